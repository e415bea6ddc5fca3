"""Graphs in and out: vipro.load(graph=G) for networkx graphs, Result.to_networkx(), and GraphML
([output] graph_format, network.edges_file) checked against networkx's own reader and writer."""
import sys

import networkx as nx
import numpy as np
import pytest

import vipro

# a few steps of constant gain on a fixed start, without robots: what every test here shares
COMMON = dict(steps=3, gain={"mode": "constant", "value": 0.05}, physics={"enabled": False})


def weighted_graph(directed: bool) -> "nx.Graph":
    g = nx.gnp_random_graph(7, 0.4, seed=4, directed=directed)
    g.add_edges_from([(i, (i + 1) % 7) for i in range(7)])  # connected (directed: strongly)
    for k, (u, v) in enumerate(g.edges):
        g.edges[u, v]["weight"] = 0.5 + 0.25 * (k % 4)
    return g


def test_importing_vipro_does_not_import_networkx():
    import subprocess
    code = "import sys, vipro; sys.exit('networkx' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


@pytest.mark.parametrize("directed", [False, True])
def test_a_networkx_graph_is_the_run_s_graph_and_its_first_step_is_the_laplacian_s(directed):
    g = weighted_graph(directed)
    x0 = np.linspace(-1.0, 2.0, 7)
    r = vipro.run(vipro.load(graph=g, network={"delay": 0}, initial={"values": x0.tolist()}, **COMMON))
    # networkx's own Laplacian: L = D_in - A with A[i, j] the weight of j -> i (networkx's adjacency
    # puts u -> v at A[u, v], so the transpose)
    a = nx.to_numpy_array(g, nodelist=range(7), weight="weight").T
    lap = np.diag(a.sum(axis=1)) - a
    assert np.allclose(r.states[1], x0 - 0.05 * lap @ x0, rtol=0, atol=1e-14)
    back = r.to_networkx()  # the kind of graph it was given: an undirected one is a Graph again
    assert type(back) is (nx.DiGraph if directed else nx.Graph) and sorted(back.nodes) == list(range(7))
    assert back.number_of_edges() == g.number_of_edges()
    assert np.array_equal(nx.to_numpy_array(back, nodelist=range(7), weight="weight"),
                          nx.to_numpy_array(g, nodelist=range(7), weight="weight"))
    assert all(back.edges[e]["weight"] == g.edges[e]["weight"] for e in g.edges)


def test_delays_that_differ_by_direction_keep_a_digraph_and_a_traced_graph_counts_both_directions():
    # delays drawn per link: the ring's two directions differ somewhere, so each link is its own edge
    drawn = vipro.run(vipro.load(network={"agents": 6, "delay_min": 1, "delay_max": 5}, **COMMON)).to_networkx()
    assert type(drawn) is nx.DiGraph and drawn.number_of_edges() == 12
    assert any(drawn.edges[u, v]["delay"] != drawn.edges[v, u]["delay"] for u, v in drawn.edges)
    # a directed scene whose links are not symmetric
    one_way = vipro.run(vipro.load(graph=nx.DiGraph(nx.cycle_graph(5, create_using=nx.DiGraph)), **COMMON))
    assert type(one_way.to_networkx()) is nx.DiGraph
    # an undirected edge's messages are those of both of its links
    r = vipro.run(vipro.load(graph=nx.cycle_graph(4), network={"delay": 1, "loss": 0.3}, **COMMON), trace=True)
    g = r.to_networkx()
    assert type(g) is nx.Graph and g.number_of_edges() == 4
    m = r.messages
    for u, v in g.edges:
        both = ((m["from"] == u) & (m["to"] == v)) | ((m["from"] == v) & (m["to"] == u))
        assert g.edges[u, v]["messages"] == int(both.sum()) > 0
        assert g.edges[u, v]["lost"] == int((both & (m["arrival"] < 0)).sum())


def test_nodes_are_mapped_in_sorted_order_and_delays_come_from_the_delay_attribute():
    g = nx.Graph()
    g.add_edge("c", "a", delay=2)
    g.add_edge("a", "b", delay=5, weight=2.0)
    g.add_edge("b", "c", delay=2)
    scene = vipro.load(graph=g, **COMMON)
    assert scene.agents == 3 and scene.per_link
    back = vipro.run(scene).to_networkx()
    # a -> 0, b -> 1, c -> 2; an undirected edge's delay on both of its links
    assert back.edges[0, 1] == {"weight": 2.0, "delay": 5} and back.edges[1, 0]["delay"] == 5
    assert back.edges[2, 0]["delay"] == 2 and back.edges[1, 2]["weight"] == 1.0


