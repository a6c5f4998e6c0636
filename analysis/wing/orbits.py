"""The wing's periodic orbits: its stepped period map, LCOs by shooting, period doublings.

The coupled wing steps with a fixed ``dt``, so its period map is the generic
:class:`analysis.stability.periodic.SteppedPeriodMap` with ``numerics.dt_factor`` set so
that ``N`` steps make the period (see :mod:`analysis.stability.periodic`). The section
is ``alpha_dot = 0`` crossed downwards (pitch maxima), as in the response analysis.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from solver import CoupledDynamics, Parameters
from solver.symmetry import asymmetry, mirror_signs

from ..dynamics.systems import check_parameters
from ..stability.continuation import Observable, OrbitBranch, OrbitProblem, continue_orbits
from ..stability.linear import Crossing
from ..stability.periodic import (
    PeriodicOrbit,
    ShootingFailure,
    SteppedPeriodMap,
    approach_orbit,
    attach_multipliers,
    continue_with_halving,
    doubling_direction,
    doubling_transient,
    locate_period_doubling,
    section_crossings,
    shoot,
)
from .stability import wing_dynamics

__all__ = [
    "ALPHA_DOT_INDEX",
    "wing_period_map",
    "wing_orbit",
    "wing_period_two",
    "distinct_returns",
    "continue_wing_orbit",
    "secant_start",
    "locate_wing_period_doubling",
    "orbit_extent",
    "continue_wing_orbit_to",
    "WING_PD_ORBIT_TOL",
    "WING_OBSERVABLES",
    "WingSystem",
    "wing_system",
    "strip_wing_system",
    "wing_orbit_problem",
    "wing_orbit_branch",
]

#: Shooting tolerance (scaled max-norm residual) of the orbits continued by ``floquet --pd``
#: for the wing and by the readings study's doublings. Measured on the strip wing at 19.66 m/s
#: (benchmarks/floquet_cost.py --tol-scan, docs/studies/stability-cost.md, "Floquet and
#: Benettin"): the most negative multiplier moves by about 0.4 x the residual, and d mu / dU ~ -1
#: per m/s there (UVLM -1.2), so a residual of 1e-5 moves the located speed by ~4e-6 m/s, far
#: inside the 0.01 m/s tolerance (Brent stops at a quarter of it). Newton-Picard's residuals fall
#: by ~1e-3 an iteration, so 1e-5 instead of 1e-9 saves about one iteration in three.
WING_PD_ORBIT_TOL = 1e-5

#: Newton--Picard subspace of the wing's orbits by aerodynamic model (:func:`analysis.stability.periodic.shoot`'s
#: ``subspace``). The UVLM's LCOs near their doublings have three nontrivial multipliers above
#: 1e-3 (period 1 at 21.5 m/s: -0.82, 0.73, -0.034; period 2 at 21.9 m/s: a pair of modulus
#: 0.56 and 1.3e-3) and the rest below 1e-5, so four vectors hold every multiplier that slows
#: Picard's iteration in the complement, and each Newton step costs two period maps fewer than
#: with six. The strip wing keeps six: with four, its natural-parameter step from 19.5 to 19.85
#: m/s diverges.
NEWTON_SUBSPACE = {"uvlm": 4, "strip": 6}


def _subspace(subspace: int | None, aero: str) -> int:
    """The Newton--Picard subspace asked for, or the model's (:data:`NEWTON_SUBSPACE`)."""
    return NEWTON_SUBSPACE[aero] if subspace is None else int(subspace)


def _retime(state, dt: float):
    new = state.copy()
    new.history.dt = float(dt)
    return new


