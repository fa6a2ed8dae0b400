"""`wmr.run`: the trace and metrics equal the files of `wmr run`, bit for bit; the GIL is
released while Rust runs."""

import json
import threading
import time

import numpy as np
import wmr
from conftest import float_columns


def test_trace_equals_the_cli_trace_csv_to_the_last_bit(cli):
    out = cli("run", "paper-asmdc")
    expected = float_columns(out / "trace.csv")
    run = wmr.run(wmr.Scenario.builtin("paper-asmdc"))
    assert run.status == "complete"
    assert list(run.trace) == list(expected)
    for name, column in expected.items():
        got = run.trace[name]
        assert got.dtype == np.float64
        assert got.tobytes() == column.tobytes(), name
    assert len(run.trace["t"]) == 30001


def test_metrics_equal_the_cli_metrics_json(cli):
    out = cli("run", "paper-smdc")
    expected = json.loads((out / "metrics.json").read_text())
    run = wmr.run(wmr.Scenario.builtin("paper-smdc"))
    assert run.metrics == expected
    assert run.metrics["status"] == run.status == "complete"


def test_an_edited_scenario_runs_as_the_cli_runs_its_toml_file(cli, tmp_path):
    s = wmr.Scenario.builtin("paper-asmdc")
    s["dynamic.rho"] = [80.0, 80.0]
    s["sim.t_end"] = 5.0
    s["windows"] = []
    path = tmp_path / "edited.toml"
    path.write_text(s.to_toml())
    out = cli("run", str(path))
    expected = float_columns(out / "trace.csv")
    run = wmr.run(s)
    assert run.trace["t"][-1] == 5.0
    for name, column in expected.items():
        assert run.trace[name].tobytes() == column.tobytes(), name
    assert run.metrics == json.loads((out / "metrics.json").read_text())


def test_a_diverged_run_reports_it_and_its_trace_ends_there():
    s = wmr.Scenario.builtin("paper-smdc")
    s["sim.max_position_error"] = 0.1  # the initial error is 0.58 m
    run = wmr.run(s)
    assert run.status == "diverged"
    assert "position error" in run.error
    assert len(run.trace["t"]) == 1


def test_to_pandas_has_the_trace_columns():
    run = wmr.run(wmr.Scenario.builtin("paper-smdc"))
    df = run.to_pandas()
    assert list(df.columns) == list(run.trace)
    assert np.array_equal(df["x"].to_numpy(), run.trace["x"])


def test_the_gil_is_released_while_rust_runs():
    """While a long run is inside Rust, the main thread keeps running Python: the longest
    pause between two of its iterations stays far below the run's length (with the GIL held,
    it would be the whole run)."""
    s = wmr.Scenario.builtin("paper-asmdc")
    s["sim.t_end"] = 300.0
    s["windows"] = []
    started = time.perf_counter()
    wmr.run(s)
    alone = time.perf_counter() - started
    worker = threading.Thread(target=wmr.run, args=(s,))
    worker.start()
    last, longest, spins = time.perf_counter(), 0.0, 0
    while worker.is_alive():
        now = time.perf_counter()
        longest, last, spins = max(longest, now - last), now, spins + 1
    worker.join()
    assert spins > 100
    assert longest < 0.3 * alone, (longest, alone)


def test_a_scenario_may_be_named_as_wmr_run_names_it(tmp_path):
    by_name = wmr.run("paper-smdc")
    path = tmp_path / "s.toml"
    path.write_text(wmr.Scenario.builtin("paper-smdc").to_toml())
    by_file = wmr.run(path)
    assert by_name.metrics == by_file.metrics
    assert by_name.metrics == wmr.run(wmr.Scenario.builtin("paper-smdc")).metrics
