"""The Snakemake workflow: the whole quick DAG, reruns, a killed job, a killed
and resumed sweep, bad configs.

The quick DAG (config/quick.yaml: strip-model sweeps, two short UVLM wake runs and the
UVLM-alone figures) runs once, in a copy of the repository in a temporary directory;
the other checks are dry runs (``snakemake -n``) on that copy, so that they stay cheap.
The killed-job check uses a second copy and two long strip runs in one batch; the
killed-sweep check a third copy, killed three times and resumed, against the
uninterrupted run of the first. That check makes the bifurcation and gust aggregates only
(:data:`RESUME_TARGETS`: batches, a checkpoint and its refinement rounds), not the whole
DAG: the whole DAG a second time put 5.5 of the 15 minutes of CI on the shared worker.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from analysis.paper.speeds import refinement_plan
from analysis.paper.table import VERDICTS
from analysis.response.summary import read_summary
from workflow.sweeps import Sweeps, load_config_files

from .workflow_run import (
    QUICK,
    REPO,
    assert_same_datasets,
    copy_repository,
    incomplete_outputs,
    kill_snakemake,
    snakemake,
    start_snakemake,
)

#: One pytest-xdist worker runs test_workflow.py and test_slurm.py (the group "workflow"):
#: they share the session's quick-DAG run (conftest.quick_workflow), which then runs once, and
#: the SLURM daemons are this machine's alone.
pytestmark = pytest.mark.xdist_group("workflow")

FIGURES = ["fig03_wake", "fig04_polar", "fig05_heave", "fig06_time_histories", "fig07_bifurcation",
           "fig08_lco_amplitudes", "fig09_dynamics", "fig10_separation", "fig11_decay", "fig13_gust_U16.5",
           "fig14_gust_U18.0", "fig15_gust_U19.5", "fig16_gust_U21.0", "fig17_stiffness_histories",
           "fig18_stiffness_means", "fig19_stiffness_amplitudes", "orbit_diagram", "lyapunov_exponent",
           "gust_jump_map"]

#: Documented contents of the aggregates (Snakefile, docs: dims and the variables a reader uses).
SUMMARY_VARIABLES = {"regime", "period_number", "mean_alpha", "mean_h", "branch_sign", "alpha_max",
                     "alpha_min", "h_max", "h_min", "frequency", "settling_time", "poincare_alpha",
                     "poincare_count", "status"}
AGGREGATES = {
    "bifurcation": ({"U", "branch"}, SUMMARY_VARIABLES),
    "dynamics": ({"U"}, SUMMARY_VARIABLES),
    "gust": ({"U", "gust_amplitude"}, SUMMARY_VARIABLES),
    "stiffness": ({"U", "k_alpha2"}, SUMMARY_VARIABLES),
    "lyapunov": ({"U"}, {"exponent", "uncertainty", "t_start", "t_end", "note", "benettin_exponent", "benettin_std",
                          "benettin_standard_error"}),
}


def planned_jobs(output: str) -> dict[str, int]:
    """Job counts per rule from a dry run's "Job stats" table ({} when nothing is to be done)."""
    counts: dict[str, int] = {}
    if "Job stats:" not in output:
        return counts
    table = output.split("Job stats:", 1)[1]
    for line in table.splitlines()[3:]:
        match = re.fullmatch(r"\s*(\S+)\s+(\d+)\s*", line)
        if match is None:
            break
        if match.group(1) != "total":
            counts[match.group(1)] = int(match.group(2))
    return counts


@pytest.fixture(scope="module")
def quick(quick_workflow) -> Path:
    """A copy of the repository after a complete quick-DAG run (tests/integration/conftest.py)."""
    return quick_workflow


