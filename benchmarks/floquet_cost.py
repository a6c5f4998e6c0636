"""Where the period-doubling job's period maps go, and what the repeat cuts buy.

One period doubling of the wing's LCO branch (``locate_wing_period_doubling``: an orbit at
``--U``, continued to the bracket's ends and refined by Brent to ``--tol`` m/s) is located
once per variant, in this process, from the same first orbit (shot once, at the strictest
orbit tolerance, outside the comparison). For each variant the script reports the period
maps by phase (``PeriodicOrbit.counts``: ``residual``, ``subspace``, ``newton``,
``picard``, ``multipliers``), split into the first orbit's multipliers, the continuation to
the bracket's points and the Brent points, the Newton iterations per orbit, the CPU
seconds, and the located speed against the baseline's (the issue's bar: 0.02 m/s).

Variants (cumulative levers are named by ``+``):

- ``baseline``: the previous defaults (orbit tolerance 1e-9, ARPACK multipliers, the nearest
  orbit as the start);
- ``ritz``: multipliers by Rayleigh--Ritz on the Newton--Picard subspace;
- ``secant``: the start on the secant through the two nearest orbits;
- ``tol``: the orbit tolerance ``--orbit-tol``;
- ``all``: the three together.

    python benchmarks/floquet_cost.py --aero strip --U 19.6 --low 19.55 --high 19.75
    python benchmarks/floquet_cost.py --aero strip --method dense --variants baseline secant tol all
    python benchmarks/floquet_cost.py --aero uvlm --U 21.5 --low 21.3 --high 21.7 --variants all
    python benchmarks/floquet_cost.py --aero strip --tol-scan 19.66 --variants

``--tol-scan U1`` also continues the first orbit to ``U1`` (m/s, near the doubling) at a
series of orbit tolerances and reports the most negative multiplier's change against the
orbit shot to 1e-12 (ARPACK and Rayleigh--Ritz), and the slope d mu / dU between the
bracket's ends: the multiplier error that moves the located speed by ``d U`` is
``|d mu / dU| d U``.

Writes benchmarks/out/floquet_cost_<aero>_<method>.json.
"""

from __future__ import annotations

import argparse
import copy
import json
import resource
import sys
import time
from pathlib import Path

import numba
import numpy as np

from analysis.stability.periodic import attach_multipliers
from analysis.wing.orbits import continue_wing_orbit, locate_wing_period_doubling, wing_orbit
from solver import Parameters
from solver.io import json_safe, write_text

OUT = Path(__file__).resolve().parent / "out"

VARIANTS = {
    "baseline": {},
    "ritz": {"multipliers": "ritz"},
    "secant": {"secant": True},
    "tol": {"tol": None},
    "all": {"multipliers": "ritz", "secant": True, "tol": None},
}


def cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def summarise(orbits: dict, first: float, points: set[float]) -> dict:
    """Period maps by phase over the continuation (bracket and grid points, and the halving
    points on the way) and over the Brent points; Newton iterations per orbit."""
    groups: dict[str, dict[str, int]] = {"continuation": {}, "brent": {}}
    iterations = {}
    for U, orbit in orbits.items():
        if U == first:
            continue
        group = groups["continuation" if U in points else "brent"]
        for phase, count in orbit.counts.items():
            group[phase] = group.get(phase, 0) + count
        iterations[f"{U:.6f}"] = orbit.iterations
        if orbit.ritz_error is not None:
            iterations[f"{U:.6f} ritz_error"] = orbit.ritz_error
    totals = {name: sum(group.values()) for name, group in groups.items()}
    return {"by_phase": groups, "maps": totals, "total_maps": sum(totals.values()),
            "orbits": len(orbits) - 1, "newton_iterations": iterations}


def progress(line: str) -> None:
    """The continuation's orbit lines and the shooting's residuals, to stderr."""
    print(line, file=sys.stderr, flush=True)


def most_negative(orbit) -> float:
    rest = orbit.nontrivial()
    return float(np.min(rest[np.abs(rest.imag) <= 1e-9].real))


