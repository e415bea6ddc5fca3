"""vipro.sweep and vipro.analyze."""
import numpy as np
import pytest

import vipro


def test_a_delay_sweep_is_one_row_per_run_in_order(scenes):
    path = scenes / "paper" / "02-constant-d10.toml"
    rows = vipro.sweep(path, vary={"network.delay": range(0, 31, 10), "gain.value": [0.05, 0.12]}, jobs=2,
                       physics={"enabled": False})
    assert len(rows) == 8
    assert list(rows["network.delay"]) == [0, 0, 10, 10, 20, 20, 30, 30]
    assert list(rows["gain.value"][:2]) == [0.05, 0.12]
    one = vipro.run(vipro.load(path, network={"delay": 20}, gain={"value": 0.12}, physics={"enabled": False}))
    assert rows[5]["convergence_step"] == one.metrics["convergence_step"]
    assert rows[5]["verdict"] == one.verdict
    assert rows[5]["expected"] is None or isinstance(rows[5]["expected"], bool)
    assert rows.dtype.names[-1] == "expected"


def test_expected_is_none_without_expectations(scenes, tmp_path):
    scene = tmp_path / "plain.toml"
    scene.write_text("steps = 50\n[physics]\nenabled = false\n")
    rows = vipro.sweep(scene, vary={"network.delay": [0, 5]})
    assert list(rows["expected"]) == [None, None]


def test_analyze_gives_the_report(scenes):
    report = vipro.analyze(scenes / "paper" / "02-constant-d10.toml")
    assert report["laplacian"]["lambda2"] == pytest.approx(1.0)
    assert report["delay"] == 10 and report["measured"]["verdict"] == "settled"


def test_a_two_dimensional_sweep_has_a_consensus_value_per_coordinate(scenes):
    rows = vipro.sweep(scenes / "examples" / "plane-rendezvous.toml", vary={"seed": [1, 2]}, physics={"enabled": False})
    assert "consensus_value_x" in rows.dtype.names and "consensus_value_y" in rows.dtype.names
    one = vipro.run(vipro.load(scenes / "examples" / "plane-rendezvous.toml", seed=2, physics={"enabled": False}))
    assert [rows[1]["consensus_value_x"], rows[1]["consensus_value_y"]] == one.metrics["consensus_value"]
