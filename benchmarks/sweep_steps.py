"""Planned coupled runs and time steps of a workflow config (issue 16), counted from the plan.

Counts the runs known before any job (workflow.sweeps.Sweeps.static_runs without the
basin sweep, plus the wake runs) and their time steps (t_end / dt, dt = dt_factor c /
(n_chord U)), split into the runs that stop once settled and those kept full length. With
``--summary COARSE.nc`` (a coarse bifurcation summary, results/analysis/bifurcation_coarse.nc)
it also counts the refinement: the runs to lengthen, and the grid refinement's points (every
refine_step on both branches between neighbours whose responses differ) against the most
that bisection adds (ceil(log2 m) per branch that differs, m grid gaps), at extended_t_end.

    python benchmarks/sweep_steps.py                                # the default config
    python benchmarks/sweep_steps.py --configfile config/quick.yaml --summary results/analysis/bifurcation_coarse.nc
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from analysis.paper.reproduction import refinement_grid, response_labels
from analysis.response.summary import read_summary
from workflow import sweeps
from workflow.sweeps import Run, Sweeps

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--configfile", nargs="*", default=[], help="config files after config/{config,workflow}.yaml")
    parser.add_argument("--summary", help="a coarse bifurcation summary (dims U, branch)")
    args = parser.parse_args()
    files = [ROOT / "config" / "config.yaml", ROOT / "config" / "workflow.yaml", *args.configfile]
    sw = Sweeps(sweeps.load_config_files(files))
    basins = set(sw.basin_runs)
    runs = [r for r in sw.static_runs if r not in basins] + list(sw.wake_runs)
    for label, group in (("stop once settled", [r for r in runs if r.settle]),
                         ("full length", [r for r in runs if not r.settle]), ("all", runs)):
        print(f"{label:18s}: {len(group):4d} runs, {sum(sw.run_steps(r) for r in group):10,d} steps")
    if not args.summary:
        return 0
    summary = read_summary(args.summary)
    step, t_ext = float(sw.bifurcation["refine_step"]), sw.bifurcation_extended_t_end
    grids = refinement_grid(summary["U"].values, step)
    extend, grid_points, bisect_most = [], set(), 0
    for branch in summary["branch"].values:
        labels = response_labels(summary, float(branch))
        extend += [(U, int(branch)) for U, label in labels if label is None]
        for grid, ((_, a), (_, b)) in zip(grids, zip(labels, labels[1:])):  # the coarse summary: one grid per pair
            if a is not None and a == b:
                continue
            grid_points |= {U for U in grid[1:-1]}
            bisect_most += math.ceil(math.log2(len(grid) - 1)) if len(grid) > 2 else 0
    aero = sw.aero("bifurcation")

    def steps(points) -> int:
        return sum(sw.run_steps(Run(aero, U, b * sw.pitch0, sw.plunge0, 0.0, sw.k2_0, t_ext)) for U, b in points)

    grid_runs = [(U, b) for U in grid_points for b in sw.branches]
    print(f"lengthened runs    : {len(extend):4d} runs, {steps(extend):10,d} steps (to {t_ext:g} s)")
    print(f"grid refinement    : {len(grid_runs):4d} runs, {steps(grid_runs):10,d} steps")
    print(f"bisection, at most : {bisect_most:4d} runs (ceil(log2 m) per differing branch and interval)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
