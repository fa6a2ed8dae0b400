"""Monte Carlo studies and tuning on a Dask cluster, with the same results as on one machine.

A study's run ``i`` depends only on ``(seed, i)``: `montecarlo` cuts the run indices into
chunks, each Dask task runs one chunk with the Rust simulator and returns it encoded
losslessly, and the client merges the parts in Rust into the study ``wmr.montecarlo`` gives
(same ``runs`` arrays, same ``summary``). `tune` runs the CMA-ES search on the client and
scores each generation's candidates across the cluster, one task per candidate; the search
depends only on the seed and the scores, so it equals ``wmr.tune``.

On a laptop::

    import wmr
    import wmr.distributed
    from distributed import Client, LocalCluster
    s = wmr.Scenario.builtin("paper-asmdc")
    client = Client(LocalCluster(n_workers=4, threads_per_worker=1))
    mc = wmr.distributed.montecarlo(s, runs=100_000, seed=1, client=client, chunk=500)

On a Slurm cluster with dask-jobqueue (``pip install dask-jobqueue``; every worker needs the
``wmr`` package, e.g. the same virtual environment on a shared file system)::

    import wmr
    import wmr.distributed
    from dask_jobqueue import SLURMCluster
    from distributed import Client
    s = wmr.Scenario.builtin("paper-asmdc")
    cluster = SLURMCluster(queue="compute", cores=32, processes=32, memory="64GB",
                           walltime="01:00:00", job_script_prologue=["source ~/venv/bin/activate"])
    cluster.scale(jobs=8)                  # 8 Slurm jobs of 32 single-threaded workers
    client = Client(cluster)
    mc = wmr.distributed.montecarlo(s, runs=1_000_000, seed=1, client=client, chunk=2000)
    tuned = wmr.distributed.tune(wmr.Scenario.builtin("tune-smdc"), client=client)

Any other Dask deployment (``dask scheduler`` / ``dask worker`` by hand, Kubernetes, ...)
works the same: only a ``distributed.Client`` is needed.

Ctrl-C in `tune` raises ``KeyboardInterrupt`` with the best-so-far ``Tuning`` as ``.partial``
(the generations told so far), as ``wmr.tune`` does; in `montecarlo` it is Dask's
``KeyboardInterrupt`` (the parts run so far are not kept).
"""

from __future__ import annotations

from typing import Any

from wmr import MonteCarlo, Tuning, _count, _montecarlo, _native, _scenario, _tuning
from wmr._native import Scenario

__all__ = ["montecarlo", "tune"]


def _part(
    scenario: Scenario,
    runs: int | None,
    seed: int | None,
    start: int,
    stop: int,
    threads: int | None,
) -> str:
    """One Dask task: runs ``start..stop`` of the study, encoded."""
    return _native.montecarlo_part(scenario, runs, seed, start, stop, threads)


def _scores(
    scenario: Scenario,
    budget: int | None,
    seed: int | None,
    candidate: list[float],
    threads: int | None,
) -> str:
    """One Dask task: a candidate's scores on the training draws, encoded."""
    return _native.tune_scores(scenario, budget, seed, [candidate], threads)[0]


def montecarlo(
    scenario: Scenario | str,
    *,
    runs: int | None = None,
    seed: int | None = None,
    client: Any,
    chunk: int = 1000,
    threads: int | None = 1,
) -> MonteCarlo:
    """``wmr.montecarlo`` on a Dask cluster: the same runs and summary for the same seed.

    Args:
        runs, seed: as ``wmr.montecarlo`` (default: the scenario's ``[montecarlo]`` table).
        client: a ``distributed.Client``.
        chunk: runs per Dask task.
        threads: threads per task (default 1: one task per Dask worker thread); None for one
            per core of the worker's machine.
    """
    scenario, chunk = _scenario(scenario), _count(chunk, "chunk", 1)
    total = _native.montecarlo_runs(scenario, _count(runs, "runs", 1), _count(seed, "seed", 0))
    threads = _count(threads, "threads", 1)
    futures = [
        client.submit(_part, scenario, runs, seed, a, min(a + chunk, total), threads, pure=False)
        for a in range(0, total, chunk)
    ]
    return _montecarlo(*_native.montecarlo_merge(client.gather(futures)))


def tune(
    scenario: Scenario | str,
    *,
    budget: int | None = None,
    seed: int | None = None,
    client: Any,
    threads: int | None = 1,
) -> Tuning:
    """``wmr.tune`` with each CMA-ES generation scored across a Dask cluster, one task per
    candidate; the same result as ``wmr.tune`` for the same seed.

    Args:
        budget, seed: as ``wmr.tune`` (default: the scenario's ``[tune]`` table).
        client: a ``distributed.Client``.
        threads: threads per task (default 1); the held-out validation draws of the report
            run on the client, on one thread per core.
    """
    scenario = _scenario(scenario)
    budget, seed = _count(budget, "budget", 1), _count(seed, "seed", 0)
    threads = _count(threads, "threads", 1)
    search = _native.TuneSearch(scenario, budget, seed)
    try:
        while (candidates := search.ask()) is not None:
            futures = [
                client.submit(_scores, scenario, budget, seed, c, threads, pure=False)
                for c in candidates
            ]
            search.tell(client.gather(futures))
    except KeyboardInterrupt:
        search.stop()
        told = search.told()
        stopped = KeyboardInterrupt(
            f"wmr.distributed.tune: stopped by Ctrl-C after {told} evaluations; `.partial` is "
            "the best so far (a wmr.Tuning)"
            if told
            else "wmr.distributed.tune: stopped by Ctrl-C before any evaluation"
        )
        stopped.partial = _tuning(*search.result(None)) if told else None
        raise stopped from None
    return _tuning(*search.result(None))
