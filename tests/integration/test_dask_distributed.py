"""The sweep summary on a ``dask.distributed`` cluster equals the threaded scheduler's.

On a cluster the aggregation runs as ``summarise_runs(paths, parallel=True)`` inside a
``dask.distributed.Client``: ``parallel=True`` turns each file's read and reduction into
a dask task, and an active client is dask's default scheduler, so the tasks
run on the client's workers (docs/workflow.md, "Running on a cluster"). ``LocalCluster`` stands in for
``dask_jobqueue.SLURMCluster``: both are ``distributed`` clusters of separate worker
processes, so the reduction has to survive pickling to another process either way.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from analysis.dynamics.models import synthetic_run
from analysis.response.summary import summarise_runs
from solver.io import provenance, write_dataset

distributed = pytest.importorskip(
    "distributed", reason="dask.distributed is not installed (pip install 'dask[distributed]')")

FREQUENCY = 2.2  # Hz, an LCO frequency of the wing's size
OMEGA = 2 * np.pi * FREQUENCY


def _run(U: float, sign: int, *, period_two: bool) -> xr.Dataset:
    """A synthetic LCO run on the branch of sign ``sign`` (alpha(0) has that sign), 8 s at 250 Hz."""
    t = np.arange(0.0, 8.0, 4e-3)
    amplitude = 0.02 * (U - 20.0) / 4.0
    alpha = sign * 0.05 + amplitude * np.cos(OMEGA * t)
    alpha_dot = -amplitude * OMEGA * np.sin(OMEGA * t)
    if period_two:
        alpha = alpha + 0.1 * amplitude * np.cos(OMEGA / 2 * t)
        alpha_dot = alpha_dot - 0.1 * amplitude * OMEGA / 2 * np.sin(OMEGA / 2 * t)
    attrs = provenance({"U": U}, command=f"python -m solver simulate --set U={U}")
    return synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot,
                         U=U, attrs=attrs)


@pytest.fixture(scope="module")
def run_files(tmp_path_factory):
    """Six run files over U x branch, one speed period-2, written as the solver writes them."""
    folder = tmp_path_factory.mktemp("runs")
    return [write_dataset(_run(U, sign, period_two=U == 25.0), folder / f"U{U:g}_{sign:+d}.nc")
            for U in (22.0, 24.0, 25.0) for sign in (1, -1)]


def _without_creation_time(summary: xr.Dataset) -> xr.Dataset:
    # The summary's own `history` attribute is its creation time, which may differ by a second
    # between two runs; every other attribute, coordinate and variable must be identical.
    summary.attrs.pop("history")
    return summary


def test_local_cluster_summary_is_identical_to_the_threaded_scheduler(run_files):
    import dask
    from distributed import Client, LocalCluster, get_task_stream

    with dask.config.set(scheduler="threads"):
        threaded = _without_creation_time(summarise_runs(run_files, parallel=True))

    # Two single-threaded worker processes, as two SLURM jobs of one core would be.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client, get_task_stream(client) as tasks:
        on_cluster = _without_creation_time(summarise_runs(run_files, parallel=True))
        worker_addresses = set(client.scheduler_info()["workers"])
    workers_used = {task["worker"] for task in tasks.data}

    # The reduction really ran on the cluster's workers, not in this process: at least one
    # task per file reached a worker.
    assert len(tasks.data) >= len(run_files)
    assert workers_used and workers_used <= worker_addresses

    # Exactly identical, not close: the same files, the same float operations in each task.
    xr.testing.assert_identical(threaded, on_cluster)
    # and the result is the sweep, not something empty that would also compare equal
    assert on_cluster["regime"].dims == ("U", "branch")
    assert list(on_cluster.sel(U=25)["regime"].values) == ["period-2", "period-2"]
