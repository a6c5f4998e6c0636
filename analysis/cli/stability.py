"""``python -m analysis equilibria | stability | floquet``: branches, spectra, bifurcation speeds, orbits.

- ``equilibria --aero uvlm --speeds 10 12 ... --out results/analysis/equilibria.nc``
  continuation of the steady equilibria, the pitchfork, both mirror branches, and the
  one-step-map stability of each equilibrium on the speed grid (``--no-stability`` skips it;
  ``--locate`` refines the bifurcation speeds the grid brackets, as attributes).
- ``stability --aero uvlm --U 22 --branch upper``: the leading eigenvalues (JSON).
  ``stability --aero uvlm --locate pitchfork|flutter|hopf|restabilisation --low 18 --high 20``:
  the speed where the branch loses (regains) stability, to ``--tol`` m/s (JSON).
- ``floquet --system vdp --p 0.2`` / ``--system rossler --c 2.5 [--pd LOW HIGH] [--returns 2]`` /
  ``--system wing --U 24 [--aero uvlm] [--pd LOW HIGH]``: a periodic orbit by shooting, its
  period and Floquet multipliers (JSON); ``--pd`` locates a period doubling in the range
  (for the wing: of the orbit found at ``--U``, continued in U). ``--switch-at U1`` (the
  wing) continues the period-1 orbit found at ``--U`` to ``U1``, past its doubling, and
  switches onto the period-2 orbit born there; ``--pd`` then follows that branch (the
  second doubling).

Parameters of the wing are changed with ``--param KEY=VALUE`` (dotted config keys, e.g.
``--param k_alpha2=300``). Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Sequence

import numpy as np

from solver import Parameters
from solver.cli import output_path
from solver.io import json_safe, write_dataset, write_text

from ..dynamics.bifurcation_models import RosslerFlow, VanDerPolType
from ..dynamics.models import VectorState
from ..stability.periodic import FlowPeriodMap, approach_orbit, continue_with_halving, locate_period_doubling, shoot
from ..wing.curves import EQUILIBRIUM_CURVES
from ..wing.equilibria import wing_branches
from ..wing.orbits import (
    WING_PD_ORBIT_TOL,
    continue_wing_orbit,
    continue_wing_orbit_to,
    locate_wing_period_doubling,
    orbit_extent,
    wing_orbit,
    wing_period_two,
)
from ..wing.stability import locate_wing_bifurcations, wing_crossing, wing_equilibria, wing_spectrum

#: (branch, eigenvalue kind, direction) of each ``stability --locate`` target.
LOCATE = {**EQUILIBRIUM_CURVES, "flutter": ("trivial", "complex", 1)}


def log_progress(message: str) -> None:
    """A progress line on stderr, so that stdout keeps only the JSON result."""
    print(message, file=sys.stderr, flush=True)


def emit_json(result: dict, path: str | None) -> None:
    """Print ``result`` as JSON and, with ``path``, write it there atomically
    (:func:`solver.io.write_text`; the folder is made if missing), so that hours of
    continuation are not lost to a missing folder and no half file looks complete."""
    text = json.dumps(json_safe(result), indent=2)
    if path:
        write_text(path, text + "\n")
    print(text)


def wing_parameters(pairs: Sequence[str] | None):
    params = Parameters()
    return params.updated(list(pairs)) if pairs else params


def cmd_equilibria(args: argparse.Namespace) -> int:
    params = wing_parameters(args.param)
    speeds = args.speeds or list(np.arange(args.U_min, args.U_max + 1e-9, args.dU))
    ds, found = wing_equilibria(params, args.aero, speeds, stability=not args.no_stability,
                                mirror_lower=False if args.all_branches else None, strict=args.strict, log=log_progress)
    if args.locate:
        if args.no_stability:
            raise ValueError("--locate needs the stability (drop --no-stability)")
        locate_wing_bifurcations(ds, params, args.aero, tol=args.tol, found=found, log=log_progress)
    write_dataset(ds, args.out)
    log_progress(f"wrote {args.out}: {dict(ds.sizes)}; pitchfork at U_s = {ds.attrs['pitchfork_speed']:.6g} m/s")
    if "missing_equilibria" in ds.attrs:
        log_progress(f"not computed: {ds.attrs['missing_equilibria']}")
    return 0


def cmd_stability(args: argparse.Namespace) -> int:
    params = wing_parameters(args.param)
    if args.locate:
        branch, kind, direction = LOCATE[args.locate]
        if args.low is None or args.high is None:
            raise ValueError("--locate needs --low and --high (m/s)")
        crossing = wing_crossing(params, aero=args.aero, branch=branch, kind=kind, low=args.low, high=args.high,
                                 grid=args.grid, tol=args.tol, direction=direction, log=log_progress)
        emit_json({"aero": args.aero, "target": args.locate, "branch": branch, "kind": kind, "tol": args.tol,
               **crossing.as_dict()}, args.json)
        return 0
    if args.U is None:
        raise ValueError("give --U (m/s), or --locate with --low/--high")
    x = np.zeros(2)
    if args.branch != "trivial":
        x = wing_branches(params, args.aero, U_max=args.U + 1.0).equilibrium(args.branch, args.U)
        if x is None:
            raise ValueError(f"branch {args.branch!r} does not exist at U = {args.U} m/s")
    spectrum, info = wing_spectrum(params, args.U, aero=args.aero, x_guess=x, n_eigs=args.n_eigs)
    emit_json({"aero": args.aero, "U": args.U, "branch": args.branch, "h_map": info.x[0], "alpha_map": info.x[2],
           **spectrum.as_dict()}, args.json)
    return 0


def cmd_floquet(args: argparse.Namespace) -> int:
    if args.system == "wing":
        if args.U is None:
            raise ValueError("--system wing needs --U (m/s)")
        params = wing_parameters(args.param)
        if args.pd and not (args.pd[0] < args.pd[1]):
            raise ValueError(f"--pd needs LOW < HIGH (m/s), got {args.pd}")
        if args.continue_to is not None and (args.switch_at is not None or args.returns not in (None, 1)):
            raise ValueError(f"--continue-to follows the period-1 orbit: leave out --switch-at and set --returns "
                             f"to 1, got --switch-at {args.switch_at} --returns {args.returns}")
        if args.continue_to is not None and not (0 < args.continue_to <= 100):
            raise ValueError(f"--continue-to must be a speed in (0, 100] m/s, got {args.continue_to}")
        if args.switch_at is not None and args.returns not in (None, 1):
            raise ValueError(f"--switch-at starts from the period-1 orbit: --returns must be 1 or left out, "
                             f"got {args.returns}")
        if not (args.orbit_tol > 0):
            raise ValueError(f"--orbit-tol must be a scaled residual > 0, got {args.orbit_tol}")
        orbit, period_map = wing_orbit(params, args.U, aero=args.aero,
                                       transient=8.0 if args.transient is None else args.transient,
                                       returns=1 if args.switch_at is not None else args.returns,
                                       multipliers=args.multipliers, log=log_progress)
        switched = {}
        if args.switch_at is not None:
            first = {args.U: (orbit, period_map)}
            continue_with_halving(first, args.switch_at,
                                  lambda entry, U: continue_wing_orbit(*entry, params, U, aero=args.aero,
                                                                       multipliers=args.multipliers, log=log_progress),
                                  log=log_progress)
            switched = {"switched_from": {"U": args.U, "period_one": first[args.switch_at][0].as_dict()}}
            orbit, period_map = wing_period_two(*first[args.switch_at], params, aero=args.aero,
                                                multipliers=args.multipliers, log=log_progress)
        result = {"system": "wing", "aero": args.aero, "U": orbit.parameter, **orbit.as_dict(), **switched}
        # The doubling's orbits join `known`, so that --continue-to starts from the nearest of them.
        known = {float(orbit.parameter): (orbit, period_map)}
        if args.pd:
            crossing, orbits = locate_wing_period_doubling(
                orbit, period_map, params, args.pd[0], args.pd[1], aero=args.aero,
                tol=0.01 if args.tol is None else args.tol, grid=args.grid, secant=not args.no_secant,
                orbit_tol=args.orbit_tol, multipliers=args.multipliers, known=known, log=log_progress)
            result["period_maps_by_phase"] = _phase_totals(orbits.values())
            result["period_doubling"] = crossing.as_dict()
            result["orbits"] = {f"{U:g}": o.as_dict() for U, o in sorted(orbits.items())}
        if args.continue_to is not None:
            # A continuation that fails is a result of its own: the doubling located above stands.
            try:
                far, far_map = continue_wing_orbit_to(known, params, args.continue_to, aero=args.aero,
                                                      multipliers=args.multipliers, log=log_progress)
                result["continued"] = {"U": far.parameter, **far.as_dict(), **orbit_extent(far, far_map)}
            except RuntimeError as exc:  # ShootingFailure after the step halvings, or the solver's
                result["continued"] = {"U": args.continue_to, "error": f"{type(exc).__name__}: {exc}"}
                log_progress(f"continuation to {args.continue_to:g} m/s failed: {exc}")
        emit_json(result, args.json)
        return 0
    if args.system == "vdp":
        make, value, section, direction, start = (lambda p: VanDerPolType(p)), args.p, 1, -1, [0.5, 0.0]
    else:
        make, value, section, direction, start = (lambda c: RosslerFlow(c)), args.c, 1, 1, [1.0, 1.0, 0.0]
    flow = make(value)
    near, period, _ = approach_orbit(flow, VectorState(0.0, start), section=section, direction=direction,
                                     sample=0.01, transient=args.transient or 300.0, returns=args.returns)
    period_map = FlowPeriodMap(flow, near)
    orbit = shoot(period_map, period_map.scaled(near), period, section=section, tol=1e-11, parameter=value)
    result = {"system": args.system, "parameter": value, **orbit.as_dict()}
    if args.pd:
        orbits = {value: orbit}

        def orbit_at(p: float):
            nearest = orbits[min(orbits, key=lambda q: abs(q - p))]
            pm = FlowPeriodMap(make(p), VectorState(0.0, nearest.x))
            orbits[p] = shoot(pm, nearest.x, nearest.period, section=section, tol=1e-11, parameter=p)
            return orbits[p]

        grid = args.grid if args.grid is not None else list(np.linspace(args.pd[0], args.pd[1], 6)[1:-1])
        crossing = locate_period_doubling(orbit_at, args.pd[0], args.pd[1], tol=1e-7 if args.tol is None else args.tol,
                                          grid=grid)
        result["period_doubling"] = crossing.as_dict()
    emit_json(result, args.json)
    return 0


def _phase_totals(orbits) -> dict[str, int]:
    """Period maps by phase summed over the orbits (``PeriodicOrbit.counts``)."""
    totals: dict[str, int] = {}
    for orbit in orbits:
        for phase, count in orbit.counts.items():
            totals[phase] = totals.get(phase, 0) + count
    return totals


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``equilibria``, ``stability`` and ``floquet`` to ``python -m analysis``."""
    param_help = "wing parameter change KEY=VALUE (dotted config keys), repeatable"

    p = sub.add_parser("equilibria", help="static branches (continuation, pitchfork, branch switching) "
                                          "and their one-step-map stability -> netCDF")
    p.add_argument("--aero", choices=("uvlm", "strip"), default="uvlm")
    p.add_argument("--speeds", nargs="+", type=float, metavar="U", help="speeds (m/s); default the U range")
    p.add_argument("--U-min", dest="U_min", type=float, default=10.0, help="m/s (default 10)")
    p.add_argument("--U-max", dest="U_max", type=float, default=34.0, help="m/s (default 34)")
    p.add_argument("--dU", type=float, default=2.0, help="m/s (default 2)")
    p.add_argument("--no-stability", action="store_true", help="branches only, no spectra")
    p.add_argument("--all-branches", action="store_true",
                   help="compute the lower branch's spectra too (default for uvlm: mirror the upper branch)")
    p.add_argument("--locate", action="store_true",
                   help="also refine the pitchfork, trivial-branch flutter, Hopf and restabilisation speeds "
                        "bracketed by the grid (attributes; a few spectra each)")
    p.add_argument("--tol", type=float, default=0.01, help="bracket width of --locate (m/s, default 0.01)")
    p.add_argument("--strict", action="store_true",
                   help="stop (exit 2) at the first equilibrium that cannot be found, instead of leaving it "
                        "not computed (stable = -1) and naming it in the attribute missing_equilibria")
    p.add_argument("--param", action="append", metavar="KEY=VALUE", help=param_help)
    p.add_argument("--out", type=output_path, default="results/analysis/equilibria.nc", metavar="FILE.nc")
    p.set_defaults(func=cmd_equilibria)

    p = sub.add_parser("stability", help="leading eigenvalues of an equilibrium, or a bifurcation speed (JSON)")
    p.add_argument("--aero", choices=("uvlm", "strip"), default="uvlm")
    p.add_argument("--U", type=float, help="speed (m/s)")
    p.add_argument("--branch", choices=("trivial", "upper", "lower"), default="trivial")
    p.add_argument("--n-eigs", dest="n_eigs", type=int, default=4, help="eigenvalues for Arnoldi (default 4)")
    p.add_argument("--locate", choices=sorted(LOCATE), help="bifurcation speed to locate")
    p.add_argument("--low", type=float, help="lower end of the speed bracket (m/s)")
    p.add_argument("--high", type=float, help="upper end of the speed bracket (m/s)")
    p.add_argument("--grid", nargs="+", type=float, help="speeds inside the bracket to scan first (m/s)")
    p.add_argument("--tol", type=float, default=0.01, help="bracket width of the located speed (m/s, default 0.01)")
    p.add_argument("--param", action="append", metavar="KEY=VALUE", help=param_help)
    p.add_argument("--json", type=output_path, metavar="OUT.json", help="also write the JSON here")
    p.set_defaults(func=cmd_stability)

    p = sub.add_parser("floquet", help="periodic orbit by shooting, period and Floquet multipliers (JSON)")
    p.add_argument("--system", choices=("wing", "vdp", "rossler"), required=True)
    p.add_argument("--U", type=float, help="wing speed (m/s)")
    p.add_argument("--aero", choices=("uvlm", "strip"), default="uvlm")
    p.add_argument("--p", type=float, default=0.2, help="van der Pol-type parameter (default 0.2)")
    p.add_argument("--c", type=float, default=2.5, help="Rossler c (a = b = 0.2; default 2.5)")
    p.add_argument("--returns", type=int, default=None,
                   help="section returns per period (period-k orbit; default: found from the repeating section points)")
    p.add_argument("--transient", type=float, default=None,
                   help="time marched before shooting (wing default 8 s, flows 300)")
    p.add_argument("--pd", nargs=2, type=float, metavar=("LOW", "HIGH"),
                   help="locate a period doubling of the orbit's branch in this parameter range "
                        "(the wing: speeds in m/s, the orbit found at --U and continued)")
    p.add_argument("--grid", nargs="+", type=float, metavar="P",
                   help="parameters inside the --pd range to continue through first, in order, until the "
                        "multiplier has passed -1 (default: the wing none, the flows 4 evenly spaced)")
    p.add_argument("--switch-at", dest="switch_at", type=float, metavar="U",
                   help="the wing: continue the period-1 orbit found at --U to this speed (m/s), past its period "
                        "doubling, and switch onto the period-2 orbit born there (its -1 eigenvector); --pd then "
                        "follows the period-2 branch")
    p.add_argument("--continue-to", dest="continue_to", type=float, metavar="U",
                   help="the wing: continue the period-1 orbit found at --U (after any --pd) to "
                        "this speed (m/s) in steps of at most 0.5 m/s, stable or not, and report it under "
                        "'continued' with its Floquet multipliers and its pitch and plunge extremes")
    p.add_argument("--tol", type=float, default=None,
                   help="parameter tolerance of --pd (default 1e-7 for the flows, 0.01 m/s for the wing)")
    p.add_argument("--orbit-tol", dest="orbit_tol", type=float, default=WING_PD_ORBIT_TOL,
                   help="the wing's --pd: shooting tolerance (scaled residual) of the continued orbits "
                        f"(default {WING_PD_ORBIT_TOL:g}; see WING_PD_ORBIT_TOL)")
    p.add_argument("--multipliers", choices=("ritz", "arnoldi"), default="ritz",
                   help="the wing's Newton-Picard multipliers: Rayleigh-Ritz on the Newton subspace (default; "
                        "ARPACK if its eigen-residual stays above 1e-6) or ARPACK from scratch")
    p.add_argument("--no-secant", dest="no_secant", action="store_true",
                   help="the wing's --pd: start each continued orbit from the nearest one, not from the secant "
                        "through the two nearest")
    p.add_argument("--param", action="append", metavar="KEY=VALUE", help=param_help)
    p.add_argument("--json", type=output_path, metavar="OUT.json", help="also write the JSON here")
    p.set_defaults(func=cmd_floquet)