def wing_period_map(params, U: float, template, steps: int, aero: str = "uvlm", *,
                    corrector_tol: float = 1e-12, scales: np.ndarray | None = None) -> SteppedPeriodMap:
    """:class:`SteppedPeriodMap` of the coupled wing at ``U`` (m/s) with ``steps`` steps per
    period: the time step ``T / steps`` is set through ``numerics.dt_factor``."""
    n_chord, chord = params.lattice.n_chord, params.chord

    def dynamics_for(dt: float):
        factor = dt * n_chord * U / chord
        tight = params.updated({"numerics.dt_factor": factor, "numerics.corrector_tol": corrector_tol})
        return CoupledDynamics(tight, U=U, aero=aero)

    return SteppedPeriodMap(dynamics_for, template, steps, _retime, scales=scales)


#: Index of ``alpha_dot`` in the solver State's vector (``history.y[0]`` comes first).
ALPHA_DOT_INDEX = 3


def wing_orbit(params, U: float, *, aero: str = "uvlm", initial_state: Sequence[float] = (0.0, 0.0, 0.01, 0.0),
               transient: float = 8.0, returns: int | None = None, start=None, tol: float = 1e-9,
               method: str = "auto", subspace: int | None = None, n_multipliers: int = 8, multipliers: str = "arnoldi",
               log: Callable[[str], None] | None = None) -> tuple[PeriodicOrbit, SteppedPeriodMap]:
    """The wing's LCO at ``U`` on the section ``alpha_dot = 0`` (downward: pitch maxima).

    Time-marches from ``initial_state`` (or from the solver ``State`` ``start``, which must
    step with the default time step at ``U``) for ``transient`` seconds, estimates the
    period of ``returns`` section crossings (default: found from the repeating section
    points, :func:`approach_orbit`), and shoots on the discrete map with
    ``N = round(T / dt)`` steps per period. ``multipliers``: how a Newton--Picard orbit's
    multipliers are computed (:func:`analysis.stability.periodic.attach_multipliers`);
    ``subspace``: the Newton--Picard subspace (default the model's, :data:`NEWTON_SUBSPACE`).
    Returns the orbit and its period map."""
    dynamics = wing_dynamics(params, U, aero)
    state = dynamics.initial_state(list(initial_state)) if start is None else start
    near, period, found = approach_orbit(dynamics, state, section=ALPHA_DOT_INDEX, direction=-1, sample=dynamics.dt,
                                         transient=transient, returns=returns, max_time=transient + 40.0)
    return _shoot_wing(params, U, near, period, found, dynamics.dt, aero=aero, tol=tol, method=method,
                       subspace=subspace, n_multipliers=n_multipliers, multipliers=multipliers, log=log,
                       where=f"at U = {U:g} m/s after a {transient:g} s transient")


def _shoot_wing(params, U: float, near, period: float, returns: int, dt: float, *, aero: str, tol: float,
                method: str, subspace: int, n_multipliers: int, multipliers: str, log, where: str
                ) -> tuple[PeriodicOrbit, SteppedPeriodMap]:
    """Shoot for the wing's orbit of ``returns`` section returns from the marched state
    ``near`` (on the section) and its period estimate: ``N = round(T / dt)`` steps per period."""
    period_map = wing_period_map(params, U, near, int(round(period / dt)), aero)
    orbit = shoot(period_map, period_map.scaled(near), period, section=ALPHA_DOT_INDEX, tol=tol, method=method,
                  subspace=_subspace(subspace, aero), floquet=False, parameter=U, log=log)
    orbit.returns = returns
    _accept_orbit(period_map, orbit, where, n_multipliers, multipliers)
    return orbit, period_map


