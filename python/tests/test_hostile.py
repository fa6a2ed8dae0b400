"""What a hostile or unlucky user does to the Python package (the classes of issue 19):
seeds outside u64 (class 4), Ctrl-C at any time of a run, a Monte Carlo study or a tuning
(class 8: a `KeyboardInterrupt` soon, never a panic, the best-so-far result attached), a law
editing the scenario it runs in, and the examples of the docs run as written (class 11).

The Ctrl-C cases run a child `python -c SCRIPT`, send it SIGINT after a delay and check how
it ends: killed by SIGINT (what Python does on an uncaught `KeyboardInterrupt`), the
traceback's last line a `KeyboardInterrupt` (with wmr's message), no panic, within a
bound of time; the child prints what the exception carries, and the parent recomputes it.
"""

from __future__ import annotations

import json
import pathlib
import re
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import wmr
import wmr.distributed

PYTHON = pathlib.Path(__file__).resolve().parents[1]
GUIDE = PYTHON.parent / "docs" / "python.md"


# ---- class 4: seeds are u64, anything else is a ValueError naming the argument ----------

def short_study() -> wmr.Scenario:
    s = wmr.Scenario.builtin("paper-smdc-atan")
    s["sim.t_end"] = 2.0
    s["windows"] = []
    s["montecarlo"] = {"runs": 2, "transient": 1.0}
    return s


SEED_CALLS = {
    "montecarlo": lambda seed: wmr.montecarlo(short_study(), seed=seed),
    "tune": lambda seed: wmr.tune("tune-smdc", budget=1, seed=seed),
    "distributed.montecarlo": lambda seed: wmr.distributed.montecarlo(
        short_study(), seed=seed, client=None
    ),
    "distributed.tune": lambda seed: wmr.distributed.tune("tune-smdc", seed=seed, client=None),
}


@pytest.mark.parametrize("call", SEED_CALLS)
@pytest.mark.parametrize(
    "seed", [-1, -(2**63), 2**64, 2**64 + 5, 2**100, 1.0, 2.5, "7", True, np.float64(3.0)]
)
def test_a_seed_outside_0_to_2_64_is_a_value_error_naming_the_argument(call, seed):
    with pytest.raises(ValueError) as e:
        SEED_CALLS[call](seed)
    assert isinstance(e.value, wmr.ConfigError)
    assert e.value.field == "seed"
    assert f"seed={seed!r}" in str(e.value) and "2**64 - 1" in str(e.value), str(e.value)


@pytest.mark.parametrize("seed", [0, 2**63, 2**64 - 1, np.uint64(2**64 - 1)])
def test_montecarlo_takes_every_u64_seed_and_reports_it(seed):
    mc = wmr.montecarlo(short_study(), seed=seed)
    assert mc.summary["seed"] == int(seed)
    assert mc.runs["run"].tolist() == [0, 1]


def test_tune_takes_a_seed_above_i64_max():
    # 2**63 does not fit in a TOML integer (i64): the tuned scenario still has to carry it.
    t = wmr.tune("tune-smdc", budget=2, seed=2**63)
    assert t.report["training"]["seed"] == 2**63
    assert len(t.history["evaluation"]) == 2


# ---- class 8: Ctrl-C ---------------------------------------------------------------------

def child(script: str, delay: float, bound: float) -> tuple[subprocess.CompletedProcess, float]:
    """Runs `python -c script`, sends SIGINT `delay` s after it prints `ready`, and returns
    how it ended and how long it took after the signal (at most `bound` s, else the test
    fails and the child is killed)."""
    p = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    first = p.stdout.readline()
    assert first == "ready\n", first + p.stderr.read()
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        out, err = p.communicate(timeout=bound)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        raise AssertionError(f"still running {bound} s after SIGINT: {out} {err}")
    return subprocess.CompletedProcess(p.args, p.returncode, first + out, err), (
        time.monotonic() - sent
    )


def assert_keyboard_interrupt(
    done: subprocess.CompletedProcess, exception: str, notes: int = 0
) -> str:
    """The child died of an uncaught KeyboardInterrupt, not of a panic; the traceback's
    exception line (followed by `notes` lines of notes) starts with `exception` and is
    returned."""
    assert "Panic" not in done.stderr and "panicked" not in done.stderr, done.stderr
    assert done.returncode == -signal.SIGINT, (done.returncode, done.stderr)
    line = done.stderr.strip().splitlines()[-1 - notes]
    assert line.startswith(exception), done.stderr
    return line


