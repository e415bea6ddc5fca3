"""Event-triggered sending (docs/model.md, "Saturation and a leader", event paragraph) against a
replay of its rule on the recorded states: who broadcast, the counts metrics.json reports, the
saving up to settling, the law itself with x̂ in place of x, the mean the broadcast own term keeps,
and on a per-link network the message trace."""
import numpy as np
import pytest

from replay import adjacency, broadcasts, graph, initial, run, scene_text, settling_step

# graph, agents, seed, delay, gain, model, own term, c0, c1, α
CASES = [
    ("ring", 6, 1, 20, 0.05, "neighbor", "state", 2e-4, 0.02, 0.005),
    ("ring", 6, 2, 0, 0.2, "neighbor", "broadcast", 1e-3, 0.05, 0.01),
    ("er", 10, 3, 3, 0.04, "neighbor", "state", 1e-3, 0.1, 0.02),
    ("er", 10, 4, 3, 0.04, "neighbor", "broadcast", 1e-3, 0.1, 0.02),
    ("er", 12, 5, 0, 0.05, "neighbor", "broadcast", 5e-4, 0.05, 0.01),
    ("star", 7, 6, 4, 0.05, "full", "state", 1e-3, 0.05, 0.01),
    ("path", 8, 7, 2, 0.1, "full", "broadcast", 1e-3, 0.05, 0.03),
    ("complete", 6, 8, 0, 0.1, "neighbor", "state", 0.0, 0.0, 0.0),
]


def event_case(case, steps=1500, extra=""):
    kind, n, seed, d, a, model, own, c0, c1, alpha = case
    g = graph(kind, n, seed)
    x0 = initial(n, seed)
    protocol = (f'[protocol]\ntrigger = "event"\nown_term = "{own}"\nthreshold = {c0}\n'
                f'threshold_decay_start = {c1}\nthreshold_decay_rate = {alpha}\n')
    return g, x0, run(scene_text(g, x0, d, a, model, steps, protocol + extra))


def law_step(A, x, heard, own_hat, a, model, own):
    """One step of docs/model.md's law with the neighbours' x̂_j(k - d): own term x_i(k) (neighbor,
    state), x̂_i(k) (neighbor, broadcast) or x̂_i(k - d) (full)."""
    if model == "full":
        own_value = heard
    else:
        own_value = own_hat if own == "broadcast" else x
    return x + a * (A @ heard - A.sum(axis=1) * own_value)


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}{c[1]}-s{c[2]}-d{c[3]}-{c[5]}-{c[6]}")
def test_counts_and_law_match_a_replay(case):
    kind, n, seed, d, a, model, own, c0, c1, alpha = case
    g, x0, r = event_case(case)
    x = r.states
    assert np.array_equal(r.steps, np.arange(len(x)))
    sent, hat = broadcasts(x, c0, c1, alpha)
    degree = np.array([g.degree(i) for i in range(n)])
    t = r.metrics["trigger"]
    links = 2 * g.number_of_edges()
    assert t["broadcasts"] == int(sent.sum())
    assert t["messages"] == int((sent * degree).sum())
    assert t["periodic_messages"] == len(x) * links
    assert t["saved_fraction"] == pytest.approx(1 - sent.sum(axis=0) @ degree / (len(x) * links), rel=1e-12)
    gaps = np.concatenate([np.diff(np.nonzero(sent[:, i])[0]) for i in range(n)])
    assert t["mean_interval"] == pytest.approx(gaps.mean() if len(gaps) else 0.0, rel=1e-12)
    assert t["max_interval"] == (int(gaps.max()) if len(gaps) else 0)
    # up to settling: δ, τ and S computed here
    delta = x.max(axis=1) - x.min(axis=1)
    tau = 1e-3 * abs(x0.mean())
    s = settling_step(delta, tau)
    assert r.metrics["settling_step"] == s
    if s is None:
        assert t["saved_until_settled"] is None
    else:
        until = int((sent[: s + 1] * degree).sum())
        assert t["messages_until_settled"] == until
        assert t["saved_until_settled"] == pytest.approx(1 - until / ((s + 1) * links), rel=1e-12, abs=1e-15)
    # the law, from the replayed x̂: every row from the one before, to rounding
    A = adjacency(g)
    scale = max(1.0, np.abs(x).max())
    for k in range(len(x) - 1):
        heard = hat[max(0, k - d)]
        expected = law_step(A, x[k], heard, hat[k], a, model, own)
        assert np.abs(expected - x[k + 1]).max() <= 1e-12 * scale, f"step {k}"


@pytest.mark.parametrize("case", [c for c in CASES if c[6] == "broadcast" and (c[3] == 0 or c[5] == "full")]
                         + [("er", 9, 11, 5, 0.03, "full", "state", 1e-3, 0.05, 0.01)],
                         ids=lambda c: f"{c[0]}{c[1]}-s{c[2]}-d{c[3]}-{c[5]}")
def test_the_mean_is_kept_where_the_updates_sum_to_zero(case):
    g, x0, r = event_case(case, steps=2500)
    assert np.abs(r.states.mean(axis=1) - x0.mean()).max() <= 1e-12


def test_the_default_own_term_drifts_and_the_broadcast_one_does_not():
    base = ("er", 12, 5, 0, 0.05, "neighbor", "state", 1e-3, 0.2, 0.03)
    _, x0, state = event_case(base, steps=2500)
    _, _, kept = event_case(base[:6] + ("broadcast",) + base[7:], steps=2500)
    assert abs(state.metrics["drift"]) > 1e-4
    assert abs(state.metrics["drift"] - abs(state.states[-1].mean() - x0.mean())) <= 1e-15
    assert kept.metrics["drift"] <= 1e-12


def test_the_trace_on_a_per_link_network_carries_only_broadcasts():
    case = ("er", 8, 21, 4, 0.05, "neighbor", "state", 1e-3, 0.05, 0.01)
    kind, n, seed, d, a, model, own, c0, c1, alpha = case
    g = graph(kind, n, seed)
    x0 = initial(n, seed)
    text = scene_text(g, x0, d, a, model, 800,
                      f'[protocol]\ntrigger = "event"\nthreshold = {c0}\nthreshold_decay_start = {c1}\n'
                      f'threshold_decay_rate = {alpha}\n').replace("[initial]", 'jitter = "uniform"\njitter_max = 2\n[initial]')
    import vipro
    r = vipro.run(vipro.load(text), trace=True)
    sent, _ = broadcasts(r.states, c0, c1, alpha)
    m = r.messages
    expected = sorted((k, j, i) for k in range(len(r.states)) for j in np.nonzero(sent[k])[0] for i in g.neighbors(j))
    got = sorted(zip(m["sent"].tolist(), m["from"].tolist(), m["to"].tolist()))
    # the last steps' messages may still be in flight (not yet delivered, so not in the trace)
    assert set(got) <= set(expected)
    assert len(expected) - len(got) <= 2 * g.number_of_edges() * 3
    assert np.array_equal(m["value"], r.states[m["sent"], m["from"]])
