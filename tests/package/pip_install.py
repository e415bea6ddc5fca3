"""`pip install` of the source tree into a fresh venv, offline, then vipro imported from outside the
tree: the installed package is the wheel's (its version the project's) and runs a scene.

Usage: pip_install.py SOURCE SUITE_TREE WORK VERSION. The backend builds the extension in the
suite's own build tree (--config-settings build-dir=) when that tree's extension is newer than every
source it is built from (pip then compiles nothing, in seconds; CI's case, a fresh clone built once), and
otherwise in a tree of the test's own, WORK/build: a source edited while the suite runs would have
this test rebuild the shared _vipro.so under the Python tests importing it beside it. (An edit in the
seconds between the check and pip's build can still do so.) WORK/build is kept from one run to the
next (configured and compiled once, incremental after; with a compiler cache such as
CMAKE_CXX_COMPILER_LAUNCHER=ccache in the environment, mostly its hits); the venv is made afresh
each time. WORK is the clone's build/pip-test, one for every build tree of the clone (it is a
Release build either way), so the test holds a lock on WORK/.lock while it runs: two suites at once
take turns.
The venv has no pip of its own (--without-pip: ensurepip takes ~15 s): `python -m pip` in it is the
system's pip, seen through --system-site-packages with numpy, and installs into the venv.
"""
import fcntl
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

# run inside the venv, from WORK: the complete graph of 5 under a constant gain and no delay, whose
# states x(k+1) = (I - a L) x(k) numpy computes here too; the mean of x(0) is kept
CHECK = r"""
import importlib.metadata, sys
import numpy as np
import vipro
venv, version = sys.argv[1], sys.argv[2]
assert vipro.__file__.startswith(venv), f"vipro imported from {vipro.__file__}, not from the venv {venv}"
assert vipro.__version__ == importlib.metadata.version("vipro") == version, (vipro.__version__, version)
x0 = [1.0, 2.0, 3.0, 4.0, 10.0]
scene = vipro.load(name="installed", steps=60, network={"agents": 5, "topology": "complete", "delay": 0},
                   gain={"mode": "constant", "value": 0.1}, initial={"values": x0}, physics={"enabled": False})
result = vipro.run(scene)
x, step = np.array(x0), np.eye(5) - 0.1 * (5 * np.eye(5) - np.ones((5, 5)))
for _ in range(60):
    x = step @ x
assert np.allclose(result.states[-1], x, rtol=0, atol=1e-12), (result.states[-1], x)
assert abs(result.states[-1].mean() - 4.0) < 1e-12 and result.scene.name == "installed"
print("vipro", vipro.__version__, "from", vipro.__file__, ": x(60) =", result.states[-1])
"""


def run(command: list[str], cwd: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PIP_CONFIG_FILE")}
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # the backend's module leaves no __pycache__ in the tree
    start = time.monotonic()
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"failed ({done.returncode}): {' '.join(command)}\n{done.stdout}\n{done.stderr}")
    # the seconds each step took, for a reader of the log (no limit: speed is the benchmarks')
    print(f"[{time.monotonic() - start:.1f} s] {' '.join(command[:4])} ...\n{done.stdout.strip()}")


def up_to_date(source: Path, tree: Path) -> bool:
    """whether `tree`'s extension is newer than every file it is built from (then pip compiles
    nothing there). Ninja's dry run cannot tell: the globs' re-check always shows as work to do."""
    built = list((tree / "python" / "vipro").glob("_vipro*.so"))
    if not built:
        return False
    newest = 0.0
    for part in ("src", "include", "python", "cmake", "tools/packaging", "CMakeLists.txt", "CMakePresets.json", "pyproject.toml"):
        path = source / part
        files = [path] if path.is_file() else (p for p in path.rglob("*") if p.is_file()) if path.is_dir() else []
        for f in files:
            newest = max(newest, f.stat().st_mtime)
    return min(b.stat().st_mtime for b in built) > newest


def main() -> None:
    source, suite_tree, work, version = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4]
    work.mkdir(parents=True, exist_ok=True)
    with open(work / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # another suite's run of this test: wait for it
        build = suite_tree if up_to_date(source, suite_tree) else work / "build"
        print(f"the backend builds in {build}" + (" (up to date: nothing to compile)" if build == suite_tree else ""))
        install_and_check(source, work, build, version)


def install_and_check(source: Path, work: Path, build: Path, version: str) -> None:
    # build: the tree the backend builds in; everything in WORK but its own tree made afresh
    for old in work.iterdir():
        if old not in (work / "build", work / ".lock"):
            shutil.rmtree(old) if old.is_dir() and not old.is_symlink() else old.unlink()
    venv = work / "venv"
    run([sys.executable, "-m", "venv", "--without-pip", "--system-site-packages", str(venv)], work)
    python = str(venv / "bin" / "python")
    run([python, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-index", "--no-cache-dir",
         "--config-settings", f"build-dir={build}", str(source)], work)
    # the wheel's extension is the one built in the tree it was given
    built = sorted((build / "python" / "vipro").glob("_vipro*.so"))
    assert built, f"no _vipro*.so in {build / 'python' / 'vipro'}: the backend did not build there"
    run([python, "-c", CHECK, str(venv.resolve()), version], work)


if __name__ == "__main__":
    main()
