"""The settling step where ρ is within ~1e-7 of 1 (tens of millions of steps): vipro's prediction
against the lifted matrix's own powers, M^k X(0) by repeated squaring in long double (80-bit,
numpy's matrix_power: no eigenvalue involved), and, at d = 0, against the closed form x(k) =
Σ_m (1 − aλ_m)^k u_m u_mᵀ x0 with (1 − aλ)^k = exp(k log1p(−aλ)) (numpy's eigh of L).

Double precision fixes ρ itself to ~1e-16, so ρ^k to ~k·1e-16 relative (1e-8 at 1e8 steps), and a
step changes δ by 1 − ρ = 1e-7: a crossing within ~0.2 of a step is not decided by a computation in
doubles (vipro's, or these in float64: matrix_power's squarings amplify their round-off by k and
landed a step early; numpy's eig of the lifted matrix, 21 steps late, on the 8-ring). One step is
allowed between vipro and the long-double reference."""
import numpy as np
import pytest

from lifted import analyze, rho, scene


def ring(n):
    adj = np.zeros((n, n))
    for i in range(n):
        adj[i, (i + 1) % n] = adj[(i + 1) % n, i] = 1.0
    return adj


def lifted_long(adj, a, d):
    """The neighbor law's lifted matrix (lifted.py's) in long double: B0 = I − aD, Bd = aA."""
    n = adj.shape[0]
    adj, a = adj.astype(np.longdouble), np.longdouble(a)
    m = np.zeros((n * (d + 1), n * (d + 1)), dtype=np.longdouble)
    m[:n, :n] += np.eye(n, dtype=np.longdouble) - a * np.diag(adj.sum(axis=1))
    m[:n, n * d:] += a * adj
    for s in range(1, d + 1):
        m[n * s:n * (s + 1), n * (s - 1):n * s] = np.eye(n, dtype=np.longdouble)
    return m


def squared(adj, a, d, x0):
    """δ(k) of X(0) = [x0; …; x0] (the history rule) as M^k X(0), in long double."""
    m, n = lifted_long(adj, a, d), len(x0)
    x = np.tile(np.asarray(x0, dtype=np.longdouble), d + 1)
    return lambda k: float(np.ptp((np.linalg.matrix_power(m, int(k)) @ x)[:n]))


def closed_form(adj, a, x0):
    """δ(k) at d = 0 from L's eigenvectors: (I − aL)^k x0."""
    w, v = np.linalg.eigh(np.diag(adj.sum(axis=1)) - adj)
    c, log_z = v.T @ x0, np.log1p(-a * w)
    return lambda k: float(np.ptp(v @ (np.exp(k * log_z) * c)))


def last_crossing(delta, tau, hi):
    """The step after the last k with δ(k) > τ, by bisection on k in [0, hi] (δ falls monotonically
    there: checked by the caller at the steps after it)."""
    lo = 0
    assert delta(lo) > tau >= delta(hi)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if delta(mid) > tau:
            lo = mid
        else:
            hi = mid
    return hi


# (agents, d, 1 − ρ wanted): 8 and 12 agents take vipro's dense path up to 64 agents (or the modes
# where the roots crowd), 80 agents the modes path; 1e-7 was "not predicted" there before
CASES = [(8, 0, 1e-7), (12, 2, 1e-7), (10, 3, 5e-8), (80, 0, 1e-7)]


@pytest.mark.parametrize("n,d,gap", CASES)
def test_slow_settling_step(tmp_path, n, d, gap):
    adj = ring(n)
    lam2 = 2.0 - 2.0 * np.cos(2.0 * np.pi / n)
    gain = gap / lam2
    r = rho(adj, gain, d, "neighbor")
    assert 0.5 * gap < 1.0 - r < 2.0 * gap
    x0 = np.random.default_rng(7 + n + d).uniform(-1, 1, n)
    j = analyze(tmp_path, scene(adj, d, "neighbor", gain, x0, 10))
    tau = j["threshold"]
    predicted = j["predicted_settling_step"]
    assert predicted is not None, j["constant"]
    # the long double powers cost (N(d + 1))³ a product: the 80 agents (d = 0) take the closed form
    delta = squared(adj, gain, d, x0) if n <= 20 else closed_form(adj, gain, x0)
    # the envelope of the slowest mode (λ₂'s, of multiplicity 2 on a ring): x0's part in it decays
    # as ρ^k, so δ falls to τ near ln(C/τ)/ln(1/ρ), C its spread
    w, v = np.linalg.eigh(np.diag(adj.sum(axis=1)) - adj)
    slow = v[:, np.abs(w - lam2) < 1e-9]
    c = float(np.ptp(slow @ (slow.T @ x0)))
    envelope = np.log(c / tau) / -np.log(r)
    ref = last_crossing(delta, tau, int(3 * envelope))
    for k in (ref, ref + 1, ref + 10, ref + 1000, ref + 10 ** 5):
        assert delta(k) <= tau, k
    assert delta(ref - 1) > tau
    if d == 0 and n <= 20:  # the two references agree
        assert abs(last_crossing(closed_form(adj, gain, x0), tau, int(3 * envelope)) - ref) <= 1
    assert abs(predicted - ref) <= 1, (predicted, ref, envelope)
    # the spread analyze gives the step, from ρ's accuracy: k·Δρ/(1 − ρ), and it covers the error
    c_json = j["constant"]
    within = c_json["predicted_settling_step_within"]
    bound = predicted * c_json["accuracy"] / (1.0 - c_json["rho"])
    assert within == (np.ceil(bound) if bound >= 0 else None), (within, bound)
    assert within >= abs(predicted - ref), (within, predicted, ref)
    # the other modes decay faster: the envelope formula is within a step per mille
    assert abs(predicted - envelope) <= 1e-3 * envelope, (predicted, envelope)