def test_quick_dag_makes_every_figure_and_table(quick):
    for name in FIGURES:
        for suffix, magic in ((".png", b"\x89PNG"), (".pdf", b"%PDF")):
            path = quick / "results" / "figures" / f"{name}{suffix}"
            assert path.is_file(), f"missing {path.name}"
            assert path.read_bytes()[:4] == magic, f"{path.name} is not a {suffix} file"
    with open(quick / "results" / "reproduction.csv", encoding="utf-8") as handle:
        rows = list(__import__("csv").DictReader(handle))
    assert {f"R{i}" for i in range(1, 15)} <= {row["result"] for row in rows}
    assert set(rows[0]) == {"result", "quantity", "paper", "ours", "stability", "difference", "verdict", "note"}
    assert all(row["verdict"].startswith(VERDICTS) and row["note"].startswith("Rule (") for row in rows)
    assert "| R7 |" in (quick / "results" / "reproduction.md").read_text(encoding="utf-8")
    # the stability machinery's speeds in the table: located Hopf, Floquet period doubling
    r2 = next(row for row in rows if row["result"] == "R2")
    assert "located to 0.01 m/s" in r2["stability"], r2
    r6 = next(row for row in rows if row["result"] == "R6")
    assert "Floquet multiplier through -1" in r6["stability"], r6
    pd = yaml.safe_load((quick / "results" / "analysis" / "period_doubling" / "pd0.json").read_text(encoding="utf-8"))
    assert 19.55 <= pd["period_doubling"]["speed"] <= 19.75  # the strip model's 19.661 m/s (docs/stability.md)
    config = yaml.safe_load((quick / "results" / "config.yaml").read_text(encoding="utf-8"))
    assert config["run_configuration"]["aero"] == "strip" and config["batching"]["runs_per_job"] == 6


def test_report_is_one_self_contained_html_with_every_figure_and_caption(quick):
    snakemake(quick, "--report", "results/report.html", *QUICK)
    html = (quick / "results" / "report.html").read_text(encoding="utf-8")
    for name in FIGURES:
        assert f"{name}.png" in html, name
    # captions are rendered with the config's values (Jinja), not left as templates
    assert "free wake at the end of UVLM runs at U = [20.0, 24.0] m/s" in html
    assert "{{ snakemake" not in html


@pytest.mark.parametrize("name", sorted(AGGREGATES))
def test_aggregates_have_the_documented_dims_and_variables(quick, name):
    dims, variables = AGGREGATES[name]
    with xr.open_dataset(quick / "results" / "analysis" / f"{name}.nc") as ds:
        assert dims <= set(ds.dims), f"{name}.nc dims {dict(ds.sizes)}"
        assert variables <= set(ds.variables), f"{name}.nc lacks {variables - set(ds.variables)}"
        first = float(ds["U"].values[0])
        assert float(ds.sel(U=first)["U"]) == first  # selectable by speed


def test_bifurcation_sweep_is_refined_between_differing_responses(quick):
    """The plans (one per bisection round) add points between neighbouring speeds whose labels
    differ, on the branch where they differ, and the sweep runs each on both branches (the quick
    config's lower branch is mirrored: the point costs one run either way); bifurcation.nc holds
    exactly the coarse and the planned points, every boundary is located to refine_step after
    the last round, and names in the files have no float noise (15 + i * 0.75 is exact here)."""
    folder = quick / "results" / "analysis" / "bifurcation_plan"
    plans = [yaml.safe_load((folder / f"round~{r}.json").read_text()) for r in (1, 2)]  # 1 + ceil(log2 2)
    assert not (folder / "round~3.json").exists()
    planned = {(U, b) for plan in plans for U, b in plan["refine"]}
    assert planned, plans
    # another round would add nothing: every pair of neighbours that differ is a located bracket
    analysis = quick / "results" / "analysis"
    again = refinement_plan(read_summary(analysis / "bifurcation.nc"),
                            read_summary(analysis / "bifurcation_coarse.nc")["U"].values, 0.75, 3)
    assert again["refine"] == [] and all(b["located"] for b in again["boundaries"]), again
    with xr.open_dataset(quick / "results" / "analysis" / "bifurcation.nc") as ds:
        speeds = set(np.round(ds["U"].values, 9).tolist())
        assert set(ds["branch"].values.tolist()) == {-1.0, 1.0}
        coarse = {15.0 + 1.5 * i for i in range(7)}
        assert coarse <= speeds
        runs = {(float(U), int(b)) for U in ds["U"].values for b in ds["branch"].values
                if str(ds["regime"].sel(U=U, branch=b).values) != "no run"}
        assert runs - {(U, b) for U in coarse for b in (1, -1)} == {(U, b) for U, _ in planned for b in (1, -1)}
    names = [p.name for p in (quick / "results" / "runs").rglob("U~*.nc")]
    assert names and not [n for n in names if re.search(r"\d{11,}", n)], "unrounded floats in file names"
    # the runs no figure draws as a time history stopped once settled (numerics.settle_stop)
    assert [n for n in names if n.endswith("_settle.nc")]


def test_second_run_does_nothing(quick):
    result = snakemake(quick, "-n", *QUICK)
    assert "Nothing to be done" in result.stdout + result.stderr, planned_jobs(result.stdout)


