"""First-hit step against the delay for the constant and the adaptive gain, one run per point.

    PYTHONPATH=build/release/python python3 examples/python/delay_sweep.py [out.png]
"""
import sys

import matplotlib.pyplot as plt
import numpy as np

import vipro

rows, summary = vipro.sweep("scenes/paper/04-constant-d50.toml",
                   vary={"gain.mode": ["constant", "adaptive"], "network.delay": range(0, 71, 10)},
                   physics={"enabled": False})
for mode in ("constant", "adaptive"):
    mine = rows[rows["gain.mode"] == mode]
    hit = np.where(mine["converged"], mine["convergence_step"], np.nan)  # no first-hit: a gap
    plt.plot(mine["network.delay"], hit, "o-", label=f"{mode} gain")
plt.xlabel("delay d (steps)")
plt.ylabel("first step with δ ≤ τ (gap: none in the run)")
plt.legend()
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "delay_sweep.png", dpi=120)
print(rows[["gain.mode", "network.delay", "convergence_step", "verdict"]])
