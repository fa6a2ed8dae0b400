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
cluster: `import wmr.distributed`. From a robot's log to the plant's parameters and a scenario
to tune on: `identify` (a CSV or MCAP file, or numpy columns).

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
import sys
from collections.abc import Mapping, Sequence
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
    "Identification",
    "MonteCarlo",
    "Run",
    "Scenario",
    "Setup",
    "Tuning",
    "builtins",
    "identify",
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


@dataclass(frozen=True)
class Identification:
    """An identification's results, as `wmr identify` writes them.

    Attributes:
        scenario: the identified scenario (``identified.toml``): the base with its nominal and
            actual parameters set to the estimates and a ``[montecarlo]`` uncertainty set
            built from the intervals, ready for ``wmr.tune`` and ``wmr.montecarlo``.
        report: the content of ``report.json``: per parameter the estimate, standard error,
            interval and unit; the residual RMS per output; the excitation diagnostics; the
            uncertainty set.
        toml: the identified scenario's text (``identified.toml``, its comments included).
        fits: the fit's samples, a dict of float64 numpy arrays: ``t``, and for each output
            (``v``, ``w``, ...) ``<output>_measured`` and ``<output>_simulated`` (the
            identified model replayed on the log's inputs).
    """

    scenario: Scenario
    report: dict[str, Any]
    toml: str
    fits: dict[str, np.ndarray]

    def to_pandas(self) -> pandas.DataFrame:
        """The estimates as a pandas DataFrame, one row per parameter (indexed by its name):
        ``estimate``, ``std_error``, ``low``, ``high`` (the interval at ``report
        ["confidence"]``) and ``unit``."""
        import pandas

        rows = self.report["parameters"]
        return pandas.DataFrame(
            {
                "estimate": [p["estimate"] for p in rows],
                "std_error": [p["std_error"] for p in rows],
                "low": [p["interval"][0] for p in rows],
                "high": [p["interval"][1] for p in rows],
                "unit": [p["unit"] for p in rows],
            },
            index=pandas.Index([p["name"] for p in rows], name="parameter"),
        )


def _refused(argument: str, message: str, kind: type[Exception] = ConfigError) -> Exception:
    """An exception about the argument ``argument`` of ``wmr.identify``; a ``ConfigError``
    has ``.field`` set to it."""
    error = kind(f"wmr.identify: {argument}: {message}")
    if isinstance(error, ConfigError):
        error.field = argument
    return error


