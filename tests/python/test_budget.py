"""A run from Python is refused before it starts when what it would keep or write is above the
scene's limits: the message trace (trace=True) counts toward memory_limit_gib, messages.csv
toward output_limit_gib when a run writes its files (out=; the frames with render=True), and the
message names the key to raise."""
import pytest

import vipro
from conftest import LOSSY, lossy

LINKS = 12  # the ring of six: each agent hears its two neighbours


def test_a_trace_above_the_memory_limit_is_refused_before_the_run():
    scene = lossy(steps=100_000, physics={"enabled": False}, memory_limit_gib=0.01)
    # one message per link and step at most, 40 bytes each (sent, arrival, from, to, value, used)
    assert 100_000 * LINKS * 40 / 2**30 > 0.01
    with pytest.raises(ValueError, match="of it the trace\\), above memory_limit_gib.*raise memory_limit_gib"):
        vipro.run(scene, trace=True, record=False)
    assert vipro.run(scene, record=False).messages is None  # untraced, the same run fits


def test_the_trace_estimate_bounds_the_trace():
    steps = 3000
    r = vipro.run(lossy(steps=steps, physics={"enabled": False}), trace=True, record=False)
    assert 0 < len(r.messages) <= steps * LINKS and r.messages.dtype.itemsize == 40
    fits = steps * LINKS * 40 / 2**30
    vipro.run(lossy(steps=steps, physics={"enabled": False}, memory_limit_gib=fits * 1.01), trace=True, record=False)
    with pytest.raises(ValueError, match="memory_limit_gib"):
        vipro.run(lossy(steps=steps, physics={"enabled": False}, memory_limit_gib=fits * 0.99), trace=True,
                  record=False)


def test_messages_csv_above_the_output_limit_is_refused_when_written(tmp_path):
    quiet = {"physics": {"enabled": False}, "render": {"enabled": False}, "output_limit_gib": 1}
    # 10^7 steps x 12 links x about 60 bytes a row: 6.7 GiB; loading writes none of it
    scene = vipro.load(LOSSY, steps=10_000_000, output={"states": False, "messages": True}, **quiet)
    with pytest.raises(vipro.SceneError, match="most of it messages.csv\\), above output_limit_gib = 1; raise "
                                               "output_limit_gib.*output.messages"):
        vipro.run(scene, out=tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_the_output_limit_applies_to_what_a_run_writes(tmp_path):
    # states.csv of 50 steps fits in 10^-4 GiB, its frames (1280 x 720) do not
    scene = vipro.load(LOSSY, steps=50, physics={"enabled": False}, output_limit_gib=1e-4)
    assert vipro.run(scene).metrics["steps_run"] == 50  # no files: no limit
    assert vipro.run(scene, out=tmp_path / "files").metrics["steps_run"] == 50
    assert (tmp_path / "files" / "states.csv").is_file()
    with pytest.raises(vipro.SceneError, match="most of it frames/\\), above output_limit_gib = 0.0001"):
        vipro.run(scene, out=tmp_path / "frames", render=True)
    assert not (tmp_path / "frames").exists()
    tiny = vipro.load(LOSSY, steps=50, physics={"enabled": False}, output_limit_gib=1e-9)
    with pytest.raises(vipro.SceneError, match="most of it states.csv\\), above output_limit_gib = 1e-09"):
        vipro.run(tiny, out=tmp_path / "states")
    assert not (tmp_path / "states").exists()
    assert vipro.run(tiny).metrics["steps_run"] == 50
