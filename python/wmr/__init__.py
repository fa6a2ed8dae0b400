"""wmr from Python: simulate, study and tune trajectory-tracking controllers of
differential-drive robots with the Rust simulator of the `wmr` project.

    import wmr
    s = wmr.Scenario.builtin("paper-asmdc")
    s["dynamic.rho"] = [60.0, 60.0]        # any field, by its TOML path
    run = wmr.run(s)                       # the GIL is released while Rust runs
    run.status, run.metrics["windows"][0]["position"]["rms"]
    df = run.to_pandas()                   # trace.csv as a DataFrame
    mc = wmr.montecarlo(s, runs=200, seed=1)
    mc.summary["success_probability"]

Laws written in Python run in the same simulator and metrics as the Rust ones: pass an
object with `control(self, t, nu, nu_c, nu_c_dot)` as `dynamic=`, or one with
`command(self, t, pose, nu, ref, error)` as `kinematic=` (see `run`). Studies on a Dask
cluster: `import wmr.distributed`.

Ctrl-C stops `run`, `montecarlo` and `tune` after the step under way (a control step, a chunk
of runs, a generation) and raises `KeyboardInterrupt` with the best-so-far result as
`.partial`: the `Tuning` of the evaluations done, the `MonteCarlo` of the runs done (None for
a run). Seeds are any whole number from 0 to 2**64 - 1.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from wmr import _native
from wmr._native import ConfigError, Estimator, Scenario, Setup

if TYPE_CHECKING:
    import pandas

__all__ = [
    "ConfigError",
    "Estimator",
    "MonteCarlo",
    "Run",
    "Scenario",
    "Setup",
    "Tuning",
    "builtins",
    "montecarlo",
    "plugins",
    "run",
    "tune",
]


def _columns(text: str) -> dict[str, np.ndarray]:
    """The columns of CSV text written by wmr, keyed by header: numbers as float64 (an empty
    cell, a metric without samples, as NaN), `run`/`evaluation`/`generation`/`diverged` as
    int64, `status`/`refused` and any other non-numeric column as str, `true`/`false`
    columns as bool."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        if name in ("run", "evaluation", "generation", "diverged"):
            out[name] = np.array([int(c) for c in cells], dtype=np.int64)
        elif name in ("status", "refused"):
            out[name] = np.array(cells, dtype=str)
        elif cells and all(c in ("true", "false") for c in cells):
            out[name] = np.array([c == "true" for c in cells], dtype=bool)
        else:
            try:
                out[name] = np.array(
                    [float(c) if c != "" else math.nan for c in cells], dtype=np.float64
                )
            except ValueError:
                out[name] = np.array(cells, dtype=str)
    return out


def _frame(columns: dict[str, np.ndarray]) -> pandas.DataFrame:
    import pandas

    return pandas.DataFrame(columns)


@dataclass(frozen=True)
class Run:
    """One run's results, as `wmr run` writes them.

    Attributes:
        status: ``"complete"``, ``"diverged"`` (the run stopped early; the trace ends there) or
            ``"degraded"`` (controllers fell back to a degraded output too often).
        trace: every sample, a dict of float64 numpy arrays keyed by the ``trace.csv`` column
            names (``t``, ``x``, ``y``, ``phi``, ..., and the laws' diagnostic channels).
        metrics: the content of ``metrics.json`` (status, error, samples, per-window metrics).
    """

    status: str
    trace: dict[str, np.ndarray]
    metrics: dict[str, Any]

    @property
    def error(self) -> str | None:
        """The divergence or the degradation, in words, when the run did not complete."""
        return self.metrics.get("error")

    def to_pandas(self) -> pandas.DataFrame:
        """The trace as a pandas DataFrame, one column per ``trace.csv`` column."""
        return _frame(self.trace)