def wing_period_two(orbit: PeriodicOrbit, period_map: SteppedPeriodMap, params, *, aero: str = "uvlm",
                    displacement: float = 0.1, transient: float | None = None, tol: float = 1e-9,
                    method: str = "auto", subspace: int | None = None, n_multipliers: int = 8, multipliers: str = "arnoldi",
                    log: Callable[[str], None] | None = None) -> tuple[PeriodicOrbit, SteppedPeriodMap]:
    """Branch switching at a period doubling: the period-2 orbit born from the wing's
    period-1 ``orbit`` (at its speed ``orbit.parameter``, past the doubling: a multiplier
    ``mu < -1``).

    Just past the doubling the period-1 orbit is a fixed point of the two-return map too,
    close to the period-2 orbit, and Newton started from a time-marched state converges
    onto whichever is nearer (:func:`distinct_returns`). Instead the orbit's section state
    is displaced by ``displacement`` (scaled units: 0.1 is 1 mm of plunge or 1e-3 rad of
    pitch, see :func:`analysis.stability.linear.state_scales`) along :func:`doubling_direction`,
    marched for ``transient`` s (default :func:`doubling_transient`) with the orbit's own
    step, during which the displacement grows by ``|mu|`` a period and the rest of the
    state settles, and shot as an orbit of two returns. Raises ``ValueError`` if the orbit
    is not past a doubling, :class:`ShootingFailure` if the march does not settle (a
    subcritical doubling) or the shooting falls back onto the period-1 orbit."""
    U = orbit.parameter
    if U is None:
        raise ValueError("the orbit has no speed (orbit.parameter): shoot it with parameter=U")
    direction, mu, residual = doubling_direction(period_map, orbit)
    if log:
        log(f"branch switching at U = {U:g} m/s: multiplier {mu:.5f}, eigen-residual {residual:.2e}")
    duration = doubling_transient(orbit.period, mu) if transient is None else float(transient)
    dynamics = period_map.dynamics(orbit.period)
    start = period_map.state_at(orbit.x + displacement * direction, orbit.period)
    near, period, found = approach_orbit(dynamics, start, section=ALPHA_DOT_INDEX, direction=-1, sample=dynamics.dt,
                                         transient=duration, returns=2, max_time=duration + 40.0)
    return _shoot_wing(params, U, near, period, found, dynamics.dt, aero=aero, tol=tol, method=method,
                       subspace=subspace, n_multipliers=n_multipliers, multipliers=multipliers, log=log,
                       where=f"switched from the period-1 orbit at U = {U:g} m/s")


def distinct_returns(period_map: SteppedPeriodMap, orbit: PeriodicOrbit, returns: int, *,
                     repeat_tol: float = 1e-4) -> int:
    """The smallest ``d`` dividing ``returns`` for which the section points of the converged
    ``orbit`` repeat after ``d`` returns (``returns`` when they are all distinct).

    Shooting for a period-k orbit can converge onto a period-d orbit (d | k) traversed k/d
    times: it is a fixed point of the k-return map too, with multipliers the (k/d)-th
    powers of its own, so the orbit's multiplier near -1 shows up near +1. The orbit is
    marched for ``returns + 1`` crossings of the section alpha_dot = 0, downward (up to
    two periods: the orbit starts on the section, where the first crossing may not count),
    and its section points are compared to ``repeat_tol`` times the range of the
    motion; a converged orbit repeats to its shooting tolerance, far below that."""
    if returns <= 1:
        return 1
    dynamics = period_map.dynamics(orbit.period)
    state = period_map.state_at(orbit.x, orbit.period)
    _, P, _, spread = section_crossings(dynamics, state, section=ALPHA_DOT_INDEX, level=0.0, direction=-1,
                                         sample=dynamics.dt, needed=returns + 1, t0=0.0,
                                         limit=2.0 * orbit.period, components=slice(0, 4))
    for d in range(1, returns):
        if returns % d == 0 and float(np.max(np.abs(P[d:] - P[:-d]))) < repeat_tol * spread:
            return d
    return returns


def _accept_orbit(period_map: SteppedPeriodMap, orbit: PeriodicOrbit, where: str, n_multipliers: int,
                  multipliers: str = "arnoldi") -> None:
    """Refuse a k-return orbit that is a shorter orbit traversed several times; then (not
    before: they cost more than the check) attach the Floquet multipliers of one that is
    not, as :func:`shoot` would have."""
    k = orbit.returns or 1
    d = distinct_returns(period_map, orbit, k)
    if d < k:
        raise ShootingFailure(
            f"the period-{k} orbit {where} converged onto the period-{d} orbit traversed {k // d} times "
            f"(its multipliers are the {k // d}-th powers of that orbit's); march longer, start nearer the "
            f"period-{k} orbit, or switch onto it from the period-{d} orbit (wing_period_two)")
    attach_multipliers(period_map, orbit, n_multipliers, method=multipliers)


