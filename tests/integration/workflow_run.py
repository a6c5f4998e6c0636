"""Running the project's Snakemake workflow from tests: a copy of the repository, a bounded
call, the environment those calls need, a call in the background that can be killed with its
jobs, what a killed call left marked incomplete, and the comparison of two runs' datasets.
Shared by test_workflow.py and test_slurm.py."""

from __future__ import annotations

import atexit
import os
import shutil
import signal
import subprocess
import sys
import time
from base64 import urlsafe_b64decode
from pathlib import Path

import xarray as xr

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


def start_snakemake(workdir: Path, *args: str, log: Path) -> subprocess.Popen:
    """Snakemake in the background, its output to ``log``, in a process group of its own: the
    local executor starts its jobs in Snakemake's group, so `kill_snakemake` reaches them too."""
    with open(log, "w", encoding="utf-8") as handle:
        return subprocess.Popen([sys.executable, "-m", "snakemake", *args], cwd=workdir, stdout=handle,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True,
                                env=ENVIRONMENT)


def _group_members(pgid: int) -> list[int]:
    """Live (not zombie) processes of process group ``pgid``, from /proc (Linux)."""
    members = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()  # after "pid (comm)": state ppid pgrp
        except (OSError, IndexError):
            continue  # the process ended while being read
        if fields[0] != "Z" and int(fields[2]) == pgid:
            members.append(int(stat.parent.name))
    return members


def kill_snakemake(process: subprocess.Popen) -> None:
    """`kill -9` of Snakemake and every job it started (its process group), as a crash or an
    out-of-time cluster allocation would; returns once none of them is left running."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass  # it had ended already
    process.wait(timeout=30)
    if not Path("/proc/self/stat").exists():
        return
    deadline = time.monotonic() + 30
    while (left := _group_members(process.pid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not left, f"processes {left} of the killed Snakemake are still running"


def incomplete_outputs(workdir: Path) -> set[Path]:
    """The outputs Snakemake marked as being made when it was stopped (.snakemake/incomplete:
    one file per output, named by the urlsafe base64 of its path, split into folders whose names
    start with '@' where the name would be too long); relative to ``workdir``."""
    root = workdir / ".snakemake" / "incomplete"
    outputs = set()
    for marker in root.rglob("*") if root.is_dir() else ():
        if marker.is_file() and marker.name != "migration_underway":
            parts = marker.relative_to(root).parts
            encoded = "".join(part.removeprefix("@") for part in parts)
            outputs.add(Path(urlsafe_b64decode(encoded).decode()))
    return outputs


#: Global attributes and per-run variables that say when, where and by which command a file was
#: made (solver.io.provenance; analysis.response.summary.PROVENANCE_ATTRIBUTES): they may differ.
PROVENANCE_KEYS = ("Conventions", "source", "solver_version", "git_commit", "command", "history", "source_file")


def without_provenance(ds):
    out = ds.drop_vars([name for name in PROVENANCE_KEYS if name in ds.variables and name not in ds.dims])
    out.attrs = {key: value for key, value in ds.attrs.items() if key not in PROVENANCE_KEYS}
    return out


def assert_same_datasets(reference: Path, other: Path, relative_paths) -> None:
    """Each of ``relative_paths`` (netCDF files) is identical under ``reference`` and ``other``,
    provenance aside. Bit-identical, not close: the same commands on the same inputs with
    deterministic numerics; only where, when and in how many Snakemake calls they ran differs."""
    for relative in relative_paths:
        with xr.open_dataset(reference / relative) as here, xr.open_dataset(other / relative) as there:
            xr.testing.assert_identical(without_provenance(here.load()), without_provenance(there.load()))
