"""The settling step: vipro's prediction (the initial state in its modes) and its measured run
against a numpy simulation of the same update (lifted.py), on graph families from fixed seeds."""
import numpy as np
import pytest

from cases import FAMILIES, draw
from lifted import analyze, scene, simulate

PER_FAMILY = 5  # 7 families: 35 cases
CASES = [(f, s) for f in FAMILIES for s in range(PER_FAMILY)]
STEPS = 4000


def settling_step(delta, tau):
    """The step after the last k with δ(k) > τ (None if δ is still above τ at the end)."""
    above = np.nonzero(delta > tau)[0]
    if len(above) == 0:
        return 0
    return None if above[-1] == len(delta) - 1 else int(above[-1]) + 1


@pytest.mark.parametrize("family,seed", CASES)
def test_settling_step(tmp_path, family, seed):
    adj, d, model = draw(family, seed)
    n = adj.shape[0]
    deg = adj.sum(axis=1).max()
    # a stable gain: well inside the convexity bound (neighbor) or a*(d) (full, symmetric)
    gain = 0.3 / deg if model == "neighbor" else 0.3 * 2 * np.sin(np.pi / (2 * (2 * d + 1))) / (2 * deg)
    x0 = np.random.default_rng(100 + seed).uniform(-1, 1, n) + 3.0  # mean far from 0: τ relative to it
    j = analyze(tmp_path, scene(adj, d, model, gain, x0, STEPS, directed=family == "directed"))
    delta = simulate(adj, gain, d, model, x0, STEPS)
    ref = settling_step(delta, j["threshold"])
    if ref is None:
        pytest.skip("does not settle within the run")
    assert j["measured"]["settling_step"] == ref
    predicted = j["predicted_settling_step"]
    assert predicted is not None
    # the bar for the prediction: 15 % or 2(d + 1) steps
    assert abs(predicted - ref) <= max(0.15 * ref, 2 * (d + 1)), (predicted, ref)
