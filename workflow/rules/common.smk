# Shared definitions: the sweeps of this config and the input functions of the rule files.
#
# The logic (validation, every sweep's runs, names, batches, each run's full configuration)
# is plain Python in workflow/sweeps.py, unit-tested without Snakemake; here it is built once
# from the merged config (SW) and exposed under the names the rule files use.

import dataclasses  # figures.smk's Figure
import json
import os
import shlex
import shutil
import sys
from pathlib import Path

import yaml

from solver.io import atomic_path, write_text
from solver.parameters import dump_manifest

# `workflow/` is a package of the repository, not installed: importable from the Snakefile's
# folder whatever the working directory or PYTHONPATH.
if workflow.basedir not in sys.path:
    sys.path.insert(0, workflow.basedir)

from workflow import sweeps
from workflow.sweeps import (BIFURCATION_PRIORITY, FLOAT_PATTERN, LIFETIMES_PRIORITY, RUN_NAME_PATTERN, Run, canonical,
                             number_text, value_text)

ROOT = Path(workflow.basedir)


def _relative(path: Path) -> str:
    """A path relative to the working directory when it lies below it (the usual case: the
    workflow runs from the repository root), else absolute."""
    try:
        return os.path.relpath(path)
    except ValueError:  # another drive
        return str(path)


#: Solver and analysis sources: inputs of the jobs that run them, so that a code change
#: reruns exactly the jobs it can affect (the solver schema holds every default).
SOLVER_SOURCES = sorted(_relative(p) for p in (ROOT / "solver").glob("*.py")) + [
    _relative(ROOT / "solver" / "config.schema.yaml")]
ANALYSIS_SOURCES = sorted(_relative(p) for p in (ROOT / "analysis").rglob("*.py"))
WARM_MARKER = "results/.cache/numba-warm.txt"
CONFIG_DIR = sweeps.CONFIG_DIR
PLAN_DIR = sweeps.PLAN_DIR
LIFETIMES_PLAN = "results/analysis/lifetimes_plan.json"
LIFETIMES_TABLE = "results/analysis/lifetimes.nc"
#: The software of every job: the project's environment (lint: one per rule).
ENVIRONMENT = "../envs/wingflutter.yaml"

sweeps.retype_command_line_config(config, workflow.config_settings.config)
SW = sweeps.Sweeps(config, plan_dir=PLAN_DIR)
BASE, WF = SW.base, SW.wf

# The names the rule files use (figures.smk among them).
SWEEPS, FIG = SW.sweeps, WF["figures"]
BIF, BIF_COARSE, BRANCHES = SW.bifurcation, SW.bifurcation_coarse, SW.branches
#: Bisection rounds of the bifurcation refinement (one plan_bifurcation checkpoint each).
REFINE_ROUNDS = SW.refine_rounds
PITCH0, PLUNGE0 = SW.pitch0, SW.plunge0
DYNAMICS, TWIN_U, TWINS, LYAPUNOV_U = SW.dynamics, SW.twin_U, SW.twins, SW.lyapunov_U
BENETTIN, BENETTIN_FILES, TWIN_OFFSET = SW.benettin, SW.benettin_files, SW.twin_offset
GUST_CASES, GUST_RUNS, GUST_CASE_RUNS = SW.gust_cases, SW.gust_runs, SW.gust_case_runs
STIFF_U, STIFFNESS = SW.stiffness_U, SW.stiffness_runs
EQUILIBRIA_U, PD, PD_FILES = SW.equilibria_U, SW.period_doubling, SW.period_doubling_files
WAKE_RUNS = SW.wake_runs
BASINS, BASIN_U, BASIN_RUNS = SW.basins, SW.basin_U, SW.basin_runs
LIFE, LIFETIMES_ALSO = SW.lifetimes, SW.lifetimes_also
POLAR, HEAVE = SWEEPS["polar"], SWEEPS["heave"]
HEAVE_K = sorted({canonical(k) for k in HEAVE["reduced_frequencies"]})
SENSITIVITY = SW.sensitivity
#: `python -m analysis equilibria` is part of the default target.
EQUILIBRIA = True
run_file, run_target, wake_file = SW.run_file, SW.run_target, SW.wake_file
runtime_minutes = SW.runtime_minutes

ANALYSIS_SETTINGS = " ".join(f"--set {k}={value_text(v)}" for k, v in sorted(WF["analysis"].items()))


def quoted(argv) -> str:
    return shlex.join(str(a) for a in argv)


def files(runs) -> str:
    """Run files as one shell-quoted argument list."""
    return quoted(run_file(r) for r in runs)


def bifurcation_runs_after(rounds: int) -> list:
    """The bifurcation sweep after the first ``rounds`` refinement checkpoints (0: coarse)."""
    if not 0 <= rounds <= REFINE_ROUNDS:
        raise ValueError(f"refinement round {rounds} is not one of 0..{REFINE_ROUNDS}")
    return SW.bifurcation_runs([checkpoints.plan_bifurcation.get(round=str(r)).output[0]
                                for r in range(1, rounds + 1)])


