"""network.partition = "rcm" (docs/distributed.md, "A bandwidth-reducing order"): the bandwidth of
vipro's reverse Cuthill-McKee order, as `vipro analyze --ranks R --json` reports it, against
scipy.sparse.csgraph.reverse_cuthill_mckee's on the same graphs: shuffled grids, a random geometric
graph and clusters joined by single links (vipro refuses a graph that is not connected, so a graph
of several components never reaches a run; its unit test, test_core's [graph_order], covers them).
vipro's must be no worse than 1.1 times scipy's. The index order's bandwidth and halo per rank are
checked against numpy's reading of the same links. Where RCM is no narrower (a star whose hub is in
the middle, a path in order: scipy's RCM has no smaller halo, no smaller bandwidth) vipro keeps
index order and says "index (rcm not narrower)". Graphs above analyze's 4000 agents, so that it
reports the memory and the partition without the spectrum."""
import json
import math
import os
import subprocess

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components, reverse_cuthill_mckee

VIPRO = os.environ.get("VIPRO_EXE", "vipro")


def grid_links(rows, cols, first=0):
    i = np.arange(rows * cols).reshape(rows, cols) + first
    right = np.stack([i[:, :-1].ravel(), i[:, 1:].ravel()], axis=1)
    down = np.stack([i[:-1, :].ravel(), i[1:, :].ravel()], axis=1)
    return np.concatenate([right, down])


def geometric_links(n, seed):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0.0, 1.0, size=(n, 2))
    radius = 1.6 * math.sqrt(math.log(n) / (math.pi * n))  # above the connectivity threshold
    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    a, b = np.nonzero(np.triu(d < radius, k=1))
    return np.stack([a, b], axis=1)


def clusters_links(seed):
    """three 40 x 40 grids, the first joined to the second and the second to the third by one link"""
    parts = [grid_links(40, 40, 1600 * k) for k in range(3)]
    bridges = np.array([[1599, 1600], [3199, 3200]])
    return np.concatenate(parts + [bridges])


def shuffled(links, n, seed):
    label = np.random.default_rng(seed).permutation(n)
    return label[links]


def undirected(links, n):
    a = np.concatenate([links[:, 0], links[:, 1]])
    b = np.concatenate([links[:, 1], links[:, 0]])
    return csr_matrix((np.ones(a.size), (a, b)), shape=(n, n))


def bandwidth(links, order):
    position = np.empty(order.size, dtype=np.int64)
    position[order] = np.arange(order.size)
    return int(np.abs(position[links[:, 0]] - position[links[:, 1]]).max())


def vipro_partition(tmp_path, links, n, partition, ranks):
    edges = tmp_path / "edges.csv"
    both = np.concatenate([links, links[:, ::-1]])
    np.savetxt(edges, both, fmt="%d", delimiter=",", header="from,to", comments="")
    scene = tmp_path / "scene.toml"
    scene.write_text(f'[network]\ntopology = "custom"\nedges_file = "edges.csv"\ndelay = 3\npartition = "{partition}"\n'
                     "[physics]\nenabled = false\n[render]\nenabled = false\n")
    out = subprocess.run([VIPRO, "analyze", str(scene), "--ranks", str(ranks), "--json"], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)["partition"]


CASES = [
    ("shuffled grid 70 x 60", lambda: (shuffled(grid_links(70, 60), 4200, 1), 4200)),
    ("shuffled grid 65 x 65", lambda: (shuffled(grid_links(65, 65), 4225, 2), 4225)),
    ("shuffled grid 100 x 45", lambda: (shuffled(grid_links(100, 45), 4500, 3), 4500)),
    ("random geometric graph of 4100", lambda: (geometric_links(4100, 4), 4100)),
    ("three shuffled clusters joined by single links", lambda: (shuffled(clusters_links(5), 4800, 5), 4800)),
]


