"""ρ, the best constant gain's ρ and the stability limit against numpy's dense eigenvalues of the
lifted matrix (lifted.py), on graph families from fixed seeds (cases.py), both models."""
import json
import os

import numpy as np
import pytest

from cases import FAMILIES, draw
from lifted import analyze, critical, rho, scene

PER_FAMILY = 29  # 7 families: 203 cases
CASES = [(f, s) for f in FAMILIES for s in range(PER_FAMILY)]


def record(**row):
    """VIPRO_VALIDATION_REPORT=FILE: one JSON line per case (the accuracy table of docs/analysis.md)."""
    if os.environ.get("VIPRO_VALIDATION_REPORT"):
        with open(os.environ["VIPRO_VALIDATION_REPORT"], "a") as f:
            f.write(json.dumps(row) + "\n")


@pytest.mark.parametrize("family,seed", CASES)
def test_rho_and_critical_gain(tmp_path, family, seed):
    adj, d, model = draw(family, seed)
    n = adj.shape[0]
    gain = 0.5 / adj.sum(axis=1).max()
    x0 = np.random.default_rng(seed).uniform(-1, 1, n)
    j = analyze(tmp_path, scene(adj, d, model, gain, x0, 50, directed=family == "directed"))
    best = j["best_constant"]
    ref_rho, ref_best = rho(adj, gain, d, model), rho(adj, best["gain"], d, model)
    ref = critical(adj, d, model, best["gain"]) if ref_best < 1.0 else None
    record(family=family, seed=seed, model=model, d=d, method=j["constant"]["method"],
           rho_error=abs(j["constant"]["rho"] - ref_rho), best_method=best["method"],
           best_rho_error=abs(best["rho"] - ref_best), critical=j["critical_gain"], critical_ref=ref,
           critical_method=j["critical_gain_check"]["method"])
    # ρ at the scene's gain and at the best gain vipro reports
    assert j["constant"]["rho"] == pytest.approx(ref_rho, abs=1e-8)
    assert best["rho"] == pytest.approx(ref_best, abs=1e-8)
    # the stability limit: bisection on numpy's ρ from vipro's best gain
    if ref is None:
        assert j["critical_gain"] is None
    else:
        assert j["critical_gain"] == pytest.approx(ref, rel=1e-6), j["critical_gain_check"]


@pytest.mark.skipif(not os.environ.get("VIPRO_VALIDATION_EXTENDED"), reason="extended set: VIPRO_VALIDATION_EXTENDED=1")
def test_arnoldi_above_the_dense_limit(tmp_path):
    """d = 0 on a random geometric graph of 2600 agents: the lifted matrix (2600 rows) is above the
    dense limit and N above Aberth's; M = I − aL, whose eigenvalues numpy gets exactly (eigvalsh).
    Extended: vipro's analyze takes 2.5 minutes here (a dense Laplacian and ~200 Arnoldi solves)."""
    import networkx as nx
    g = nx.random_geometric_graph(2600, 0.045, seed=3)
    g = g.subgraph(max(nx.connected_components(g), key=len)).copy()
    adj = nx.to_numpy_array(g, nodelist=sorted(g.nodes()))
    if adj.shape[0] <= 2500:
        pytest.skip("component too small")
    lap = np.diag(adj.sum(axis=1)) - adj
    lam = np.linalg.eigvalsh(lap)
    gain = 0.5 / adj.sum(axis=1).max()
    ref = max(abs(1 - gain * lam[1]), abs(1 - gain * lam[-1]))
    x0 = np.random.default_rng(1).uniform(-1, 1, adj.shape[0])
    j = analyze(tmp_path, scene(adj, 0, "neighbor", gain, x0, 5))
    record(family="geometric-2600", seed=3, model="neighbor", d=0, method=j["constant"]["method"],
           rho_error=abs(j["constant"]["rho"] - ref))
    assert j["constant"]["method"].startswith("lifted (Arnoldi)")
    assert j["constant"]["rho"] == pytest.approx(ref, abs=1e-8)


@pytest.mark.skipif(not os.environ.get("VIPRO_VALIDATION_EXTENDED"), reason="extended set: VIPRO_VALIDATION_EXTENDED=1")
def test_aberth_above_the_dense_limit(tmp_path):
    """The issue's case: 12 agents, d = 220 (2652 rows; numpy takes minutes per gain)."""
    import networkx as nx
    g = next(nx.gnp_random_graph(12, 0.4, seed=k) for k in range(100) if nx.is_connected(nx.gnp_random_graph(12, 0.4, seed=k)))
    adj = nx.to_numpy_array(g)
    x0 = np.random.default_rng(2).uniform(-1, 1, 12)
    for gain in (0.01, 0.05, 0.1):
        j = analyze(tmp_path, scene(adj, 220, "neighbor", gain, x0, 5))
        assert j["constant"]["rho"] == pytest.approx(rho(adj, gain, 220, "neighbor"), abs=1e-9)
