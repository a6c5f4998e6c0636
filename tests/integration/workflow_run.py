"""Running the project's Snakemake workflow from tests: a copy of the repository, a bounded
call, and the environment those calls need. Shared by test_workflow.py and test_slurm.py."""

from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
QUICK = ["--configfile", "config/quick.yaml"]
#: Hard bound on one Snakemake call; the quick DAG takes 1.5-4 min on the shared 2-core machine.
TIMEOUT = 900


def copy_repository(target: Path) -> Path:
    """The project's files without results, Snakemake state, git data or caches."""
    ignore = shutil.ignore_patterns("results", ".snakemake", ".git", "*.egg-info", ".pytest_cache",
                                    ".hypothesis", ".venv*", "cache", "out")
    shutil.copytree(REPO, target, symlinks=True, ignore=ignore)
    return target


def _environment() -> dict:
    """The environment of the Snakemake calls, with a `scontrol` that fails at once first on
    PATH. The SLURM executor plugin runs `scontrol show config` whenever Snakemake starts
    (with a 10 s timeout); on a machine with SLURM installed but no controller running (e.g.
    after the SLURM tests) that adds about 9 s to every call. These tests use the local
    executor only, which never calls SLURM."""
    shim = Path(os.environ.get("TMPDIR", "/tmp")) / f"wingflutter-no-slurm-{os.getpid()}"
    shim.mkdir(exist_ok=True)
    atexit.register(shutil.rmtree, shim, ignore_errors=True)
    stub = shim / "scontrol"
    if not stub.exists():
        stub.write_text("#!/bin/sh\nexit 1\n", encoding="utf-8")
        stub.chmod(0o755)
    return {**os.environ, "PATH": f"{shim}{os.pathsep}{os.environ.get('PATH', '')}"}


ENVIRONMENT = _environment()


def snakemake(workdir: Path, *args: str, timeout: float = TIMEOUT, check: bool = True) -> subprocess.CompletedProcess:
    """Run Snakemake in ``workdir`` (its default workflow profile applies)."""
    result = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir, capture_output=True,
                            text=True, timeout=timeout, env=ENVIRONMENT)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed ({result.returncode}):\n"
                             f"{result.stdout[-4000:]}\n{result.stderr[-6000:]}")
    return result
