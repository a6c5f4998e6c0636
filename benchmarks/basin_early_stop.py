"""Early stop of basin runs: wall time with numerics.settle_stop against fixed-length runs.

For each initial state of a grid, the same run is made twice in this process, once to
``t_end`` and once with the early stop, on one thread; the script reports the total wall
time of each mode, their ratio, the fraction of steps saved, and whether both modes give
the same attractor label (``analysis.wing.basins.attractor_label``). Runs alternate between
the two modes, so load from other processes falls on both alike.

    python benchmarks/basin_early_stop.py --aero strip --speeds 17 22.5 --grid 5
    python benchmarks/basin_early_stop.py --aero uvlm --speeds 32 --alpha0 0.05 0.3 --h0 0

Writes benchmarks/out/basin_early_stop_<aero>.json.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numba
import numpy as np

from analysis.response.response import analyse_run
from analysis.wing.basins import attractor_label
from solver import Parameters, simulate
from solver.io import write_text

OUT = Path(__file__).resolve().parent / "out"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--aero", choices=("strip", "uvlm"), default="strip")
    parser.add_argument("--speeds", nargs="+", type=float, default=[17.0, 22.5], help="m/s")
    parser.add_argument("--grid", type=int, default=5, help="points per axis of the default alpha0 x h0 grid")
    parser.add_argument("--alpha0", nargs="+", type=float, default=None, help="rad (default: grid over +-0.3)")
    parser.add_argument("--h0", nargs="+", type=float, default=None, help="m (default: grid over +-0.04)")
    parser.add_argument("--t-end", type=float, default=20.0, help="s")
    args = parser.parse_args()
    numba.set_num_threads(1)
    alpha0 = args.alpha0 or np.linspace(-0.3, 0.3, args.grid).round(10).tolist()
    h0 = args.h0 or np.linspace(-0.04, 0.04, args.grid).round(10).tolist()
    fixed, stopping = Parameters(), Parameters().updated({"numerics.settle_stop": True})
    simulate(fixed, U=args.speeds[0], t_end=0.05, aero=args.aero)  # compile outside the timing
    rows, wall = [], {"fixed": 0.0, "early": 0.0}
    for U in args.speeds:
        for a in alpha0:
            for h in h0:
                result = {"U": U, "alpha0": a, "h0": h}
                for mode, params in (("fixed", fixed), ("early", stopping)):
                    start = time.perf_counter()
                    run = simulate(params, U=U, t_end=args.t_end, aero=args.aero, initial_state=[h, 0.0, a, 0.0])
                    seconds = time.perf_counter() - start
                    wall[mode] += seconds
                    result[f"{mode}_wall_s"] = seconds
                    result[f"{mode}_steps"] = int(run.attrs["steps"])
                    result[f"{mode}_label"] = attractor_label(analyse_run(run))
                rows.append(result)
                print(f"U={U:g} alpha0={a:+.3g} h0={h:+.3g}: {result['fixed_label']} / {result['early_label']}, "
                      f"{result['early_steps']}/{result['fixed_steps']} steps, "
                      f"{result['early_wall_s']:.2f}/{result['fixed_wall_s']:.2f} s", flush=True)
    steps_fixed = sum(r["fixed_steps"] for r in rows)
    steps_early = sum(r["early_steps"] for r in rows)
    summary = {
        "aero": args.aero, "speeds": args.speeds, "alpha0": alpha0, "h0": h0, "t_end": args.t_end,
        "runs": len(rows), "wall_fixed_s": wall["fixed"], "wall_early_s": wall["early"],
        "wall_ratio_early_over_fixed": wall["early"] / wall["fixed"],
        "steps_ratio_early_over_fixed": steps_early / steps_fixed,
        "labels_agree": sum(r["fixed_label"] == r["early_label"] for r in rows),
        "disagreements": [r for r in rows if r["fixed_label"] != r["early_label"]],
        "rows": rows,
    }
    write_text(OUT / f"basin_early_stop_{args.aero}.json", json.dumps(summary, indent=1) + "\n")
    print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
