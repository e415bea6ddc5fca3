"""`pip install` of the source tree into a fresh venv, offline, then vipro imported from outside the
tree: the installed package is the wheel's (its version the project's) and runs a scene.

Usage: pip_install.py SOURCE BUILD WORK VERSION. The backend reuses BUILD (--config-settings
build-dir=), which the suite has just built, so nothing is compiled: the test costs seconds.
The venv has no pip of its own (--without-pip: ensurepip takes ~15 s): `python -m pip` in it is the
system's pip, seen through --system-site-packages with numpy, and installs into the venv.
"""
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


def main() -> None:
    source, build, work, version = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    venv = work / "venv"
    run([sys.executable, "-m", "venv", "--without-pip", "--system-site-packages", str(venv)], work)
    python = str(venv / "bin" / "python")
    run([python, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-index", "--no-cache-dir",
         "--config-settings", f"build-dir={build}", str(source)], work)
    run([python, "-c", CHECK, str(venv.resolve()), version], work)


if __name__ == "__main__":
    main()
