"""Malformed values thrown at the Python API, as a hostile user would: every one must raise
SceneError or ValueError (or TypeError for a wrong type), never crash the interpreter, never be
taken. The draws are seeded (random.Random(seed)), so a failure is the same on every run."""
import math
import random

import numpy as np
import pytest

import vipro
from conftest import RING, ring

NON_FINITE = [math.nan, math.inf, -math.inf]
ABSURD = [1e7, -1e7, 1e39, -1e300]


def test_non_finite_or_absurd_robot_positions_and_targets_raise_value_error():
    sim = vipro.Simulation(ring(steps=50))
    sim.step(2)
    before = sim.robots["x"].copy()
    for bad in NON_FINITE + ABSURD:
        for x, y in [(bad, 0.0), (0.0, bad)]:
            with pytest.raises(ValueError, match="place_robot"):
                sim.place_robot(1, x, y)
            with pytest.raises(ValueError, match="hold_target"):
                sim.hold_target(1, (x, y))
    for bad in NON_FINITE:
        with pytest.raises(ValueError, match="theta"):
            sim.place_robot(1, 0.0, 0.0, theta=bad)
    assert sim.robots["x"].tobytes() == before.tobytes()  # nothing was taken
    sim.step(5)
    assert np.isfinite(sim.robots["x"]).all() and np.isfinite(sim.robots["target_x"]).all()


def test_non_finite_states_raise_value_error_and_leave_the_state():
    sim = vipro.Simulation(ring(steps=50, physics={"enabled": False}))
    sim.step(3)
    before = sim.state.copy()
    rng = random.Random(27)
    for _ in range(30):
        values = np.array([rng.uniform(-5, 5) for _ in range(6)])
        values[rng.randrange(6)] = rng.choice(NON_FINITE)
        with pytest.raises(ValueError, match="not a finite number"):
            sim.set_state(values)
    assert sim.state.tobytes() == before.tobytes()


def hostile_text(rng: random.Random) -> str:
    """A scene with one malformed part: deep nesting, long dotted keys, long keys, long names."""
    n = rng.choice([33, 100, 5000, 50000])
    kind = rng.randrange(6)
    if kind == 0:
        return ".".join(["a"] * n) + " = 1\n"
    if kind == 1:
        return "x = " + "[" * n + "1" + "]" * n + "\n"
    if kind == 2:
        return "x = " + "{a = " * n + "1" + "}" * n + "\n"
    if kind == 3:
        return "[" + ".".join(["t"] * n) + "]\n"
    if kind == 4:
        return RING + "[convergence]\n" + "k" * (n + 129) + " = 1\n"
    return f'name = "{"n" * (n + 201)}"\n'


def test_hostile_scene_texts_raise_scene_error():
    rng = random.Random(2027)
    for _ in range(40):
        text = hostile_text(rng)
        with pytest.raises(vipro.SceneError):
            vipro.load(text)


def test_hostile_overrides_raise_scene_error():
    rng = random.Random(72)
    for _ in range(20):
        n = rng.choice([33, 1000, 50000])
        with pytest.raises(vipro.SceneError):
            ring(**{".".join(["network"] * n): 1})
        with pytest.raises(vipro.SceneError):
            ring(**{"network." + "x" * (n + 129): 1})
        with pytest.raises(vipro.SceneError):
            ring(name="a" * (n + 201))


def test_non_finite_and_tiny_geometry_raise_scene_error():
    rng = random.Random(9)
    for _ in range(30):
        key = rng.choice(["robots.length", "robots.width", "robots.radius", "physics.arena_width"])
        bad = rng.choice(NON_FINITE + [1e-9, 1e-4, 0.002, -1.0, 1e300])
        with pytest.raises(vipro.SceneError):
            ring(**{key: bad, "robots.shape": "disc" if key == "robots.radius" else "box"})
        with pytest.raises(vipro.SceneError):
            ring(**{"initial.low": rng.choice(NON_FINITE)})
    with pytest.raises(vipro.SceneError, match="density"):
        ring(**{"robots.mass": 1e-300})
    for size in [1e-9, 0.001, 0.0024]:
        with pytest.raises(vipro.SceneError, match="b2_linearSlop"):
            vipro.load(RING + f'[[obstacle]]\nshape = "box"\ncenter = [9.0, 9.0]\nsize = [{size}, 0.5]\n')


def test_a_long_unknown_key_is_refused_quickly_and_shown_short():
    with pytest.raises(vipro.SceneError, match="unknown key 'convergence.z+'") as e:
        vipro.load(RING + "[convergence]\n" + "z" * 128 + " = 1\n")
    assert len(str(e.value)) < 400
    with pytest.raises(vipro.SceneError) as e:
        vipro.load(RING + "[convergence]\n" + "z" * 10_000_000 + " = 1\n")
    assert "longer than 128 characters" in str(e.value) and len(str(e.value)) < 400


def test_a_long_array_is_refused_before_it_is_parsed():
    """2·10^6 elements took toml++ minutes and 2 GB; more than 10^6 in one array are refused at once,
    in a text and in an override alike, with the bound in the message"""
    text = "[initial]\nvalues = [" + "0," * 2_000_000 + "0]\n"
    with pytest.raises(vipro.SceneError, match=r"more than 1000000 elements") as e:
        vipro.load(text)
    assert (e.value.line, e.value.column) == (2, 10)
    with pytest.raises(vipro.SceneError, match=r"more than 1000000 elements"):
        ring(initial={"values": [0.0] * 1_000_001})


def test_a_law_returning_none_or_complex_values_raises_value_error():
    scene = ring(steps=5, physics={"enabled": False})
    with pytest.raises(ValueError, match="dtype object"):
        vipro.run(scene, law=lambda k, x, held, gain: np.array(list(x[:-1]) + [None], dtype=object))
    with pytest.raises(ValueError, match="dtype complex128"):  # its imaginary part would be dropped
        vipro.run(scene, law=lambda k, x, held, gain: x + 1j)
    with pytest.raises(ValueError, match="dtype complex128"):  # a list of them too
        vipro.run(scene, law=lambda k, x, held, gain: [complex(v, 1.0) for v in x])
    ints = vipro.run(scene, law=lambda k, x, held, gain: np.zeros(len(x), dtype=np.int64))
    assert (ints.states[-1] == 0).all()  # whole numbers are real numbers


def test_wrong_kinds_of_scene_and_values_are_named():
    with pytest.raises(TypeError, match="load: expected a scene file's path, TOML text or None, got int"):
        vipro.load(5)
    with pytest.raises(TypeError, match="got bytes"):
        vipro.load(b"steps = 5")
    with pytest.raises(ValueError, match="an empty list of links"):
        vipro.load(graph=[])
    with pytest.raises(ValueError, match="out = ''"):
        vipro.run(ring(steps=5, physics={"enabled": False}), out="")
    with pytest.raises(ValueError, match=r"vary\['gain.mode'\] is the text 'constant'"):
        vipro.sweep(None, vary={"gain.mode": "constant"})
    for call in (vipro.sweep, vipro.analyze):
        with pytest.raises(ValueError, match="give the scene as a file"):
            call(RING, **({"vary": {"seed": [1]}} if call is vipro.sweep else {}))
        with pytest.raises(TypeError, match="got int"):
            call(5, **({"vary": {"seed": [1]}} if call is vipro.sweep else {}))
