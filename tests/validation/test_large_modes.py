"""The modes path on 300 agents (docs/analysis.md, "Mode decomposition"): ρ at the scene's gain and
at the best gain, and the stability limit, against numpy's eigenvalues of the lifted companion
matrix built from first principles (lifted.py), on graphs that decouple: d = 0 on an irregular
graph (either law is I - aL), the full law on an irregular graph at d = 1, a regular graph at d = 1;
and a directed graph of 100 agents at d = 0, whose searches run Arnoldi. numpy's bisection on ρ
would take minutes at this size, so the limit is checked where it matters: numpy's ρ below 1
halfway from the best gain to it and just below it, and at or above 1 just past it."""
import networkx as nx
import numpy as np
import pytest

from lifted import analyze, rho, scene

N = 300


def _connected(make):
    for k in range(100):
        g = make(k)
        if nx.is_connected(g):
            return nx.to_numpy_array(g, nodelist=sorted(g.nodes()))
    raise RuntimeError("no connected draw")


CASES = {
    "random d=0 neighbor": (lambda: _connected(lambda k: nx.gnp_random_graph(N, 0.03, seed=100 + k)), 0, "neighbor"),
    "geometric d=1 full": (lambda: _connected(lambda k: nx.random_geometric_graph(N, 0.12, seed=200 + k)), 1, "full"),
    "4-regular d=1 neighbor": (lambda: _connected(lambda k: nx.random_regular_graph(4, N, seed=300 + k)), 1, "neighbor"),
}


def _directed(n, seed):
    """A ring of arcs i -> i+1 and random extra arcs (as cases.py), weights 1."""
    rng = np.random.default_rng(seed)
    adj = (rng.random((n, n)) < 0.05).astype(float)
    np.fill_diagonal(adj, 0.0)
    for i in range(n):
        adj[(i + 1) % n, i] = 1.0
    return adj


@pytest.mark.parametrize("name", CASES)
def test_modes_against_the_lifted_matrix(tmp_path, name):
    make, d, model = CASES[name]
    adj = make()
    degrees = adj.sum(axis=1)
    gain = 0.5 / degrees.max()
    x0 = np.random.default_rng(7).uniform(-1, 1, N)
    j = analyze(tmp_path, scene(adj, d, model, gain, x0, 20))
    assert j["constant"]["method"].startswith("modes"), j["constant"]["method"]
    assert j["constant"]["rho"] == pytest.approx(rho(adj, gain, d, model), abs=1e-9)
    best = j["best_constant"]
    assert best["rho"] == pytest.approx(rho(adj, best["gain"], d, model), abs=1e-9)
    limit = j["critical_gain"]
    if model == "full":  # closed form a*(d) = 2 sin(π/(2(2d+1))) / λ_max, and the lifted ρ there
        assert limit == pytest.approx(2 * np.sin(np.pi / (2 * (2 * d + 1))) / np.linalg.eigvalsh(np.diag(degrees) - adj)[-1], rel=1e-12)
    assert limit is not None
    for a in ((best["gain"] + limit) / 2, limit * (1 - 1e-6)):
        assert rho(adj, a, d, model) < 1.0, a
    assert rho(adj, limit * (1 + 1e-6), d, model) >= 1.0


def test_a_directed_graph_at_d0_goes_to_arnoldi(tmp_path):
    """No mode decomposition (L is not symmetric) and no delay: the searches run Arnoldi at once
    above 64 agents (an LU of P(z) per root would cost O(N⁴) a sweep); the limit against numpy."""
    adj = _directed(100, 5)
    gain = 0.5 / adj.sum(axis=1).max()
    x0 = np.random.default_rng(8).uniform(-1, 1, 100)
    j = analyze(tmp_path, scene(adj, 0, "neighbor", gain, x0, 20, directed=True))
    assert j["constant"]["rho"] == pytest.approx(rho(adj, gain, 0, "neighbor"), abs=1e-9)
    assert j["critical_gain_check"]["method"].startswith("lifted (Arnoldi)"), j["critical_gain_check"]
    limit = j["critical_gain"]
    assert limit is not None, j["critical_gain_check"]
    assert rho(adj, limit * (1 - 1e-6), 0, "neighbor") < 1.0
    assert rho(adj, limit * (1 + 1e-6), 0, "neighbor") >= 1.0