def test_changing_a_solver_file_reruns_the_simulations(quick):
    """An edit of one solver source reruns the numba warm-up, every simulation and what
    depends on them. (Snakemake 9 compares checksums of small inputs, so a bare `touch`
    that changes nothing does not; an edit does.)"""
    source = quick / "solver" / "structure.py"
    text, before = source.read_bytes(), source.stat()
    try:
        source.write_bytes(text + b"\n# an edit\n")
        jobs = planned_jobs(snakemake(quick, "-n", *QUICK).stdout)
    finally:
        source.write_bytes(text)
        os.utime(source, ns=(before.st_atime_ns, before.st_mtime_ns))
    # every batch known before the refinement checkpoint (the refined runs end at 15 s)
    static = [d for d in (quick / "results" / "runs" / "strip").glob("batch~*")
              if not list(d.glob("*_T~15.0*.nc"))]
    assert jobs.get("warm_numba_cache") == 1, jobs
    assert jobs.get("simulate_batch") == len(static) >= 5, (len(static), jobs)
    for rule, count in (("simulate_wake", 2), ("uvlm_polar", 1), ("uvlm_heave", 2),
                        ("summarise_bifurcation_coarse", 1)):
        assert jobs.get(rule) == count, (rule, jobs)



def test_basins_target_on_the_quick_config(quick):
    """`snakemake basins` (not part of `all`): the quick grid's runs stop early once settled,
    and the map, its figures and the R2/R8 table exist with the documented dims."""
    snakemake(quick, "--cores", "2", "basins", *QUICK)
    settings = yaml.safe_load((quick / "config" / "quick.yaml").read_text(encoding="utf-8"))["sweeps"]["basins"]
    with xr.open_dataset(quick / "results" / "analysis" / "basins.nc") as basins:
        assert basins["label"].dims == ("U", "alpha0", "h0")
        assert basins["U"].values.tolist() == settings["U"]
        assert basins["alpha0"].values.tolist() == settings["alpha0"]
        for name in ("label", "attractor", "mean_alpha", "alpha_amplitude", "settling_time", "end_time",
                     "attractor_label", "attractor_fraction"):
            assert name in basins, name
        labels = set(np.asarray(basins["label"].values).astype(str).ravel())
        assert "no run" not in labels and "failed" not in labels, labels
        # early stop: most runs end before t_end, and every run that stopped says so
        early = basins["end_time"] < settings["t_end"] - 0.01
        assert (basins["stopped_early"] == early.astype(int)).all()
        assert float(early.mean()) >= 0.5
    for U in settings["U"]:
        assert (quick / "results" / "figures" / f"basins_U{U!r}.png").is_file()
    assert (quick / "results" / "figures" / "basin_fractions.pdf").is_file()
    table = (quick / "results" / "reproduction_basins.md").read_text(encoding="utf-8")
    assert "| R8 (basins) |" in table and "| R2 (basins) |" in table
    again = snakemake(quick, "-n", "basins", *QUICK)
    assert "Nothing to be done" in again.stdout + again.stderr

def test_a_config_change_reruns_only_what_it_changes(quick, tmp_path):
    """One more stiffness value: its batch, the stiffness aggregate and what draws it; not
    the bifurcation, gust or dynamics sweeps."""
    extra = tmp_path / "more-stiffness.yaml"
    extra.write_text("sweeps:\n  stiffness:\n    k_alpha2: [250.0, 500.0, 1000.0, 2000.0]\n", encoding="utf-8")
    jobs = planned_jobs(snakemake(quick, "-n", *QUICK, str(extra)).stdout)
    assert 1 <= jobs.get("simulate_batch", 0) <= 2, jobs
    assert jobs.get("summarise_stiffness") == 1
    for untouched in ("summarise_bifurcation", "summarise_gust", "summarise_dynamics", "warm_numba_cache",
                      "figure_fig09_dynamics", "simulate", "simulate_wake"):
        assert untouched not in jobs, jobs


