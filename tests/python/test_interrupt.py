"""Ctrl-C stops a run from Python with KeyboardInterrupt, and leaves an output folder as it was."""
import os
import signal

import pytest

import vipro
from conftest import lossy, ring, second_order


def test_ctrl_c_stops_a_run_and_leaves_earlier_outputs(scenes, tmp_path):
    scene = ring(steps=5000)
    out = tmp_path / "run"
    vipro.run(ring(steps=10), out=out)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    seen = []

    def progress(k, steps):
        seen.append(k)
        if k >= 1024:
            os.kill(os.getpid(), signal.SIGINT)  # what Ctrl-C sends

    with pytest.raises(KeyboardInterrupt):
        vipro.run(scene, out=out, progress=progress)
    assert seen[-1] == 1024  # stopped at the next check
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    # no staging folder left behind (the lock file beside the folder is the output folder's own)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != ".run.lock") == ["run"]


def test_progress_reports_the_steps(scenes):
    seen = []
    vipro.run(ring(steps=600), progress=lambda k, n: seen.append((k, n)))
    assert seen == [(0, 600), (256, 600), (512, 600), (600, 600)]


def test_ctrl_c_stops_a_sweep_and_its_runs_in_progress(tmp_path):
    import threading
    import time

    scene = tmp_path / "long.toml"
    scene.write_text("steps = 1000000\n[network]\nagents = 2000\n[physics]\nenabled = false\n")
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.sweep(scene, vary={"network.delay": range(8)}, jobs=2)
    finally:
        timer.cancel()
    # 8 runs of 10^6 steps on 2000 agents take minutes; stopped, the sweep ends within a second
    assert time.monotonic() - started < 5.0
