"""Shared fixtures: the `wmr` command-line program, whose result files are the reference the
Python results must equal."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def wmr_bin() -> pathlib.Path:
    """The `wmr` program: $WMR_BIN, else the repository's release build (built if missing)."""
    if "WMR_BIN" in os.environ:
        return pathlib.Path(os.environ["WMR_BIN"])
    exe = ROOT / "target" / "release" / "wmr"
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "wmr-studies", "--bin", "wmr"],
            cwd=ROOT,
            check=True,
        )
    return exe


@pytest.fixture
def cli(wmr_bin, tmp_path):
    """Runs `wmr ARGS... --out DIR` and returns DIR."""

    def go(*args: str) -> pathlib.Path:
        out = tmp_path / "out"
        done = subprocess.run(
            [str(wmr_bin), *args, "--out", str(out)], capture_output=True, text=True
        )
        assert out.is_dir(), f"wmr {' '.join(args)} wrote nothing: {done.stderr}"
        return out

    return go


def read_csv(path: pathlib.Path) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a CSV file, as text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def float_columns(path: pathlib.Path) -> dict[str, np.ndarray]:
    """Every column of a numeric CSV file as float64 (parsed here, independently of wmr)."""
    header, rows = read_csv(path)
    return {
        name: np.array([float(r[j]) for r in rows], dtype=np.float64)
        for j, name in enumerate(header)
    }
