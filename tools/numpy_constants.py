#!/usr/bin/env python3
"""Prints every constant vipro's tests take from numpy, computed with numpy.

    python3 tools/numpy_constants.py      (Debian: apt-get install python3-numpy)

- tests/core/test_rng.cpp: numpy.random.RandomState streams (repr: round-trip exact);
- tests/core/test_consensus.cpp: x(2000) of the study's runs on the ring of six, by the same
  equation in the same summation order as vipro (docs/model.md):
      neighbor: x_i + a * ((x_{i-1}(k-d) - x_i) + (x_{i+1}(k-d) - x_i))
      full:     x_i + a * ((x_{i-1}(k-d) - x_i(k-d)) + (x_{i+1}(k-d) - x_i(k-d)))
  with x(k - d) = x(0) while k < d, and the adaptive gain a = a_min + (a_max - a_min) min(1, δ/δ(0)).
Without numpy it says so and exits 0 (nothing to compare).
"""
import sys

try:
    import numpy as np
except ImportError:
    print("numpy is not installed (Debian: apt-get install python3-numpy); nothing printed")
    sys.exit(0)


def ring_run(d, mode, steps, rule="neighbor", value=0.12, lo=0.02, hi=0.12, seed=302, n=6):
    x0 = np.random.RandomState(seed).uniform(-5.0, 5.0, n)
    rows = [x0.copy()]
    delta0 = x0.max() - x0.min()
    a = value if mode == "constant" else lo + (hi - lo) * 1.0
    for k in range(steps):
        cur = rows[-1]
        held = rows[k - d] if k - d >= 0 else x0
        left, right = np.roll(held, 1), np.roll(held, -1)
        self_ = cur if rule == "neighbor" else held
        nxt = cur + a * ((left - self_) + (right - self_))
        rows.append(nxt)
        delta = nxt.max() - nxt.min()
        if mode != "constant":
            e = delta / delta0 if delta0 > 0 else 0.0
            a = lo + (hi - lo) * min(1.0, e)
    return rows[-1]


def show(name, values):
    print(f"{name}: {{{', '.join(repr(float(v)) for v in values)}}}")


print(f"numpy {np.__version__}")
print("# tests/core/test_rng.cpp")
r = np.random.RandomState(42)
show("RandomState(42).random_sample(5)", r.random_sample(5))
show("RandomState(302).uniform(-5, 5, 6)", np.random.RandomState(302).uniform(-5.0, 5.0, 6))
show("RandomState(4294967295).uniform(-1, 1, 3)", np.random.RandomState(4294967295).uniform(-1.0, 1.0, 3))
show("RandomState(7).uniform(10, 20, (3, 2)).ravel()", np.random.RandomState(7).uniform(10.0, 20.0, (3, 2)).ravel())
print("# tests/core/test_consensus.cpp")
show("adaptive d = 50, x(2000)", ring_run(50, "adaptive", 2000))
show("adaptive d = 70, x(2000)", ring_run(70, "adaptive", 2000))
show("constant d = 20, x(2000)", ring_run(20, "constant", 2000))
show("full rule, constant 0.1, d = 10, x(500)", ring_run(10, "constant", 500, rule="full", value=0.1))
