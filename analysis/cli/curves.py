"""``python -m analysis curve | curve-points``: two-parameter bifurcation curves of the wing.

- ``curve --kind hopf --parameter rho --values 1.225 1.1 1.0 --start 18.15 --aero strip
  --out results/analysis/curves/rho/hopf-strip.nc``: the curve of ``--kind`` (``pitchfork``,
  ``hopf``, ``restabilisation``, ``doubling``, ``fold``: the large LCO's) in the plane (U,
  ``--parameter``) through
  ``--values`` (:mod:`analysis.wing.curves`); ``doubling`` needs the Hopf curve
  (``--hopf HOPF.nc``) of the same wing and model. ``--hold-divergence-speed 19`` recalibrates
  the elastic axis at each value so that the static divergence stays there (the readings
  study's rule, :func:`analysis.paper.sensitivity.calibrate_elastic_axis`).
- ``curve-points --curves A.nc B.nc ... --json OUT.json``: the codim-2 points the curves
  bracket, and where each curve passes the paper's speed for it (U_H 21.4 m/s, the first
  doubling 25 m/s, static again at 32 m/s: ``analysis/paper/paper.yaml``).
"""

from __future__ import annotations

import argparse
import math
from typing import Callable

import xarray as xr

from solver import Parameters
from solver.cli import output_path
from solver.io import write_dataset

from ..paper.reproduction import paper_values
from ..paper.sensitivity import calibrate_elastic_axis
from ..wing.curves import (
    CURVE_KINDS,
    codim_two_points,
    doubling_curve,
    equilibrium_curve,
    fold_curve,
    speed_crossings,
)
from .stability import emit_json, log_progress, wing_parameters

#: The paper's speed (a key of ``paper.yaml``) that each curve is compared with: where the curve
#: passes it, the wing shows that number of the paper (the paper gives no speed for the large
#: LCO's fold).
PAPER_SPEEDS = {"hopf": "hopf_speed", "doubling": "period_doubling_speed", "restabilisation": "static_stable_at",
                "pitchfork": "divergence_speed"}


def wing_factory(args: argparse.Namespace) -> Callable[[float], Parameters]:
    """``p -> Parameters`` of the wing at each value of the curve's parameter: the default
    with ``--param`` changes and ``parameter = p``, its elastic axis recalibrated where
    ``--hold-divergence-speed`` is given."""
    base = wing_parameters(args.param)
    hold = args.hold_divergence_speed

    def wing_at(p: float) -> Parameters:
        params = base.updated({args.parameter: p})
        if hold is None:
            return params
        # rounded to 1e-12 m, as the readings study stores it, so that the stored value rebuilds the wing
        return params.updated({"x_ea": round(calibrate_elastic_axis(params, args.aero, hold), 12)})

    return wing_at


def cmd_curve(args: argparse.Namespace) -> int:
    if args.hold_divergence_speed is not None and not (math.isfinite(args.hold_divergence_speed)
                                                       and 0 < args.hold_divergence_speed <= 100):
        raise ValueError(f"--hold-divergence-speed must be a speed in (0, 100] m/s, got {args.hold_divergence_speed}")
    if args.kind == "doubling" and not args.hopf:
        raise ValueError("--kind doubling needs --hopf HOPF.nc (the Hopf curve of the same wing, model and parameter)")
    if args.kind != "doubling" and args.start is None:
        raise ValueError(f"--kind {args.kind} needs --start U (m/s): the first point's speed guess")
    wing_at = wing_factory(args)
    if args.kind == "doubling":
        hopf = xr.load_dataset(args.hopf)
        if hopf.attrs.get("curve") != "hopf" or hopf.attrs.get("parameter") != args.parameter:
            raise ValueError(f"--hopf {args.hopf} is not a Hopf curve in {args.parameter} (curve "
                             f"{hopf.attrs.get('curve')!r}, parameter {hopf.attrs.get('parameter')!r})")
        ds = doubling_curve(wing_at, args.parameter, args.values, aero=args.aero, hopf=hopf, width=args.width,
                            tol=args.tol, log=log_progress)
    elif args.kind == "fold":
        ds = fold_curve(wing_at, args.parameter, args.values, aero=args.aero, start=args.start, width=args.width,
                        log=log_progress)
    else:
        ds = equilibrium_curve(wing_at, args.parameter, args.values, args.kind, aero=args.aero, start=args.start,
                               width=args.width, tol=args.tol, log=log_progress)
    if args.hold_divergence_speed is not None:
        ds.attrs["held_divergence_speed"] = args.hold_divergence_speed
        ds.attrs["held_divergence_speed_note"] = ("x_ea recalibrated at each value so that the static divergence "
                                                  "speed stays here (m s-1)")
    write_dataset(ds, args.out)
    log_progress(f"wrote {args.out}: {ds.sizes['point']} points, {ds.attrs['status']} ({ds.attrs['status_reason'][:200]}), "
         f"{ds.attrs['total_cpu_time']:.1f} CPU s")
    return 0


