"""`wmr.distributed` on a two-process `LocalCluster` (scenarios and parts really pickled
across processes): the same results as on one machine, for the same seed."""

import numpy as np
import pytest

import wmr
import wmr.distributed

distributed = pytest.importorskip("distributed")


def same(a, b):
    """Equal arrays, NaN equal to NaN in float columns."""
    return np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    )
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_montecarlo_on_dask_equals_the_local_study(client):
    s = wmr.Scenario.builtin("paper-smdc-atan")
    local = wmr.montecarlo(s, runs=9, seed=4)
    remote = wmr.distributed.montecarlo(s, runs=9, seed=4, client=client, chunk=2)
    assert remote.summary == local.summary
    assert list(remote.runs) == list(local.runs)
    for name in local.runs:
        assert same(remote.runs[name], local.runs[name]), name
    workers = client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values())) == 2


def test_tune_on_dask_equals_the_local_tuning(client):
    s = wmr.Scenario.builtin("tune-smdc")
    s["tune.runs"] = 3
    s["tune.validation"] = {"runs": 3, "seed": 9}
    local = wmr.tune(s, budget=9, seed=2)
    remote = wmr.distributed.tune(s, budget=9, seed=2, client=client)
    assert remote.report == local.report
    assert remote.scenario == local.scenario
    for name in local.history:
        assert same(remote.history[name], local.history[name]), name
    assert remote.history["generation"].max() >= 1


def test_a_bad_chunk_is_refused_naming_it(client):
    with pytest.raises(wmr.ConfigError) as info:
        wmr.distributed.montecarlo(
            wmr.Scenario.builtin("paper-smdc"), runs=4, seed=1, client=client, chunk=0
        )
    assert info.value.field == "chunk"
