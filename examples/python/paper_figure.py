"""The study's figure: the ring of six at d = 50, constant against adaptive gain (docs/model.md).

    PYTHONPATH=build/release/python python3 examples/python/paper_figure.py [out.png]
"""
import sys

import matplotlib.pyplot as plt

import vipro

fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), sharey=True)
for ax, name in zip(axes, ["04-constant-d50", "07-adaptive-d50"]):
    r = vipro.run(vipro.load(f"scenes/paper/{name}.toml"))
    ax.plot(r.steps, r.states, linewidth=0.8)
    ax.set_title(f"{name}: {r.verdict}, first-hit {r.metrics['convergence_step']}")
    ax.set_xlabel("step k")
axes[0].set_ylabel("x_i(k)")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "paper_figure.png", dpi=120)