def curve_points(curves: list[xr.Dataset], tol: float = 0.01) -> dict:
    """The codim-2 points of each parameter's curves (:func:`codim_two_points`, per model) and
    where each curve passes the paper's speed for it (``crossings``: the parameter values)."""
    paper = paper_values()
    groups: dict[tuple[str, str], dict[str, xr.Dataset]] = {}
    crossings = []
    for ds in curves:
        key = (ds.attrs["parameter"], ds.attrs["aero_model"])
        groups.setdefault(key, {})[ds.attrs["curve"]] = ds
        if ds.attrs["curve"] not in PAPER_SPEEDS:
            continue
        speed = float(paper[PAPER_SPEEDS[ds.attrs["curve"]]])
        crossings.append({"parameter": key[0], "aero": key[1], "curve": ds.attrs["curve"], "paper_speed": speed,
                          "values": speed_crossings(ds, speed), "status": ds.attrs["status"],
                          "range": [float(ds[key[0]].min()), float(ds[key[0]].max())] if ds.sizes["point"] else []})
    points = [dict(point, aero=aero) for (_, aero), group in groups.items()
              for point in codim_two_points(group, tol=tol)]
    return {"codim_two_points": points, "paper_speed_crossings": crossings}


def cmd_curve_points(args: argparse.Namespace) -> int:
    emit_json(curve_points([xr.load_dataset(p) for p in args.curves], tol=args.tol), args.json)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``curve`` and ``curve-points`` to ``python -m analysis``."""
    p = sub.add_parser("curve", help="a two-parameter bifurcation curve of the wing in (U, PARAMETER) -> netCDF")
    p.add_argument("--kind", choices=CURVE_KINDS, required=True, help="which bifurcation to follow")
    p.add_argument("--parameter", required=True, metavar="KEY",
                   help="the second parameter: a numeric top-level config key (k_alpha2, rho, x_alpha, m_total, ...)")
    p.add_argument("--values", nargs="+", type=float, required=True, metavar="P",
                   help="its values, in increasing or decreasing order (its own unit)")
    p.add_argument("--aero", choices=("uvlm", "strip"), default="strip")
    p.add_argument("--start", type=float, metavar="U", help="speed guess of the first point (m/s; not for doubling)")
    p.add_argument("--hopf", metavar="HOPF.nc", help="the Hopf curve of the same wing (doubling)")
    p.add_argument("--width", type=float, default=0.5,
                   help="half-width of the bracket about the predicted speed (m/s, default 0.5)")
    p.add_argument("--tol", type=float, default=0.01, help="bracket width of each located speed (m/s, default 0.01)")
    p.add_argument("--hold-divergence-speed", dest="hold_divergence_speed", type=float, metavar="U_S",
                   help="recalibrate x_ea at each value so that the static divergence speed stays U_S (m/s)")
    p.add_argument("--param", action="append", metavar="KEY=VALUE",
                   help="wing parameter change KEY=VALUE (dotted config keys), repeatable")
    p.add_argument("--out", type=output_path, required=True, metavar="FILE.nc")
    p.set_defaults(func=cmd_curve)

    p = sub.add_parser("curve-points", help="codim-2 points of curves and where they pass the paper's speeds (JSON)")
    p.add_argument("--curves", nargs="+", required=True, metavar="CURVE.nc", help="python -m analysis curve outputs")
    p.add_argument("--tol", type=float, default=0.01,
                   help="speed gap (m/s) under which the Hopf counts as meeting the pitchfork (default 0.01)")
    p.add_argument("--json", type=output_path, metavar="OUT.json", help="also write the JSON here")
    p.set_defaults(func=cmd_curve_points)