def test_a_second_period_doubling_entry_switches_branch_and_passes_its_grid(quick, tmp_path):
    """A second sweeps.period_doubling entry (the strip's second doubling, from the period-1
    orbit switched onto the period-2 one at 20 m/s) plans that one job, with --switch-at and
    --grid on its command line; the first entry (the quick config's own) is not rerun."""
    extra = tmp_path / "second-doubling.yaml"
    extra.write_text("sweeps:\n  period_doubling:\n    orbits:\n      - {U: 19.6, low: 19.55, high: 19.75}\n"
                     "      - {U: 19.5, low: 20.0, high: 20.4, switch_at: 20.0, grid: [20.2]}\n", encoding="utf-8")
    plan = snakemake(quick, "-n", "-p", "results/analysis/period_doubling/pd0.json",
                     "results/analysis/period_doubling/pd1.json", *QUICK, str(extra)).stdout
    assert planned_jobs(plan).get("period_doubling") == 1, plan[-2000:]
    (command,) = [line for line in plan.splitlines() if "analysis floquet" in line]
    assert "--switch-at 20.0" in command and "--grid 20.2" in command and "pd1.json" in command


KILL_CONFIG = """\
batching: {runs_per_job: 50}
sweeps:
  stiffness: {U: [18.0], k_alpha2: [400.0, 600.0], t_end: 150.0}
"""


@pytest.mark.xdist_group("killed-batch")  # its own copy and run: off the shared worker's critical path
def test_a_killed_batch_leaves_no_complete_looking_output_and_is_rerun(tmp_path):
    """Kill Snakemake (and its job) after the first of two runs of a batch is written. The
    batch folder is then marked incomplete: without --rerun-incomplete Snakemake refuses to
    trust it; the default profile's rerun-incomplete recovers. No run file is ever partial:
    the solver writes through a temporary '.part' file and a rename."""
    workdir = copy_repository(tmp_path / "repo")
    (workdir / "kill.yaml").write_text(KILL_CONFIG, encoding="utf-8")
    config = [*QUICK, "kill.yaml"]  # last: --configfile takes every argument after it
    # the batch of the two 150 s runs, from the workflow's own sweeps (workflow/sweeps.py)
    files = [workdir / "config" / name for name in ("config.yaml", "workflow.yaml", "quick.yaml")]
    plan = Sweeps(load_config_files([*files, workdir / "kill.yaml"]))
    targets = [f"results/runs/{aero}/batch~{ident}" for (aero, ident), runs in plan.batches.items()
               if [r.t_end for r in runs] == [150.0, 150.0]]
    assert len(targets) == 1, plan.batches
    target = targets[0]
    planned = snakemake(workdir, "-n", target, *config).stdout
    assert planned_jobs(planned).get("simulate_batch") == 1, planned[-3000:]
    process = start_snakemake(workdir, "--cores", "1", target, *config, log=tmp_path / "snakemake.log")
    folder = workdir / target
    try:
        deadline = time.monotonic() + 300  # the numba warm-up runs first
        while not list(folder.glob("*.nc")):
            assert process.poll() is None, "the batch finished before it could be killed"
            assert time.monotonic() < deadline, "the first run of the batch never appeared"
            time.sleep(0.1)
    finally:
        kill_snakemake(process)
    written = sorted(folder.glob("*.nc"))
    assert len(written) == 1, written  # one finished run, the other was killed mid-way
    with xr.open_dataset(written[0]) as ds:  # what is there is complete
        assert ds.attrs["status"] == "ok" and float(ds["time"].values[-1]) > 149.9
    refused = snakemake(workdir, "-n", "--workflow-profile", "none", target, *config, check=False)
    assert refused.returncode != 0 and "incomplete" in (refused.stdout + refused.stderr).lower()
    snakemake(workdir, "--unlock", *config)  # the killed Snakemake left its lock
    snakemake(workdir, "--cores", "1", target, *config)  # the default profile: rerun-incomplete
    finished = sorted(folder.glob("*.nc"))
    assert len(finished) == 2 and not list(folder.glob(".*.part"))
    for path in finished:
        with xr.open_dataset(path) as ds:
            assert ds.attrs["status"] == "ok" and float(ds["time"].values[-1]) > 149.9


#: When the quick DAG is killed: shares of the jobs it plans at the start (50) done, counted
#: over the calls. Chosen by progress, not by time, so that a slower machine kills at the
#: same stages: after the first run batches, in the middle of the fan-out, among the summaries
#: and figures.
KILL_AT = (0.2, 0.5, 0.8)
#: Hard bound on the wait for one kill moment; the whole quick DAG takes 1.5-4 min here.
KILL_WAIT = 600
PROGRESS = re.compile(r"^(\d+) of (\d+) steps \(.*\) done$", re.MULTILINE)


