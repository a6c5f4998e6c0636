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

The programs are looked for on ``PATH`` and then in the system folders (``SYSTEM_DIRS``, the
ones local-slurm.sh appends to its own PATH): under a stripped PATH such as ``/usr/bin:/bin``
the sbin programs (runuser, munged, slurmctld, slurmd) are still found (no "runuser:
command not found"). Where one is missing for good, the tests skip and the reason names it.
The first tests below check that discovery cheaply, without slurm.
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

#: One pytest-xdist worker runs test_workflow.py and test_slurm.py (the group "workflow"):
#: they share the session's quick-DAG run (conftest.quick_workflow), which then runs once, and
#: the SLURM daemons are this machine's alone.
pytestmark = pytest.mark.xdist_group("workflow")

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "workflow" / "scripts" / "local-slurm.sh"
PROFILE = REPO / "workflow" / "profiles" / "slurm"
SLURM_CONF = Path("/etc/slurm/slurm.conf")
SCRIPT_MARKER = "# Written by workflow/scripts/local-slurm.sh"
#: Searched after PATH, in this order; local-slurm.sh's default LOCAL_SLURM_SYSTEM_PATH.
SYSTEM_DIRS = ("/usr/local/sbin", "/usr/sbin", "/sbin", "/usr/local/bin", "/usr/bin", "/bin")


def search_path() -> str:
    """``PATH``, then the system folders: where the programs are looked for."""
    return os.pathsep.join([p for p in os.environ.get("PATH", "").split(os.pathsep) if p] + list(SYSTEM_DIRS))


def find_program(name: str) -> str | None:
    """Full path of the executable ``name`` on :func:`search_path`, or None."""
    return shutil.which(name, path=search_path())


def _environment() -> dict:
    """The environment of every command the tests run: PATH extended as :func:`search_path`
    (snakemake's executor plugin calls sbatch, squeue and scontrol through it), and
    local-slurm.sh told to search the same folders."""
    return {**os.environ, "PATH": search_path(), "LOCAL_SLURM_SYSTEM_PATH": os.pathsep.join(SYSTEM_DIRS)}


def slurm_programs_missing() -> list[str]:
    """The programs local-slurm.sh needs (its ``programs`` list) that it cannot find."""
    report = subprocess.run([find_program("bash") or "bash", str(SCRIPT), "programs"], capture_output=True,
                            text=True, stdin=subprocess.DEVNULL, env=_environment(), timeout=30)
    return [name for name, where in (line.split("\t", 1) for line in report.stdout.splitlines()) if where == "missing"]


def _why_slurm_cannot_run() -> str | None:
    if not sys.platform.startswith("linux"):
        return "a local SLURM cluster needs Linux"
    where = f"on PATH nor in {os.pathsep.join(SYSTEM_DIRS)}"
    for name in ("bash", "timeout"):  # to run local-slurm.sh, and to bound every call
        if find_program(name) is None:
            return f"{name} not found {where}"
    missing = slurm_programs_missing()
    if missing and find_program("apt-get") is None:
        return f"{', '.join(missing)} not found {where}, and apt-get is not available to install slurm-wlm/munge"
    if os.geteuid() != 0:
        return "installing and starting slurm needs root (local-slurm.sh writes /etc/slurm and starts daemons)"
    if SLURM_CONF.exists() and SCRIPT_MARKER not in SLURM_CONF.read_text(errors="replace"):
        return f"{SLURM_CONF} belongs to a real cluster; the test does not replace it"
    return None


#: Why the SLURM tests cannot run here (None: they run), computed once at collection.
CANNOT_RUN = _why_slurm_cannot_run()
needs_slurm = pytest.mark.skipif(CANNOT_RUN is not None, reason=str(CANNOT_RUN))


def _run(args: list[str], limit_s: int, **kwargs) -> subprocess.CompletedProcess:
    """``args`` under ``timeout -s KILL limit_s``: a hung process is killed, never waited for."""
    return subprocess.run([find_program("timeout") or "timeout", "-s", "KILL", str(limit_s), *args],
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, env=_environment(), **kwargs)


# ----------------------------------------------------------------------------- discovery (cheap)
def _executable(path: Path, text: str = "#!/bin/sh\nexit 0\n") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(0o755)
    return path


def test_programs_are_found_in_the_system_folders_beyond_a_minimal_path(tmp_path, monkeypatch):
    sbin = tmp_path / "sbin"
    daemon = _executable(sbin / "fake-daemon")
    (sbin / "not-a-program").write_text("data")  # not executable: never "found"
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))  # a PATH without sbin (and empty)
    monkeypatch.setattr(sys.modules[__name__], "SYSTEM_DIRS", (str(sbin),))
    assert find_program("fake-daemon") == str(daemon)
    assert find_program("not-a-program") is None and find_program("no-such-program") is None
    # PATH comes first: the caller's choice of a program wins over the system's
    own = _executable(tmp_path / "bin" / "fake-daemon")
    assert find_program("fake-daemon") == str(own)