def round_summary(rounds: int) -> str:
    """The summary of the bifurcation sweep after ``rounds`` refinement rounds, which the next
    round's plan reads: the coarse summary, then one per round, the last bifurcation.nc."""
    if rounds == 0:
        return "results/analysis/bifurcation_coarse.nc"
    if rounds == REFINE_ROUNDS:
        return "results/analysis/bifurcation.nc"
    return f"{PLAN_DIR}/summary_round~{rounds}.nc"


def final_bifurcation_runs(wildcards=None) -> list:
    """The bifurcation sweep after its last refinement checkpoint."""
    return bifurcation_runs_after(REFINE_ROUNDS)


def planned_lifetimes(wildcards=None) -> list[str]:
    plan = json.loads(Path(checkpoints.plan_lifetimes.get().output[0]).read_text(encoding="utf-8"))
    return [lifetimes_file(U) for U in plan["U"]]


def lifetimes_file(U: float) -> str:
    return f"results/analysis/lifetimes/lifetimes_U~{number_text(U)}.nc"


# ------------------------------------------------------------------------------ runs as data
def run_config_file(folder: str, name: str) -> str:
    """The full run configuration of one single run (RunConfig.dump; `simulate --config`)."""
    return f"{CONFIG_DIR}/{folder}/{name}.yaml"


def single_run_config(wildcards):
    """The RunConfig of run file results/runs/FOLDER/NAME.nc, looked up by name."""
    return SW.run_config(SW.run_named(wildcards.folder, wildcards.name))


def batch_configs(wildcards) -> dict:
    """{name: RunConfig} of batch AERO/batch~ID: the rows of its manifest."""
    return {run.name: SW.run_config(run) for run in SW.batch(wildcards.aero, wildcards.batch)}


def write_logged(output: str, log: str, text: str) -> None:
    """Write ``text`` to ``output`` atomically, and say so in the job's log."""
    write_text(output, text)
    write_text(log, f"wrote {output}\n")


def write_configs(output: str, log: str, configs, mirrors=None) -> None:
    """Write a run configuration (RunConfig.dump) or a manifest ({name: RunConfig} and the
    mirror images its batch writes, {image: source}; dump_manifest) atomically, and say so in
    the log."""
    if isinstance(configs, dict):
        dump_manifest(output, configs, mirrors)
    else:
        configs.dump(output)
    write_text(log, f"wrote {output}\n")


def copy_files(sources, targets, log: str) -> None:
    """Copy each source to its target atomically (a killed copy leaves no target)."""
    for source, target in zip(sources, targets):
        with atomic_path(target) as partial:
            shutil.copyfile(source, partial)
    write_text(log, "copied " + ", ".join(f"{s} -> {t}" for s, t in zip(sources, targets)) + "\n")


EFFECTIVE_CONFIG_HEADER = (
    "# Effective config of this workflow run (config/config.yaml, config/workflow.yaml and\n"
    "# any --configfile/--config overrides, merged and validated).\n")


def parameter_options(aero: str) -> str:
    """The run configuration's changes as `--param KEY=VALUE` (parameters only, no run keys)."""
    return quoted(a for k, v in sorted(SW.parameter_changes(aero).items()) for a in ("--param", f"{k}={value_text(v)}"))


def initial_state_text() -> str:
    """`--initial-state h h_dot alpha alpha_dot` of the upper branch (m, m/s, rad, rad/s)."""
    return " ".join(number_text(v) for v in (PLUNGE0, BASE.initial_state.h_dot, PITCH0, BASE.initial_state.alpha_dot))


def period_doubling_options(entry: dict) -> str:
    """`floquet` options of one sweeps.period_doubling.orbits entry (schema defaults for the
    optional keys)."""
    options = (f"--U {entry['U']} --returns {int(entry.get('returns', 1))}"
               f" --transient {number_text(entry.get('transient', 8.0))}")
    if "switch_at" in entry:
        options += f" --switch-at {number_text(entry['switch_at'])}"
    if entry.get("grid"):
        options += " --grid " + " ".join(number_text(g) for g in entry["grid"])
    if "continue_to" in entry:
        options += f" --continue-to {number_text(entry['continue_to'])}"
    return options + f" --pd {entry['low']} {entry['high']}"


def lattice_options(n_chord: int, n_span: int) -> str:
    options = f"--n-chord {n_chord} --n-span {n_span}"
    return options + (" --full-span" if n_span % 2 else "")


def basin_figure_jobs() -> list:
    """The jobs of the basin figures (`python -m analysis figures --jobs`): one map per
    speed, and the attractor shares (figure_job, figures.smk)."""
    common = {"basins": "results/analysis/basins.nc"}
    jobs = [figure_job("basins", f"results/figures/basins_U{number_text(U)}.png", U=canonical(U), **common)
            for U in BASIN_U]
    return jobs + [figure_job("basin_fractions", "results/figures/basin_fractions.png", **common)]
