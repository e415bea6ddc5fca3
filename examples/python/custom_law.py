"""A law written in Python: the neighbor law that ignores neighbours closer than a dead band ε,
run on the paper's ring with its robots, against the built-in law.

    PYTHONPATH=build/release/python python3 examples/python/custom_law.py
"""
import numpy as np

import vipro

EPS = 0.05


def dead_band(k, x, held, gain):
    """x_i + a Σ_j (x_j(k-d) - x_i), each term dropped while |x_j(k-d) - x_i| < ε."""
    left, right = np.roll(held, 1) - x, np.roll(held, -1) - x
    left[np.abs(left) < EPS] = 0.0
    right[np.abs(right) < EPS] = 0.0
    return x + gain * (left + right)


scene = vipro.load("scenes/paper/02-constant-d10.toml")
for name, law in (("built-in neighbor law", None), (f"dead band {EPS}", dead_band)):
    r = vipro.run(scene, law=law)
    print(f"{name:24s} verdict {r.verdict:12s} first-hit {r.metrics['convergence_step']}, "
          f"final δ {r.metrics['final_disagreement']:.3g}")