@dataclass(frozen=True)
class MonteCarlo:
    """A Monte Carlo study's results, as `wmr montecarlo` writes them.

    Attributes:
        runs: one entry per run, a dict of numpy arrays keyed by the ``runs.csv`` columns
            (``run``, the drawn values, ``status``, ``success``, the metrics; a metric without
            samples is NaN).
        summary: the content of ``summary.json`` (quantiles of the post-transient error, the
            success probability and its Clopper-Pearson 95% interval).
    """

    runs: dict[str, np.ndarray]
    summary: dict[str, Any]

    def to_pandas(self) -> pandas.DataFrame:
        """The runs as a pandas DataFrame, one row per run."""
        return _frame(self.runs)


@dataclass(frozen=True)
class Tuning:
    """A tuning's results, as `wmr tune` writes them.

    Attributes:
        scenario: the tuned scenario (``tuned.toml``), with the best parameters found.
        report: the content of ``report.json``: the initial and tuned parameters and scores on
            the training and validation draws.
        history: every evaluation, a dict of numpy arrays keyed by the ``history.csv``
            columns.
    """

    scenario: Scenario
    report: dict[str, Any]
    history: dict[str, np.ndarray]

    def to_pandas(self) -> pandas.DataFrame:
        """The history as a pandas DataFrame, one row per evaluation."""
        return _frame(self.history)


_U64_MAX = 2**64 - 1


def _count(value: Any, name: str, low: int) -> int | None:
    """`value` as a whole number from `low` to 2**64 - 1 (what Rust's u64 holds), or None; a
    ConfigError (a ValueError) naming the argument `name` otherwise."""
    if value is None:
        return None
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, np.integer))
        or not low <= value <= _U64_MAX
    ):
        error = ConfigError(f"{name}={value!r}: give a whole number from {low} to 2**64 - 1")
        error.field = name
        raise error
    return int(value)


def _interruptible(call: Any, convert: Any) -> Any:
    """``convert(*call())``: the raw results of a ``_native`` call as their class. On
    ``KeyboardInterrupt`` (Ctrl-C), the raw ``.partial`` it carries is converted the same way
    (``.partial`` is None when it carries none) and it is re-raised."""
    try:
        raw = call()
    except KeyboardInterrupt as stopped:
        partial = getattr(stopped, "partial", None)
        stopped.partial = convert(*partial) if isinstance(partial, tuple) else None
        raise
    return convert(*raw)


