"""The notebook-style example runs and writes its figures."""

import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "notebook.py"


def test_the_notebook_example_runs(tmp_path):
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), str(tmp_path)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    for name in ("paper.png", "montecarlo.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    assert "computed torque (Python)" in done.stdout
    assert "P(success)" in done.stdout
