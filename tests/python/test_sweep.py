"""vipro.sweep and vipro.analyze."""
from pathlib import Path

import numpy as np
import pytest

import vipro


def test_a_delay_sweep_is_one_row_per_run_in_order(scenes):
    path = scenes / "paper" / "02-constant-d10.toml"
    rows, summary = vipro.sweep(path, vary={"network.delay": range(0, 31, 10), "gain.value": [0.05, 0.12]}, jobs=2,
                                physics={"enabled": False})
    assert len(rows) == 8
    assert list(rows["network.delay"]) == [0, 0, 10, 10, 20, 20, 30, 30]
    assert list(rows["gain.value"][:2]) == [0.05, 0.12]
    one = vipro.run(vipro.load(path, network={"delay": 20}, gain={"value": 0.12}, physics={"enabled": False}))
    assert rows[5]["convergence_step"] == one.metrics["convergence_step"]
    assert rows[5]["verdict"] == one.verdict
    assert rows[5]["expected"] is None or isinstance(rows[5]["expected"], bool)
    assert rows.dtype.names[-2:] == ("expected", "expected_if_settled")
    assert list(summary["runs"]) == [1] * 8 and "first_hit_median" in summary.dtype.names


def test_expected_is_none_without_expectations(scenes, tmp_path):
    scene = tmp_path / "plain.toml"
    scene.write_text("steps = 50\n[physics]\nenabled = false\n")
    rows, summary = vipro.sweep(scene, vary={"network.delay": [0, 5]})
    assert list(rows["expected"]) == [None, None]
    assert np.isnan(summary["expected"]).all()


def test_analyze_gives_the_report(scenes):
    report = vipro.analyze(scenes / "paper" / "02-constant-d10.toml")
    assert report["laplacian"]["lambda2"] == pytest.approx(1.0)
    assert report["delay"] == 10 and report["measured"]["verdict"] == "settled"


def test_a_two_dimensional_sweep_has_a_consensus_value_per_coordinate(scenes):
    rows, _ = vipro.sweep(scenes / "examples" / "plane-rendezvous.toml", vary={"seed": [1, 2]}, physics={"enabled": False})
    assert "consensus_value_x" in rows.dtype.names and "consensus_value_y" in rows.dtype.names
    one = vipro.run(vipro.load(scenes / "examples" / "plane-rendezvous.toml", seed=2, physics={"enabled": False}))
    assert [rows[1]["consensus_value_x"], rows[1]["consensus_value_y"]] == one.metrics["consensus_value"]


def test_the_rows_are_vipro_sweeps_csv(scenes, tmp_path):
    """the same engine: the command line's CSV, field by field"""
    import csv
    import subprocess
    path = scenes / "paper" / "02-constant-d10.toml"
    rows, summary = vipro.sweep(path, vary={"seed": [1, 2, 3], "gain.mode": ["constant", "adaptive"]},
                                physics={"enabled": False})
    vipro_cli = Path(vipro.__file__).resolve().parents[2] / "vipro"
    out = tmp_path / "sweep.csv"
    subprocess.run([str(vipro_cli), "sweep", str(path), "--vary", "seed=1,2,3", "--vary", "gain.mode=constant,adaptive",
                    "--out", str(out), "--quiet"], check=True)
    with open(out) as f:
        cli = list(csv.DictReader(f))
    assert len(cli) == len(rows) == 6
    for got, want in zip(rows, cli):
        assert str(got["gain.mode"]) == want["gain.mode"] and int(got["seed"]) == int(want["seed"])
        assert got["verdict"] == want["verdict"]
        assert got["convergence_step"] == (int(want["convergence_step"]) if want["convergence_step"] else -1)
        assert repr(float(got["final_disagreement"])) == repr(float(want["final_disagreement"]))
    assert len(summary) == 2 and list(summary["runs"]) == [3, 3]


def test_a_bad_value_is_named_by_its_key(scenes):
    with pytest.raises(vipro.SceneError, match="network.delay"):
        vipro.sweep(scenes / "paper" / "02-constant-d10.toml", vary={"network.delay": [0, 1.5]})


