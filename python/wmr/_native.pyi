"""Type stubs of ``wmr._native``, the Rust extension of the ``wmr`` package. The public API is
``wmr`` (``wmr/__init__.py``), which wraps these raw functions."""

from typing import Any

import numpy as np
import numpy.typing as npt

class ConfigError(ValueError):
    """A scenario or a setting that wmr refuses; the message names the field and the fix."""

    field: str | None
    """The path of the field in the scenario (``dynamic.rho[1]``), or None."""

class Scenario:
    """A closed-loop experiment, held as its TOML value tree: item access reads and edits any
    field by its TOML path (``s["dynamic.rho"] = [60.0, 60.0]``); edits are checked when the
    scenario is run or validated."""

    @staticmethod
    def builtin(name: str) -> Scenario:
        """A built-in scenario by name (``wmr.builtins()`` lists them)."""
    @staticmethod
    def from_file(path: str | Any) -> Scenario:
        """Reads, parses and validates a TOML scenario file."""
    @staticmethod
    def from_toml(text: str) -> Scenario:
        """Parses and validates a scenario from TOML text."""
    def to_toml(self) -> str:
        """The scenario as TOML, which ``from_toml`` reads back to the same scenario."""
    def validate(self) -> None:
        """Loads and validates the scenario as a run would; raises ``ConfigError``."""
    @property
    def name(self) -> str:
        """The scenario's name."""
    def __getitem__(self, path: str) -> Any:
        """The value at a TOML path, as floats, ints, strings, bools, lists and dicts."""
    def __setitem__(self, path: str, value: Any) -> None:
        """Sets the value at a TOML path (a new key may be added to an existing table);
        ``RuntimeError`` while a run holds the scenario."""
    def copy(self) -> Scenario:
        """A copy, whose edits do not change this scenario."""
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: Any) -> Scenario: ...
    def __eq__(self, other: object) -> bool: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    @staticmethod
    def _from_tree(text: str) -> Scenario: ...

class Estimator:
    """A scenario's ``[estimator]`` as a robot runs it (``perfect``, ``odometry``, ``ekf``):
    the simulator's own estimator, one ``step`` per control sample with that sample's
    measurements."""

    def __init__(self, scenario: Scenario) -> None:
        """Builds ``scenario``'s ``[estimator]`` for its plant's nominal geometry, its control
        period and its initial state; ``ConfigError`` (a ``ValueError``) if it has none."""
    def step(
        self,
        t: float,
        wheel_angles: tuple[float, float] | None = None,
        gyro: float | None = None,
        pose_fix: tuple[float, float, float] | None = None,
        pose_fix_age: float = 0.0,
        state: tuple[tuple[float, float, float], tuple[float, float]] | None = None,
    ) -> tuple[tuple[float, float, float], tuple[float, float]]:
        """The estimate ``((x, y, phi), (v, w))`` at sample time ``t`` (s) from that sample's
        measurements (None: the sensor gave nothing new): encoder angles ``(theta_r,
        theta_l)`` (rad), the gyro's yaw rate (rad/s), a pose fix ``(x, y, phi)`` taken
        ``pose_fix_age`` s before ``t``, a full-state ``((x, y, phi), (v, w))``. A non-finite
        number or a negative age raises ``ConfigError`` naming the argument."""
    @property
    def pose_covariance(self) -> tuple[tuple[float, float, float], ...] | None:
        """The 3x3 covariance of the last step's pose estimate (row by row), or None (before
        a step, or for ``perfect`` and ``odometry``)."""
    def reset(self) -> None:
        """Forgets every state: the estimator as it was built."""

class Setup:
    """What a law written in Python is built for, as ``build(self, setup)`` sees it."""

    @property
    def control_period(self) -> float:
        """The control period h (s)."""
    @property
    def input(self) -> str:
        """``"torque"`` (wheel torques, N m) or ``"velocity"``."""
    @property
    def e0(self) -> npt.NDArray[np.float64] | None:
        """``E0`` of the nominal model ``nu' = E0 tau`` (2x2), or None."""
    @property
    def e0_inv(self) -> npt.NDArray[np.float64] | None:
        """``E0^-1`` (2x2), or None."""

def run(
    scenario: Scenario, kinematic: Any = None, dynamic: Any = None
) -> tuple[list[str], list[npt.NDArray[np.float64]], str]:
    """The trace columns (names, arrays) and the text of ``metrics.json``. Ctrl-C:
    ``KeyboardInterrupt`` (``.partial`` None) at the control step under way."""

def montecarlo(
    scenario: Scenario,
    runs: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
) -> tuple[str, str]:
    """The text of ``runs.csv`` and ``summary.json``. Ctrl-C: ``KeyboardInterrupt`` after the
    chunk of runs under way, ``.partial`` those of the runs done (or None)."""

def tune(
    scenario: Scenario,
    budget: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
) -> tuple[Scenario, str, str]:
    """The tuned scenario, the text of ``report.json`` and of ``history.csv``. Ctrl-C:
    ``KeyboardInterrupt`` after the generation under way, ``.partial`` that tuple of the
    evaluations done."""

def plugins() -> list[dict[str, Any]]:
    """Every registered plug-in as a dict."""

def builtins() -> dict[str, str]:
    """Built-in scenario names and descriptions."""

def identify(
    scenario: Scenario,
    path: str | None = None,
    arrays: list[tuple[str, npt.NDArray[np.float64]]] | None = None,
    columns: str = "",
    model: str | None = None,
    fix: list[str] = ...,
    confidence: float = 0.95,
) -> tuple[
    Scenario,
    str,
    str,
    npt.NDArray[np.float64],
    list[tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64]]],
]:
    """Identifies ``scenario``'s plant from the log file at ``path`` or the named columns
    ``arrays``: the identified scenario, the text of ``report.json``, the scenario's TOML, the
    fit's times and each output's ``(name, measured, simulated)``. A refusal is a
    ``ConfigError`` whose ``.field`` names the argument; an unreadable file an ``OSError``."""

def montecarlo_runs(scenario: Scenario, runs: int | None = None, seed: int | None = None) -> int:
    """The number of runs of the study (validated as ``montecarlo`` validates it)."""

def montecarlo_part(
    scenario: Scenario,
    runs: int | None,
    seed: int | None,
    start: int,
    stop: int,
    threads: int | None = None,
) -> str:
    """Runs ``start..stop`` of the study; the part, encoded losslessly."""

def montecarlo_merge(parts: list[str]) -> tuple[str, str]:
    """The whole study of its encoded parts: the text of ``runs.csv`` and ``summary.json``."""

def tune_scores(
    scenario: Scenario,
    budget: int | None,
    seed: int | None,
    candidates: list[list[float]],
    threads: int | None = None,
) -> list[str]:
    """Each candidate's scores on the training draws, encoded."""

class TuneSearch:
    """A tuning search driven from Python (ask, score anywhere, tell)."""

    def __init__(self, scenario: Scenario, budget: int | None = None, seed: int | None = None) -> None: ...
    def ask(self) -> list[list[float]] | None:
        """The candidates to score next, or None when the search is over."""
    def told(self) -> int:
        """How many evaluations were told so far."""
    def stop(self) -> None:
        """Stops the search before its budget: ``result`` says it stopped early."""
    def tell(self, scores: list[str]) -> None:
        """The encoded scores of the last ``ask``'s candidates, in their order."""
    def result(self, threads: int | None = None) -> tuple[Scenario, str, str]:
        """The tuned scenario, the text of ``report.json`` and of ``history.csv``."""
