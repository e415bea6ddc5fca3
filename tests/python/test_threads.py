"""vipro from several threads: one Simulation stepped by two threads loses no step, and the sweep's
thread count is checked before any thread starts."""
import os
import subprocess
import sys
import threading

import pytest

import vipro
from conftest import lossy, ring


def test_two_threads_stepping_one_simulation_take_every_step_once():
    scene = lossy(steps=600, network={"agents": 300})
    alone = vipro.Simulation(scene)
    alone.step(600)
    shared = vipro.Simulation(scene)
    start = threading.Barrier(2)

    def step_half():
        start.wait()
        for _ in range(300):
            shared.step(1)

    threads = [threading.Thread(target=step_half) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert shared.k == 600 and shared.finished
    assert shared.state.tobytes() == alone.state.tobytes()
    assert shared.metrics() == alone.metrics()


def test_reading_a_simulation_while_another_thread_steps_it_sees_whole_steps():
    scene = ring(steps=3000, network={"agents": 300}, physics={"enabled": False})
    reference = vipro.run(scene)  # output.every = 1: every step's row
    sim = vipro.Simulation(scene)
    stepper = threading.Thread(target=lambda: [sim.step(1) for _ in range(3000)])
    stepper.start()
    seen = []
    while stepper.is_alive():
        k, state, disagreement, k_after = sim.k, sim.state.copy(), sim.disagreement, sim.k
        if k == k_after:  # no step between the reads: they show one step, k
            seen.append((k, state, disagreement))
    stepper.join()
    for k, state, disagreement in seen:  # never half of a step
        assert state.tobytes() == reference.states[k].tobytes() and disagreement == reference.disagreement[k]


def test_a_law_using_its_own_simulation_is_an_error_not_a_deadlock():
    sim = None

    def law(k, x, held, gain):
        return sim.state.copy()

    sim = vipro.Simulation(ring(steps=10), law=law)
    with pytest.raises(RuntimeError, match="inside its own step"):
        sim.step(1)


@pytest.mark.parametrize("jobs", [-1, 0, 4097, 100000, 1.5, True, "2"])
def test_a_sweep_refuses_a_thread_count_it_cannot_use(jobs):
    with pytest.raises(ValueError, match="jobs"):
        vipro.sweep(None, vary={"seed": [1, 2]}, jobs=jobs, steps=10, physics={"enabled": False})


def test_the_engine_refuses_a_bad_thread_count_too():
    """vipro._vipro.sweep_csv, under vipro.sweep: a negative count no longer waits forever for rows"""
    with pytest.raises(ValueError, match="1 to 4096"):
        vipro._vipro.sweep_csv("<default>", ["steps=10"], ["seed=1,2"], -1, vipro._vipro.StopToken())


def _python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=os.environ)


# an address space that holds the interpreter and a few threads' stacks (8 MiB each), not 64
SMALL_ADDRESS_SPACE = """
import resource, vipro
with open("/proc/self/status") as f:
    size = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
resource.setrlimit(resource.RLIMIT_AS, (size + 160 * 2**20, resource.RLIM_INFINITY))
"""


def test_a_thread_that_cannot_start_is_an_error_not_an_abort():
    done = _python(SMALL_ADDRESS_SPACE + """
try:
    vipro.sweep(None, vary={"seed": range(64)}, jobs=64, steps=10, physics={"enabled": False})
    print("ran")
except (RuntimeError, MemoryError) as e:
    print("refused:", e)
""")
    if "cannot allocate memory for thread-local data" in done.stderr:
        # glibc's own abort: a thread that did start found no room for its thread-local data (1 run
        # in 27 under stress-ctest); that is the small address space, not vipro's thread start
        pytest.skip("glibc ran out of address space for a started thread's TLS")
    assert done.returncode == 0, done.stderr
    assert "refused: sweep: could not start thread" in done.stdout and "use fewer jobs" in done.stdout


def test_a_sweep_starts_no_more_threads_than_runs():
    """64 jobs for 2 runs: 2 threads, which fit where 64 would not"""
    done = _python(SMALL_ADDRESS_SPACE + """
rows, _ = vipro.sweep(None, vary={"seed": [1, 2]}, jobs=64, steps=10, physics={"enabled": False})
print(len(rows))
""")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "2"
