"""The workflow's slurm profile against a real SLURM controller and node daemon on this machine.

``workflow/scripts/local-slurm.sh`` installs Debian's slurm-wlm and munge if they are missing,
writes a one-node slurm.conf, starts munged, slurmctld and slurmd and waits for an idle node.
These tests then submit through ``snakemake-executor-plugin-slurm`` with
``workflow/profiles/slurm``, and bring the cluster down at the end (unless it was already up
before the tests: then it is somebody's session and stays).

Runs only where slurm can be installed and started: as root, on Linux, with apt-get (or slurm
already installed). Everything that could hang -- the install, the daemons, each snakemake
run, each squeue call -- runs under ``timeout -s KILL``, so a hung scheduler fails the test
instead of hanging CI.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from .workflow_run import assert_same_datasets, copy_repository

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "workflow" / "scripts" / "local-slurm.sh"
PROFILE = REPO / "workflow" / "profiles" / "slurm"
SLURM_CONF = Path("/etc/slurm/slurm.conf")
SCRIPT_MARKER = "# Written by workflow/scripts/local-slurm.sh"


def _why_slurm_cannot_run() -> str | None:
    if not sys.platform.startswith("linux"):
        return "a local SLURM cluster needs Linux"
    if os.geteuid() != 0:
        return "installing and starting slurm needs root (local-slurm.sh writes /etc/slurm and starts daemons)"
    if shutil.which("slurmctld") is None and shutil.which("apt-get") is None:
        return "slurm is not installed and apt-get is not available to install it"
    if SLURM_CONF.exists() and SCRIPT_MARKER not in SLURM_CONF.read_text(errors="replace"):
        return f"{SLURM_CONF} belongs to a real cluster; the test does not replace it"
    return None


pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(_why_slurm_cannot_run() is not None, reason=str(_why_slurm_cannot_run())),
]


def _run(args: list[str], limit_s: int, **kwargs) -> subprocess.CompletedProcess:
    """``args`` under ``timeout -s KILL limit_s``: a hung process is killed, never waited for."""
    return subprocess.run(["timeout", "-s", "KILL", str(limit_s), *args], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, **kwargs)


def _ensure_executor_plugin() -> None:
    """The executor plugin, installed with pip if this environment lacks it (a test dependency)."""
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is not None:
        return
    done = _run([sys.executable, "-m", "pip", "install", "--quiet", "snakemake-executor-plugin-slurm"], 240)
    if done.returncode != 0 or importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip(f"snakemake-executor-plugin-slurm could not be installed: {done.stderr[-500:]}")


@pytest.fixture(scope="module")
def slurm_cluster():
    """A running one-node cluster; brought down afterwards if this fixture brought it up."""
    _ensure_executor_plugin()
    installed = _run(["bash", str(SCRIPT), "install"], 600)
    if installed.returncode != 0:
        pytest.skip(f"slurm-wlm/munge could not be installed: {installed.stderr[-500:]}")
    was_up = _run(["bash", str(SCRIPT), "status"], 30).returncode == 0
    if not was_up:
        up = _run(["bash", str(SCRIPT), "up"], 150)
        assert up.returncode == 0, f"local-slurm.sh up failed:\n{up.stdout}\n{up.stderr}"
    status = _run(["bash", str(SCRIPT), "status"], 30)
    assert status.returncode == 0 and re.search(r"^node\s+\S+ idle", status.stdout, re.M), status.stdout
    yield
    if not was_up:
        down = _run(["bash", str(SCRIPT), "down"], 60)
        assert down.returncode == 0, f"local-slurm.sh down failed:\n{down.stderr}"
        after = _run(["bash", str(SCRIPT), "status"], 30)
        # exit 3 and every daemon stopped: nothing left running
        assert after.returncode == 3 and after.stdout.count("stopped") == 3, after.stdout


def _squeue_state(job_id: str) -> str:
    done = _run(["squeue", "-h", "-t", "all", "-j", job_id, "-o", "%T"], 15)
    return done.stdout.strip()


def test_a_batch_job_runs_on_the_local_node(slurm_cluster, tmp_path):
    out = tmp_path / "job.out"
    submitted = _run(["sbatch", "--parsable", "-o", str(out), "--wrap", "echo ran-on-$(hostname -s)"], 30)
    assert submitted.returncode == 0, submitted.stderr
    job_id = submitted.stdout.strip().split(";")[0]
    deadline = time.monotonic() + 60
    state = ""
    while time.monotonic() < deadline:
        state = _squeue_state(job_id)
        if state in {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL"}:
            break
        time.sleep(0.5)
    assert state == "COMPLETED", f"job {job_id} ended as {state!r}"
    assert out.read_text().strip() == f"ran-on-{subprocess.run(['hostname', '-s'], capture_output=True, text=True).stdout.strip()}"


# A tiny workflow through the project's profile: three "simulate" jobs (submitted as one array
# job, as the profile asks for that rule) and a job that writes part of its output and then fails.
TINY_SNAKEFILE = textwrap.dedent("""\
    rule simulate:
        output: "out/point_{n}.txt"
        shell: "echo point={wildcards.n} locking=$HDF5_USE_FILE_LOCKING task=${{SLURM_ARRAY_TASK_ID:-none}} > {output}"

    rule broken:
        output: "out/broken.nc"
        shell: "echo half-written > {output}; exit 1"
    """)


def test_profile_runs_array_jobs_and_reports_a_failed_job(slurm_cluster, tmp_path):
    (tmp_path / "Snakefile").write_text(TINY_SNAKEFILE)
    targets = [f"out/point_{n}.txt" for n in (1, 2, 3)] + ["out/broken.nc"]
    done = _run([sys.executable, "-m", "snakemake", "--workflow-profile", str(PROFILE), *targets], 240, cwd=tmp_path)
    log = done.stdout + done.stderr
    assert done.returncode == 1, f"expected the run to fail on rule broken (rc {done.returncode}):\n{log[-3000:]}"

    # The other jobs finished, in SLURM, with the profile's environment, as one array job.
    lines = [(tmp_path / "out" / f"point_{n}.txt").read_text().split() for n in (1, 2, 3)]
    assert [line[0] for line in lines] == ["point=1", "point=2", "point=3"]
    assert all(line[1] == "locking=FALSE" for line in lines), lines
    assert sorted(line[2] for line in lines) == ["task=1", "task=2", "task=3"], f"not one array job: {lines}"

    # The failed job is reported as failed, by its SLURM state, and its half-written output is gone.
    assert re.search(r"Error in rule broken", log), log[-3000:]
    assert re.search(r"SLURM-job '\d+' failed, SLURM status is: 'FAILED'", log), log[-3000:]
    assert not list((tmp_path / "out").glob("*broken*"))


# ---------------------------------------------------------------------------------------------
# The project's workflow on its quick config, through SLURM and locally: the same datasets.
QUICK_CONFIG = REPO / "config" / "quick.yaml"
SNAKEFILE = REPO / "Snakefile"
#: What goes through SLURM: the quick config's stiffness aggregate and Fig. 19 drawn from it: the
#: numba warm-up, the run batches it needs as one array job, the summary and the figure group --
#: each kind of job of the DAG's fan-out/fan-in, 4 stages. The whole quick DAG (38 jobs, ~8
#: dependent stages) through the 2-CPU local cluster took 8-9 min even on an idle machine
#: (a status poll and a Snakemake start-up per job; docs/performance.md, "SLURM"), three times
#: the CI budget of this test; its datasets were identical to the local run's too.
SLURM_TARGET = "results/figures/fig19_stiffness_amplitudes.png"


@pytest.mark.skipif(not (SNAKEFILE.exists() and QUICK_CONFIG.exists()),
                    reason="the workflow (Snakefile, config/quick.yaml; issue 6) is not in the tree yet")
def test_quick_workflow_on_slurm_equals_a_local_run(slurm_cluster, quick_workflow, tmp_path):
    # The local side is the session's quick-DAG run (`--cores 2`, default profile), which the
    # workflow tests inspect too; here only the SLURM run is paid for.
    local_dir, slurm_dir = quick_workflow, copy_repository(tmp_path / "slurm")
    # A hard limit (timeout -s KILL) of 900 s guards against a hung scheduler, not a budget
    # (measured times: docs/performance.md, "SLURM").
    on_slurm = _run([sys.executable, "-m", "snakemake", SLURM_TARGET, "--workflow-profile", str(PROFILE),
                     "--configfile", "config/quick.yaml"], 900, cwd=slurm_dir)
    slurm_log = on_slurm.stdout + on_slurm.stderr
    assert on_slurm.returncode == 0, f"SLURM run failed (rc {on_slurm.returncode}):\n{slurm_log[-3000:]}"
    assert "SLURM run ID" in slurm_log, slurm_log[:2000]  # it did go through the executor plugin
    assert re.search(r"Submitted array job", slurm_log), "the runs were not submitted as job arrays"

    # every file the SLURM run made, against the same file of the local run
    slurm_files = sorted(p.relative_to(slurm_dir) for p in (slurm_dir / "results").rglob("*.nc"))
    assert all((local_dir / p).is_file() for p in slurm_files), slurm_files
    # not trivially equal: the runs of the sweep (2 speeds x 3 stiffnesses, with batch-mates)
    # and the aggregate are there, and the figure was drawn
    assert sum(1 for p in slurm_files if p.parts[1] == "runs") >= 6
    assert Path("results/analysis/stiffness.nc") in slurm_files
    assert (slurm_dir / SLURM_TARGET).read_bytes()[:4] == b"\x89PNG"
    assert_same_datasets(local_dir, slurm_dir, slurm_files)
