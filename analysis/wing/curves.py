"""Two-parameter bifurcation curves of the wing in the plane (U, p).

``p`` is any numeric top-level key of the run configuration (``k_alpha2``, ``rho``,
``x_alpha``, ``m_total``, ``c_h``, ...), named as ``--param`` names it. Each curve is a
codimension-1 bifurcation followed in ``p`` by **natural-parameter continuation of the
located speed**: at every ``p`` the speed is located again, from a bracket about the
secant predictor through the two previous points, by the one-parameter methods of
:mod:`analysis.wing.stability` (equilibria: :func:`wing_crossing`) and
:mod:`analysis.wing.orbits` (the small LCO's first period doubling:
:func:`locate_wing_period_doubling`, continued from the previous ``p``'s orbit). It is not
an extended (defining) system: every point costs a full one-parameter location, and a
curve that turns back in ``p`` (a fold of the curve) ends the continuation there.

Curves (:data:`CURVE_KINDS`):

- ``pitchfork``: a real eigenvalue of the trivial branch through 0 (static divergence);
- ``hopf``: the static branches lose stability through a complex pair;
- ``restabilisation``: they regain it (a second Hopf, the pair back inside);
- ``doubling``: the small LCO born at the Hopf has a Floquet multiplier through -1;
- ``fold``: the large symmetric LCO's fold of cycles (its lowest speed), located on the
  branch that pseudo-arclength continuation follows down in U
  (:func:`analysis.wing.orbits.wing_orbit_branch`).

Codimension-2 points are read off the curves (:func:`codim_two_points`): a Bautin point
where the first Lyapunov coefficient of a Hopf point changes sign (strip model only: the
UVLM has no continuous vector field), a fold-Hopf where the Hopf speed meets the
pitchfork's, and the closing of the unstable window where the Hopf and restabilisation
curves meet.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np
import xarray as xr

from solver import CoupledDynamics, Parameters
from solver.io import provenance
from solver.parameters import config_schema

from ..stability.linear import first_lyapunov_coefficient
from ..stability.periodic import most_negative_multiplier
from .equilibria import wing_branches
from .orbits import WING_PD_ORBIT_TOL, continue_wing_orbit, locate_wing_period_doubling, wing_orbit, wing_orbit_branch
from .stability import wing_crossing

__all__ = [
    "EQUILIBRIUM_CURVES",
    "CURVE_KINDS",
    "CURVE_STATUS",
    "curve_parameter",
    "equilibrium_curve",
    "doubling_curve",
    "fold_curve",
    "codim_two_points",
    "speed_crossings",
]

#: (branch, eigenvalue kind, direction) of each equilibrium curve, as ``stability --locate``
#: names its targets.
EQUILIBRIUM_CURVES = {
    "pitchfork": ("trivial", "real", 1),
    "hopf": ("upper", "complex", 1),
    "restabilisation": ("upper", "complex", -1),
}
CURVE_KINDS = (*EQUILIBRIUM_CURVES, "doubling", "fold")

#: Why a curve ended (attribute ``status``): every requested ``p`` reached, or the
#: location failed at a ``p`` after the bracket widenings and step halvings.
CURVE_STATUS = ("complete", "lost")

#: Bracket half-widths tried about the predicted speed, as multiples of ``width``: a miss
#: of the prediction by more than the first is rare on a smooth curve, so the next two
#: are a safety net before the step in p is halved.
WIDENINGS = (1.0, 3.0, 9.0)

#: Speed margin (m/s) above the static pitchfork below which no upper-branch spectrum is
#: asked for: the static branches exist only past it, and the one-step map's fixed point
#: just past the steady pitchfork may not exist yet (``wing_equilibrium_state``).
PITCHFORK_MARGIN = 0.05

#: Finite-difference step of the first Lyapunov coefficient, in the scaled coordinates of
#: :func:`_strip_lyapunov` (0.1: 1 mm, 1e-3 rad). The strip wing's vector field is a cubic
#: polynomial, so the differences' truncation error is O(step^2) on the Jacobian alone:
#: at the default wing's Hopf (18.15 m/s) l1 = -9.09e-7 at 0.1 and -8.91e-7 at 1.0, while at
#: 1e-3 round-off gives -3.3e-6 and at the restabilisation the wrong sign (1.6e-4 for 5.6e-8).
LYAPUNOV_STEP = 0.1


@dataclass
class _Point:
    """One located point of a curve: ``p`` (the parameter's unit), ``U`` (m/s), the
    bracket, and what the kind records."""

    p: float
    U: float
    low: float
    high: float
    frequency: float = math.nan
    multiplier: float = math.nan
    lyapunov: float = math.nan
    pitchfork: float = math.nan
    evaluations: int = 0
    cpu: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)


def curve_parameter(name: str, values: Sequence[float]) -> tuple[str, list[float]]:
    """Check the curve's parameter before any work: ``name`` a numeric top-level key of the
    run configuration other than ``U`` (the curve's other axis), and every value inside
    the key's valid range; at least two distinct values, in increasing or decreasing
    order. Returns ``(name, values)``; raises ``ValueError`` naming the argument."""
    properties = config_schema()["properties"]
    numeric = sorted(k for k, v in properties.items() if v.get("type") == "number" and k != "U")
    if name not in numeric:
        raise ValueError(f"parameter must be a numeric top-level config key other than U, one of "
                         f"{', '.join(numeric)}; got {name!r}")
    values = [float(v) for v in values]
    if len(values) < 2 or len(set(values)) != len(values):
        raise ValueError(f"values of {name} must be at least two distinct numbers; got {values}")
    steps = np.diff(values)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        raise ValueError(f"values of {name} must be in increasing or decreasing order; got {values}")
    base = Parameters()
    for value in values:
        base.updated({name: value})  # the schema's check: raises naming the key and its valid range
    return name, values


def _predicted(points: list[_Point], p: float, fallback: float, guide: Callable[[float], float]) -> float:
    """The speed at ``p`` on the secant through the last two points (the last point alone,
    or ``fallback`` with none), of the speed's distance from ``guide(p)`` (a curve known
    already, which the followed one runs beside)."""
    if not points:
        return fallback
    if len(points) == 1 or points[-1].p == points[-2].p:
        return points[-1].U - guide(points[-1].p) + guide(p)
    a, b = points[-2], points[-1]
    da, db = a.U - guide(a.p), b.U - guide(b.p)
    return guide(p) + db + (db - da) / (b.p - a.p) * (p - b.p)


@dataclass
class _Followed:
    """What :func:`_follow` returns: the points, the status (:data:`CURVE_STATUS`) and its
    reason, the leading values where the bifurcation was not found (``skipped``: value ->
    why), and the CPU time of every location tried (s), failed ones included."""

    points: list[_Point]
    status: str
    reason: str
    skipped: dict[float, str]
    cpu: float


def _follow(values: list[float], locate: Callable[[float, float, float], _Point], *, start: float, width: float,
            max_halvings: int, log, guide: Callable[[float], float] = lambda p: 0.0,
            first_widenings: Sequence[float] = WIDENINGS) -> _Followed:
    """Natural-parameter continuation of a located speed through ``values``: at each ``p``,
    ``locate(p, low, high)`` in the bracket of half-width ``width`` (then the
    :data:`WIDENINGS`) about the secant predictor (:func:`_predicted`, beside ``guide``);
    where all fail, the step in ``p`` towards the next requested value is halved (up to
    ``max_halvings`` times on the way to it) before the curve is declared lost. Until a
    first point is found, a value where the location fails (with ``first_widenings``) is
    skipped: the curve starts where the bifurcation exists."""
    points: list[_Point] = []
    skipped: dict[float, str] = {}
    pending = list(values)
    requested = set(values)
    depth = 0
    clock = time.process_time()
    while pending:
        p = pending[0]
        U_guess = _predicted(points, p, start, guide)
        # the last correction of the predictor says how good it is: the bracket follows it
        half = width if len(points) < 3 else max(width / 4, min(width, 4 * abs(points[-1].extra["correction"])))
        errors = []
        for factor in (WIDENINGS if points else first_widenings):
            w = half * factor
            try:
                point = locate(p, U_guess - w, U_guess + w)
                break
            except (ValueError, RuntimeError) as exc:  # no crossing in the bracket, or no equilibrium/orbit
                errors.append(f"[{U_guess - w:.4g}, {U_guess + w:.4g}] m/s: {exc}")
        else:
            if not points:
                skipped[p] = errors[-1]
                pending.pop(0)
                if log:
                    log(f"curve: none at p = {p:g} ({errors[-1][:200]}); trying the next value")
                continue
            if depth < max_halvings:
                depth += 1
                pending.insert(0, 0.5 * (points[-1].p + p))
                if log:
                    log(f"curve: no point at p = {p:g}; halving the step to p = {pending[0]:g}")
                continue
            reason = f"no crossing located at p = {p:g} (predicted U = {U_guess:.4g} m/s): " + "; ".join(errors)
            return _Followed(points, "lost", reason, skipped, time.process_time() - clock)
        point.extra["correction"] = point.U - U_guess
        points.append(point)
        pending.pop(0)
        if p in requested:
            depth = 0  # the halvings count towards one requested value: a curve that fails there ends
        if log:
            log(f"curve: p = {p:g}, U = {point.U:.5g} m/s (predicted {U_guess:.5g}), {point.evaluations} "
                f"evaluations, {point.cpu:.1f} CPU s")
    cpu = time.process_time() - clock
    if not points:
        return _Followed(points, "lost", f"no value of {len(values)} has the bifurcation", skipped, cpu)
    reached = len(values) - len(skipped)
    return _Followed(points, "complete", f"every value from the first with the bifurcation reached ({reached} of "
                                         f"{len(values)})", skipped, cpu)


def _strip_lyapunov(params: Parameters, U: float, x: np.ndarray) -> float:
    """First Lyapunov coefficient of the strip wing's Hopf at ``U`` (m/s) on the static
    equilibrium ``x = (h, alpha)``: the continuous vector field of the wing and its Wagner
    lag states (the strip model's loads carry no step state), in coordinates scaled by
    1 cm, 0.1 m/s, 0.01 rad, 0.1 rad/s and 0.01 for the lag states. The sign is what
    matters: negative supercritical, positive subcritical."""
    dynamics = CoupledDynamics(params, U=U, aero="strip")
    structural = np.array([x[0], 0.0, x[1], 0.0])
    lag = dynamics.aero.states_at_rest(0.0, structural)
    y0 = np.concatenate([structural, lag])
    scales = np.concatenate([[0.01, 0.1, 0.01, 0.1], np.full(lag.size, 0.01)])
    # _rhs is the integrator's right-hand side; with the strip model it has no side effect
    # but the trial loads it records
    l1, _ = first_lyapunov_coefficient(lambda y: dynamics._rhs(0.0, y), y0, scales=scales, step=LYAPUNOV_STEP)
    return l1


def equilibrium_curve(wing_at: Callable[[float], Parameters], name: str, values: Sequence[float], kind: str, *,
                      aero: str = "strip", start: float, width: float = 0.5, tol: float = 0.01,
                      max_halvings: int = 3, lyapunov: bool | None = None,
                      log: Callable[[str], None] | None = None) -> xr.Dataset:
    """The curve of ``kind`` (a key of :data:`EQUILIBRIUM_CURVES`) in the plane (U, ``name``)
    through ``values`` of the parameter, as a dataset (:func:`_curve_dataset`).

    ``wing_at(p)`` makes the wing at each ``p`` (e.g. the default with ``name = p``, or with
    its elastic axis recalibrated). ``start`` (m/s) is the first point's guess; each point
    is located to ``tol`` m/s in a bracket of half-width ``width`` m/s about the secant
    predictor (:func:`_follow`). ``lyapunov`` (default: for the strip model) adds the
    first Lyapunov coefficient at each Hopf and restabilisation point."""
    if kind not in EQUILIBRIUM_CURVES:
        raise ValueError(f"kind must be one of {', '.join(EQUILIBRIUM_CURVES)}; got {kind!r}")
    name, values = curve_parameter(name, values)
    for label, value in (("start", start), ("width", width), ("tol", tol)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{label} must be a finite speed > 0 m/s; got {value!r}")
    if lyapunov is None:
        lyapunov = aero == "strip"
    if lyapunov and aero != "strip":
        raise ValueError(f"lyapunov needs the strip model's continuous vector field; aero is {aero!r}")
    branch, eigen_kind, direction = EQUILIBRIUM_CURVES[kind]

    def locate(p: float, low: float, high: float) -> _Point:
        clock = time.process_time()
        params = wing_at(p)
        found = wing_branches(params, aero, U_min=min(5.0, low), U_max=high + 1.0)
        U_D = float(found.pitchfork.p) if found.pitchfork is not None else math.nan
        if branch == "upper":
            if not math.isfinite(U_D):
                raise ValueError(f"no static branches below {high + 1.0:g} m/s at {name} = {p:g}")
            low = max(low, U_D + PITCHFORK_MARGIN)
            if not low < high:
                raise ValueError(f"the bracket ends below the pitchfork U_D = {U_D:.4g} m/s")
        crossing = wing_crossing(params, aero=aero, branch=branch, kind=eigen_kind, low=low, high=high, tol=tol,
                                 direction=direction, branches=found if branch != "trivial" else None)
        point = _Point(p=p, U=crossing.speed, low=crossing.low, high=crossing.high, pitchfork=U_D,
                       frequency=crossing.frequency if eigen_kind == "complex" else math.nan,
                       evaluations=crossing.evaluations)
        if lyapunov and eigen_kind == "complex":
            point.lyapunov = _strip_lyapunov(params, crossing.speed, found.equilibrium("upper", crossing.speed))
        point.cpu = time.process_time() - clock
        return point

    followed = _follow(values, locate, start=start, width=width, max_halvings=max_halvings, log=log)
    return _curve_dataset(followed, name, kind, aero, wing_at(values[0]), tol=tol,
                          method=(f"{eigen_kind} eigenvalue of the {branch} branch's one-step map through the unit "
                                  f"circle (direction {direction:+d}), located at each {name} by Brent's method "
                                  f"(analysis.wing.stability.wing_crossing)"))


def doubling_curve(wing_at: Callable[[float], Parameters], name: str, values: Sequence[float], *,
                   aero: str = "strip", hopf: xr.Dataset, offset: float = 0.5, width: float = 0.5,
                   scan_step: float = 0.25, reach: float = 3.0, tol: float = 0.01, max_halvings: int = 2,
                   start_pitch: float = 0.01, log: Callable[[str], None] | None = None) -> xr.Dataset:
    """The small LCO's first period doubling in the plane (U, ``name``) through ``values``.

    At the first ``p`` the LCO is marched to from the upper static equilibrium, its pitch
    displaced by ``start_pitch`` rad, at ``U_H + offset`` (``U_H`` from the ``hopf`` curve
    at that ``p``), shot, and followed in U to the multiplier's crossing of -1 up to
    ``U_H + reach`` (:func:`locate_wing_period_doubling`, steps of ``scan_step`` m/s, to
    ``tol`` m/s).
    At each later ``p`` the previous ``p``'s orbit nearest below the bracket is continued to
    the new wing at the same speed (:func:`continue_wing_orbit`: no march) and followed
    into the bracket of half-width ``width`` about the secant predictor. ``values`` must lie
    inside the ``hopf`` curve's range of ``p`` (its U_H is interpolated)."""
    name, values = curve_parameter(name, values)
    for label, value in (("offset", offset), ("width", width), ("scan_step", scan_step), ("reach", reach),
                         ("tol", tol)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{label} must be a finite speed > 0 m/s; got {value!r}")
    hopf_p, hopf_U = hopf[name].values.astype(float), hopf["U"].values.astype(float)
    if hopf_p.size < 1 or not (hopf_p.min() <= min(values) and max(values) <= hopf_p.max()):
        raise ValueError(f"values of {name} must lie inside the Hopf curve's range "
                         f"[{hopf_p.min() if hopf_p.size else math.nan:g}, "
                         f"{hopf_p.max() if hopf_p.size else math.nan:g}]; got {values}")
    order = np.argsort(hopf_p)
    previous: dict[str, Any] = {}
    tried: dict[float, dict[float, tuple]] = {}  # p -> the orbits computed there, kept across widenings

    def start_orbit(p: float, params: Parameters, U_H: float, low: float) -> tuple:
        """The period-1 orbit the location at ``p`` starts from: the highest orbit computed
        at ``p`` already that has not doubled, else the previous ``p``'s nearest below
        ``low`` continued to this wing, else (the first ``p``) marched to at ``U_H + offset``."""
        known = tried[p]
        ready = [U for U in known if most_negative_multiplier(known[U][0]) > -1.0]
        if ready:
            return known[max(ready)]
        if previous:
            last = previous["orbits"]
            below = [U for U in last if U <= low and most_negative_multiplier(last[U][0]) > -1.0]
            U0 = max(below) if below else min(last)
            return continue_wing_orbit(*last[U0], params, U0, aero=aero, tol=WING_PD_ORBIT_TOL, multipliers="ritz",
                                       log=log)
        found = wing_branches(params, aero, U_min=5.0, U_max=U_H + offset + 1.0)
        U0 = round(U_H + offset, 6)
        upper = found.equilibrium("upper", U0)
        if upper is None:
            raise ValueError(f"the upper static branch does not reach {U0:g} m/s")
        initial = (float(upper[0]), 0.0, float(upper[1]) + start_pitch, 0.0)
        return wing_orbit(params, U0, aero=aero, initial_state=initial, transient=8.0, returns=1, multipliers="ritz",
                          log=log)

    def locate(p: float, low: float, high: float) -> _Point:
        clock = time.process_time()
        params = wing_at(p)
        U_H = hopf_speed(p)
        low = max(low, U_H + 0.5 * scan_step)  # the small LCO exists only past the Hopf
        if not previous:
            high = max(high, U_H + reach)  # the first point: scanned from the march's speed
        known = tried.setdefault(p, {})
        orbit, period_map = start_orbit(p, params, U_H, low)
        U0 = float(orbit.parameter)
        if most_negative_multiplier(orbit) <= -1.0:
            raise ValueError(f"the period-1 orbit at {U0:g} m/s has doubled already "
                             f"(multiplier {most_negative_multiplier(orbit):.4f})")
        top = max(high, U0 + scan_step)
        grid = list(np.arange(U0 + scan_step, top - 1e-9, scan_step))
        crossing, _ = locate_wing_period_doubling(orbit, period_map, params, U0, top, aero=aero, tol=tol, grid=grid,
                                                  secant=True, orbit_tol=WING_PD_ORBIT_TOL, multipliers="ritz",
                                                  known=known, log=log)
        previous["orbits"] = known
        nearest = known[min(known, key=lambda U: abs(U - crossing.speed))][0]
        return _Point(p=p, U=crossing.speed, low=crossing.low, high=crossing.high, frequency=1.0 / nearest.period,
                      multiplier=most_negative_multiplier(nearest), evaluations=len(known),
                      cpu=time.process_time() - clock, extra={"hopf_speed": U_H})

    def hopf_speed(p: float) -> float:
        return float(np.interp(p, hopf_p[order], hopf_U[order]))

    # the doubling follows the Hopf at a distance that changes slowly: the predictor extrapolates it
    # the first point's location scans to U_H + reach whatever its bracket: one try is enough
    followed = _follow(values, locate, start=hopf_speed(values[0]) + offset + width, width=width,
                       max_halvings=max_halvings, log=log, guide=hopf_speed, first_widenings=(1.0,))
    return _curve_dataset(followed, name, "doubling", aero, wing_at(values[0]), tol=tol,
                          method=(f"Floquet multiplier of the small LCO through -1, located at each {name} by "
                                  f"natural-parameter continuation in U from the previous {name}'s orbit "
                                  f"(analysis.wing.orbits.locate_wing_period_doubling)"))


#: Initial pitch (rad) of the march onto the large symmetric LCO: its own amplitude at 10-30 m/s
#: (0.17-0.34 rad in the default UVLM wing, docs/fidelity.md), so that the march lands on it
#: and not on the small LCO or a static branch.
LARGE_LCO_PITCH = 0.3


def fold_curve(wing_at: Callable[[float], Parameters], name: str, values: Sequence[float], *, aero: str = "strip",
               start: float, width: float = 0.5, above: float = 0.75, max_halvings: int = 2,
               log: Callable[[str], None] | None = None) -> xr.Dataset:
    """The large symmetric LCO's fold of cycles in the plane (U, ``name``) through ``values``.

    At each ``p`` the large LCO is marched to at ``above`` m/s over the bracket's top (from
    a pitch of :data:`LARGE_LCO_PITCH` rad, at rest) and its branch followed down in U by
    pseudo-arclength continuation (:func:`wing_orbit_branch`) to the bracket's bottom; the
    first fold located on it is the point (its speed, period and the multiplier that marks
    it, near +1). Past the fold the branch comes back up as the unstable cycle and stops a
    quarter m/s above the start: the continuation has no stop at its first fold, so a start
    close above the bracket keeps that return short. ``start`` (m/s) is the first value's
    fold guess."""
    name, values = curve_parameter(name, values)
    for label, value in (("start", start), ("width", width), ("above", above)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{label} must be a finite speed > 0 m/s; got {value!r}")

    def locate(p: float, low: float, high: float) -> _Point:
        clock = time.process_time()
        params = wing_at(p)
        U0 = high + above
        branch = wing_orbit_branch(params, U0, aero=aero, U_min=max(0.5, low), U_max=U0 + 0.25, direction=-1,
                                   initial_state=(0.0, 0.0, LARGE_LCO_PITCH, 0.0), log=log)
        folds = [q for q in branch.special_points if q.kind == "fold"]
        if not folds:
            raise ValueError(f"no fold on the large LCO's branch from {U0:.4g} m/s down to {max(0.5, low):.4g} m/s "
                             f"({branch.status}: {branch.reason})")
        fold = folds[0]
        return _Point(p=p, U=float(fold.parameter), low=float(fold.parameter), high=float(fold.parameter),
                      frequency=1.0 / float(fold.period), multiplier=float(np.real(fold.multiplier)),
                      evaluations=int(branch.evaluations), cpu=time.process_time() - clock)

    followed = _follow(values, locate, start=start, width=width, max_halvings=max_halvings, log=log)
    return _curve_dataset(followed, name, "fold", aero, wing_at(values[0]), tol=math.nan,
                          method=(f"first fold of cycles on the large LCO's branch, followed down in U by "
                                  f"pseudo-arclength continuation at each {name} "
                                  f"(analysis.wing.orbits.wing_orbit_branch); located by its test function"))


def _parameter_attrs(name: str) -> dict[str, str]:
    node = config_schema()["properties"][name]
    description = str(node.get("description", name)).split(". ")[0].rstrip(".")
    return {"units": str(node.get("units", "1")), "long_name": description}


def _curve_dataset(followed: _Followed, name: str, kind: str, aero: str, params: Parameters, *, tol: float,
                   method: str) -> xr.Dataset:
    """The curve as a dataset: dimension ``point``; coordinates ``U`` (m s-1) and ``name``
    (the parameter, its unit from the config schema); variables ``U_low``/``U_high`` (the
    located bracket), ``frequency`` (Hz; the pair's for a Hopf, the orbit's 1/T for a
    doubling), ``multiplier`` (the doubling's most negative Floquet multiplier),
    ``lyapunov_coefficient`` (strip Hopf points), ``pitchfork_speed`` (the steady
    pitchfork U_D at that p, equilibrium curves), ``cpu_time`` (s per point); attributes
    ``status`` (:data:`CURVE_STATUS`), ``status_reason``, ``last_point``, ``skipped_values``
    (the leading values without the bifurcation, and why), ``total_cpu_time`` (every
    location tried)."""
    points = followed.points
    p = np.array([q.p for q in points])
    variables = {
        "U_low": (("point",), np.array([q.low for q in points]),
                  {"units": "m s-1", "long_name": "lower end of the located speed's bracket"}),
        "U_high": (("point",), np.array([q.high for q in points]),
                   {"units": "m s-1", "long_name": "upper end of the located speed's bracket"}),
        "frequency": (("point",), np.array([q.frequency for q in points]),
                      {"units": "Hz", "long_name": "frequency of the critical pair (Hopf) or of the orbit, 1/T "
                                                   "(period doubling)"}),
        "multiplier": (("point",), np.array([q.multiplier for q in points]),
                       {"units": "1", "long_name": "Floquet multiplier that marks the bifurcation (doubling: the "
                                                   "most negative, of the orbit nearest it; fold: the one near +1)"}),
        "lyapunov_coefficient": (("point",), np.array([q.lyapunov for q in points]),
                                 {"units": "1", "long_name": "first Lyapunov coefficient of the Hopf in scaled "
                                                             "coordinates (sign: < 0 supercritical, > 0 "
                                                             "subcritical; strip model only)"}),
        "pitchfork_speed": (("point",), np.array([q.pitchfork for q in points]),
                            {"units": "m s-1", "long_name": "static pitchfork speed U_D (steady continuation) at "
                                                            "this parameter value"}),
        "cpu_time": (("point",), np.array([q.cpu for q in points]),
                     {"units": "s", "long_name": "process CPU time to locate the point"}),
    }
    ds = xr.Dataset(variables, coords={
        "U": (("point",), np.array([q.U for q in points]), {"units": "m s-1", "long_name": f"free-stream speed of "
                                                                                         f"the {kind}"}),
        name: (("point",), p, _parameter_attrs(name)),
        "point": ("point", np.arange(len(points)), {"units": "1", "long_name": "index along the curve"}),
    })
    last = points[-1] if points else None
    attrs = provenance(parameters={"aero": aero, **params.to_mapping()})
    attrs.update(title=f"Two-parameter curve of the wing's {kind} in (U, {name})", curve=kind, parameter=name,
                 aero_model=aero, method=method, speed_tolerance=tol, speed_tolerance_units="m s-1",
                 status=followed.status, status_reason=followed.reason,
                 last_point=(f"{name} = {last.p:.6g}, U = {last.U:.6g} m/s" if last else "none"),
                 skipped_values="; ".join(f"{name} = {p:g}: {why}" for p, why in followed.skipped.items()) or "none",
                 total_cpu_time=followed.cpu, total_cpu_time_units="s")
    ds.attrs.update(attrs)
    return ds


def codim_two_points(curves: dict[str, xr.Dataset], *, tol: float = 0.01) -> list[dict[str, Any]]:
    """Codimension-2 points bracketed on the curves of one parameter (``curves``: kind ->
    dataset of :func:`equilibrium_curve` / :func:`doubling_curve`), as dicts with
    ``kind``, ``parameter``, ``p_low``/``p_high`` (the bracket in p) and ``U`` (m/s):

    - ``bautin`` on a Hopf or restabilisation curve where the first Lyapunov coefficient
      changes sign between two points (the Hopf changes criticality);
    - ``fold_hopf`` where the Hopf speed comes within ``tol`` m/s of the pitchfork's
      (the static branches' Hopf meets the branch point);
    - ``hopf_window_closes`` where the Hopf and restabilisation curves cross (the static
      branches' unstable speed interval vanishes).

    Only what the curves' points bracket is found: a codim-2 point between two points
    whose quantities do not change sign is missed."""
    found: list[dict[str, Any]] = []
    for kind in ("hopf", "restabilisation"):
        ds = curves.get(kind)
        if ds is None or ds.sizes.get("point", 0) < 2:
            continue
        name = ds.attrs["parameter"]
        p, U, l1 = ds[name].values, ds["U"].values, ds["lyapunov_coefficient"].values
        for i in range(1, p.size):
            if np.isfinite(l1[i - 1]) and np.isfinite(l1[i]) and np.sign(l1[i - 1]) != np.sign(l1[i]):
                w = l1[i - 1] / (l1[i - 1] - l1[i])
                found.append({"kind": "bautin", "curve": kind, "parameter": name, "p_low": float(p[i - 1]),
                              "p_high": float(p[i]), "U": float(U[i - 1] + w * (U[i] - U[i - 1]))})
    hopf = curves.get("hopf")
    if hopf is not None and hopf.sizes.get("point", 0):
        name = hopf.attrs["parameter"]
        gap = hopf["U"].values - hopf["pitchfork_speed"].values
        for i in np.flatnonzero(np.abs(gap) < tol):
            found.append({"kind": "fold_hopf", "curve": "hopf", "parameter": name, "p_low": float(hopf[name][i]),
                          "p_high": float(hopf[name][i]), "U": float(hopf["U"][i])})
        restab = curves.get("restabilisation")
        if restab is not None and restab.sizes.get("point", 0) >= 2 and hopf.sizes["point"] >= 2:
            p = hopf[name].values
            order = np.argsort(restab[name].values)
            inside = (p >= restab[name].values.min()) & (p <= restab[name].values.max())
            window = restab["U"].values[order]
            width = np.interp(p, restab[name].values[order], window) - hopf["U"].values
            for i in range(1, p.size):
                if inside[i - 1] and inside[i] and np.sign(width[i - 1]) != np.sign(width[i]):
                    found.append({"kind": "hopf_window_closes", "curve": "hopf", "parameter": name,
                                  "p_low": float(p[i - 1]), "p_high": float(p[i]), "U": float(hopf["U"][i])})
    return found


def speed_crossings(ds: xr.Dataset, speed: float) -> list[float]:
    """Values of the curve's parameter where its speed passes ``speed`` (m/s), by linear
    interpolation between consecutive points (in the order of the curve); empty if the
    curve stays on one side."""
    name = ds.attrs["parameter"]
    p, U = ds[name].values.astype(float), ds["U"].values.astype(float) - float(speed)
    out = []
    for i in range(1, p.size):
        if U[i - 1] == 0.0:
            out.append(float(p[i - 1]))
        elif np.sign(U[i - 1]) != np.sign(U[i]) and U[i] != 0.0:
            out.append(float(p[i - 1] + U[i - 1] / (U[i - 1] - U[i]) * (p[i] - p[i - 1])))
    if p.size and U[-1] == 0.0:
        out.append(float(p[-1]))
    return out
