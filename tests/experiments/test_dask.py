"""A sweep on a local Dask cluster (loopback only) gives the local process pool's results."""

from __future__ import annotations

import distributed
import pytest

from frontview.experiments.sweep import SerialExecutor, SweepSpec, run_sweep
from frontview.scenario import parse_yaml
from frontview.scenario.io import builtin_text

SPEC = SweepSpec(
    scenario=parse_yaml(builtin_text("paper-fig4"), file="paper-fig4.yaml"),
    grid=[{"sim.duration": [3.0], "policy": ["paper", "acmommt"]},
          {"sim.duration": [3.0], "policy": ["paper"], "policy.assignment": ["energy"]}],
    seeds=[0, 1],
)


@pytest.fixture(scope="module")
def pool_rows():
    # the local process pool first: no Dask threads exist yet in this process
    return run_sweep(SPEC, max_workers=2).rows


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  host="127.0.0.1", protocol="tcp",
                                  dashboard_address=None) as local:
        yield local


def test_dask_cluster_matches_the_local_pool(pool_rows, cluster):
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    with distributed.Client(cluster.scheduler_address) as client:
        dask_rows = run_sweep(SPEC, executor=client.get_executor(pure=False)).rows
    assert len(dask_rows) == 6
    assert dask_rows == pool_rows
    assert run_sweep(SPEC, executor=SerialExecutor()).rows == pool_rows
