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


def test_a_law_may_keep_its_arguments_past_the_step_and_the_run():
    """x and held are the law's own arrays: kept, they still show the step they were given at"""
    kept = []

    def law(k, x, held, gain):
        kept.append((x, held, x.copy(), held.copy()))
        return neighbor_ring(k, x, held, gain)

    vipro.run(ring(steps=200, physics={"enabled": False}), law=law)
    import gc
    gc.collect()  # the run, its history and its model are gone
    for x, held, x_then, held_then in kept:
        assert x.tobytes() == x_then.tobytes() and held.tobytes() == held_then.tobytes()
        assert not x.flags.writeable and not held.flags.writeable


@pytest.mark.parametrize("returned, said", [
    (None, "returned None"),
    (1.5, "returned float of shape \\(\\)"),
    ([1.0, 2.0], "returned list of shape \\(2,\\)"),
    ("six", "returned str"),
    ({"a": 1}, "returned dict"),
])
def test_a_law_returning_something_else_is_told_what_it_returned(returned, said):
    with pytest.raises(ValueError, match=said + ".*at step 0; expected one value per agent, an array of shape \\(6,\\)"):
        vipro.run(ring(steps=5), law=lambda k, x, held, gain: returned)


def test_a_list_of_one_value_per_agent_is_an_array(scenes):
    as_list = vipro.run(ring(steps=50), law=lambda k, x, held, gain: list(neighbor_ring(k, x, held, gain)))
    assert as_list.states.tobytes() == vipro.run(ring(steps=50)).states.tobytes()