def test_one_delay_on_every_edge_is_the_uniform_delay_run():
    g = nx.cycle_graph(6)
    nx.set_edge_attributes(g, 4, "delay")
    scene = vipro.load(graph=g, **COMMON)
    assert scene.delay == 4 and not scene.per_link


def test_graph_mistakes_are_refused_with_a_message():
    with pytest.raises(ValueError, match="multigraph"):
        vipro.load(graph=nx.MultiGraph([(0, 1), (0, 1)]))
    half = nx.path_graph(3)
    half.edges[0, 1]["delay"] = 3
    with pytest.raises(ValueError, match="1 of 2 edges have a delay"):
        vipro.load(graph=half)
    with pytest.raises(ValueError, match="must sort"):
        vipro.load(graph=nx.Graph([(0, "a"), ("a", 1)]))
    with pytest.raises(vipro.SceneError, match="not connected"):
        vipro.load(graph=nx.Graph([(0, 1), (2, 3)]))


def test_numpy_adjacency_and_edge_lists_as_before():
    a = np.array([[0, 1, 0], [1, 0, 2], [0, 2, 0]], dtype=float)
    from_matrix = vipro.run(vipro.load(graph=a, **COMMON))
    from_list = vipro.run(vipro.load(graph=[[0, 1], [1, 2, 2.0]], **COMMON))
    assert np.array_equal(from_matrix.graph, from_list.graph)
    assert np.array_equal(from_matrix.states, from_list.states)


def test_a_traced_run_counts_each_link_s_messages_and_losses():
    r = vipro.run(vipro.load(graph=nx.cycle_graph(4), network={"delay": 1, "loss": 0.3}, **COMMON), trace=True)
    g = r.to_networkx()
    assert sum(d["messages"] for *_, d in g.edges(data=True)) == len(r.messages)
    assert sum(d["lost"] for *_, d in g.edges(data=True)) == int((r.messages["arrival"] < 0).sum()) > 0


def test_networkx_reads_vipro_s_graphml(tmp_path):
    for network, kind in [({"agents": 6, "topology": "grid", "delay": 2}, nx.Graph),
                          ({"agents": 6, "delay_min": 1, "delay_max": 5}, nx.DiGraph)]:  # drawn per direction
        r = vipro.run(vipro.load(network=network, output={"graph": True, "graph_format": "graphml"}, **COMMON),
                      out=tmp_path / "out")
        assert not (tmp_path / "out" / "graph.csv").exists()
        g = nx.read_graphml(tmp_path / "out" / "graph.graphml", node_type=int)
        assert type(g) is kind and sorted(g.nodes) == list(range(6))
        want = {(int(f), int(t)): (float(w), int(d)) for f, t, w, d in r.graph}
        got = {}
        for u, v, data in g.edges(data=True):
            pairs = [(u, v)] if kind is nx.DiGraph else [(u, v), (v, u)]
            for e in pairs:
                got[e] = (data["weight"], data["delay"])
        assert got == want


def test_vipro_runs_the_graphml_networkx_writes(tmp_path):
    g = weighted_graph(directed=True)
    for k, e in enumerate(g.edges):
        g.edges[e]["delay"] = k % 3
    g = nx.relabel_nodes(g, {i: f"n{i}" for i in g.nodes})  # ids that are not indices: numbered in file order
    nx.write_graphml(g, tmp_path / "g.graphml")
    scene = tmp_path / "s.toml"
    scene.write_text('[network]\ntopology = "custom"\nedges_file = "g.graphml"\n')
    r = vipro.run(vipro.load(scene, **COMMON))
    assert r.scene.per_link and r.metrics["topology"] == "custom (directed)"  # edgedefault="directed"
    order = list(nx.read_graphml(tmp_path / "g.graphml").nodes)
    want = {(order.index(u), order.index(v)): (d["weight"], d["delay"]) for u, v, d in g.edges(data=True)}
    assert {(int(f), int(t)): (float(w), int(d)) for f, t, w, d in r.graph} == want
    # the same graph given as graph=G (nodes n0..n6 sort as their file order here) runs the same
    same = vipro.run(vipro.load(graph=g, **COMMON))
    # (its rows sorted, the file's in the file's order: sums in another order, equal to rounding)
    assert np.allclose(same.states, r.states, rtol=0, atol=1e-12)