def test_local_slurm_script_finds_its_programs_under_a_minimal_path():
    """local-slurm.sh run with PATH=/usr/bin:/bin: no "command not found", and each program is
    reported where a search of PATH and then the system folders finds it (or as missing)."""
    minimal = os.pathsep.join(["/usr/bin", "/bin"])
    bash = shutil.which("bash", path=os.pathsep.join(SYSTEM_DIRS))
    if bash is None:
        pytest.skip(f"no bash in {SYSTEM_DIRS}")
    done = subprocess.run([bash, str(SCRIPT), "programs"], capture_output=True, text=True, timeout=30,
                          stdin=subprocess.DEVNULL, env={"PATH": minimal, "HOME": os.environ.get("HOME", "/")})
    assert "not found" not in done.stderr, done.stderr
    report = dict(line.split("\t", 1) for line in done.stdout.splitlines())
    assert {"runuser", "slurmctld", "slurmd", "munged", "sbatch", "squeue", "timeout"} <= set(report), done.stdout
    searched = os.pathsep.join([minimal, *SYSTEM_DIRS])
    for name, where in report.items():
        assert where == (shutil.which(name, path=searched) or "missing"), (name, where)
    assert done.returncode == (4 if "missing" in report.values() else 0), done.stdout
    # the program whose absence stops a start: in sbin on Debian (util-linux), so not on the minimal PATH
    if shutil.which("runuser", path=minimal) is None and shutil.which("runuser", path=searched):
        assert report["runuser"] != "missing"


def test_a_missing_program_skips_with_a_reason_that_names_it(tmp_path, monkeypatch):
    """Nothing but bash and timeout on the search path, no apt-get: the reason names what is
    missing (no error, no attempt to install)."""
    tools = tmp_path / "tools"
    tools.mkdir()
    for name in ("bash", "timeout"):
        (tools / name).symlink_to(find_program(name))
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    monkeypatch.setattr(sys.modules[__name__], "SYSTEM_DIRS", (str(tools),))
    reason = _why_slurm_cannot_run()
    if not sys.platform.startswith("linux"):
        assert reason == "a local SLURM cluster needs Linux"
        return
    assert reason is not None and "runuser" in reason and "slurmctld" in reason and "apt-get" in reason, reason
    # and without timeout, that is what the reason names
    (tools / "timeout").unlink()
    assert _why_slurm_cannot_run() == f"timeout not found on PATH nor in {tools}"


# ----------------------------------------------------------------------------- the cluster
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
    missing = slurm_programs_missing()
    if missing:  # install succeeded, yet (say) a package put a program where no search looks
        pytest.skip(f"after installing slurm-wlm and munge, still not found: {', '.join(missing)}")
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


@pytest.mark.slow
@needs_slurm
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
    host = subprocess.run(["hostname", "-s"], capture_output=True, text=True).stdout.strip()
    assert out.read_text().strip() == f"ran-on-{host}"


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


@pytest.mark.slow
@needs_slurm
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
#: What goes through SLURM: the quick config's stiffness aggregate and Fig. 19 drawn from it: the
#: numba warm-up, the run batches it needs as one array job, the summary and the figure group --
#: each kind of job of the DAG's fan-out/fan-in, 4 stages. The whole quick DAG (38 jobs, ~8
#: dependent stages) through the 2-CPU local cluster took 8-9 min even on an idle machine
#: (a status poll and a Snakemake start-up per job; docs/performance.md, "SLURM"), three times
#: the CI budget of this test; its datasets were identical to the local run's too.
SLURM_TARGET = "results/figures/fig19_stiffness_amplitudes.png"


@pytest.mark.slow
@needs_slurm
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
