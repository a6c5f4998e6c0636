"""The early stop in the sweeps: where a sweep run stops, and whether its numbers change.

For each speed, the workflow's run (``workflow.sweeps.Sweeps.run_config``: the default
config, one branch, the sweep's t_end) is made once to ``t_end`` without the early stop. The
stopped run is the same run cut where :class:`solver.settling.SettleDetector` stops it: the
detector reads only the accepted samples, so a run made with ``numerics.settle_stop`` is
the first samples of the full run, bit for bit (``--check U`` makes one such run and
compares). Both records go through the response analysis
(:func:`analysis.response.response.analyse_run`, the summary's numbers); the script reports
the stop time, the steps saved and the numbers of both.

    python benchmarks/sweep_settle_stop.py --aero uvlm --speeds 19 22 27 32 --branch -1 --check 32
    python benchmarks/sweep_settle_stop.py --aero strip --speeds 16.5 18 19.5 21 22.5 24 --t-end 10

Writes benchmarks/out/sweep_settle_stop_<aero>.json.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
from pathlib import Path

import numba
import numpy as np
import xarray as xr

from analysis.response.response import analyse_run
from solver import simulate
from solver.cli.simulate import run_settings
from solver.io import json_safe, write_text
from solver.settling import SettleDetector
from workflow import sweeps
from workflow.sweeps import Run, Sweeps

ROOT = Path(__file__).resolve().parents[1]
OUT = Path(__file__).resolve().parent / "out"
#: Summary numbers compared (analysis.response.response.RunAnalysis.as_dict).
NUMBERS = ("regime", "period_number", "branch_sign", "mean_alpha", "mean_h", "alpha_max", "alpha_min", "h_max",
           "h_min", "frequency", "settled", "zero_one_K", "aperiodic_until")


def stop_index(ds: xr.Dataset, params) -> tuple[int, str]:
    """Samples the early stop keeps of the full run ``ds`` (the solver's detector, fed sample
    by sample as :func:`solver.coupled.simulate` feeds it), and its reason ("" if none)."""
    n = params.numerics
    detector = SettleDetector(n.settle_tolerance, n.settle_cycles, n.settle_window, n.settle_min_time,
                              float(ds.attrs["dt"]))
    time = np.asarray(ds["time"].values, dtype=np.float64)
    x = np.stack([np.asarray(ds[v].values, dtype=np.float64) for v in ("h", "h_dot", "alpha", "alpha_dot")], axis=1)
    for count in range(2, time.size + 1):
        if detector.update(time, x, count):
            return count, detector.reason
    return time.size, ""


def numbers(ds: xr.Dataset) -> dict:
    result = analyse_run(ds).as_dict()
    return {k: result.get(k, math.nan) for k in NUMBERS}


def relative_change(a, b) -> float | None:
    if isinstance(a, str) or isinstance(b, str):
        return None
    if not (math.isfinite(a) and math.isfinite(b)):
        return None
    return abs(b - a) / max(abs(a), 1e-300)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--aero", choices=("strip", "uvlm"), default="uvlm")
    parser.add_argument("--speeds", nargs="+", type=float, default=[19.0, 22.0, 27.0, 32.0], help="m/s")
    parser.add_argument("--branch", type=int, choices=(1, -1), default=-1, help="sign of the initial pitch")
    parser.add_argument("--t-end", type=float, default=20.0, help="s (the coarse sweep's; 40 for the refinement)")
    parser.add_argument("--check", nargs="*", type=float, default=[], help="speeds also run with the early stop")
    args = parser.parse_args()
    numba.set_num_threads(1)
    sw = Sweeps(sweeps.load_config_files([ROOT / "config" / "config.yaml", ROOT / "config" / "workflow.yaml"]))
    rows = []
    for U in args.speeds:
        run = Run(args.aero, U, args.branch * sw.pitch0, sw.plunge0, 0.0, sw.k2_0, args.t_end)
        settings = run_settings(sw.run_config(run))
        cpu0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime
        full = simulate(**settings)
        cpu = resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu0
        keep, reason = stop_index(full, settings["params"])
        stopped = full.isel(time=slice(0, keep))
        row = {"U": U, "branch": args.branch, "t_end": args.t_end, "full_steps": int(full.sizes["time"] - 1),
               "stopped_steps": keep - 1, "stop_time": float(stopped["time"].values[-1]), "reason": reason,
               "full_cpu_s": cpu, "full": numbers(full), "stopped": numbers(stopped)}
        row["steps_saved"] = 1.0 - row["stopped_steps"] / row["full_steps"]
        row["changes"] = {k: relative_change(row["full"][k], row["stopped"][k]) for k in NUMBERS}
        row["same_regime"] = row["full"]["regime"] == row["stopped"]["regime"]
        if U in args.check:
            real = simulate(**{**settings, "params": settings["params"].updated({"numerics.settle_stop": True})})
            row["check_prefix_bit_for_bit"] = bool(
                real.sizes["time"] == keep and all(np.array_equal(real[v].values, stopped[v].values)
                                                   for v in ("time", "h", "h_dot", "alpha", "alpha_dot")))
        rows.append(row)
        print(f"U={U:g} branch {args.branch:+d}: {row['full']['regime']} -> {row['stopped']['regime']}, stop at "
              f"{row['stop_time']:.3f} s ({reason or 'not settled'}), {row['steps_saved']:.0%} of "
              f"{row['full_steps']} steps saved, full run {cpu:.1f} CPU s; largest relative change "
              f"{max((v for v in row['changes'].values() if v is not None), default=0.0):.2e}"
              + (f"; prefix check {row['check_prefix_bit_for_bit']}" if "check_prefix_bit_for_bit" in row else ""),
              flush=True)
    total_full = sum(r["full_steps"] for r in rows)
    total_stopped = sum(r["stopped_steps"] for r in rows)
    summary = {"aero": args.aero, "branch": args.branch, "t_end": args.t_end, "runs": len(rows),
               "steps_full": total_full, "steps_stopped": total_stopped,
               "steps_saved": 1.0 - total_stopped / total_full,
               "same_regime": sum(r["same_regime"] for r in rows), "rows": rows}
    write_text(OUT / f"sweep_settle_stop_{args.aero}.json", json.dumps(json_safe(summary), indent=1) + "\n")
    print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
