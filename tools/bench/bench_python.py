"""The Python package's speed targets (issue 17), medians of repeated runs in one process:

  1. vipro.run of the paper scene (the default, physics and render off, as BM_PaperRun) against
     the same run in C++ with nothing recorded (vipro._vipro.run_summary): at most 2x;
  2. a neighbor law written in Python on the ring of 10^5 against a plain numpy loop doing the
     same arithmetic over the same delay history: at most 2x.

    PYTHONPATH=build/release/python python3 tools/bench/bench_python.py [--repeat 7]
"""
import argparse
import statistics
import time

import numpy as np

import vipro
from vipro import _vipro


def median_seconds(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def neighbor_ring(k, x, held, gain):
    return x + gain * ((np.roll(held, 1) - x) + (np.roll(held, -1) - x))


def plain_numpy(x0, steps, delay, gain):
    """The yardstick: the same law over a list of rows as the delay history, and the spread of
    each new row (what the engine computes besides calling the law)."""
    rows = [x0]
    for k in range(steps):
        x, held = rows[-1], rows[max(0, k - delay)]
        nxt = neighbor_ring(k, x, held, gain)
        float(nxt.max() - nxt.min())
        rows.append(nxt)
        if len(rows) > delay + 2:
            rows[len(rows) - delay - 3] = None  # keep d + 2 rows, as a ring buffer would
    return rows[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()

    paper = vipro.load(physics={"enabled": False}, render={"enabled": False})
    py_run = median_seconds(lambda: vipro.run(paper), 10 * args.repeat)  # 0.1 ms a run: more repeats
    cpp_run = median_seconds(lambda: _vipro.run_summary(paper), 10 * args.repeat)
    print(f"paper scene, {paper.steps} steps: vipro.run {py_run * 1e3:.2f} ms, C++ run {cpp_run * 1e3:.2f} ms, "
          f"ratio {py_run / cpp_run:.2f} (target <= 2)")

    n, steps, delay = 100_000, 200, 10
    ring = vipro.load(f"steps = {steps}\n[network]\nagents = {n}\ndelay = {delay}\n[gain]\nmode = \"constant\"\n"
                      "value = 0.1\n[physics]\nenabled = false\n[render]\nenabled = false\n")
    x0 = vipro.run(ring).states[0].copy()
    assert vipro.run(ring, law=neighbor_ring).states[-1].tobytes() == plain_numpy(x0, steps, delay, 0.1).tobytes()
    py_law = median_seconds(lambda: vipro.run(ring, law=neighbor_ring), args.repeat)
    numpy_loop = median_seconds(lambda: plain_numpy(x0, steps, delay, 0.1), args.repeat)
    py_law_last = median_seconds(lambda: vipro.run(ring, law=neighbor_ring, record=False), args.repeat)
    print(f"Python law, ring of {n}, {steps} steps: vipro.run {py_law * 1e3:.1f} ms (every row recorded; "
          f"record=False: {py_law_last * 1e3:.1f} ms), plain numpy loop {numpy_loop * 1e3:.1f} ms, "
          f"ratio {py_law / numpy_loop:.2f} (target <= 2)")


if __name__ == "__main__":
    main()