def tolerance_scan(orbit, period_map, params, args) -> dict:
    """The most negative multiplier at ``args.tol_scan`` against the orbit's tolerance."""
    options = {"aero": args.aero, "method": args.method}
    reference, ref_map = continue_wing_orbit(orbit, period_map, params, args.tol_scan, tol=1e-12, **options)
    mu_ref = most_negative(reference)
    attach_multipliers(ref_map, reference, 8, method="ritz", ritz_tol=1e-7)
    mu_ref_ritz = most_negative(reference)
    ends = [continue_wing_orbit(orbit, period_map, params, U, tol=1e-9, **options)[0] for U in (args.low, args.high)]
    slope = (most_negative(ends[1]) - most_negative(ends[0])) / (args.high - args.low)
    rows = []
    for tol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        new, new_map = continue_wing_orbit(orbit, period_map, params, args.tol_scan, tol=tol, **options)
        mu = most_negative(new)
        attach_multipliers(new_map, new, 8, method="ritz")
        row = {"tol": tol, "residual": new.residual, "iterations": new.iterations,
               "x_error": float(np.max(np.abs(new.x - reference.x))), "period_error": new.period - reference.period,
               "mu_error_arnoldi": mu - mu_ref, "mu_error_ritz": most_negative(new) - mu_ref,
               "ritz_error": new.ritz_error}
        rows.append(row)
        print(f"orbit tol {tol:.0e}: residual {new.residual:.2e} after {new.iterations} iterations, "
              f"|x - x_ref| {row['x_error']:.2e}, mu error {row['mu_error_arnoldi']:+.2e} (ARPACK), "
              f"{row['mu_error_ritz']:+.2e} (Ritz, error estimate {new.ritz_error:.1e})", flush=True)
    print(f"reference mu {mu_ref:.8f} (ARPACK), {mu_ref_ritz:.8f} (Ritz); d mu / dU = {slope:.4f} per m/s "
          f"between {args.low} and {args.high}: 0.001 m/s is a multiplier change of {abs(slope) * 1e-3:.1e}")
    return {"U": args.tol_scan, "mu_reference": mu_ref, "mu_reference_ritz": mu_ref_ritz, "slope": slope,
            "rows": rows}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--aero", choices=("strip", "uvlm"), default="strip")
    parser.add_argument("--U", type=float, default=19.6, help="m/s, the first orbit")
    parser.add_argument("--low", type=float, default=19.55, help="m/s")
    parser.add_argument("--high", type=float, default=19.75, help="m/s")
    parser.add_argument("--grid", nargs="*", type=float, default=None, help="m/s")
    parser.add_argument("--tol", type=float, default=0.01, help="m/s, the located speed's tolerance")
    parser.add_argument("--orbit-tol", dest="orbit_tol", type=float, default=1e-6,
                        help="scaled residual of the 'tol' variants (baseline 1e-9)")
    parser.add_argument("--transient", type=float, default=8.0, help="s, before the first orbit")
    parser.add_argument("--returns", type=int, default=1)
    parser.add_argument("--method", choices=("auto", "dense", "newton-picard"), default="newton-picard")
    parser.add_argument("--variants", nargs="*", choices=sorted(VARIANTS), default=list(VARIANTS))
    parser.add_argument("--tol-scan", dest="tol_scan", type=float, default=None, metavar="U1",
                        help="m/s: the multiplier's error against the orbit tolerance at this speed")
    args = parser.parse_args()
    numba.set_num_threads(1)
    params = Parameters()
    start_cpu, start_wall = cpu_seconds(), time.perf_counter()
    orbit, period_map = wing_orbit(params, args.U, aero=args.aero, transient=args.transient, returns=args.returns,
                                   method=args.method, tol=1e-9)
    first = {"cpu_s": cpu_seconds() - start_cpu, "wall_s": time.perf_counter() - start_wall,
             "counts": orbit.counts, "steps_per_period": period_map.steps, "unknowns": int(orbit.x.size),
             "multipliers": orbit.nontrivial()[:4].tolist()}
    print(f"first orbit at {args.U} m/s: {orbit.x.size} unknowns, {period_map.steps} steps per period, "
          f"maps {orbit.counts}, {first['cpu_s']:.1f} CPU s", flush=True)
    if orbit.subspace is not None:
        # the same orbit's multipliers by Rayleigh-Ritz on its subspace, against ARPACK's
        ritz = copy.copy(orbit)
        ritz.counts = {}
        attach_multipliers(period_map, ritz, 8, method="ritz")
        rest, arpack = ritz.nontrivial()[:3], orbit.nontrivial()[:3]
        first.update(ritz_multipliers=rest.tolist(), ritz_error=ritz.ritz_error, ritz_maps=ritz.counts,
                     ritz_minus_arpack=(rest - arpack).tolist())
        print(f"  Ritz on its subspace: {np.round(rest, 6)} (ARPACK {np.round(arpack, 6)}), error estimate "
              f"{ritz.ritz_error:.1e}, maps {ritz.counts}", flush=True)
    scan = tolerance_scan(orbit, period_map, params, args) if args.tol_scan is not None else None
    points = {args.low, args.high, *(args.grid or [])}
    rows = {}
    for name in args.variants:
        lever = dict(VARIANTS[name])
        options = {"method": args.method, "orbit_tol": 1e-9}
        if "tol" in lever:
            options["orbit_tol"] = args.orbit_tol
        if "multipliers" in lever:
            options["multipliers"] = lever["multipliers"]
        # the first orbit's own multipliers as the variant computes them (its state and subspace are shared)
        start = orbit
        cpu, wall = cpu_seconds(), time.perf_counter()
        crossing, orbits = locate_wing_period_doubling(start, period_map, params, args.low, args.high,
                                                       aero=args.aero, tol=args.tol, grid=args.grid, log=progress,
                                                       secant=bool(lever.get("secant")), **options)
        row = {"speed": crossing.speed, "bracket": [crossing.low, crossing.high], "options": options,
               "secant": bool(lever.get("secant")), "cpu_s": cpu_seconds() - cpu,
               "wall_s": time.perf_counter() - wall, **summarise(orbits, float(args.U), points),
               "multiplier_at_low": orbits[min(orbits)].nontrivial()[:3].tolist()}
        rows[name] = row
        print(f"{name:9s} U_PD = {crossing.speed:.5f} m/s, {row['orbits']} orbits, {row['total_maps']} maps "
              f"({row['maps']}), {row['cpu_s']:.1f} CPU s; by phase {row['by_phase']}", flush=True)
    if "baseline" in rows:
        for name, row in rows.items():
            row["speed_change"] = row["speed"] - rows["baseline"]["speed"]
            row["maps_ratio"] = row["total_maps"] / rows["baseline"]["total_maps"]
            row["cpu_ratio"] = row["cpu_s"] / rows["baseline"]["cpu_s"]
            print(f"{name:9s} speed change {row['speed_change']:+.2e} m/s, maps x{row['maps_ratio']:.3f}, "
                  f"CPU x{row['cpu_ratio']:.3f}")
    OUT.mkdir(exist_ok=True)
    path = OUT / f"floquet_cost_{args.aero}_{args.method}.json"
    write_text(str(path), json.dumps(json_safe({"args": vars(args), "first_orbit": first, "variants": rows,
                                                "tolerance_scan": scan}),
                                     indent=2) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