def test_a_bad_graphml_is_refused_at_its_line_and_column(tmp_path):
    (tmp_path / "g.graphml").write_text('<graphml>\n  <graph edgedefault="undirected">\n    <node id="0"/><node id="1"/>\n'
                                        '    <edge source="0" target="2"/>\n  </graph>\n</graphml>\n')
    scene = tmp_path / "s.toml"
    scene.write_text('[network]\ntopology = "custom"\nedges_file = "g.graphml"\n')
    with pytest.raises(vipro.SceneError) as e:
        vipro.load(scene)
    assert (e.value.line, e.value.column) == (4, 5) and "'2', which is not in the graph" in e.value.message


def test_metrics_json_names_a_networkx_graph_by_its_summary_and_graph_csv_gives_it_back(tmp_path):
    # a 300-edge graph: its links would be ~9 kB of metrics.json's overrides; the summary is one line
    g = nx.gnm_random_graph(60, 300, seed=5)
    g.add_edges_from([(i, (i + 1) % 60) for i in range(60)])
    for k, (u, v) in enumerate(g.edges):
        g.edges[u, v]["weight"] = 0.5 + 0.125 * (k % 5)
    scene = vipro.load(graph=g, network={"delay": 2}, **COMMON)
    assert any(s.startswith("network.edges=") for s in scene.overrides)  # the Scene keeps the links, to reload
    r = vipro.run(scene, out=str(tmp_path / "out"))
    recorded = r.metrics["overrides"]
    summary = vipro.graph_summary(g)
    assert f"graph={summary}" in recorded and not any(s.startswith("network.edges=") for s in recorded)
    assert summary.startswith(f"networkx Graph: 60 agents, {2 * g.number_of_edges()} links, sha256 ")
    assert len((tmp_path / "out" / "metrics.json").read_text()) < 20000
    # the same graph built in another order has the same summary; one weight changed, another
    assert vipro.graph_summary(nx.Graph(sorted(g.edges(data=True), reverse=True))) == summary
    h = g.copy()
    h.edges[0, 1]["weight"] = 2.0 if g.edges[0, 1]["weight"] != 2.0 else 1.0
    assert vipro.graph_summary(h) != summary
    # graph.csv beside metrics.json holds every link: read as a DiGraph it is the graph that ran
    rows = np.genfromtxt(tmp_path / "out" / "graph.csv", delimiter=",", names=True)
    back = nx.DiGraph()
    back.add_nodes_from(range(60))
    back.add_weighted_edges_from((int(f), int(t), float(w)) for f, t, w in zip(rows["from"], rows["to"], rows["weight"]))
    assert vipro.graph_summary(back).split(", sha256 ")[1] == summary.split(", sha256 ")[1]
    # and as network.edges_file (its delay column the links' delays) it runs again to the same states
    again = vipro.run(vipro.load(network={"topology": "custom", "directed": True, "agents": 60,
                                          "edges_file": str(tmp_path / "out" / "graph.csv")}, **COMMON))
    assert np.array_equal(again.states, r.states)


def test_an_adjacency_and_a_list_are_summarised_too():
    a = np.array([[0.0, 1.0, 0.0], [2.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
    scene = vipro.load(graph=a, network={"directed": True}, **COMMON)
    run = vipro.run(scene)
    assert not any(s.startswith("network.adjacency=") for s in run.metrics["overrides"])
    # a_ij: the weight agent i gives j, the link j -> i; its text is what the summary hashes
    import hashlib
    text = "0,1,2.0\n1,0,1.0\n1,2,1.0\n2,1,1.0\n"
    assert f"graph=adjacency: 3 agents, 4 links, sha256 {hashlib.sha256(text.encode()).hexdigest()}" in run.metrics["overrides"]
    assert vipro.graph_summary([[0, 1], [1, 2, 0.5]]).startswith("list: 3 agents, 2 links, sha256 ")