def _log_columns(log: Any, columns: Any) -> tuple[dict[str, np.ndarray], Any]:
    """The named 1-D float64 columns of an in-memory log (a mapping, a pandas DataFrame, or a
    2-D numpy array whose columns ``columns`` names), and the column map left to apply
    (None for a 2-D array: its names are the map)."""
    if isinstance(log, np.ndarray):
        if log.ndim != 2:
            raise _refused(
                "log",
                f"a numpy array log must be 2-D (one column per signal), got {log.ndim}-D; "
                "give a dict of 1-D arrays for separate columns",
            )
        if isinstance(columns, str) or not isinstance(columns, Sequence):
            raise _refused(
                "columns",
                "a 2-D array log needs `columns` as a list of its column names, one per "
                f"column (e.g. ['t', 'v', 'w', 'tau_r', 'tau_l']), got {columns!r}",
                TypeError,
            )
        if len(columns) != log.shape[1]:
            raise _refused(
                "columns",
                f"names {len(columns)} columns but the array has {log.shape[1]}; name each",
            )
        named = {str(name): log[:, j] for j, name in enumerate(columns)}
        if len(named) != len(columns):
            raise _refused("columns", f"names a column twice: {list(columns)!r}")
        columns = None
    elif "pandas" in sys.modules and isinstance(log, sys.modules["pandas"].DataFrame):
        named = {str(name): log[name].to_numpy() for name in log.columns}
    elif isinstance(log, Mapping):
        named = dict(log)
    else:
        raise _refused(
            "log",
            "give a file path (CSV or MCAP), a dict of 1-D numpy arrays (with `t`), a pandas "
            f"DataFrame, or a 2-D numpy array with `columns`; got a {type(log).__name__}",
            TypeError,
        )
    out: dict[str, np.ndarray] = {}
    for name, values in named.items():
        if not isinstance(name, str):
            raise _refused("log", f"column names must be strings, got {name!r}", TypeError)
        try:
            array = np.ascontiguousarray(values, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise _refused(
                "log", f"column `{name}` is not numbers ({e}); give floats", TypeError
            ) from None
        if array.ndim != 1:
            raise _refused(
                "log", f"column `{name}` must be 1-D, got shape {array.shape}", TypeError
            )
        out[name] = array
    return out, columns


def _column_map(columns: Any) -> str:
    """The ``--columns`` text of a map given as a dict (``{"t": "time"}``) or a string."""
    if columns is None:
        return ""
    if isinstance(columns, str):
        return columns
    if isinstance(columns, Mapping):
        for key, name in columns.items():
            if not isinstance(key, str) or not isinstance(name, str):
                raise _refused(
                    "columns",
                    f"keys and names must be strings, got {key!r}: {name!r}",
                    TypeError,
                )
            if "," in key + name or "=" in key + name:
                raise _refused(
                    "columns", f"{key!r}: {name!r} holds `,` or `=`, which a map cannot carry"
                )
        return ",".join(f"{key}={name}" for key, name in columns.items())
    raise _refused(
        "columns",
        f"give a dict {{signal: column}} or a string 'signal=column,...', not {columns!r}",
        TypeError,
    )


def identify(
    log: str | os.PathLike[str] | Mapping[str, Any] | pandas.DataFrame | np.ndarray,
    scenario: Scenario | str | os.PathLike[str] | None = None,
    columns: Mapping[str, str] | str | Sequence[str] | None = None,
    *,
    model: str | None = None,
    fix: str | Sequence[str] | None = None,
    confidence: float = 0.95,
) -> Identification:
    """Estimates the unknown parameters of a scenario's plant from a robot's log, like
    ``wmr identify``: the rigid differential drive's mass, inertia and friction from ``v``,
    ``w``, ``tau_r``, ``tau_l`` (a ``dc_motor`` actuator's constants from voltages and
    currents, the slip model's stiffness from wheel speeds); geometry is taken from the
    scenario.

    Args:
        log: a file (CSV: ``wmr``'s own ``trace.csv`` or any CSV with a header; MCAP: a ROS 2
            bag with ``nav_msgs/Odometry`` and the command topic); or the log's columns in
            memory: a dict of 1-D arrays, a pandas DataFrame, or a 2-D numpy array (then
            ``columns`` lists its column names). Columns are named as ``trace.csv`` names them
            (``t``, ``v``, ``w``, ``tau_r``, ``tau_l``, ...) unless ``columns`` maps them; the
            time ``t`` is needed, samples are resampled onto one time base (commands held,
            measurements interpolated).
        scenario: the base (``wmr.Scenario``, a built-in name or a file); default the paper's
            plant (``paper-asmdc``).
        columns: the ``--columns`` map, as a dict ``{"t": "time", "v": "odom_v"}`` or the
            string ``"t=time,v=odom_v"`` (for an MCAP: topics, ``{"odom": "/odom"}``); for a
            2-D array, the list of its column names.
        model: ``"rigid"``, ``"dc_motor"`` or ``"slip"`` (default: from the plant).
        fix: parameters held at the scenario's values (``"coulomb_v,viscous_v"`` or a list).
        confidence: the intervals' level, in (0, 1).

    Raises:
        ConfigError: a refused log, map, scenario or option (a ``ValueError``; ``.field``
            names the argument; the message names the file, row and column and the fix).
        TypeError: an argument of the wrong kind (named).
        OSError: a log file that cannot be read.
    """
    base = Scenario.builtin("paper-asmdc") if scenario is None else _scenario(scenario)
    if isinstance(model, bool) or (model is not None and not isinstance(model, str)):
        raise _refused(
            "model", f"give a model name (rigid, dc_motor, slip), not {model!r}", TypeError
        )
    if fix is None:
        fixed: list[str] = []
    elif isinstance(fix, str):
        fixed = [f.strip() for f in fix.split(",") if f.strip()]
    elif isinstance(fix, Sequence) and all(isinstance(f, str) for f in fix):
        fixed = list(fix)
    else:
        raise _refused(
            "fix", f"give parameter names ('mass,inertia' or a list), not {fix!r}", TypeError
        )
    if isinstance(confidence, bool) or not isinstance(confidence, (int, float, np.floating)):
        raise _refused("confidence", f"give a number in (0, 1), not {confidence!r}", TypeError)
    if isinstance(log, (str, os.PathLike)):
        path, arrays, map_text = os.fspath(log), None, _column_map(columns)
    else:
        named, rest = _log_columns(log, columns)
        path, arrays, map_text = None, list(named.items()), _column_map(rest)
    identified, report, toml, t, fits = _native.identify(
        base,
        path=path,
        arrays=arrays,
        columns=map_text,
        model=model,
        fix=fixed,
        confidence=float(confidence),
    )
    samples: dict[str, np.ndarray] = {"t": t}
    for name, measured, simulated in fits:
        samples[f"{name}_measured"] = measured
        samples[f"{name}_simulated"] = simulated
    return Identification(identified, json.loads(report), toml, samples)


def plugins() -> list[dict[str, Any]]:
    """Every registered plug-in, as ``wmr list`` shows them: a dict per plug-in with its
    ``section`` (``plant``, ``kinematic``, ...), ``kind``, ``type`` tag, ``summary``, default
    ``parameters`` and named ``examples`` (full tables, ``type`` included)."""
    return _native.plugins()


def builtins() -> dict[str, str]:
    """The built-in scenarios: name -> description, in ``wmr list`` order."""
    return _native.builtins()
