"""The best constant gain and the stability limit on small irregular graphs at d > 0, where the
neighbor law does not decouple in L's eigenvectors and analyze tracks the lifted roots from gain to
gain: against numpy's eigenvalues of the lifted matrix (lifted.py) on a grid of gains. A tester
found analyze's best gain on a star of 20 at d = 1 to be 0.00066 (ρ 0.99934) where the scene's own
0.05 gives ρ 0.95, and a 7 x 7 grid's limit "not resolved": the warm start from the last gain's
roots had lost the dominant one."""
import networkx as nx
import numpy as np
import pytest

from lifted import analyze, critical, rho, scene

CASES = {
    "star 20, d = 1": (nx.star_graph(19), 1, 0.05),
    "star 40, d = 3": (nx.star_graph(39), 3, 0.001),
    "grid 7 x 7, d = 1": (nx.grid_2d_graph(7, 7), 1, 0.01),
    "grid 4 x 4, d = 2": (nx.grid_2d_graph(4, 4), 2, 0.05),
}


@pytest.mark.parametrize("name", CASES)
def test_best_gain_and_limit_against_the_lifted_matrix(tmp_path, name):
    g, d, gain = CASES[name]
    adj = nx.to_numpy_array(g, nodelist=sorted(g.nodes()))
    x0 = np.random.default_rng(3).uniform(-1, 1, adj.shape[0])
    j = analyze(tmp_path, scene(adj, d, "neighbor", gain, x0, 20))
    assert j["constant"]["rho"] == pytest.approx(rho(adj, gain, d, "neighbor"), abs=1e-9)
    # the best gain: no gain of numpy's grid over (0, 1/Δ_max] does better, and its ρ is numpy's
    best = j["best_constant"]
    top = 1.0 / adj.sum(axis=1).max()
    grid_best = min(rho(adj, a, d, "neighbor") for a in np.linspace(top / 100, top, 100))
    assert best["rho"] == pytest.approx(rho(adj, best["gain"], d, "neighbor"), abs=1e-9)
    assert best["rho"] <= grid_best + 1e-9, (best, grid_best)
    # the limit: numpy's bisection from a gain it finds stable
    limit = j["critical_gain"]
    assert limit is not None, j.get("critical_gain_check")
    assert limit == pytest.approx(critical(adj, d, "neighbor", best["gain"]), rel=1e-6)
