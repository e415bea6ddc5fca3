"""The robots' path lengths and physical verdict against what robots.csv's columns show
(docs/model.md, "Verdicts", its last paragraph): a robot is at its target within
2 · position_tolerance; it is stuck when it is not and has not come position_tolerance closer for
stuck_time seconds while its target stayed within position_tolerance of where it was."""
from pathlib import Path

import numpy as np
import pytest

import vipro

ROOT = Path(__file__).resolve().parents[2]

# scene, overrides: settled robots, robots stuck behind obstacles, a swarm in the plane
CASES = [
    ("scenes/paper/02-constant-d10.toml", {"physics.substeps": 1}),
    ("scenes/examples/obstacles.toml", {"robots.controller": "direct"}),
    ("scenes/examples/obstacles.toml", {"robots.controller": "direct", "steps": 400}),
    ("scenes/navigation/rendezvous-10.toml", {"robots.controller": "direct", "steps": 600}),
]


def replay_arrival(t, x, y, tx, ty, at, stuck_time):
    """The arrival rule on recorded rows: the stuck robots at the end, and the episodes."""
    steps, n = x.shape
    dist = np.hypot(x - tx, y - ty)
    mark_t, mark_d = t[0] * np.ones(n), dist[0].copy()
    mark_x, mark_y = tx[0].copy(), ty[0].copy()
    was = np.zeros(n, dtype=bool)
    episodes = 0
    for k in range(steps):
        moved = np.hypot(tx[k] - mark_x, ty[k] - mark_y) > at / 2
        closer = dist[k] < mark_d - at / 2
        reset = moved | closer | (k == 0)
        mark_t = np.where(reset, t[k], mark_t)
        mark_d = np.where(reset, dist[k], mark_d)
        mark_x = np.where(reset, tx[k], mark_x)
        mark_y = np.where(reset, ty[k], mark_y)
        now = ~(dist[k] <= at) & (t[k] - mark_t >= stuck_time)
        episodes += int((now & ~was).sum())
        was = now
    return dist[-1], list(np.nonzero(was)[0]), episodes


def check_robots(r):
    rb, p = r.robots, r.metrics["physics"]
    t = r.steps * (p["robot_time"] / r.steps[-1])  # robot time is steps × physics.period
    final, stuck, episodes = replay_arrival(t, rb["x"], rb["y"], rb["target_x"], rb["target_y"], p["at_target"],
                                            p["stuck_time"])
    assert p["final_distance"] == pytest.approx(final.tolist(), rel=1e-12, abs=1e-15)
    assert p["stuck"] == stuck
    assert p["stuck_episodes"] == episodes
    away = [i for i in range(len(final)) if not final[i] <= p["at_target"]]
    assert p["not_at_target"] == away
    expected = "stuck at the end" if stuck else ("not at target" if away else "settled")
    assert p["verdict"] == expected
    return rb


@pytest.mark.parametrize("path,overrides", CASES, ids=lambda c: str(c).replace("/", "_")[-40:])
def test_verdict_and_paths_match_robots_csv(path, overrides):
    scene = vipro.load(str(ROOT / path), **{"output.every": 1, "render.enabled": False}, **overrides)
    r = vipro.run(scene)
    assert np.array_equal(r.steps, np.arange(len(r.steps)))
    rb = check_robots(r)
    sampled = np.hypot(np.diff(rb["x"], axis=0), np.diff(rb["y"], axis=0)).sum(axis=0)
    reported = np.array(r.metrics["physics"]["path_length"])
    if overrides.get("physics.substeps") == 1:  # one Box2D step per row: the same polyline
        assert reported == pytest.approx(sampled, rel=1e-9, abs=1e-12)
    else:  # the substeps' polyline is at least as long as the rows' chords
        assert np.all(reported >= sampled * (1 - 1e-12))
        assert np.all(reported <= sampled * 1.05 + 1e-3)


def test_a_run_cut_short_is_not_at_target():
    """The complete graph of 32 with the default adaptive gain diverges; its robots, held on their
    own starting points, stand still and have not reached any consensus."""
    scene = vipro.load("steps = 3000\n[network]\nagents = 32\ntopology = \"complete\"\ndelay = 0\n[render]\nenabled = false\n")
    sim = vipro.Simulation(scene)
    starts = sim.robots
    for i in range(32):
        sim.hold_target(i, (float(starts["x"][i]), float(starts["y"][i])))
    while not sim.finished:
        sim.step(100)
    m = sim.metrics()
    assert m["diverged"] and m["ended"] == "diverged"
    assert m["steps_run"] < 3000
    assert m["physics"]["verdict"] == "not at target"
    assert m["physics"]["not_at_target"] == list(range(32))