def continue_wing_orbit(orbit: PeriodicOrbit, period_map: SteppedPeriodMap, params, U: float, *,
                        aero: str = "uvlm", tol: float = 1e-9, method: str = "auto", subspace: int | None = None,
                        n_multipliers: int = 8, multipliers: str = "arnoldi",
                        previous: tuple[PeriodicOrbit, SteppedPeriodMap] | None = None,
                        log: Callable[[str], None] | None = None) -> tuple[PeriodicOrbit, SteppedPeriodMap]:
    """The orbit at a new speed ``U`` (m/s) from a converged one (natural-parameter
    continuation), with the same steps per period; its Newton subspace is reused (no ARPACK
    basis). The shooting starts from the previous orbit's state and period or, given a
    second converged orbit ``previous`` of the same branch (another speed, the same steps
    per period and state layout), from the secant through the two (:func:`secant_start`),
    linear in U: an error of second order in the step instead of first. Unstable orbits
    are followed too."""
    template = period_map.state_at(orbit.x, orbit.period)
    period = orbit.period
    if previous is not None:
        template, period = secant_start((orbit, period_map), previous, U)
    new_map = wing_period_map(params, U, template, period_map.steps, aero)
    new = shoot(new_map, new_map.scaled(template), period, section=ALPHA_DOT_INDEX, tol=tol, method=method,
                subspace=_subspace(subspace, aero), basis=orbit.subspace if method != "dense" else None,
                floquet=False, parameter=U, log=log)
    new.returns = orbit.returns
    _accept_orbit(new_map, new, f"continued from {orbit.parameter:g} to {U:g} m/s", n_multipliers, multipliers)
    return new, new_map


def secant_start(nearest: tuple[PeriodicOrbit, SteppedPeriodMap], other: tuple[PeriodicOrbit, SteppedPeriodMap],
                 U: float):
    """Start of the shooting at ``U`` (m/s) on the secant through two converged orbits of a
    branch, ``nearest`` and ``other`` (at other speeds): their full solver states (wing,
    Hamming history, wake) and periods interpolated or extrapolated linearly in U.
    Returns ``(state, period)``, the state marked with the nearest orbit's step. Falls back to
    the nearest orbit itself where the two cannot be combined (another number of steps per
    period or state layout, or the same speed)."""
    (o1, m1), (o0, m0) = nearest, other
    s1 = m1.state_at(o1.x, o1.period)
    if (o0.parameter is None or o1.parameter is None or o0.parameter == o1.parameter or m0.steps != m1.steps
            or o0.x.shape != o1.x.shape):
        return s1, o1.period
    v1, v0 = s1.vector(), m0.state_at(o0.x, o0.period).vector()
    if v0.shape != v1.shape:
        return s1, o1.period
    w = (float(U) - o1.parameter) / (o1.parameter - o0.parameter)
    period = o1.period + w * (o1.period - o0.period)
    if not period > 0:
        return s1, o1.period
    return s1.with_vector(v1 + w * (v1 - v0)), period


def _continuation_step(known: dict[float, tuple[PeriodicOrbit, SteppedPeriodMap]], params, *, secant: bool,
                       **options) -> Callable:
    """The step of :func:`continue_with_halving` along a branch whose converged orbits are
    ``known`` (speed -> (orbit, map)): :func:`continue_wing_orbit` from ``entry``, and with
    ``secant`` from the secant through it and the known orbit nearest the new speed."""

    def step(entry, U: float):
        previous = None
        if secant:
            others = [q for q in known if known[q] is not entry]
            if others:
                previous = known[min(others, key=lambda q: abs(q - U))]
        return continue_wing_orbit(*entry, params, U, previous=previous, **options)

    return step