@pytest.mark.parametrize("name,make", CASES, ids=[c[0] for c in CASES])
def test_rcm_bandwidth_against_scipy(tmp_path, name, make):
    links, n = make()
    assert connected_components(undirected(links, n), directed=False)[0] == 1
    reference = bandwidth(links, reverse_cuthill_mckee(undirected(links, n), symmetric_mode=True))
    shuffled_bandwidth = bandwidth(links, np.arange(n))
    got = vipro_partition(tmp_path, links, n, "rcm", 4)
    assert got["order"] == "rcm"
    assert got["bandwidth"] <= math.ceil(1.1 * reference), f"{name}: vipro {got['bandwidth']}, scipy {reference}"
    assert got["bandwidth"] < shuffled_bandwidth / 10  # the shuffle is undone, not merely dented


@pytest.mark.parametrize("ranks", [2, 4])
def test_index_order_bandwidth_and_halo_against_numpy(tmp_path, ranks):
    links, n = shuffled(grid_links(70, 60), 4200, 6), 4200
    got = vipro_partition(tmp_path, links, n, "index", ranks)
    assert got["order"] == "index"
    assert got["bandwidth"] == bandwidth(links, np.arange(n))
    owner = np.searchsorted([n * r // ranks for r in range(1, ranks)], np.arange(n), side="right")
    both = np.concatenate([links, links[:, ::-1]])
    halo = [np.unique(both[(owner[both[:, 0]] == r) & (owner[both[:, 1]] != r), 1]).size for r in range(ranks)]
    assert got["halo_agents"] == halo


def halo_total(links, order, ranks):
    """Σ over the ranks of the outside agents a block's agents hear, blocks along `order`"""
    n = order.size
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)
    owner = np.searchsorted([n * r // ranks for r in range(1, ranks)], position, side="right")
    both = np.concatenate([links, links[:, ::-1]])
    return sum(np.unique(both[(owner[both[:, 0]] == r) & (owner[both[:, 1]] != r), 1]).size for r in range(ranks))


def star_links(n, hub):
    return np.array([[hub, i] for i in range(n) if i != hub])


NOT_NARROWER = [
    # a star whose hub is in the middle: RCM puts it at one end (bandwidth ~N against ~N/2), same halo
    ("star of 200, hub 63", lambda: (star_links(200, 63), 200)),
    # a path numbered along itself: bandwidth 1 either way, the same halo
    ("path of 300 in order", lambda: (np.stack([np.arange(299), np.arange(1, 300)], axis=1), 300)),
]


@pytest.mark.parametrize("name,make", NOT_NARROWER, ids=[c[0] for c in NOT_NARROWER])
@pytest.mark.parametrize("ranks", [2, 4])
def test_rcm_not_narrower_than_index_order_keeps_index_order(tmp_path, name, make, ranks):
    links, n = make()
    index = np.arange(n)
    scipy_rcm = reverse_cuthill_mckee(undirected(links, n), symmetric_mode=True)
    # scipy's RCM is no better than index order here: not a smaller halo, not a smaller bandwidth
    assert halo_total(links, scipy_rcm, ranks) >= halo_total(links, index, ranks)
    assert bandwidth(links, scipy_rcm) >= bandwidth(links, index)
    got = vipro_partition(tmp_path, links, n, "rcm", ranks)
    assert got["order"] == "index (rcm not narrower)"
    assert got["bandwidth"] == bandwidth(links, index)
    assert sum(got["halo_agents"]) == halo_total(links, index, ranks)


def test_rcm_kept_where_it_is_narrower(tmp_path):
    # the shuffled grid: scipy's RCM halves the halo and more; vipro keeps its own RCM order
    links, n = shuffled(grid_links(70, 60), 4200, 7), 4200
    scipy_rcm = reverse_cuthill_mckee(undirected(links, n), symmetric_mode=True)
    assert 2 * halo_total(links, scipy_rcm, 4) < halo_total(links, np.arange(n), 4)
    got = vipro_partition(tmp_path, links, n, "rcm", 4)
    assert got["order"] == "rcm"
    assert sum(got["halo_agents"]) < halo_total(links, np.arange(n), 4)
    assert got["bandwidth"] <= math.ceil(1.1 * bandwidth(links, scipy_rcm))
