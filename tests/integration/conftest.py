"""Fixtures shared by the integration tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from .workflow_run import QUICK, copy_repository, snakemake


@pytest.fixture(scope="session")
def quick_workflow(tmp_path_factory) -> Path:
    """A copy of the repository after one complete quick-DAG run (`snakemake --cores 2
    --configfile config/quick.yaml`), made once per session: the workflow tests inspect it
    and the SLURM test compares its own run with it."""
    workdir = copy_repository(tmp_path_factory.mktemp("workflow") / "repo")
    snakemake(workdir, "--cores", "2", *QUICK)
    return workdir
