"""A law written in Python: the paper's neighbor law in numpy reproduces the built-in run bit for
bit (the ring's kernel adds (x_{i-1} - x_i) + (x_{i+1} - x_i), as np.roll does here)."""
import numpy as np
import pytest

import vipro
from conftest import lossy, ring, second_order


def neighbor_ring(k, x, held, gain):
    return x + gain * ((np.roll(held, 1) - x) + (np.roll(held, -1) - x))


def test_the_neighbor_law_in_python_is_the_built_in_one_bit_for_bit(scenes):
    for name in ("02-constant-d10.toml", "07-adaptive-d50.toml"):
        scene = vipro.load(scenes / "paper" / name)
        built_in, in_python = vipro.run(scene), vipro.run(scene, law=neighbor_ring)
        assert built_in.states.tobytes() == in_python.states.tobytes(), name
        assert built_in.gain.tobytes() == in_python.gain.tobytes()
        assert built_in.metrics["convergence_step"] == in_python.metrics["convergence_step"]
        assert built_in.robots["x"].tobytes() == in_python.robots["x"].tobytes()


def test_the_law_sees_read_only_views_and_the_step(scenes):
    seen = []

    def law(k, x, held, gain):
        seen.append(k)
        assert not x.flags.writeable and not held.flags.writeable
        with pytest.raises(ValueError):
            x[0] = 1.0
        return x.copy()

    vipro.run(ring(steps=5, physics={"enabled": False}), law=law)
    assert seen == [0, 1, 2, 3, 4]


def test_a_wrong_law_is_an_error_not_a_crash(scenes):
    scene = ring(steps=5)
    with pytest.raises(ValueError, match="shape \\(6,\\)"):
        vipro.run(scene, law=lambda k, x, held, gain: x[:3])
    with pytest.raises(ZeroDivisionError):
        vipro.run(scene, law=lambda k, x, held, gain: x / 0 if k < 0 else 1 / 0)
    with pytest.raises(ValueError, match="per-link network"):
        vipro.run(lossy(steps=5), law=neighbor_ring)
