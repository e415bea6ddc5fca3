"""vipro.run: its arrays are the CSV files of the same run, byte for byte once formatted."""
import csv
import json
import os

import numpy as np
import pytest

import vipro
from conftest import lossy, ring, second_order


def number(v: float) -> str:
    """states.csv's format: 17 significant digits, shortest exponent form (std::to_chars general)."""
    return "%.17g" % v


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_states_equal_states_csv_and_nothing_is_written_without_out(scenes, tmp_path):
    scene = ring(network={"delay": 20}, gain={"mode": "adaptive"}, output={"every": 7}, steps=300)
    before = set(os.listdir(tmp_path))
    r = vipro.run(scene)
    assert set(os.listdir(tmp_path)) == before
    out = tmp_path / "run"
    written = vipro.run(scene, out=out)
    assert r.states.tobytes() == written.states.tobytes()
    header, rows = read_csv(out / "states.csv")
    assert len(rows) == len(r.steps) == 300 // 7 + 2
    for k, row in enumerate(rows):
        assert int(row[0]) == r.steps[k]
        assert row[1] == number(r.gain[k]) and row[2] == number(r.disagreement[k])
        assert row[3:] == [number(x) for x in r.states[k]]
    assert r.metrics == json.loads((out / "metrics.json").read_text())
    assert r.metrics["verdict"] == r.verdict


def test_robots_equal_robots_csv(scenes, tmp_path):
    scene = ring(steps=60)
    r = vipro.run(scene, out=tmp_path / "run")
    header, rows = read_csv(tmp_path / "run" / "robots.csv")
    n = scene.agents
    assert len(rows) == len(r.steps) * n
    col = {name: header.index(name) for name in ("x", "y", "theta", "v", "omega", "target_x", "target_y")}
    for at, row in enumerate(rows):
        k, i = divmod(at, n)
        for name, c in col.items():
            assert row[c] == number(r.robots[name][k, i]), (name, k, i)


def test_two_dimensional_and_second_order_shapes(scenes, tmp_path):
    scene = second_order(steps=40)
    r = vipro.run(scene, out=tmp_path / "run")
    assert r.states.shape == (41, 8, 2) and r.velocities.shape == (41, 8, 2)
    header, rows = read_csv(tmp_path / "run" / "states.csv")
    assert header[3:5] == ["x0", "y0"] and header[19:21] == ["vx0", "vy0"]
    for k, row in enumerate(rows):
        assert row[3:19] == [number(v) for v in r.states[k].reshape(-1)]
        assert row[19:] == [number(v) for v in r.velocities[k].reshape(-1)]
    assert "velocities" in r.metrics


def test_messages_equal_messages_csv(scenes, tmp_path):
    scene = lossy(steps=30, output={"messages": True})
    traced = vipro.run(scene, trace=True)
    vipro.run(scene, out=tmp_path / "run")
    header, rows = read_csv(tmp_path / "run" / "messages.csv")
    m = traced.messages
    assert len(rows) == len(m) > 0
    c = {name: header.index(name) for name in header}
    for row, msg in zip(rows, m):
        assert int(row[c["send_step"]]) == msg["sent"] and int(row[c["from"]]) == msg["from"]
        assert int(row[c["to"]]) == msg["to"] and row[c["value"]] == number(msg["value"])
    with pytest.raises(ValueError, match="per-link network"):
        vipro.run(ring(), trace=True)


def test_the_graph_is_the_runs(scenes):
    r = vipro.run(ring(steps=5))
    assert r.graph.dtype.names == ("from", "to", "weight", "delay")
    assert len(r.graph) == 12
    assert set(zip(r.graph["from"], r.graph["to"])) == {(i, (i + 1) % 6) for i in range(6)} | {((i + 1) % 6, i) for i in range(6)}
    assert (r.graph["delay"] == 10).all() and (r.graph["weight"] == 1).all()


def test_arrays_outlive_the_result_and_own_their_memory(scenes):
    states = vipro.run(ring(steps=20)).states
    assert states.base is not None and states.shape == (21, 6)
    assert np.isfinite(states).all()
    repr(vipro.run(ring(steps=20)))


def test_record_false_keeps_only_the_last_row():
    scene = ring(steps=80, physics={"enabled": False})
    full, last = vipro.run(scene), vipro.run(scene, record=False)
    assert last.states.shape == (1, 6) and list(last.steps) == [80]
    assert last.states[0].tobytes() == full.states[-1].tobytes()
    assert last.metrics == full.metrics
    diverged = vipro.run(ring(steps=3000, gain={"value": 0.6}, network={"delay": 0}, physics={"enabled": False}),
                         record=False)
    assert diverged.metrics["diverged"] and diverged.states.shape == (0, 6)


def test_arrays_too_large_for_the_memory_limit_are_refused_before_the_run():
    scene = ring(steps=2000, physics={"enabled": False}, memory_limit_gib=0.00001)
    with pytest.raises(ValueError, match="record=False"):
        vipro.run(scene)
    assert vipro.run(scene, record=False).states.shape == (1, 6)


def test_the_gil_is_released_while_the_engine_runs():
    import threading
    import time

    scene = ring(steps=5000, network={"agents": 20000}, physics={"enabled": False}, render={"enabled": False})
    worker = threading.Thread(target=lambda: vipro.run(scene, record=False))
    ticks = 0
    worker.start()
    while worker.is_alive():  # Python keeps running beside the engine: the GIL is free
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert ticks > 10


def test_metrics_name_the_overrides_and_the_settings_the_run_used(scenes):
    scene = ring(network={"delay": 3, "jitter": "uniform", "jitter_max": 2}, steps=30)
    m = vipro.run(scene).metrics
    assert m["overrides"] == list(scene.overrides) == ["network.delay=3", 'network.jitter="uniform"',
                                                      "network.jitter_max=2", "steps=30"]
    assert (m["network"]["jitter"], m["network"]["jitter_max"], m["network"]["delivery"]) == ("uniform", 2, "latest")