def _finished_outputs(workdir: Path) -> dict[Path, tuple[int, int]]:
    """Inode and mtime of every file of results/ that a finished job made: not under an output
    Snakemake marked incomplete, not a stray '.part' file of a killed atomic write, not a log or
    benchmark (a killed job's log is half-written and rewritten by design), not the numba
    warm-up's scratch folder (``results/.cache/warm``: files that job writes and deletes on the
    way to its one output, the marker; a kill during it leaves them, and the rerun remakes them)."""
    in_flight = incomplete_outputs(workdir)
    scratch = Path("results/.cache/warm")
    stamps = {}
    for path in (workdir / "results").rglob("*"):
        relative = path.relative_to(workdir)
        if (path.is_file() and relative.parts[1] not in ("logs", "benchmarks") and not path.name.endswith(".part")
                and scratch not in relative.parents
                and not any(relative == p or p in relative.parents for p in in_flight)):
            stamps[relative] = (path.stat().st_ino, path.stat().st_mtime_ns)
    return stamps


#: What the killed and resumed sweep makes: the quick DAG's bifurcation sweep (batched strip
#: runs, the coarse summary, the refinement checkpoint and its rounds) and the gust sweep,
#: about a third of the quick DAG's cost, and the effective config.
RESUME_TARGETS = ["results/analysis/bifurcation.nc", "results/analysis/gust.nc", "results/config.yaml"]


def test_a_sweep_killed_three_times_and_resumed_equals_the_uninterrupted_run(quick_workflow, tmp_path):
    """`kill -9` of Snakemake and its jobs at ~20 %, ~50 % and ~80 % of the jobs that make
    :data:`RESUME_TARGETS`, each time with a job running, then the resume a user would type:
    `snakemake --unlock` (the killed Snakemake's lock refuses a new call, shown at the first
    kill) and the same command again. No file a finished job made is made again (same inode
    and mtime at the end), the resumed DAG is complete, and its datasets equal the
    uninterrupted quick DAG's, provenance aside."""
    workdir = copy_repository(tmp_path / "repo")
    command = [*RESUME_TARGETS, "--cores", "2", *QUICK]  # targets first: --configfile takes several values
    done, total, finished = 0, None, {}
    for call, share in enumerate(KILL_AT):
        log = tmp_path / f"call{call}.log"
        process = start_snakemake(workdir, *command, log=log)
        try:
            deadline = time.monotonic() + KILL_WAIT
            while True:
                steps = PROGRESS.findall(log.read_text(encoding="utf-8"))
                total = total or (int(steps[0][1]) if steps else None)
                if (total and done + (int(steps[-1][0]) if steps else 0) >= share * total
                        and incomplete_outputs(workdir)):  # a job is running: the kill hits it
                    break
                assert process.poll() is None, \
                    f"call {call} ended before {share:.0%} of the jobs:\n" + log.read_text()[-3000:]
                assert time.monotonic() < deadline, f"call {call} never reached {share:.0%} of the jobs"
                time.sleep(0.1)
        finally:
            kill_snakemake(process)
        steps = PROGRESS.findall(log.read_text(encoding="utf-8"))
        done += int(steps[-1][0]) if steps else 0
        killed = incomplete_outputs(workdir)
        assert killed, "no job was running at the kill"
        before = _finished_outputs(workdir)
        # what finished before an earlier kill stays finished (checked again at the end)
        assert finished.items() <= before.items(), set(finished.items()) - set(before.items())
        finished = before
        print(f"kill {call + 1}: {done} of {total} planned jobs done, killed while making {sorted(map(str, killed))}")
        if call == 0:
            refused = snakemake(workdir, *command, check=False)
            assert refused.returncode != 0 and "cannot be locked" in refused.stdout + refused.stderr, \
                (refused.stdout + refused.stderr)[-3000:]
        snakemake(workdir, *RESUME_TARGETS, "--unlock", *QUICK)
    snakemake(workdir, *command)  # the last resume runs to the end

    after = _finished_outputs(workdir)
    rerun = sorted(str(path) for path, stamp in finished.items() if after.get(path) != stamp)
    assert not rerun, f"made again by the resume: {rerun}"
    runs = [path for path in finished if path.parts[1] == "runs" and path.suffix == ".nc"]
    assert len(runs) >= 10, runs  # the check is not empty: most run files were made before the last kill
    assert not incomplete_outputs(workdir)
    again = snakemake(workdir, *RESUME_TARGETS, "-n", *QUICK)
    assert "Nothing to be done" in again.stdout + again.stderr, planned_jobs(again.stdout)
    # The reference also holds what other tests made from it (basins, the report): compare
    # what the resumed DAG made, which is everything the targets need (nothing to be done).
    datasets = sorted(path.relative_to(workdir) for path in (workdir / "results").rglob("*.nc"))
    assert all(Path(target) in datasets for target in RESUME_TARGETS if target.endswith(".nc")), datasets
    assert all((quick_workflow / path).is_file() for path in datasets), datasets
    assert_same_datasets(quick_workflow, workdir, datasets)
    assert (workdir / "results/config.yaml").read_text() == (quick_workflow / "results/config.yaml").read_text()


