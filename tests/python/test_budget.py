"""A run from Python is refused before it starts when what it would keep or write is above the
scene's limits: the message trace (trace=True) counts toward memory_limit_gib, messages.csv
toward output_limit_gib, and the message names the key to raise."""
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


def test_messages_csv_above_the_output_limit_is_refused_at_load():
    quiet = {"physics": {"enabled": False}, "render": {"enabled": False}, "output_limit_gib": 1}
    # 10^7 steps x 12 links x about 60 bytes a row: 6.7 GiB
    with pytest.raises(vipro.SceneError, match="most of it messages.csv\\), above output_limit_gib = 1; raise "
                                               "output_limit_gib.*output.messages"):
        vipro.load(LOSSY, steps=10_000_000, output={"states": False, "messages": True}, **quiet)
    vipro.load(LOSSY, steps=10_000_000, output={"states": False}, **quiet)  # without messages.csv it fits
