"""The second-order law, a leader on its reference and saturation against plain numpy loops of
docs/model.md's equations. Differences are relative to the states' size: a run that diverges
grows to 1e6 and more, and the loops sum in their own order."""
import numpy as np
import pytest

from replay import adjacency, graph, initial, run, scene_text


def delayed(rows, k, d):
    return rows[max(0, k - d)]


def first_order(A, xs, k, d, a, model):
    x, old = xs[k], delayed(xs, k, d)
    own = old if model == "full" else x
    return x + a * (A @ old - A.sum(axis=1) * own)


def second_order(A, xs, vs, k, d, a, model, dt, gamma):
    """u_i = Σ_j a_ij [(x_j(k-d) - s_i) + γ (v_j(k-d) - w_i)], x += T v, v += T a u."""
    x, v, xo, vo = xs[k], vs[k], delayed(xs, k, d), delayed(vs, k, d)
    s, w = (xo, vo) if model == "full" else (x, v)
    deg = A.sum(axis=1)
    u = (A @ xo - deg * s) + gamma * (A @ vo - deg * w)
    return x + dt * v, v + dt * a * u


def close(expected, got, scale):
    return np.abs(expected - got).max() <= 1e-10 * max(1.0, scale)


# graph, agents, seed, delay, gain, model, T, γ
SECOND = [
    ("ring", 8, 1, 0, 0.1, "neighbor", 0.5, 2.0),
    ("ring", 8, 2, 5, 0.05, "neighbor", 0.5, 4.0),
    ("er", 10, 3, 3, 0.05, "full", 0.5, 3.0),
    ("star", 7, 4, 2, 0.05, "neighbor", 1.0, 2.0),
    ("complete", 6, 5, 6, 0.3, "neighbor", 1.0, 1.0),  # diverges: relative comparison
]


@pytest.mark.parametrize("case", SECOND, ids=lambda c: f"{c[0]}{c[1]}-s{c[2]}-d{c[3]}-{c[5]}")
def test_second_order_law(case):
    kind, n, seed, d, a, model, dt, gamma = case
    g = graph(kind, n, seed)
    x0 = initial(n, seed)
    v0 = initial(n, seed + 100, -0.2, 0.2)
    vel = ", ".join(repr(float(v)) for v in v0)
    extra = f'[protocol]\nlaw = "second-order"\ndt = {dt}\ndamping = {gamma}\n'
    text = scene_text(g, x0, d, a, model, 600, extra).replace("[gain]", f"velocities = [{vel}]\n[gain]")
    r = run(text)
    A = adjacency(g)
    xs, vs = [x0], [v0]
    for k in range(len(r.states) - 1):
        x, v = second_order(A, xs, vs, k, d, a, model, dt, gamma)
        xs.append(x), vs.append(v)
    xs, vs = np.array(xs), np.array(vs)
    for k in range(len(r.states)):
        scale = np.abs(xs[k]).max() + np.abs(vs[k]).max()
        assert close(xs[k], r.states[k], scale), f"x at step {k}"
        assert close(vs[k], r.velocities[k], scale), f"v at step {k}"


# graph, agents, seed, delay, gain, model, max_step
SATURATED = [
    ("ring", 6, 1, 10, 0.12, "neighbor", 0.05),
    ("er", 10, 2, 4, 0.08, "full", 0.02),
    ("complete", 8, 3, 5, 0.3, "neighbor", 1.0),  # grows until the clamp binds everywhere
]


@pytest.mark.parametrize("case", SATURATED, ids=lambda c: f"{c[0]}{c[1]}-s{c[2]}-d{c[3]}-{c[5]}")
def test_saturation(case):
    kind, n, seed, d, a, model, m = case
    g = graph(kind, n, seed)
    x0 = initial(n, seed)
    r = run(scene_text(g, x0, d, a, model, 800, f"[protocol]\nmax_step = {m}\n"))
    A = adjacency(g)
    xs = [x0]
    for k in range(len(r.states) - 1):
        law = first_order(A, xs, k, d, a, model)
        xs.append(xs[k] + np.clip(law - xs[k], -m, m))
    xs = np.array(xs)
    for k in range(len(r.states)):
        assert close(xs[k], r.states[k], np.abs(xs[k]).max()), f"step {k}"
    assert np.abs(np.diff(r.states, axis=0)).max() <= m * (1 + 1e-12)


# graph, agents, seed, delay, gain, model, leader, ramp start, slope
LED = [
    ("ring", 6, 1, 5, 0.1, "neighbor", 0, 1.0, 0.002),
    ("er", 10, 2, 3, 0.05, "full", 4, -2.0, 0.0),
    ("path", 8, 3, 0, 0.2, "neighbor", 7, 0.5, -0.001),
]


@pytest.mark.parametrize("case", LED, ids=lambda c: f"{c[0]}{c[1]}-s{c[2]}-d{c[3]}-{c[5]}")
def test_leader_on_a_ramp(case):
    kind, n, seed, d, a, model, leader, start, slope = case
    g = graph(kind, n, seed)
    x0 = initial(n, seed)
    extra = (f'[protocol]\nleader = {leader}\n[protocol.reference]\nkind = "ramp"\nstart = {start}\n'
             f"slope = {slope}\n")
    r = run(scene_text(g, x0, d, a, model, 800, extra))
    A = adjacency(g)
    first = x0.copy()
    first[leader] = start
    xs = [first]
    for k in range(len(r.states) - 1):
        nxt = first_order(A, xs, k, d, a, model)
        nxt[leader] = start + slope * (k + 1)
        xs.append(nxt)
    xs = np.array(xs)
    for k in range(len(r.states)):
        assert close(xs[k], r.states[k], np.abs(xs[k]).max()), f"step {k}"
    # the tracking error e(k) = max_i |x_i(k) - r(k)|, and its mean over the last 10 % of the steps
    ref = start + slope * np.arange(len(xs))
    e = np.abs(xs - ref[:, None]).max(axis=1)
    tail = e[len(e) - max(1, len(e) // 10):]
    assert r.metrics["leader"]["max_error"] == pytest.approx(e[1:].max(), rel=1e-9)
    assert r.metrics["leader"]["final_mean_error"] == pytest.approx(tail.mean(), rel=1e-6)
