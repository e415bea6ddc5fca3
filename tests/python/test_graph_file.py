"""network.edges_file: the graph.csv one run writes feeds another, which gives the same states."""
import numpy as np

import vipro

# what both runs share; the first draws its graph (and per-link delays), the second reads them
COMMON = 'steps = 400\nseed = 11\n[gain]\nmode = "constant"\nvalue = 0.04\n[physics]\nenabled = false\n'


def run_twice(tmp_path, network: str):
    first = tmp_path / "first.toml"
    first.write_text(COMMON + "[network]\n" + network)
    a = vipro.run(vipro.load(first), out=tmp_path / "first")
    again = tmp_path / "again.toml"  # the path is relative to this file, not to the working folder
    again.write_text(COMMON + '[network]\ntopology = "custom"\nedges_file = "first/graph.csv"\n')
    return a, vipro.run(vipro.load(again))


def test_a_random_graph_with_per_link_delays_runs_again_from_its_graph_csv(tmp_path):
    a, b = run_twice(tmp_path, 'agents = 9\ntopology = "random"\np = 0.4\ngraph_seed = 5\ndelay_min = 1\ndelay_max = 7\n')
    assert len(set(a.graph["delay"])) > 1 and b.scene.per_link  # the per-link delays came with the file
    # no one delay (network.delay's default 50 was never used): the range the links' delays span
    drawn = (int(a.graph["delay"].min()), int(a.graph["delay"].max()))
    for r in (a, b):
        assert r.scene.delay is None and r.metrics["delay"] is None
        assert (r.metrics["delay_min"], r.metrics["delay_max"]) == drawn
    assert np.array_equal(a.graph, b.graph)
    assert np.array_equal(a.states, b.states) and a.states.shape == (401, 9)
    assert a.metrics["convergence_step"] == b.metrics["convergence_step"]


def test_a_ring_of_one_delay_runs_again_as_the_same_uniform_delay(tmp_path):
    a, b = run_twice(tmp_path, 'agents = 7\ndelay = 12\n')
    assert b.scene.delay == 12 and not b.scene.per_link  # one delay for every link: the uniform run
    assert a.metrics["delay"] == b.metrics["delay"] == 12 and "delay_min" not in b.metrics
    assert np.array_equal(a.states, b.states)


def test_weights_and_directions_come_from_the_file(tmp_path):
    (tmp_path / "g.csv").write_text("from,to,weight\n0,1,2.5\n1,2,1\n2,0,0.5\n")
    scene = tmp_path / "s.toml"
    scene.write_text('[network]\ntopology = "custom"\ndirected = true\nedges_file = "g.csv"\ndelay = 0\n')
    r = vipro.run(vipro.load(scene, steps=1, gain={"mode": "constant", "value": 0.1},
                             initial={"values": [1.0, 2.0, 4.0]}))
    # x_i(1) = x_i + a * sum_j w_ij (x_j - x_i) over the links j -> i, computed here
    x = np.array([1.0, 2.0, 4.0])
    expected = x + 0.1 * np.array([0.5 * (x[2] - x[0]), 2.5 * (x[0] - x[1]), 1.0 * (x[1] - x[2])])
    assert np.allclose(r.states[1], expected, rtol=0, atol=1e-15)
    assert sorted(zip(r.graph["from"], r.graph["to"], r.graph["weight"])) == [(0, 1, 2.5), (1, 2, 1.0), (2, 0, 0.5)]
