"""Shards for batch schedulers: `wmr montecarlo --shard I/N` then `wmr merge` write the very
bytes of the unsharded `wmr montecarlo`, and the Python study holds the same runs."""

import subprocess

import wmr
from test_studies import assert_columns_equal_csv

FILES = ["runs.csv", "summary.json", "histogram.svg"]


def wmr_cli(exe, *args):
    done = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"wmr {' '.join(map(str, args))}: {done.stderr}"


def test_sharded_and_merged_cli_output_equals_the_unsharded_run_byte_for_byte(wmr_bin, tmp_path):
    study = ["montecarlo", "paper-smdc-atan", "--runs", "9", "--seed", "11", "--quiet"]
    whole = tmp_path / "whole"
    wmr_cli(wmr_bin, *study, "--threads", "2", "--out", whole)
    for n in (2, 4):
        shards = []
        for i in range(1, n + 1):
            folder = tmp_path / f"shard-{i}-of-{n}"
            # Each shard on its own thread count: the bytes must not depend on it.
            wmr_cli(wmr_bin, *study, "--shard", f"{i}/{n}", "--threads", str(1 + i % 2), "--out", folder)
            shards.append(folder)
        merged = tmp_path / f"merged-{n}"
        wmr_cli(wmr_bin, "merge", *reversed(shards), "--out", merged)
        for name in FILES:
            assert (merged / name).read_bytes() == (whole / name).read_bytes(), f"{name}, {n} shards"
    mc = wmr.montecarlo(wmr.Scenario.builtin("paper-smdc-atan"), runs=9, seed=11)
    assert_columns_equal_csv(mc.runs, whole / "runs.csv")


def test_merge_refuses_an_incomplete_set_of_shards(wmr_bin, tmp_path):
    study = ["montecarlo", "paper-smdc-atan", "--runs", "4", "--seed", "1", "--quiet"]
    first = tmp_path / "s1"
    wmr_cli(wmr_bin, *study, "--shard", "1/2", "--out", first)
    merged = tmp_path / "merged"
    done = subprocess.run(
        [str(wmr_bin), "merge", str(first), "--out", str(merged)], capture_output=True, text=True
    )
    assert done.returncode == 2, done.stderr
    assert "shard" in done.stderr
    assert not merged.exists()
