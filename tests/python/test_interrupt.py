"""Ctrl-C stops a run from Python with KeyboardInterrupt, and leaves an output folder as it was."""
import os
import signal

import pytest

import vipro
from conftest import lossy, ring, second_order


@pytest.fixture(autouse=True)
def ctrl_c_raises():
    """Python's own SIGINT handler, even when the tests were started with SIGINT ignored (a
    background job of a shell script inherits that, and Python then keeps it ignored)"""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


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

    # runs of 10^9 steps never end on their own: the sweep returns only if Ctrl-C stops the runs in
    # progress (no clock is read; a sweep that kept running would hang until CTest's timeout)
    scene = tmp_path / "long.toml"
    scene.write_text("steps = 1000000000\n[network]\nagents = 2000\n[physics]\nenabled = false\n"
                     "[output]\nstates = false\n")
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vipro.sweep(scene, vary={"network.delay": range(8)}, jobs=2)
    finally:
        timer.cancel()


def _python(code: str, timeout: float = 120.0):
    """code run by a fresh interpreter that imports vipro from the build tree, as the tests do"""
    import subprocess
    import sys
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in [os.environ.get("PYTHONPATH")] if p)))


# minutes of steps, nothing written
LONG_SCENE = ('steps = 10000000\\n[network]\\nagents = 500\\n[physics]\\nenabled = false\\n[render]\\nenabled = false\\n'
              '[output]\\nstates = false\\n')


def test_ctrl_c_in_a_sweep_then_exit_is_a_clean_exit():
    """the sweep has stopped its runs before KeyboardInterrupt reaches Python: the interpreter then
    exits at once, and nothing of the engine is left to re-take the GIL while it finalises"""
    code = f"""
import os, signal, threading, vipro
signal.signal(signal.SIGINT, signal.default_int_handler)  # as the fixture, in this interpreter
for attempt in range(5):
    threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    try:
        vipro.sweep(None, vary={{"network.delay": range(8)}}, jobs=2, steps=10000000, network={{"agents": 500}},
                    physics={{"enabled": False}})
        raise SystemExit("the sweep was not interrupted")
    except KeyboardInterrupt:
        pass
print("done")
"""
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "done" and "terminate" not in done.stderr


@pytest.mark.parametrize("engine", ["run", "step", "sweep"])
def test_a_daemon_thread_in_the_engine_at_exit_is_stopped_before_finalisation(engine):
    call = {"run": "vipro.run(scene, record=False)",
            "step": "vipro.Simulation(scene).step(10**7)",
            "sweep": "vipro.sweep(None, vary={'seed': [1, 2]}, jobs=2, steps=10000000, network={'agents': 500}, "
                     "physics={'enabled': False})"}[engine]
    code = f"""
import threading, time, vipro
scene = vipro.load('{LONG_SCENE}')
started = threading.Event()
def work():
    started.set()
    {call}
threading.Thread(target=work, daemon=True).start()
started.wait()
time.sleep(0.3)  # the thread is inside the engine, for minutes; the interpreter exits now
"""
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert "terminate" not in done.stderr  # the exit stopped the run (minutes of steps) and waited for it


def test_no_run_starts_once_the_interpreter_exits():
    code = f"""
import atexit
def late():
    try:
        vipro.run(vipro.load('{LONG_SCENE}'), record=False)
    except RuntimeError as e:
        print(e)
atexit.register(late)  # before vipro's own hook: the hooks run last registered first
import vipro
"""
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert "the engine takes no new runs" in done.stdout