TUNE = """
    import json, sys, wmr
    s = wmr.Scenario.builtin("tune-smdc")
    print("ready", flush=True)
    try:
        wmr.tune(s, budget=100000, seed=4, threads=2)
    except KeyboardInterrupt as e:
        t = e.partial
        print(json.dumps({"report": t.report, "evaluations": t.history["evaluation"].tolist(),
                          "objective": t.history["objective"].tolist(),
                          "tuned": t.scenario.to_toml()}), flush=True)
        raise
"""


def test_ctrl_c_stops_tune_after_the_generation_with_the_best_so_far_attached():
    done, took = child(TUNE, 1.5, bound=30.0)
    assert_keyboard_interrupt(done, "KeyboardInterrupt: wmr.tune: stopped by Ctrl-C after")
    got = json.loads(done.stdout.splitlines()[1])
    k = got["report"]["evaluations"]
    # The scenario's own values, then whole generations of 6 (4 + floor(3 ln 2) for the two
    # parameters); the first is always scored, so k >= 1 however late the child is.
    assert 1 <= k < 100000 and (k - 1) % 6 == 0, k
    assert got["evaluations"] == list(range(k))
    assert got["report"]["stopped_early"] is True
    # Whole generations were told: the tuning of budget k is the same search, scored on
    # the same draws (the budget cuts nothing).
    whole = wmr.tune("tune-smdc", budget=k, seed=4, threads=2)
    assert whole.history["evaluation"].tolist() == got["evaluations"]
    assert np.array_equal(whole.history["objective"], got["objective"], equal_nan=True)
    assert whole.report["tuned"] == got["report"]["tuned"]
    assert whole.scenario.to_toml() == got["tuned"].replace("budget = 100000", f"budget = {k}")
    print(f"tune: {k} evaluations, exited {took:.2f} s after SIGINT")


MONTECARLO = """
    import json, wmr
    s = wmr.Scenario.builtin("paper-smdc-atan")
    print("ready", flush=True)
    try:
        wmr.montecarlo(s, runs=1000000, seed=9, threads=2)
    except KeyboardInterrupt as e:
        mc = e.partial
        print(json.dumps({"summary": mc.summary, "run": mc.runs["run"].tolist(),
                          "post": mc.runs["post_max_position"].tolist()}), flush=True)
        raise
"""


def test_ctrl_c_stops_montecarlo_after_the_chunk_with_the_runs_done_attached():
    done, took = child(MONTECARLO, 1.0, bound=10.0)
    assert_keyboard_interrupt(done, "KeyboardInterrupt: wmr.montecarlo: stopped by Ctrl-C after")
    got = json.loads(done.stdout.splitlines()[1])
    k = got["summary"]["runs"]
    # Whole chunks of 32 runs per thread, from run 0, in order.
    assert 0 < k < 1000000 and k % 64 == 0 and got["run"] == list(range(k))
    # Run i depends only on (seed, i): the runs done are the study of k runs.
    whole = wmr.montecarlo("paper-smdc-atan", runs=k, seed=9, threads=1)
    assert whole.summary == got["summary"]
    assert whole.runs["post_max_position"].tolist() == got["post"]
    assert took < 5.0, took
    print(f"montecarlo: {k} runs, exited {took:.2f} s after SIGINT")


RUN = """
    import wmr
    s = wmr.Scenario.builtin("paper-asmdc")
    s["sim.t_end"] = 300.0
    print("ready", flush=True)
    while True:
        wmr.run(s)
"""

FIRST_IMPORT = """
    print("ready", flush=True)
    import wmr
    print("imported", flush=True)
    while True:
        wmr.run("paper-asmdc")
"""


