"""What a workflow config will cost before it runs: planned steps x measured cost.

Plans the DAG of a config as Snakemake would (``workflow.sweeps.Sweeps``, the same code the
rules use), counts every coupled run's time steps, measures the cost of one time step of
each aerodynamic model on this machine (one thread, as a sweep job runs), and prints the
planned CPU time per sweep. Jobs that are not plain runs (equilibria, Floquet period
doublings, Benettin exponents, chaotic-transient lifetimes, summaries, figures) cannot be
counted in steps before they run; their CPU seconds are read from the last run's
``results/benchmarks/`` files where those exist.

Usage::

    python benchmarks/workflow_cost.py                                   # the default config
    python benchmarks/workflow_cost.py --configfile config/quick.yaml    # as snakemake --configfile
    python benchmarks/workflow_cost.py --no-measure --seconds-per-step uvlm=2.7e-3

The bifurcation refinement is planned after checkpoints (bisection rounds); its runs are
counted from the round plans of the last run (``results/analysis/bifurcation_plan/``) when
there are any. Without them, ``--summary COARSE.nc`` (a coarse bifurcation summary) counts
what the refinement can add: the runs to lengthen, and at most ceil(log2 m) bisection points
per differing branch and coarse interval of m grid gaps, against the grid refinement's
points. Runs with the early stop (``numerics.settle_stop``) are counted at full length, an
upper bound, and shown apart.
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
import sys
import time
from pathlib import Path

import numba

from analysis.paper.speeds import refinement_grid, response_labels
from analysis.response.summary import read_summary
from solver import CoupledDynamics, Parameters

# workflow/ is the Snakefile's code, not an installed package: import it from this checkout.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from workflow.sweeps import Run, Sweeps, load_config_files  # noqa: E402

DEFAULT_CONFIGS = ("config/config.yaml", "config/workflow.yaml")
#: Per-job start-up (CPU s) of a simulate process: the imports, the numba cache loads, the
#: first model set-up and the interpreter's exit (docs/studies/startup.md,
#: ``python benchmarks/startup.py``: the whole command of one step).
JOB_START_CPU = 2.9
#: Rules whose cost is not a number of coupled steps, with their benchmark files (globs).
OTHER_JOBS = {
    "equilibria and located speeds": "equilibria.tsv",
    "period doublings (Floquet)": "period_doubling/*.tsv",
    "Benettin exponents": "lyapunov/*.tsv",
    "chaotic-transient lifetimes": "lifetimes/*.tsv",
    "summaries": "summarise/*.tsv",
    "figures": "figures/*.tsv",
}


def seconds_per_step(aero: str, U: float = 24.0, timed_steps: int = 200, repeats: int = 5) -> float:
    """Median CPU seconds of one coupled step of ``aero`` at the default configuration, with
    the wake (if any) at its full kept length, so the cost is the one a long run pays."""
    params = Parameters()
    dynamics = CoupledDynamics(params, U=U, aero=aero)
    state = dynamics.initial_state([0.0, 0.0, 0.02, 0.0])
    warm = params.wake.max_rows + 10 if aero == "uvlm" else 10
    state = dynamics.advance(state, warm * dynamics.dt)
    samples = []
    for _ in range(repeats):
        start = time.process_time()
        state = dynamics.advance(state, timed_steps * dynamics.dt)
        samples.append((time.process_time() - start) / timed_steps)
    return statistics.median(samples)


def measured_cpu(folder: Path, pattern: str) -> tuple[int, float] | None:
    """(jobs, summed cpu_time s) of the benchmark files matching ``pattern``, or None."""
    files = sorted(folder.glob(pattern))
    if not files:
        return None
    total = 0.0
    for path in files:
        with path.open(encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle, delimiter="\t"))
        total += sum(float(row["cpu_time"]) for row in rows if row.get("cpu_time") not in (None, "", "NA"))
    return len(files), total


def refinement_bound(sweeps: Sweeps, summary_path: str) -> dict[str, list[Run]]:
    """What the refinement can add after the coarse summary ``summary_path``: the runs to
    lengthen, and the bisection's points at most (ceil(log2 m) per differing branch and
    coarse interval of m grid gaps, placed at the interval's middle for the count), beside
    the grid refinement's (every refine_step on both branches), for comparison."""
    summary = read_summary(summary_path)
    step, t_ext = float(sweeps.bifurcation["refine_step"]), sweeps.bifurcation_extended_t_end
    aero = sweeps.aero("bifurcation")

    def run(U: float, branch: int) -> Run:
        return Run(aero, U, branch * sweeps.pitch0, sweeps.plunge0, sweeps.gust0, sweeps.k2_0, t_ext,
                   settle=sweeps.bifurcation_settle)

    grids = refinement_grid(summary["U"].values, step)
    extend, bisection, grid_points = [], [], set()
    for branch in summary["branch"].values:
        labels = response_labels(summary, float(branch))
        extend += [run(U, int(branch)) for U, label in labels if label is None]
        for grid, ((_, a), (_, b)) in zip(grids, zip(labels, labels[1:])):  # one grid per coarse pair
            if (a is not None and a == b) or len(grid) <= 2:
                continue
            grid_points |= set(grid[1:-1])
            bisection += [run(grid[len(grid) // 2], int(branch))] * math.ceil(math.log2(len(grid) - 1))
    grid_runs = [run(U, b) for U in sorted(grid_points) for b in sweeps.branches]
    return {"refinement: lengthened runs": extend, "refinement: bisection, at most": bisection,
            "(grid refinement, for comparison)": grid_runs}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", nargs="*", default=[], help="extra config files, as snakemake --configfile")
    parser.add_argument("--no-measure", action="store_true", help="do not time a step; use --seconds-per-step")
    parser.add_argument("--seconds-per-step", nargs="*", default=[], metavar="MODEL=S",
                        help="CPU seconds per step of a model, e.g. uvlm=2.7e-3 (overrides the measurement)")
    parser.add_argument("--cores", type=int, default=2, help="cores for the wall-time estimate")
    parser.add_argument("--results", default="results", help="folder of the last run (plan and benchmark files)")
    parser.add_argument("--summary", help="a coarse bifurcation summary (dims U, branch) to bound the refinement")
    args = parser.parse_args()
    numba.set_num_threads(1)

    sweeps = Sweeps(load_config_files([*DEFAULT_CONFIGS, *args.configfile]))
    per_sweep: dict[tuple[str, str], list] = {}
    for run in sweeps.static_runs:
        if sweeps.sweep_of[run] == "basins":
            continue  # a separate target (snakemake basins), not part of `all`
        per_sweep.setdefault((sweeps.sweep_of[run], run.aero), []).append(run)
    for run in sweeps.wake_runs:
        per_sweep.setdefault(("wake", run.aero), []).append(run)
    plans = [Path(args.results) / Path(sweeps.plan_file(r)).relative_to("results")
             for r in range(1, sweeps.refine_rounds + 1)]
    plans = [p for p in plans if p.is_file()]
    refinement_known = bool(plans)
    if refinement_known:
        coarse = set(sweeps.bifurcation_coarse)
        extra = [r for r in sweeps.bifurcation_runs(plans) if r not in coarse]
        if extra:
            per_sweep[(f"refinement ({len(plans)} plans)", extra[0].aero)] = extra
    elif args.summary:
        for label, runs in refinement_bound(sweeps, args.summary).items():
            per_sweep[(label, sweeps.aero("bifurcation"))] = runs
        refinement_known = True

    cost = dict(item.split("=", 1) for item in args.seconds_per_step)
    cost = {model: float(value) for model, value in cost.items()}
    for model in sorted({aero for _, aero in per_sweep}):
        if model not in cost:
            if args.no_measure:
                parser.error(f"--seconds-per-step {model}=S is needed with --no-measure")
            cost[model] = seconds_per_step(model)

    print("Cost per coupled step (CPU s, one thread, wake at full length):")
    for model, seconds in sorted(cost.items()):
        print(f"  {model:6s} {seconds * 1e3:8.3f} ms")
    print()
    header = (f"{'sweep':34s} {'model':6s} {'runs':>5s} {'mirrored':>8s} {'steps':>11s} {'of which settle-stop':>20s} "
              f"{'CPU s':>9s}")
    print(header)
    print("-" * len(header))
    total_cpu = 0.0
    start_up = {"jobs": 0, "runs": 0, "batches": set(), "batched": 0}
    longest = max((r for runs in per_sweep.values() for r in runs), key=lambda r: sweeps.run_steps(r) * cost[r.aero])
    for (sweep, model), runs in sorted(per_sweep.items()):
        # A lower-branch bifurcation run made as its upper twin's mirror image costs one job's
        # start-up, not its steps (sweeps.bifurcation.mirror_lower_branch).
        bifurcation = sweep == "bifurcation" or sweep.startswith(("refinement", "(grid"))
        simulated = [r for r in runs if not (bifurcation and sweeps.is_mirror_image(r))]
        images = len(runs) - len(simulated)
        steps = sum(sweeps.run_steps(r) for r in simulated)
        settle = sum(sweeps.run_steps(r) for r in simulated if r.settle)
        # a batch's runs share one start-up (the planner's batches); a run in none is a job of its own
        batches = {sweeps.batch_of[r] for r in simulated if r in sweeps.batch_of}
        alone = sum(1 for r in simulated if r not in sweeps.batch_of)
        jobs = len(batches) + alone + images
        cpu = steps * cost[model] + JOB_START_CPU * jobs
        if not sweep.startswith("("):  # a comparison row, not part of the plan
            total_cpu += cpu
            start_up["jobs"] += len(batches) + alone
            start_up["runs"] += len(simulated)
            start_up["batches"] |= batches
            start_up["batched"] += len(simulated) - alone
        print(f"{sweep:34s} {model:6s} {len(runs):5d} {images:8d} {steps:11,d} {settle:20,d} {cpu:9.0f}")
    if not refinement_known:
        print(f"{'refinement':34s} {'':6s} {'?':>5s} {'?':>8s} {'?':>11s} {'':>20s} {'?':>9s}   (planned after the coarse sweep; "
              "give --summary)")
    print()
    batching = (f"runs_per_job {sweeps.runs_per_job}" if sweeps.runs_per_job > 1
                else f"min_job_seconds {sweeps.min_job_seconds:g} s")
    print(f"Simulate jobs ({batching}): {start_up['jobs']} for {start_up['runs']} simulated runs, "
          f"{len(start_up['batches'])} of them batches of {start_up['batched']} runs; start-up "
          f"({JOB_START_CPU} CPU s a job) per simulated run {JOB_START_CPU * start_up['jobs'] / max(start_up['runs'], 1):.2f} s, "
          f"per batched run {JOB_START_CPU * len(start_up['batches']) / max(start_up['batched'], 1):.2f} s.")
    print()
    print(f"Jobs not counted in steps, CPU of the last run ({args.results}/benchmarks):")
    for label, pattern in OTHER_JOBS.items():
        found = measured_cpu(Path(args.results) / "benchmarks", pattern)
        if found is None:
            print(f"  {label:32s} not measured")
        else:
            jobs, cpu = found
            total_cpu += cpu
            print(f"  {label:32s} {jobs:4d} jobs {cpu:9.0f} CPU s")
    print()
    print(f"Total: {total_cpu:,.0f} CPU s, at least {total_cpu / args.cores / 60:.1f} min of wall time on "
          f"{args.cores} cores (all busy all the time).")
    print(f"Longest single run: {longest.name} ({longest.aero}), {sweeps.run_steps(longest):,d} steps, "
          f"{sweeps.run_steps(longest) * cost[longest.aero]:.0f} CPU s; a serial job (a period doubling) can be longer.")


if __name__ == "__main__":
    main()