def test_a_scene_swept_or_analysed_keeps_what_it_was_loaded_with(scenes):
    # the overrides given to vipro.load (a name, an agent count, a delay) apply to the runs of a
    # sweep and to analyze, which load the scene's source again: each row is the run of that scene
    study = vipro.load(name="study", network={"agents": 8, "delay": 20}, steps=3000, physics={"enabled": False})
    report = vipro.analyze(study)
    assert (report["scene"], report["agents"], report["delay"]) == ("study", 8, 20)
    rows, _ = vipro.sweep(study, vary={"seed": [3, 4]}, jobs=1)
    for row, seed in zip(rows, [3, 4]):
        one = vipro.run(vipro.load(name="study", network={"agents": 8, "delay": 20}, steps=3000,
                                   physics={"enabled": False}, seed=seed))
        assert row["convergence_step"] == one.metrics["convergence_step"]
        assert row["final_disagreement"] == pytest.approx(one.metrics["final_disagreement"], rel=1e-6)
    path = scenes / "paper" / "02-constant-d10.toml"
    slower = vipro.load(path, gain={"value": 0.05})
    assert vipro.analyze(slower)["measured"] == vipro.analyze(path, gain={"value": 0.05})["measured"]
    assert vipro.analyze(slower)["measured"] != vipro.analyze(path)["measured"]


def test_a_scene_from_text_cannot_be_analysed_again():
    with pytest.raises(ValueError, match="analyze: give the scene as a file"):
        vipro.analyze(vipro.load("[network]\nagents = 5\n"))


def test_the_columns_are_typed_by_the_engines_table(tmp_path):
    # a short run with robots: every kind of column (steps, counts, floats, booleans, words)
    scene = tmp_path / "robots.toml"
    scene.write_text("steps = 40\n[network]\nagents = 3\n[physics]\nenabled = true\n")
    rows, summary = vipro.sweep(scene, vary={"network.delay": [0, 2], "gain.mode": ["constant", "adaptive"]})
    kinds = {"b": "boolean", "O": "boolean or empty", "U": "text", "i": "integer", "f": "number"}
    table, summary_table = (dict(c) for c in vipro._vipro.sweep_columns())
    assert table["drift"] == "number" and table["collisions"] == "integer" and table["physical_verdict"] == "text"
    for name in rows.dtype.names:
        if name in ("network.delay", "gain.mode"):
            continue
        expected = "integer" if table[name] == "step" else table[name]  # a step is a whole number, -1 if none
        assert kinds[rows.dtype[name].kind] == expected, name
    assert rows.dtype["network.delay"].kind == "i" and rows.dtype["gain.mode"].kind == "U"  # guessed from the values
    assert {"tracking_rms", "collisions", "physical_verdict"} <= set(rows.dtype.names)
    for name in summary.dtype.names:
        if name not in ("network.delay", "gain.mode"):
            assert kinds[summary.dtype[name].kind] == summary_table[name], name


def test_a_scene_from_a_relative_path_is_swept_after_a_chdir(scenes, tmp_path, monkeypatch):
    # a notebook loads "paper/02-….toml", then changes directory: the Scene still names its file
    monkeypatch.chdir(scenes)
    scene = vipro.load("paper/02-constant-d10.toml", steps=400, physics={"enabled": False})
    assert scene.file == str(scenes / "paper" / "02-constant-d10.toml")
    monkeypatch.chdir(tmp_path)
    rows, _ = vipro.sweep(scene, vary={"seed": [scene.seed]}, jobs=1)  # the scene's own run
    assert rows["convergence_step"][0] == vipro.analyze(scene)["measured"]["convergence_step"]
    assert rows["convergence_step"][0] == vipro.run(scene).metrics["convergence_step"]
    assert vipro.load("[network]\nagents = 5\n").file is None and vipro.load().file is None


def test_a_seed_whose_starts_are_inside_an_obstacle_is_a_refused_row(scenes):
    # the obstacles example: seed 5 puts robot 7 on obstacle 0, seed 4 fits
    rows, summary = vipro.sweep(scenes / "examples" / "obstacles.toml", vary={"seed": [4, 5]}, jobs=2, steps=5)
    assert list(rows["verdict"][1:]) == ["refused"] and rows["verdict"][0] != "refused"
    assert "cannot start inside an obstacle" in rows["error"][1] and rows["error"][0] == ""
    assert rows["convergence_step"][1] == -1
    assert list(summary["runs"]) == [1] and list(summary["refused"]) == [1]
    free, _ = vipro.sweep(scenes / "examples" / "obstacles.toml", vary={"seed": [4, 5]}, jobs=2, steps=5,
                          robots={"start": "free"})
    assert "refused" not in list(free["verdict"])
    with pytest.raises(vipro.SceneError, match="cannot start inside an obstacle"):
        vipro.sweep(scenes / "examples" / "obstacles.toml", vary={"seed": [5]}, steps=5)
