"""Every example in examples/python runs, from the repository's root as the README says."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples" / "python").glob("*.py"))


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.stem for e in EXAMPLES])
def test_the_example_runs(example, tmp_path):
    args = [sys.executable, str(example)]
    if "figure" in example.stem or "sweep" in example.stem:
        args.append(str(tmp_path / "figure.png"))
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    if len(args) == 3:
        assert (tmp_path / "figure.png").stat().st_size > 10000
