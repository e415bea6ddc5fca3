"""vipro.run(out=...) never damages what vipro did not write (docs/outputs.md): what is in the
way is refused with FileExistsError (an OSError) and left byte for byte; what vipro wrote is
replaced, as its manifest lists it."""
import hashlib
import os
import stat

import pytest

import vipro
from conftest import ring


def snapshot(folder):
    """every entry under folder with its kind and content"""
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            st = os.lstat(p)
            digest = hashlib.sha256(open(p, "rb").read()).hexdigest() if stat.S_ISREG(st.st_mode) else None
            out[os.path.relpath(p, folder)] = (stat.S_IFMT(st.st_mode), digest)
    return out


def test_a_fifo_or_a_device_is_refused_and_kept(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(FileExistsError, match="exists and is not a folder"):
        vipro.run(ring(steps=20), out=fifo)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    with pytest.raises(FileExistsError, match="exists and is not a folder"):
        vipro.run(ring(steps=20), out="/dev/null")
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)
    assert not os.path.exists("/dev/null.incomplete")


def test_a_folder_vipro_wrote_is_replaced_and_nothing_else_is_left(tmp_path):
    out = tmp_path / "run"
    vipro.run(ring(steps=20), out=out)
    manifest = (out / ".vipro-manifest").read_text().splitlines()
    assert "f metrics.json" in manifest and "f states.csv" in manifest
    vipro.run(ring(steps=30, physics={"enabled": False}), out=out)
    assert not (out / "robots.csv").exists()
    assert sorted(os.listdir(tmp_path)) == [".run.lock", "run"]


@pytest.mark.parametrize("plant, named", [
    (lambda out: (out / "notes.txt").write_text("mine"), "'notes.txt', which vipro did not write"),
    (lambda out: (out / ".notes.tmp").write_text("mine"), "'.notes.tmp', which vipro did not write"),
    (lambda out: ((out / "metrics.json").unlink(), (out / "metrics.json").mkdir()),
     "'metrics.json' as a folder, where vipro wrote a file"),
])
def test_what_the_user_put_in_the_folder_is_refused_and_kept(tmp_path, plant, named):
    out = tmp_path / "run"
    vipro.run(ring(steps=20), out=out)
    plant(out)
    before = snapshot(tmp_path)
    with pytest.raises(FileExistsError, match=named):
        vipro.run(ring(steps=30), out=out)
    assert snapshot(tmp_path) == before


def test_a_folder_without_a_manifest_is_refused(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "states.csv").write_text("step\n")
    with pytest.raises(FileExistsError, match="no .vipro-manifest"):
        vipro.run(ring(steps=20), out=out)
    assert (out / "states.csv").read_text() == "step\n"


def test_a_read_only_folder_is_refused(tmp_path):
    out = tmp_path / "run"
    vipro.run(ring(steps=20), out=out)
    before = snapshot(tmp_path)
    out.chmod(0o555)
    try:
        with pytest.raises(FileExistsError, match="is read-only"):
            vipro.run(ring(steps=30), out=out)
    finally:
        out.chmod(0o755)
    assert snapshot(tmp_path) == before
