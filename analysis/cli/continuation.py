"""``python -m analysis continue``: pseudo-arclength continuation of a system's periodic orbits.

``continue --system PKG.MODULE:FACTORY [--param NAME=VALUE ...] --continue NAME --from A --to B
--out BRANCH.nc`` calls ``FACTORY(dict)`` with the named float parameters (``NAME`` set to
``A``), which returns ``(dynamics, initial_state)`` (:mod:`analysis.dynamics.systems`), marches
the state onto an orbit, shoots it and follows its branch in ``NAME`` from ``A`` towards ``B``
through folds, with Floquet multipliers, stability, folds, period doublings and
Neimark--Sacker points (:mod:`analysis.stability.continuation`). The built-in systems go
through the same path: ``vdp``, ``rossler``, ``logistic``, ``bautin``, ``delayed-logistic``
and ``wing`` (``--aero uvlm|strip``; parameters ``U``, ``initial_state.alpha``, ... and the
dotted config keys). A flow needs ``--section`` (the index of the state component whose zero,
crossed in ``--direction``, is the phase condition) unless its factory carries
``continuation_hints``; a map takes ``--iterations K`` (orbits of period K). The branch goes to
a netCDF (written atomically) and a JSON summary to stdout. Bad input: a message and exit
code 2. A branch that cannot go on stops with its last point and the reason (attributes
``status``, ``status_reason``), exit code 0. ``--range LOW HIGH`` widens where it may go (down
through a fold and back up past ``A``). ``--symmetric`` continues an orbit with ``x(t + T/2) =
R x(t)`` on the reflected half-period map (``R`` from the factory's ``reflection`` hint, else
-1 on every entry) and writes whole orbits; ``--switch-out`` also follows the branch born at the
first located period doubling (on a symmetric branch: the pitchfork's asymmetric orbits).

The command is for orbits and their Floquet multipliers. Equilibria of a user's system are not
continued here: a fixed point of ``advance(dt)`` is an equilibrium of the flow only to the
integrator's error and is degenerate as an orbit (any period solves it; a start that lands on
one is refused), while :mod:`analysis.stability.equilibria` continues them from the residual
``F(x, p)`` itself.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from solver.cli import output_path
from solver.io import json_safe, write_dataset, write_text

from ..dynamics.systems import BUILT_IN, build_system, load_factory
from ..stability.continuation import Observable, OrbitBranch, continue_orbits, factory_problem, switch_at_doubling
from ..stability.periodic import ShootingFailure, approach_orbit
from .stability import log_progress


def parse_parameters(pairs: list[str] | None) -> dict[str, float]:
    """``NAME=VALUE`` pairs as floats; a malformed pair is a ``ValueError`` naming it."""
    values: dict[str, float] = {}
    for pair in pairs or []:
        name, sep, text = pair.partition("=")
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not sep or not name or not math.isfinite(value):
            raise ValueError(f"--param must be NAME=VALUE with a finite number; got {pair!r}")
        values[name] = value
    return values


def _observables(pairs: list[str] | None, hints: dict) -> dict[str, Observable]:
    if not pairs:
        return dict(hints.get("observables", {}))
    found = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or not name or not text.isdigit():
            raise ValueError(f"--observe must be NAME=INDEX (an index >= 0 into the state vector); got {pair!r}")
        found[name] = Observable(int(text))
    return found


def _check(args: argparse.Namespace) -> None:
    """Every option's range, before any work."""
    for option, value in (("--from", args.start), ("--to", args.end)):
        if not math.isfinite(value):
            raise ValueError(f"{option} must be a finite number; got {value}")
    if args.start == args.end:
        raise ValueError(f"--to must differ from --from; both are {args.start}")
    if args.range is not None:
        low, high = args.range
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise ValueError(f"--range must be two finite numbers LOW < HIGH; got {low}, {high}")
        if not (low <= args.start <= high and low <= args.end <= high):
            raise ValueError(f"--range {low:g} {high:g} must hold --from {args.start:g} and --to {args.end:g}")
    for option, value in (("--step", args.step), ("--max-step", args.max_step), ("--min-step", args.min_step),
                          ("--tol", args.tol), ("--locate-tol", args.locate_tol), ("--sample", args.sample),
                          ("--transient", args.transient), ("--period", args.period), ("--max-period", args.max_period),
                          ("--parameter-scale", args.parameter_scale)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValueError(f"{option} must be a finite number > 0; got {value}")
    if not args.min_step <= args.step <= args.max_step:
        raise ValueError(f"need --min-step <= --step <= --max-step; got {args.min_step}, {args.step}, {args.max_step}")
    if args.max_points < 2:
        raise ValueError(f"--max-points must be an integer >= 2; got {args.max_points}")
    if args.iterations is not None and args.iterations < 1:
        raise ValueError(f"--iterations must be an integer >= 1; got {args.iterations}")
    if args.returns < 1:
        raise ValueError(f"--returns must be an integer >= 1; got {args.returns}")
    if args.switch_points < 2:
        raise ValueError(f"--switch-points must be an integer >= 2; got {args.switch_points}")
    if args.segments < 1:
        raise ValueError(f"--segments must be an integer >= 1; got {args.segments}")
    if args.segments > 1 and (args.method == "newton-picard" or args.iterations is not None):
        raise ValueError(f"--segments {args.segments} (multiple shooting) is for a flow's orbits with --method dense "
                         "or auto; got " + ("--iterations" if args.iterations is not None else "--method newton-picard"))


def _start(args: argparse.Namespace, dynamics: Any, state: Any, hints: dict, section: int | None
           ) -> tuple[Any, float]:
    """The state on (near) the orbit and its period: marched, or as given with ``--period``."""
    vector = state.vector()
    if section is not None and not 0 <= section < vector.size:
        raise ValueError(f"--section must index the state vector (0 <= section < {vector.size}); got {section}")
    if args.iterations is not None:  # a map: iterate onto the orbit
        transient = 1000 if args.transient is None else int(round(args.transient))
        return (state if transient == 0 else dynamics.advance(state, transient)), float(args.iterations)
    if args.period is not None:
        return state, args.period
    sample = args.sample or getattr(dynamics, "dt", None) or 0.01
    transient = args.transient if args.transient is not None else hints.get("transient", 100.0)
    direction = args.direction if args.direction is not None else hints.get("direction", -1)
    try:
        near, period, _ = approach_orbit(dynamics, state, section=section, direction=direction, sample=sample,
                                         transient=transient, returns=args.returns,
                                         max_time=transient + 200.0 * max(transient, 1.0),
                                         components=slice(0, min(4, vector.size)))
    except ShootingFailure as exc:
        raise ValueError(f"no periodic orbit reached from the initial state after {transient:g} of marching: {exc}; "
                         "give another initial state, a longer --transient, or --period to shoot from the state "
                         "itself") from None
    return near, period


def cmd_continue(args: argparse.Namespace) -> int:
    _check(args)
    spec = args.system
    if spec == "wing":
        args.aero = args.aero or "uvlm"
        spec = "analysis.wing.orbits:wing_system" if args.aero == "uvlm" else "analysis.wing.orbits:strip_wing_system"
    elif args.aero is not None:
        raise ValueError("--aero is for --system wing only")
    factory = load_factory(spec)
    hints = dict(getattr(factory, "continuation_hints", {}))
    if args.symmetric and args.iterations is not None:
        raise ValueError("--symmetric is for a flow's orbits (a half period); a map takes --iterations alone")
    params = parse_parameters(args.param)
    params[args.name] = args.start
    dynamics, state = build_system(factory, params, spec)
    section = None if args.iterations is not None else (args.section if args.section is not None
                                                        else hints.get("section"))
    if args.iterations is None and section is None:
        raise ValueError("a flow needs --section INDEX (the state component whose zero is the Poincare section), "
                         "or --iterations K for a map")
    # the reflection's signs over the state vector: the factory's, else -1 on every entry
    reflection = hints.get("reflection") if args.symmetric else None
    signs = None if reflection is None else reflection(params, state)
    near, period = _start(args, dynamics, state, hints, section)
    if signs is not None and signs.size != near.vector().size:
        signs = reflection(params, near)  # the state grew while marching (a wake): its own layout
    fields = {"parameter_units": hints.get("parameter_units", {}).get(args.name, "1"),
              "parameter_long_name": args.name,
              "parameter_scale": args.parameter_scale or hints.get("parameter_scale", {}).get(args.name, 1.0),
              "period_units": "1" if args.iterations is not None else hints.get("period_units", "1"),
              "discrete": args.iterations is not None, "observables": _observables(args.observe, hints)}
    problem = factory_problem(factory, params, args.name, near, period, section=section, spec=spec,
                              symmetric=args.symmetric, reflection=signs, **fields)
    x0 = problem.period_map_at(args.start, 1).scaled(near)
    low, high = args.range if args.range is not None else (min(args.start, args.end), max(args.start, args.end))
    options = dict(p_min=low, p_max=high, step=args.step,
                   min_step=args.min_step, max_step=args.max_step, tol=args.tol, locate_tol=args.locate_tol,
                   max_period=None if args.max_period is None else (0.5 if args.symmetric else 1.0) * args.max_period,
                   method=args.method, segments=args.segments, log=None if args.quiet else log_progress)
    try:
        # a symmetric orbit is a fixed point of the reflected map over half its period
        branch = continue_orbits(problem, x0, 0.5 * period if args.symmetric else period, args.start,
                                 direction=1 if args.end > args.start else -1, max_points=args.max_points, **options)
    except ShootingFailure as exc:
        hint = " (is the orbit symmetric, x(t + T/2) = R x(t)?)" if args.symmetric else ""
        raise ValueError(f"{exc}{hint}") from None
    summary = _write_branch(branch, args, params, args.out,
                            f"symmetric LCO from {args.start:.3g}" if args.symmetric else None)
    if args.switch_out:
        doublings = [sp for sp in branch.special_points if sp.kind == "period doubling" and sp.located]
        if doublings:
            # the switched orbits are whole ones (H^2 = Phi_T): the period limit as given
            try:
                switched = switch_at_doubling(branch, doublings[0], **{**options, "max_points": args.switch_points,
                                                                       "max_period": args.max_period})
            except ShootingFailure as exc:  # the branch itself is written: say so, and why the switch failed
                raise ValueError(f"the branch is in {args.out}, but the switch at {args.name} = "
                                 f"{doublings[0].parameter:.8g} found no orbit: {exc}") from None
            at = branch.reported(doublings[0])
            summary["switched"] = _write_branch(switched, args, params, args.switch_out,
                                                f"orbits of the {at['kind']} at {at['parameter']:.4g}")
        else:
            summary["switched"] = {"out": None, "reason": "no located period doubling on the branch"}
    text = json.dumps(json_safe(summary), indent=2)
    if args.json:
        write_text(args.json, text + "\n")
    print(text)
    return 0


def _write_branch(branch: OrbitBranch, args: argparse.Namespace, params: dict, out: str,
                  label: str | None = None) -> dict:
    """Write ``branch``'s dataset to ``out`` (atomically) and return its JSON summary, both as
    whole orbits (:meth:`~analysis.stability.continuation.OrbitBranch.reported`); ``label``
    names the branch in a figure's legend."""
    ds = branch.dataset()
    ds.attrs.update(system=args.system, parameters=json.dumps(params), command="python -m analysis continue")
    if label:
        ds.attrs["label"] = label
    if args.system == "wing":
        ds.attrs["aero_model"] = args.aero  # as the equilibria's and runs' files name their model
    write_dataset(ds, out)
    last = branch.points[-1]
    specials = [branch.reported(sp) | {"located": sp.located, "crossing": sp.crossing} for sp in branch.special_points]
    return {"system": args.system, "parameter": args.name, "status": branch.status, "reason": branch.reason,
            "points": len(branch.points), "out": out, "period_map_evaluations": branch.evaluations,
            "last": {args.name: last.parameter, "period": float(ds.attrs["last_period"]), "stable": last.unstable == 0},
            "special_points": [{"kind": sp["kind"], args.name: sp["parameter"], "period": sp["period"],
                                "multiplier": [sp["multiplier"].real, sp["multiplier"].imag],
                                "located": sp["located"], "crossing": sp["crossing"]} for sp in specials]}


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``continue`` to ``python -m analysis``."""
    p = sub.add_parser("continue", help="pseudo-arclength continuation of a system's periodic orbits through folds, "
                                        "with Floquet multipliers and bifurcations -> netCDF and a JSON summary")
    p.add_argument("--system", required=True, metavar="PKG.MODULE:FACTORY",
                   help=f"a factory returning (dynamics, initial_state), or one of {', '.join(sorted(BUILT_IN))}")
    p.add_argument("--aero", choices=("uvlm", "strip"), default=None, help="the wing: aerodynamic model (default uvlm)")
    p.add_argument("--param", action="append", metavar="NAME=VALUE", help="a named float parameter, repeatable")
    p.add_argument("--continue", dest="name", required=True, metavar="NAME", help="the parameter to continue in")
    p.add_argument("--from", dest="start", type=float, required=True, metavar="A", help="its value at the start")
    p.add_argument("--to", dest="end", type=float, required=True, metavar="B",
                   help="the branch starts towards B and stops where the parameter leaves [A, B] (or --range)")
    p.add_argument("--range", type=float, nargs=2, default=None, metavar=("LOW", "HIGH"),
                   help="the branch stops where the parameter leaves [LOW, HIGH] instead (holding A and B): "
                        "e.g. down from A through a fold and back up past A")
    p.add_argument("--section", type=int, default=None,
                   help="a flow: index of the state component whose zero is the phase condition")
    p.add_argument("--direction", type=int, choices=(-1, 1), default=None,
                   help="a flow: crossing direction of the section while marching (default -1, or the factory's)")
    p.add_argument("--iterations", type=int, default=None, metavar="K", help="a map: orbits of period K iterations")
    p.add_argument("--returns", type=int, default=1, help="a flow: section returns per period (default 1)")
    p.add_argument("--period", type=float, default=None,
                   help="a flow: shoot from the initial state itself with this period guess (no marching)")
    p.add_argument("--transient", type=float, default=None,
                   help="time (a map: iterations) marched before shooting (default 100, the wing 8 s, a map 1000)")
    p.add_argument("--sample", type=float, default=None,
                   help="a flow: marching sample step (default the dynamics' dt, else 0.01)")
    p.add_argument("--observe", action="append", metavar="NAME=INDEX",
                   help="record the amplitude and mean of state component INDEX as NAME, repeatable")
    p.add_argument("--parameter-scale", dest="parameter_scale", type=float, default=None,
                   help="the parameter's unit in the arclength (default 1; the wing's U: 10 m/s)")
    p.add_argument("--step", type=float, default=0.05, help="first arclength step, scaled (default 0.05)")
    p.add_argument("--max-step", dest="max_step", type=float, default=0.5, help="largest step (default 0.5)")
    p.add_argument("--min-step", dest="min_step", type=float, default=1e-4,
                   help="smallest step: below it the branch stops (default 1e-4)")
    p.add_argument("--max-points", dest="max_points", type=int, default=200, help="most points (default 200)")
    p.add_argument("--max-period", dest="max_period", type=float, default=None,
                   help="stop where the period passes this (a homoclinic approach)")
    p.add_argument("--tol", type=float, default=1e-9, help="corrector tolerance, scaled residual (default 1e-9)")
    p.add_argument("--locate-tol", dest="locate_tol", type=float, default=1e-6,
                   help="arclength tolerance of the located bifurcations (default 1e-6)")
    p.add_argument("--method", choices=("auto", "dense", "newton-picard"), default="auto",
                   help="Newton's linearisation: dense, Newton-Picard, or auto (dense up to 24 unknowns)")
    p.add_argument("--segments", type=int, default=1, metavar="M",
                   help="multiple shooting over M segments of the period, dense (default 1): for an orbit so "
                        "unstable that single shooting's residual stalls above --tol")
    p.add_argument("--symmetric", action="store_true",
                   help="a flow: continue the orbit with x(t + T/2) = R x(t) on the reflected half-period map "
                        "(R: the factory's reflection hint, else -1 on every entry; its pitchfork shows as a period "
                        "doubling there); the dataset holds whole orbits")
    p.add_argument("--switch-out", dest="switch_out", type=output_path, default=None, metavar="SWITCHED.nc",
                   help="also follow the branch born at the first located period doubling (with --symmetric: "
                        "the pitchfork's asymmetric orbits) and write it here")
    p.add_argument("--switch-points", dest="switch_points", type=int, default=30,
                   help="most points of the switched branch (default 30)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.add_argument("--out", type=output_path, required=True, metavar="BRANCH.nc", help="the branch (atomic)")
    p.add_argument("--json", type=output_path, metavar="OUT.json", help="also write the JSON summary here")
    p.set_defaults(func=cmd_continue)


__all__ = ["register", "cmd_continue", "parse_parameters"]