def locate_wing_period_doubling(orbit: PeriodicOrbit, period_map: SteppedPeriodMap, params, low: float, high: float,
                                *, aero: str = "uvlm", tol: float = 0.01, grid: Sequence[float] | None = None,
                                max_halvings: int = 3, secant: bool = False, orbit_tol: float = 1e-9,
                                known: dict[float, tuple[PeriodicOrbit, SteppedPeriodMap]] | None = None,
                                log: Callable[[str], None] | None = None, **options) -> tuple[Crossing, dict]:
    """Speed (m/s) in ``[low, high]`` where the wing's orbit branch through ``orbit``
    (found at a speed in the bracket or near it) doubles its period, to ``tol`` m/s.
    Natural-parameter continuation from the nearest orbit computed so far (``secant``: from
    the secant through the two nearest, :func:`secant_start`); a failed step is retried
    through its midpoint, up to ``max_halvings`` times (then :class:`ShootingFailure`).
    ``orbit_tol``: the orbits' shooting tolerance (scaled residual); ``options`` go to
    :func:`continue_wing_orbit`. ``known``: a dict (speed -> (orbit, map)) that gains every
    orbit computed with its map, also when the location raises, so that a caller can go on
    from them (:func:`continue_wing_orbit_to`) or say how far the branch was followed.
    Returns the crossing and the orbits computed, by speed."""
    orbits = {} if known is None else known
    orbits[float(orbit.parameter)] = (orbit, period_map)
    step = _continuation_step(orbits, params, secant=secant, aero=aero, tol=orbit_tol, log=log, **options)

    def orbit_at(U: float) -> PeriodicOrbit:
        continue_with_halving(orbits, U, step, max_halvings=max_halvings, log=log)
        found = orbits[U][0]
        if log:
            log(f"{aero} orbit U = {U:.6g} m/s: T = {found.period:.8g} s, multipliers "
                f"{np.round(found.nontrivial()[:3], 5)}")
        return found

    crossing = locate_period_doubling(orbit_at, low, high, tol=tol, grid=grid)
    return crossing, {U: o for U, (o, _) in orbits.items()}


def orbit_extent(orbit: PeriodicOrbit, period_map: SteppedPeriodMap) -> dict[str, float]:
    """Smallest, largest and mean pitch (rad) and plunge (m) over one period of a converged
    orbit, marched step by step from its section state (the extremes at the samples: the step
    is the period over ``period_map.steps``; the means over the ``steps`` equally spaced
    samples of one period, which is the time average to the trapezoid rule's error)."""
    dynamics = period_map.dynamics(orbit.period)
    state = period_map.state_at(orbit.x, orbit.period)
    samples = [state.structural]
    for _ in range(period_map.steps):
        state, _ = dynamics.step(state)
        samples.append(state.structural)
    y = np.asarray(samples)
    period = y[:-1]  # the last sample is the first one again, one period on
    return {"alpha_min": float(y[:, 2].min()), "alpha_max": float(y[:, 2].max()),
            "alpha_mean": float(period[:, 2].mean()),
            "h_min": float(y[:, 0].min()), "h_max": float(y[:, 0].max()), "h_mean": float(period[:, 0].mean())}


#: Largest natural-parameter step (m/s) of :func:`continue_wing_orbit_to`: the UVLM's LCO
#: branch continued from 21.5 to 24 m/s in steps of 0.5 m/s converged in 3-8 Newton
#: iterations each; a failed step is halved up to three times.
CONTINUATION_STEP = 0.5


