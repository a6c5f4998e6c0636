"""Standard error of Benettin's exponent against its renormalisation settings.

One Benettin run of the coupled wing at ``--U`` (``analysis.wing.chaos.wing_lyapunov``) with
a short transient, the finest interval and every renormalisation kept as its own segment
gives the log growth ``ln(d_k / d0)`` of each interval. In the linear regime (the
separation stays ~d0 exp(lambda interval), 1e-6 m), renormalising every ``m`` intervals
gives the sum of ``m`` consecutive log growths (the twin's direction is kept, only its
size reset), so every coarser setting is read off the same record without rerunning:

- ``interval`` = m x the base interval;
- ``transient``: the averaging starts later (the first intervals dropped; the 10
  alignment intervals follow the transient);
- ``renormalisations`` x ``interval`` = the averaged time;
- ``segments``: its split for the standard error std / sqrt(segments).

For each setting the script prints the exponent, its standard error, the cost in
simulated seconds (transient + (10 + renormalisations) interval, twice: reference and
twin) and the exponent's change against the longest window.

    python benchmarks/benettin_error.py --aero strip --U 21 24
    python benchmarks/benettin_error.py --aero uvlm --U 24 --window 21

``--files`` reads the workflow's Benettin jobs instead (``results/analysis/lyapunov/
benettin_U~*.nc``, no run): a window of the first ``k`` of a job's segments, with ``k``
segments, has exactly those segments (the same reference, twin and renormalisations), so each
job's exponent and standard error with ``k / segments`` of its renormalisations are read off
its ``segment_exponents``, with the change in units of the job's own standard error.

    python benchmarks/benettin_error.py --files results/analysis/lyapunov/benettin_U~*.nc

Writes benchmarks/out/benettin_error_<aero>.json.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
from pathlib import Path

import numba
import numpy as np

from analysis.wing.chaos import wing_lyapunov
from solver import Parameters
from solver.io import json_safe, write_text

OUT = Path(__file__).resolve().parent / "out"
ALIGNMENT = 10


def cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def estimate(growth: np.ndarray, base: float, *, skip: int, every: int, count: int, segments: int) -> dict:
    """Exponent and standard error of the setting: averaging starts after ``skip`` base
    intervals, ``count`` renormalisations of ``every`` base intervals, ``segments``."""
    used = growth[skip:skip + every * count]
    if used.size < every * count:
        return {}
    per = used.reshape(count, every).sum(axis=1)  # log growth per (coarser) interval
    interval = every * base
    parts = np.array_split(per, segments)
    exponents = np.array([p.sum() / (p.size * interval) for p in parts])
    std = float(np.std(exponents, ddof=1))
    return {"exponent": float(per.sum() / (count * interval)), "standard_error": std / math.sqrt(segments),
            "interval": interval, "renormalisations": count, "segments": segments,
            "largest_interval_growth": float(np.max(per))}


def read_off_jobs(paths: list[str]) -> dict:
    """Each Benettin job's exponent over the first k of its segments (``--files``)."""
    import xarray as xr

    results = {}
    for path in paths:
        ds = xr.open_dataset(path)
        benettin = json.loads(ds.attrs["parameters"])["benettin"]
        segments = np.asarray(benettin["segment_exponents"])
        per_segment = benettin["n_renormalisations"] // segments.size
        rows = []
        for k in range(3, segments.size + 1):
            mean, se = float(segments[:k].mean()), float(segments[:k].std(ddof=1) / math.sqrt(k))
            rows.append({"renormalisations": k * per_segment, "segments": k, "exponent": mean, "standard_error": se,
                         "change_in_job_se": (mean - benettin["exponent"]) / benettin["standard_error"]})
        U = float(ds["U"].values.ravel()[0])
        results[f"{U:g}"] = {"exponent": benettin["exponent"], "standard_error": benettin["standard_error"],
                             "rows": rows}
        print(f"U = {U:g} m/s: {benettin['exponent']:+.3f} +- {benettin['standard_error']:.2f} 1/s; "
              + "; ".join(f"{r['renormalisations']}: {r['exponent']:+.3f} +- {r['standard_error']:.2f} "
                          f"({r['change_in_job_se']:+.2f} SE)" for r in rows if r["segments"] in (4, 5, 6)))
    return results


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--aero", choices=("strip", "uvlm"), default="strip")
    parser.add_argument("--U", nargs="+", type=float, default=[21.0, 24.0], help="m/s")
    parser.add_argument("--transient", type=float, default=1.0, help="s before the twin is made")
    parser.add_argument("--interval", type=float, default=0.1, help="s, the base interval")
    parser.add_argument("--window", type=float, default=40.0, help="s of renormalised record after alignment")
    parser.add_argument("--files", nargs="+", metavar="BENETTIN_U.nc", help="read off these jobs instead of running")
    args = parser.parse_args()
    if args.files:
        OUT.mkdir(exist_ok=True)
        path = OUT / "benettin_error_jobs.json"
        write_text(str(path), json.dumps(json_safe({"args": vars(args), "results": read_off_jobs(args.files)}),
                                         indent=2) + "\n")
        print(f"wrote {path}")
        return 0
    numba.set_num_threads(1)
    params = Parameters()
    results = {}
    for U in args.U:
        n = int(round(args.window / args.interval))
        cpu = cpu_seconds()
        record = wing_lyapunov(params, U, aero=args.aero, initial_state=None, transient=args.transient,
                               interval=args.interval, n_renormalisations=n, n_segments=n, alignment=ALIGNMENT)
        spent = cpu_seconds() - cpu
        base = record.renormalisation_interval
        growth = record.segment_exponents * base  # ln(d_k / d0) of each base interval
        rows = []
        skips = sorted({0, int(round(4.0 / base))})
        for skip in skips:  # extra transient (s) = skip * base
            for every in (1, 2, 5):
                for window in (5.0, 10.0, 15.0, 20.0, 30.0, 40.0):
                    count = int(round(window / (every * base)))
                    for segments in (5, 10, 20):
                        if count < segments:
                            continue
                        row = estimate(growth, base, skip=skip, every=every, count=count, segments=segments)
                        if not row:
                            continue
                        transient = args.transient + skip * base
                        row.update(transient=transient, window=window,
                                   simulated_s=transient + 2 * (ALIGNMENT * row["interval"] + window))
                        rows.append(row)
        longest = max(rows, key=lambda r: (r["window"], -r["transient"]))
        for row in rows:
            row["change_vs_longest"] = row["exponent"] - longest["exponent"]
        results[f"{U:g}"] = {"cpu_s": spent, "base_interval": base, "log_growth": growth.tolist(), "rows": rows,
                             "longest": longest}
        print(f"U = {U:g} m/s ({args.aero}): {spent:.0f} CPU s for {args.transient + 2 * (ALIGNMENT * base + n * base):.0f} "
              f"simulated s; longest window {longest['window']:g} s: {longest['exponent']:.4f} "
              f"+- {longest['standard_error']:.4f} 1/s", flush=True)
        print("  transient interval window segments  exponent   SE    change  simulated_s")
        for row in rows:
            if row["segments"] == 10 or row["window"] == 15.0:
                print(f"  {row['transient']:8.1f} {row['interval']:8.2f} {row['window']:6.0f} {row['segments']:6d}"
                      f"  {row['exponent']:+8.4f} {row['standard_error']:7.4f} {row['change_vs_longest']:+7.4f}"
                      f"  {row['simulated_s']:6.1f}")
    OUT.mkdir(exist_ok=True)
    path = OUT / f"benettin_error_{args.aero}.json"
    write_text(str(path), json.dumps(json_safe({"args": vars(args), "results": results}), indent=2) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