def _scenario(scenario: Scenario | str | os.PathLike[str]) -> Scenario:
    """A scenario, or one named like ``wmr run`` names it: a built-in name, else a file."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str) and scenario in builtins():
        return Scenario.builtin(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.from_file(scenario)
    raise TypeError(f"a wmr.Scenario, a built-in name or a file path, not {scenario!r}")


def run(
    scenario: Scenario | str | os.PathLike[str], *, kinematic: Any = None, dynamic: Any = None
) -> Run:
    """Runs a scenario and returns its trace and metrics.

    Args:
        scenario: the experiment (``Scenario.builtin``, ``from_file``, ``from_toml``), or a
            built-in name or a file path as ``wmr run`` takes them.
        kinematic: a kinematic law written in Python, in place of the scenario's: an object
            with ``command(self, t, pose, nu, ref, error)`` returning ``(nu_c, nu_c_dot)``, two
            pairs of floats: the velocity command ``(v_c, w_c)`` and its derivative. ``pose``
            is the measured ``(x, y, phi)``, ``nu`` the measured ``(v, w)``, ``ref`` the
            reference ``((x_r, y_r, phi_r), (v_r, w_r), (v_r', w_r'))`` and ``error`` the
            posture error ``(e1, e2, e3)`` of eq 5.
        dynamic: a dynamic law written in Python, in place of the scenario's: an object with
            ``control(self, t, nu, nu_c, nu_c_dot)`` returning the plant input, two floats
            (wheel torques ``(tau_r, tau_l)`` in N m on a torque plant). ``nu``, ``nu_c`` and
            ``nu_c_dot`` are pairs of floats.

        Either law may have ``build(self, setup)``, called once before the run with a
        ``wmr.Setup`` (``control_period`` in s, ``input``, and the nominal model's ``e0`` and
        ``e0_inv``, 2x2 numpy arrays); a law is called once per control step, in order, and
        keeps its own state. Its diagnostic channels are not traced.

    Raises:
        ConfigError: the scenario is refused; ``.field`` names the field.
        Exception: whatever a Python law raised, re-raised with a note giving the time of the
            step (the run stops there); Ctrl-C during a Python law is its
            ``KeyboardInterrupt``.
        KeyboardInterrupt: Ctrl-C stopped a run of Rust laws at the control step under way
            (``.partial`` is None).
        RuntimeError: a law assigned to a field of the scenario it runs in (edit a copy).
    """
    columns, arrays, metrics = _native.run(_scenario(scenario), kinematic, dynamic)
    report = json.loads(metrics)
    return Run(report["status"], dict(zip(columns, arrays)), report)


def montecarlo(
    scenario: Scenario | str | os.PathLike[str],
    *,
    runs: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
) -> MonteCarlo:
    """Runs a Monte Carlo study of a scenario over its ``[montecarlo]`` uncertainty set (or the
    default one), like ``wmr montecarlo``.

    Args:
        scenario: as ``run``.
        runs: number of runs (default: the table's). Run ``i`` depends only on ``(seed, i)``.
        seed: the seed of every draw (default: the table's).
        threads: worker threads (default: one per core); the result does not depend on it.

    Raises:
        ConfigError: a refused scenario or argument (a seed outside 0..2**64 - 1, say).
        KeyboardInterrupt: Ctrl-C, after the chunk of runs under way (32 runs per thread);
            ``.partial`` is the ``MonteCarlo`` of the runs done, ``0..k`` in order (its
            ``summary["runs"]`` is ``k``), or None before the first chunk ended.
    """
    scenario = _scenario(scenario)
    args = (_count(runs, "runs", 1), _count(seed, "seed", 0), _count(threads, "threads", 1))
    return _interruptible(lambda: _native.montecarlo(scenario, *args), _montecarlo)


def _montecarlo(runs_csv: str, summary: str) -> MonteCarlo:
    """The ``MonteCarlo`` of the text of ``runs.csv`` and ``summary.json``."""
    return MonteCarlo(_columns(runs_csv), json.loads(summary))


def tune(
    scenario: Scenario | str | os.PathLike[str],
    *,
    budget: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
) -> Tuning:
    """Tunes a scenario's ``[tune]`` problem by CMA-ES over Monte Carlo draws, like
    ``wmr tune``.

    Args:
        scenario: as ``run``; it needs a ``[tune]`` table.
        budget: objective evaluations, the scenario's own values first (default: the table's).
        seed: the seed of the training draws and of the optimizer (default: the table's).
        threads: worker threads (default: one per core); the result does not depend on it.

    Raises:
        ConfigError: a refused scenario or argument (a seed outside 0..2**64 - 1, say).
        KeyboardInterrupt: Ctrl-C, after the generation under way, as ``wmr tune`` stops;
            ``.partial`` is the ``Tuning`` of the evaluations done (the best so far, scored
            on the validation draws like a whole tuning).
    """
    scenario = _scenario(scenario)
    args = (_count(budget, "budget", 1), _count(seed, "seed", 0), _count(threads, "threads", 1))
    return _interruptible(lambda: _native.tune(scenario, *args), _tuning)


def _tuning(tuned: Scenario, report: str, history: str) -> Tuning:
    """The ``Tuning`` of the tuned scenario and the text of ``report.json`` and
    ``history.csv``."""
    return Tuning(tuned, json.loads(report), _columns(history))


def plugins() -> list[dict[str, Any]]:
    """Every registered plug-in, as ``wmr list`` shows them: a dict per plug-in with its
    ``section`` (``plant``, ``kinematic``, ...), ``kind``, ``type`` tag, ``summary``, default
    ``parameters`` and named ``examples`` (full tables, ``type`` included)."""
    return _native.plugins()


def builtins() -> dict[str, str]:
    """The built-in scenarios: name -> description, in ``wmr list`` order."""
    return _native.builtins()