def continue_wing_orbit_to(known: dict[float, tuple[PeriodicOrbit, SteppedPeriodMap]], params, U: float, *,
                           aero: str = "uvlm", multipliers: str = "ritz",
                           log: Callable[[str], None] | None = None) -> tuple[PeriodicOrbit, SteppedPeriodMap]:
    """The orbit of the branch in ``known`` (speed -> (orbit, map), converged) at ``U`` (m/s),
    by natural-parameter continuation from the nearest known speed in steps of at most
    :data:`CONTINUATION_STEP`, each from the secant through the two nearest orbits
    (:func:`continue_wing_orbit`, :func:`secant_start`), unstable orbits too. ``known``
    gains every orbit computed."""
    start = min(known, key=lambda u: abs(u - U))
    count = int(np.ceil(abs(U - start) / CONTINUATION_STEP - 1e-9))
    if count == 0:
        return known[start]
    step = _continuation_step(known, params, secant=True, aero=aero, tol=WING_PD_ORBIT_TOL, multipliers=multipliers,
                              log=log)
    for target in np.linspace(start, U, count + 1)[1:]:
        continue_with_halving(known, float(target), step, log=log)
    return known[float(U)]  # linspace ends exactly at U, and each step adds its target or raises


# --------------------------------------------------------------------------- pseudo-arclength
#: The wing's components recorded along a continued branch (index in the solver State's vector).
WING_OBSERVABLES = {"h": Observable(0, "m", "plunge displacement (positive down)"),
                    "alpha": Observable(2, "rad", "pitch angle (positive nose up)")}

#: Speed scale (m/s) of the arclength, as the static continuation's (analysis.wing.equilibria).
WING_SPEED_SCALE = 10.0


class WingSystem:
    """The coupled wing at one speed as a system of the continuation command: a fixed-step
    flow (``advance``, ``dt``) whose period map keeps the steps per period
    (:meth:`period_map`, :func:`wing_period_map`)."""

    def __init__(self, params, U: float, aero: str):
        self.params, self.U, self.aero = params, float(U), aero
        self.dynamics = wing_dynamics(params, U, aero)
        self.dt = self.dynamics.dt

    def advance(self, state, duration: float):
        """The state ``duration`` s later (the solver's fixed step)."""
        return self.dynamics.advance(state, duration)

    def period_map(self, template, steps: int, *, scales: np.ndarray | None = None) -> SteppedPeriodMap:
        """:func:`wing_period_map` at this speed with ``steps`` steps per period."""
        return wing_period_map(self.params, self.U, template, steps, self.aero, scales=scales)


#: The wing factory's keys besides the dotted config keys: the speed and the initial state.
_WING_RUN_KEYS = {"U": 20.0, "initial_state.h": 0.0, "initial_state.h_dot": 0.0, "initial_state.alpha": 0.01,
                  "initial_state.alpha_dot": 0.0}


def _wing_factory(params: dict, aero: str) -> tuple[WingSystem, object]:
    run = check_parameters({k: v for k, v in params.items() if k in _WING_RUN_KEYS}, _WING_RUN_KEYS, "wing")
    wing = Parameters().updated({k: v for k, v in params.items() if k not in _WING_RUN_KEYS})
    system = WingSystem(wing, run["U"], aero)
    start = [run[f"initial_state.{key}"] for key in ("h", "h_dot", "alpha", "alpha_dot")]
    return system, system.dynamics.initial_state(start)


def wing_system(params: dict) -> tuple[WingSystem, object]:
    """Factory of the UVLM wing: ``U`` (m/s), ``initial_state.h`` (m), ``.h_dot`` (m/s),
    ``.alpha`` (rad), ``.alpha_dot`` (rad/s), and any dotted config key (``k_alpha2``, ...)."""
    return _wing_factory(params, "uvlm")


def strip_wing_system(params: dict) -> tuple[WingSystem, object]:
    """Factory of the Wagner strip wing (the keys of :func:`wing_system`)."""
    return _wing_factory(params, "strip")