@pytest.mark.parametrize("delay", [0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0])
@pytest.mark.parametrize("script", ["run", "import then run"])
def test_ctrl_c_at_any_time_of_the_first_runs_is_a_keyboard_interrupt_never_a_panic(
    script, delay
):
    done, took = child(RUN if script == "run" else FIRST_IMPORT, delay, bound=5.0)
    if script == "import then run" and "imported" not in done.stdout:
        # The signal came during `import wmr`, inside numpy's own import: numpy turns the
        # KeyboardInterrupt raised there into its ImportError (as `import numpy` alone does).
        # Not wmr's to change; what holds is no panic, no hang, and the import failing.
        assert "Panic" not in done.stderr and "panicked" not in done.stderr, done.stderr
        assert done.returncode == -signal.SIGINT or (
            done.returncode == 1 and "ImportError" in done.stderr
        ), (done.returncode, done.stderr)
        return
    last = assert_keyboard_interrupt(done, "KeyboardInterrupt")
    # Bare: Python's own, raised in Python code (the import, between runs); else wmr's.
    assert last in ("KeyboardInterrupt", "KeyboardInterrupt: wmr.run: stopped by Ctrl-C (a run has no partial result)"), last


PYTHON_LAW = """
    import wmr
    class ComputedTorque:
        def build(self, setup):
            self.m = setup.e0_inv.tolist()
        def control(self, t, nu, nu_c, nu_c_dot):
            a = [nu_c_dot[i] + 20.0 * (nu_c[i] - nu[i]) for i in range(2)]
            m = self.m
            return m[0][0] * a[0] + m[0][1] * a[1], m[1][0] * a[0] + m[1][1] * a[1]
    s = wmr.Scenario.builtin("paper-asmdc")
    s["sim.t_end"] = 300.0
    print("ready", flush=True)
    wmr.run(s, dynamic=ComputedTorque())
"""


def test_ctrl_c_during_a_python_law_is_its_keyboard_interrupt_with_the_step_noted():
    done, _ = child(PYTHON_LAW, 0.3, bound=5.0)
    assert assert_keyboard_interrupt(done, "KeyboardInterrupt", notes=1) == "KeyboardInterrupt"
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("raised by the dynamic law's control() at t = "), done.stderr


class InterruptedClient:
    """A stand-in for a `distributed.Client` that runs tasks in place and raises
    KeyboardInterrupt (Ctrl-C) in its `gather` number `at` (from 1)."""

    def __init__(self, at: int):
        self.at, self.gathers = at, 0

    def submit(self, fn, *args, pure=True):
        return lambda: fn(*args)

    def gather(self, futures):
        self.gathers += 1
        if self.gathers == self.at:
            raise KeyboardInterrupt
        return [f() for f in futures]


def test_ctrl_c_in_distributed_tune_keeps_the_generations_told():
    with pytest.raises(KeyboardInterrupt) as e:
        wmr.distributed.tune("tune-smdc", budget=100, seed=6, client=InterruptedClient(at=3))
    t = e.value.partial
    # Told: the scenario's own values (1) and one generation of 6; the third was lost.
    assert t.history["evaluation"].tolist() == list(range(7))
    assert t.report["stopped_early"] is True and t.report["evaluations"] == 7
    assert "after 7 evaluations" in str(e.value)
    whole = wmr.tune("tune-smdc", budget=7, seed=6)
    assert whole.report["tuned"] == t.report["tuned"]
    assert np.array_equal(whole.history["objective"], t.history["objective"], equal_nan=True)


def test_ctrl_c_in_distributed_tune_before_any_evaluation_has_no_partial():
    with pytest.raises(KeyboardInterrupt) as e:
        wmr.distributed.tune("tune-smdc", budget=100, seed=6, client=InterruptedClient(at=1))
    assert e.value.partial is None
    assert "before any evaluation" in str(e.value)


# ---- class 11: a law editing its own scenario, the docs' examples ------------------------

class Editor:
    """A dynamic law that edits the scenario it runs in at its first step."""

    def __init__(self, scenario):
        self.scenario = scenario

    def control(self, t, nu, nu_c, nu_c_dot):
        self.scenario["dynamic.rho"] = [1.0, 1.0]
        return (0.0, 0.0)


def test_a_law_editing_the_running_scenario_gets_a_clear_error():
    s = wmr.Scenario.builtin("paper-asmdc")
    before = s.to_toml()
    with pytest.raises(RuntimeError) as e:
        wmr.run(s, dynamic=Editor(s))
    message = str(e.value)
    assert "Already borrowed" not in message
    assert 's["dynamic.rho"] = ...: the scenario is running' in message, message
    assert "s.copy()" in message
    assert "raised by the dynamic law's control() at t = 0 s" in e.value.__notes__
    assert s.to_toml() == before
    # Once the run is over, and on a copy during a run, the edit is allowed.
    s["dynamic.rho"] = [1.0, 1.0]
    assert s["dynamic.rho"] == [1.0, 1.0]
    other = wmr.Scenario.builtin("paper-asmdc")
    run = wmr.run(other, dynamic=Editor(other.copy()))
    assert run.status in ("complete", "diverged", "degraded")