# ----------------------------------------------------------------------------- bad configs
BAD_CONFIGS = {
    "unknown key": ("sweeps:\n  bifurcation:\n    t_ned: 20\n", "unknown config key 'sweeps.bifurcation.t_ned'"),
    "negative U": ("U: -3.0\n", "config key 'U': -3.0 is out of range; valid: (0, 100] m s-1"),
    "gust amplitude >= 1": ("sweeps:\n  gust:\n    cases:\n      - {U: 19.0, amplitudes: [0.05, 1.0]}\n",
                            "config key 'sweeps.gust.cases[0].amplitudes[1]': 1.0 is out of range; valid: [0, 1)"),
    "empty grid": ("sweeps:\n  stiffness:\n    k_alpha2: []\n",
                   "config key 'sweeps.stiffness.k_alpha2': the grid is empty"),
    "t_end <= 0": ("sweeps:\n  twins:\n    t_end: 0.0\n",
                   "config key 'sweeps.twins.t_end': 0.0 is out of range; valid: (0, 100000] s"),
    "fewer renormalisations than segments": (
        "sweeps:\n  lyapunov:\n    benettin: {renormalisations: 3, segments: 4}\n",
        "config key 'sweeps.lyapunov.benettin.renormalisations': 3 is below sweeps.lyapunov.benettin.segments = 4; "
        "valid: >= segments"),
    "branch switching from a period-2 orbit": (
        "sweeps:\n  period_doubling:\n    orbits:\n"
        "      - {U: 21.5, low: 21.8, high: 22.0, returns: 2, switch_at: 21.8}\n",
        "config key 'sweeps.period_doubling.orbits[0].returns': 2 with switch_at; valid: 1"),
    "a period-doubling grid outside its bracket": (
        "sweeps:\n  period_doubling:\n    orbits:\n      - {U: 21.5, low: 21.3, high: 21.7, grid: [21.5, 21.8]}\n",
        "config key 'sweeps.period_doubling.orbits[0].grid': [21.5, 21.8] leaves (low, high); valid: speeds strictly "
        "between 21.3 and 21.7 m s-1"),
    "a non-number": ("sweeps:\n  dynamics:\n    t_end: long\n",
                     "config key 'sweeps.dynamics.t_end': 'long' is not a number; valid: (0, 100000] s"),
}


@pytest.fixture(scope="module")
def bare_copy(tmp_path_factory) -> Path:
    return copy_repository(tmp_path_factory.mktemp("badconfig") / "repo")


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_a_bad_config_fails_before_any_job_naming_the_key_and_range(bare_copy, case, tmp_path):
    text, message = BAD_CONFIGS[case]
    bad = tmp_path / "bad.yaml"
    bad.write_text(text, encoding="utf-8")
    result = snakemake(bare_copy, "-n", *QUICK, str(bad), check=False, timeout=120)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert message in output, output[-3000:]
    assert "Job stats" not in output and not (bare_copy / "results").exists()


# ----------------------------------------------------------------------------- config files
def _schema_defaults(node: dict):
    """The defaults of a schema node: its own, or its properties' (keys without one, such as
    a sweep's optional `aero`, are left out)."""
    if "default" in node:
        return node["default"]
    out = {}
    for key, sub in node.get("properties", {}).items():
        value = _schema_defaults(sub)
        if value is not None:
            out[key] = value
    return out or None


def test_workflow_yaml_holds_the_schema_defaults():
    """config/workflow.yaml is the documented default: every value equals the schema's. Its
    `analysis` section is empty: the schema refers to analysis/settings.schema.yaml, whose
    defaults the analysis applies itself (tests/unit/test_analysis_settings.py)."""
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text(encoding="utf-8"))
    values = yaml.safe_load((REPO / "config" / "workflow.yaml").read_text(encoding="utf-8"))
    assert values.pop("analysis") == {}
    assert schema["properties"]["analysis"]["$ref"] == "../../analysis/settings.schema.yaml"
    assert values == _schema_defaults(schema)