#: The section, observables and defaults the continuation command uses for the wing.
def _wing_reflection(aero: str) -> Callable[[dict, object], np.ndarray]:
    """The ``reflection`` hint of ``--symmetric``: the mirror's signs over a wing state's
    ``vector()`` (:func:`solver.symmetry.mirror_signs`: the UVLM wake's ``x``, ``y`` keep their
    sign), or a ``ValueError`` saying why the wing of ``params`` is not its own mirror image."""

    def reflection(params: dict, state) -> np.ndarray:
        wing = Parameters().updated({k: v for k, v in params.items() if k not in _WING_RUN_KEYS})
        reason = asymmetry(wing, aero)
        if reason is not None:
            raise ValueError(f"--symmetric: the wing is not its own mirror image: {reason}")
        return mirror_signs(state)

    return reflection


_WING_HINTS = {"section": ALPHA_DOT_INDEX, "direction": -1, "transient": 8.0, "period_units": "s",
               "parameter_units": {"U": "m s-1"}, "parameter_scale": {"U": WING_SPEED_SCALE},
               "observables": WING_OBSERVABLES}
strip_wing_system.continuation_hints = {**_WING_HINTS, "reflection": _wing_reflection("strip")}
wing_system.continuation_hints = {**_WING_HINTS, "reflection": _wing_reflection("uvlm")}


def wing_orbit_problem(params, template, steps: int, aero: str = "strip", *,
                       scales: np.ndarray | None = None) -> OrbitProblem:
    """The wing's orbits continued in U (m/s) on its stepped period map with ``steps`` steps
    per base period (``returns`` times that for a multiple-period orbit), all through
    ``template``'s layout and ``scales``; pitch and plunge recorded (:data:`WING_OBSERVABLES`)."""

    def period_map_at(U: float, returns: int) -> SteppedPeriodMap:
        return wing_period_map(params, U, template, returns * steps, aero, scales=scales)

    return OrbitProblem(period_map_at, ALPHA_DOT_INDEX, parameter="U", parameter_units="m s-1",
                        parameter_long_name="free-stream speed", parameter_scale=WING_SPEED_SCALE,
                        period_units="s", observables=WING_OBSERVABLES)


def wing_orbit_branch(params, U: float, *, aero: str = "strip", U_min: float, U_max: float, direction: int = -1,
                      initial_state: Sequence[float] = (0.0, 0.0, 0.3, 0.0), transient: float = 8.0,
                      tol: float = 1e-8, step: float = 0.1, max_step: float = 0.5, min_step: float = 1e-3,
                      max_points: int = 80, locate_tol: float = 1e-3, max_period: float | None = None,
                      log: Callable[[str], None] | None = None, **options) -> OrbitBranch:
    """The wing's LCO branch through the orbit reached at ``U`` (m/s) from ``initial_state``
    (``[h, h_dot, alpha, alpha_dot]`` in m, m/s, rad, rad/s) after ``transient`` s, followed by
    pseudo-arclength continuation in U (:func:`analysis.stability.continuation.continue_orbits`,
    Newton--Picard on the stepped period map) towards ``direction``, through its folds, until
    U leaves ``[U_min, U_max]`` or the branch ends (a Hopf point, a period past ``max_period``).
    ``step``, ``max_step``, ``min_step``, ``locate_tol``: scaled arclength (the speed in units
    of :data:`WING_SPEED_SCALE`, the state in those of
    :func:`analysis.stability.linear.state_scales`). ``options`` go to ``continue_orbits``."""
    orbit, period_map = wing_orbit(params, U, aero=aero, initial_state=initial_state, transient=transient,
                                   returns=1, tol=tol, method="newton-picard", multipliers="ritz", log=log)
    template = period_map.state_at(orbit.x, orbit.period)
    problem = wing_orbit_problem(params, template, period_map.steps, aero, scales=period_map.scales)
    return continue_orbits(problem, orbit.x, orbit.period, U, p_min=U_min, p_max=U_max, direction=direction,
                           tol=tol, step=step, max_step=max_step, min_step=min_step, max_points=max_points,
                           locate_tol=locate_tol, max_period=max_period, method="newton-picard",
                           basis=orbit.subspace, log=log, **options)
