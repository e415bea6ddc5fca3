"""vipro.load and vipro.Scene.from_dict: the command line's loader, its overrides and its errors."""
import pytest

import vipro
from conftest import lossy, ring, second_order


def test_load_a_file_with_dotted_and_nested_overrides(scenes):
    path = scenes / "paper" / "02-constant-d10.toml"
    assert vipro.load(path).delay == 10
    assert vipro.load(path, **{"network.delay": 20}).delay == 20
    assert vipro.load(str(path), network={"delay": 30}).delay == 30
    s = vipro.load(path, network={"delay": 30}, gain={"value": 0.1})
    assert (s.steps, s.agents, s.dimensions, s.order) == (2000, 6, 1, 1)
    assert repr(s).startswith("<vipro.Scene 'paper-constant-d10': ring of 6 agents, delay 30")


def test_the_default_scene_and_text():
    assert vipro.load().name == "ring6-d50-adaptive" and vipro.load().source == "<default>"
    s = vipro.load("[network]\nagents = 4\ntopology = \"path\"\n")
    assert s.agents == 4 and s.source == "<text>"


def test_errors_carry_file_line_and_column(scenes, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[network]\nagents = 6\ndealy = 5\n")
    with pytest.raises(vipro.SceneError) as e:
        vipro.load(bad)
    assert (e.value.file, e.value.line, e.value.column) == (str(bad), 3, 1)
    assert "unknown key 'network.dealy'" in e.value.message
    assert str(e.value).startswith(f"{bad}:3:1: ")
    with pytest.raises(vipro.SceneError) as e:
        ring(network={"delay": -1})
    assert "network.delay" in e.value.message
    with pytest.raises(vipro.SceneError, match="no such file|cannot read|not found"):
        vipro.load(tmp_path / "missing.toml")


def test_from_dict_builds_the_same_scene_as_its_file():
    d = {"name": "ring", "steps": 50, "network": {"agents": 5, "delay": 3},
         "gain": {"mode": "constant", "value": 0.1}, "physics": {"enabled": False},
         "protocol": {"leader": 0, "reference": {"kind": "ramp", "slope": 0.01}}}
    s = vipro.Scene.from_dict(d)
    assert (s.name, s.agents, s.delay, s.steps, s.physics) == ("ring", 5, 3, 50, False)
    text = vipro.load("name = \"ring\"\nsteps = 50\n[network]\nagents = 5\ndelay = 3\n[gain]\nmode = \"constant\"\n"
                      "value = 0.1\n[physics]\nenabled = false\n[protocol]\nleader = 0\n"
                      "[protocol.reference]\nkind = \"ramp\"\nslope = 0.01\n")
    a, b = vipro.run(s), vipro.run(text)
    assert a.states.tobytes() == b.states.tobytes()
    with pytest.raises(vipro.SceneError) as e:
        vipro.Scene.from_dict({"network": {"agents": 1}})
    assert e.value.file == "<dict>" and "network.agents" in e.value.message
