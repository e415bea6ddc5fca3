"""Ctrl-C in the phases of a call that are not steps: a scene's load (a random graph redrawn), a
sweep's plan and the validation of its values, a run waiting for ffmpeg, analyze's measured run
and its dense solves. Each case is one that,
left alone, ends on its own with an error (SceneError, or a video that failed), so a stop check
that is missing fails the test with that error instead of hanging; and each signal is sent at
several moments, so it lands in different phases (no clock is checked: the moments only spread
them)."""
import os
import signal
import threading
import time

import pytest

import vipro
from conftest import ROOT


@pytest.fixture(autouse=True)
def ctrl_c_raises():
    """Python's own SIGINT handler, even when the tests were started with SIGINT ignored"""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def ctrl_c_after(seconds: float) -> threading.Timer:
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


@pytest.mark.parametrize("moment", [0.02, 0.2, 0.5])
def test_ctrl_c_while_a_sweep_is_planned_and_its_values_validated(moment):
    # 5·10^6 listed seeds, the last one out of range: the engine splits the list, looks at every
    # value and would end with SceneError after a second or more; the plan is made beforehand (as
    # vipro.sweep hands it over), so the signal lands in the engine's planning and validation
    plan = ["seed=" + "7," * 5_000_000 + "-1"]
    sets = ["render.enabled=false", "output.states=false", "output.robots=false"]
    timer = ctrl_c_after(moment)
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro._vipro.sweep_csv(str(ROOT / "scenes/paper/05-constant-d70.toml"), sets, plan, 2,
                                   vipro._vipro.StopToken())
    finally:
        timer.cancel()


def test_a_range_of_seeds_is_handed_to_the_engine_as_a_range():
    # not 2·10^6 values to format, split and check one by one: the engine's range, checked at its ends
    assert vipro._vary_list("seed", range(0, 2_000_000)) == "seed=0:1999999"
    assert vipro._vary_list("seed", range(3, 20, 4)) == "seed=3:19:step=4"
    assert vipro._vary_list("seed", range(5, 0, -2)) == "seed=5,3,1"  # the engine's ranges go up
    rows = vipro.sweep(None, vary={"seed": range(10, 40, 10)}, steps=20, physics={"enabled": False}).rows
    assert list(rows["seed"]) == [10, 20, 30]


def test_listed_seeds_are_checked_at_their_ends_and_a_bad_one_is_named():
    with pytest.raises(vipro.SceneError, match=r"value '-1'.*seed: expected an integer in 0\.\.4294967295"):
        vipro.sweep(None, vary={"seed": [5, 3, -1, 8]}, steps=20, physics={"enabled": False})
    with pytest.raises(vipro.SceneError, match=r"value '4294967296'"):
        vipro.sweep(None, vary={"seed": [5, 4294967296, 8]}, steps=20, physics={"enabled": False})
    rows = vipro.sweep(None, vary={"seed": [7, 3, 9]}, steps=20, physics={"enabled": False}).rows
    assert list(rows["seed"]) == [7, 3, 9]


@pytest.mark.parametrize("moment", [0.05, 0.5])
def test_ctrl_c_while_a_random_graph_is_redrawn(moment):
    # p far below connectivity: 1000 draws of 2·10^6 pairs each, then SceneError, unless stopped
    timer = ctrl_c_after(moment)
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.load(network={"topology": "random", "agents": 2000, "p": 1e-6, "max_tries": 1000})
    finally:
        timer.cancel()


def load_edges_file(path):
    return vipro.load(network={"topology": "custom", "edges_file": str(path)}, physics={"enabled": False},
                      output={"states": False})


@pytest.fixture(scope="module")
def large_edges_file(tmp_path_factory):
    """a CSV of 10^6 links (14 MB, generated, not committed) whose last line is bad, and how long
    reading it to that SceneError takes on this machine now: the signal is sent at a fraction of
    that, so it lands while the file is read on a fast idle machine as on a loaded one"""
    path = tmp_path_factory.mktemp("edges") / "ring.csv"
    n = 500_000
    lines = [f"{i},{(i + 1) % n}\n{(i + 1) % n},{i}\n" for i in range(n)]
    path.write_text("from,to\n" + "".join(lines) + "0,x\n")
    start = time.monotonic()
    with pytest.raises(vipro.SceneError, match="found 'x'"):
        load_edges_file(path)
    return path, time.monotonic() - start


