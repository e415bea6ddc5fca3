"""Shared scenes. The repository's scenes carry [expect] keys tied to their step counts, so the
tests that shorten a run use these, which expect nothing."""
from pathlib import Path

import pytest

import vipro

ROOT = Path(__file__).resolve().parents[2]

# the paper's ring of six with robots, constant gain 0.12, d = 10
RING = """name = "ring"
steps = 2000
[network]
agents = 6
delay = 10
[gain]
mode = "constant"
value = 0.12
"""

# eight double integrators in the plane (scenes/protocols/second-order-robots.toml without [expect])
SECOND_ORDER = (ROOT / "scenes" / "protocols" / "second-order-robots.toml").read_text().split("[expect]")[0]

# a per-link network: loss and jitter on the ring
LOSSY = """name = "lossy"
steps = 2000
[network]
agents = 6
delay = 10
loss = 0.2
jitter = "uniform"
jitter_max = 3
[gain]
mode = "constant"
value = 0.05
"""


@pytest.fixture
def scenes() -> Path:
    return ROOT / "scenes"


def ring(**overrides) -> vipro.Scene:
    return vipro.load(RING, **overrides)


def second_order(**overrides) -> vipro.Scene:
    return vipro.load(SECOND_ORDER, **overrides)


def lossy(**overrides) -> vipro.Scene:
    return vipro.load(LOSSY, **overrides)
