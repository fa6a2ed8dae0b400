"""`wmr.montecarlo` and `wmr.tune` equal the files of `wmr montecarlo` and `wmr tune` with the
same seed."""

import json

import numpy as np

import wmr
from conftest import read_csv


def assert_columns_equal_csv(columns, path):
    header, rows = read_csv(path)
    assert list(columns) == header
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        got = columns[name]
        assert len(got) == len(cells)
        for value, cell in zip(got.tolist(), cells):
            if isinstance(value, str):
                assert value == cell, name
            elif cell == "":
                assert np.isnan(value), name
            elif cell in ("true", "false"):
                assert value == (cell == "true"), name
            else:
                assert value == float(cell), name


def test_montecarlo_equals_the_cli_runs_csv_and_summary_json(cli):
    out = cli("montecarlo", "paper-smdc-atan", "--runs", "12", "--seed", "5", "--quiet")
    mc = wmr.montecarlo(wmr.Scenario.builtin("paper-smdc-atan"), runs=12, seed=5, threads=2)
    assert_columns_equal_csv(mc.runs, out / "runs.csv")
    assert mc.summary == json.loads((out / "summary.json").read_text())
    assert mc.summary["runs"] == 12 and mc.summary["seed"] == 5
    assert mc.runs["run"].tolist() == list(range(12))
    assert len(mc.to_pandas()) == 12


def test_montecarlo_does_not_depend_on_the_thread_count():
    s = wmr.Scenario.builtin("paper-smdc-atan")
    a = wmr.montecarlo(s, runs=6, seed=3, threads=1)
    b = wmr.montecarlo(s, runs=6, seed=3, threads=3)
    assert a.summary == b.summary
    for name in a.runs:
        assert np.array_equal(a.runs[name], b.runs[name]), name


def test_bad_study_settings_raise_config_error_naming_them():
    s = wmr.Scenario.builtin("paper-smdc")
    for kwargs, field in [({"runs": 0}, "runs"), ({"threads": 0}, "threads"), ({"seed": -1}, "seed")]:
        try:
            wmr.montecarlo(s, **kwargs)
        except wmr.ConfigError as e:
            assert e.field == field
        else:
            raise AssertionError(f"{kwargs} accepted")


def test_tune_equals_the_cli_tune_files(cli):
    out = cli("tune", "tune-smdc", "--budget", "7", "--seed", "3", "--quiet")
    t = wmr.tune(wmr.Scenario.builtin("tune-smdc"), budget=7, seed=3)
    assert t.scenario.to_toml() == (out / "tuned.toml").read_text()
    assert t.report == json.loads((out / "report.json").read_text())
    assert_columns_equal_csv(t.history, out / "history.csv")
    assert len(t.to_pandas()) == 7
    assert t.history["refused"].dtype.kind == "U"
    assert t.history["evaluation"].tolist() == list(range(7))


def test_tune_without_a_tune_table_names_it():
    try:
        wmr.tune(wmr.Scenario.builtin("paper-smdc"))
    except wmr.ConfigError as e:
        assert "tune" in str(e)
    else:
        raise AssertionError("accepted")