def indented_blocks(doc: str) -> list[str]:
    """The literal blocks of a docstring: its runs of lines indented by four spaces (blank
    lines inside included), dedented."""
    blocks, current = [], []
    for line in doc.splitlines() + ["end"]:
        if line.startswith("    ") or (current and not line.strip()):
            current.append(line)
        elif current:
            blocks.append(textwrap.dedent("\n".join(current)).strip() + "\n")
            current = []
    return blocks


def test_the_package_docstring_example_runs():
    (example,) = indented_blocks(wmr.__doc__)
    assert 's["dynamic.rho"] = [60.0, 60.0]' in example
    scope: dict = {}
    exec(example, scope)
    assert scope["run"].status == "complete"
    assert scope["mc"].summary["runs"] == 200
    assert len(scope["df"]) == len(scope["run"].trace["t"])


def test_the_stubs_item_examples_run():
    stubs = (PYTHON / "wmr" / "_native.pyi").read_text()
    examples = re.findall(r"``(s\[[^`]*\] = [^`]*)``", stubs)
    assert examples, "no example in the stubs"
    for code in examples:
        s = wmr.Scenario.builtin("paper-asmdc")
        exec(code, {"s": s})
        s.validate()


# The Dask examples, run as written in a fresh interpreter: `dask_jobqueue` is a stand-in (an
# in-process cluster), `LocalCluster` is one in-process worker, and the study sizes are cut
# (a million runs to 6, the budget to 3) by wrappers that record what the example asked.
DASK_PRELUDE = """
import importlib.abc, importlib.util, json, sys, types
import distributed

class Cluster(distributed.LocalCluster):
    def __init__(self, *args, **kwargs):
        super().__init__(n_workers=1, processes=False, threads_per_worker=1,
                         dashboard_address=None)
    def scale(self, *args, **kwargs):
        pass

distributed.LocalCluster = Cluster
sys.modules["dask_jobqueue"] = types.SimpleNamespace(SLURMCluster=Cluster)

def cut(module):
    real_mc, real_tune = module.montecarlo, module.tune
    def montecarlo(scenario, *, runs, seed, client, chunk):
        mc = real_mc(scenario, runs=min(runs, 6), seed=seed, client=client, chunk=min(chunk, 4))
        print("montecarlo", json.dumps([runs, seed, chunk, mc.summary["runs"]]), flush=True)
        return mc
    def tune(scenario, *, client):
        t = real_tune(scenario, budget=3, client=client)
        print("tune", len(t.history["evaluation"]), flush=True)
        return t
    module.montecarlo, module.tune = montecarlo, tune

class Cut(importlib.abc.MetaPathFinder):
    # Wraps wmr.distributed when (and only when) the example imports it.
    def find_spec(self, name, path, target=None):
        if name != "wmr.distributed":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        real = spec.loader
        class Loader(importlib.abc.Loader):
            def create_module(self, spec):
                return real.create_module(spec)
            def exec_module(self, module):
                real.exec_module(module)
                cut(module)
        spec.loader = Loader()
        return spec

sys.meta_path.insert(0, Cut())
"""


def run_dask_example(code: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", DASK_PRELUDE + "\n" + code],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, code + "\n" + done.stderr
    return done.stdout


def test_the_readme_dask_example_runs_as_written():
    text = GUIDE.read_text()
    section = text[text.index("**On a Dask cluster**") :]
    example = section[section.index("```python\n") + 10 : section.index("```\n", 10)]
    assert "SLURMCluster" in example
    out = run_dask_example(example)
    assert "montecarlo [1000000, 1, 2000, 6]" in out, out


@pytest.mark.parametrize("which", [0, 1])
def test_the_distributed_docstring_examples_run_as_written(which):
    example = indented_blocks(wmr.distributed.__doc__)[which]
    out = run_dask_example(example)
    assert re.search(r"montecarlo \[\d+, 1, \d+, 6\]", out), out
    if "tune(" in example:
        assert "tune 3" in out, out