@pytest.mark.parametrize("fraction", [0.1, 0.4])
def test_ctrl_c_while_a_large_edges_file_is_read(large_edges_file, fraction):
    path, seconds = large_edges_file
    timer = ctrl_c_after(fraction * seconds)
    try:
        with pytest.raises(KeyboardInterrupt):
            load_edges_file(path)
    finally:
        timer.cancel()


@pytest.mark.parametrize("moment", [0.1, 0.4])
def test_ctrl_c_while_analyze_measures_the_run(tmp_path, moment):
    # 3·10^8 steps of the ring: half a minute of measured run, then a report, unless stopped
    scene = tmp_path / "long.toml"
    scene.write_text('steps = 300000000\n[network]\nagents = 6\ndelay = 10\n[gain]\nmode = "constant"\nvalue = 0.12\n'
                     '[physics]\nenabled = false\n[render]\nenabled = false\n[output]\nstates = false\n')
    timer = ctrl_c_after(moment)
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.analyze(scene)
    finally:
        timer.cancel()


@pytest.mark.parametrize("moment", [0.5, 3.0])
def test_ctrl_c_while_analyze_solves_a_large_graph(tmp_path, moment):
    # a ring of 2000 at d = 30: 17 CPU s of analysis (L's eigen-decompositions, a few seconds each
    # inside Eigen, where no stop check can be, then the modes' settling walk); the call answers at
    # once all the same, and the work it leaves stops at its next check (the interpreter's exit
    # waits for that). A 1500-agent random graph at d = 0 took minutes once; it takes 4 s now, and
    # finished before the 3 s Ctrl-C on an idle machine.
    scene = tmp_path / "large.toml"
    scene.write_text('steps = 10\n[network]\nagents = 2000\ntopology = "ring"\ndelay = 30\n'
                     '[gain]\nmode = "constant"\nvalue = 0.05\n[physics]\nenabled = false\n[render]\nenabled = false\n')
    started = time.monotonic()
    timer = ctrl_c_after(moment)
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.analyze(scene)
        answered = time.monotonic()
    finally:
        timer.cancel()
    # a generous bound (the call polls every 20 ms; left alone it takes 17 CPU s): a solve that
    # holds the call until it ends fails it, a loaded machine does not
    assert answered - started < moment + 30


@pytest.fixture
def ffmpeg_that_never_reads(tmp_path, monkeypatch):
    """an ffmpeg on PATH that takes no frame and exits 0 after 20 s without a video: a run waits
    for it at its first full pipe; the test's pid file names it so the test sees it was killed"""
    folder = tmp_path / "bin"
    folder.mkdir()
    pids = tmp_path / "ffmpeg.pid"
    fake = folder / "ffmpeg"
    fake.write_text(f"#!/bin/sh\necho $$ >> '{pids}'\nexec sleep 20\n")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{folder}{os.pathsep}{os.environ['PATH']}")
    return pids


def video_scene(steps: int):
    return vipro.load(steps=steps, render={"frames": False, "video": True, "figures": True, "width": 64,
                                           "height": 48})


@pytest.mark.parametrize("moment", [0.05, 0.6])
def test_ctrl_c_while_a_run_waits_for_ffmpeg_leaves_the_folder_and_kills_ffmpeg(tmp_path, ffmpeg_that_never_reads,
                                                                                 moment):
    out = tmp_path / "run"
    vipro.run(vipro.load(steps=10, render={"frames": False, "video": False}), out=out, render=True)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    timer = ctrl_c_after(moment)
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.run(video_scene(300), out=out, render=True)
    finally:
        timer.cancel()
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    # no staging folder left (ffmpeg.pid is there once ffmpeg had started: not at every moment)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "ffmpeg.pid") == [".run.lock", "bin", "run"]
    started = ffmpeg_that_never_reads.read_text().split() if ffmpeg_that_never_reads.exists() else []
    for pid in started:  # killed with its group, and reaped
        with pytest.raises(ProcessLookupError):
            os.kill(int(pid), 0)


def test_more_values_than_a_sweep_holds_are_refused_before_they_fill_the_memory():
    with pytest.raises(ValueError, match=r"seed has more than 10\^7 values"):
        vipro.sweep(None, vary={"seed": range(10**8)})
    with pytest.raises(ValueError, match=r"seed has more than 10\^7 values"):
        vipro.sweep(None, vary={"seed": [0] * (10**7 + 1)})
