"""Pseudo-arclength continuation of periodic orbits on the period map, through folds of cycles.

An orbit of a flow is a zero of the shooting residual of :mod:`analysis.stability.periodic`
with the parameter ``p`` as one more unknown::

    G(x, T, p) = [Phi_T(x; p) - x ;  x_s - level] = 0        (n + 1 rows, n + 2 unknowns)

For a system whose period is fixed (a map's ``k`` iterations, ``section=None``) the unknowns
are ``(x, p)`` and the rows ``Phi(x; p) - x``. The unknowns are scaled: ``x`` as the period
map scales it (:func:`analysis.stability.linear.state_scales`), ``T`` by the starting period,
``p`` by ``parameter_scale``; the arclength is measured in these. Keller's method: from a
point ``y_a`` with unit tangent ``t_a`` (the kernel of ``dG/dy``, oriented along the previous
one), the predictor ``y_a + ds t_a`` is corrected by Newton on ``[G(y); t_a . (y - y_pred)] = 0``,
so the corrector moves across the branch and passes a fold of cycles, where the branch turns
back in ``p``, as any other point.

Newton's linearisation (:class:`_Linearisation`) is dense for small states (``dG/dy`` by
central differences, ``2 n + 4`` period maps) or Newton--Picard for large ones (Lust et al.,
SIAM J. Sci. Comput. 19, 1998, as in :func:`~analysis.stability.periodic.shoot`): Newton in a
dominant subspace ``V`` of the monodromy matrix kept by subspace iteration, Picard in its
complement, with three right-hand sides there (the residual, ``dPhi/dT`` and ``dPhi/dp``).
Multiple shooting (``segments = m``): for an orbit so unstable that the map's rounding, times
its multiplier, leaves single shooting a residual floor above the tolerance, the period is cut
into ``m`` segments whose starts are all unknowns (:class:`_Shooting`); each segment's rows are
conditioned by about the ``m``-th root of the multiplier, at the same cost per Newton step (the
dense linearisation differences each segment, ``2 n + 4`` period maps in all).
Steps: a failed correction (no convergence, a non-finite map, the tangent turning by more
than ``max_turn``) halves ``ds``; an easy one (at most 3 Newton iterations) grows it by 1.3,
up to ``max_step``; below ``min_step`` the branch stops with that reason.

At each point the Floquet multipliers (dense LAPACK, or Rayleigh--Ritz on the Newton subspace,
:func:`~analysis.stability.periodic.attach_multipliers`) give the stability. Three test
functions are watched between consecutive points, and a sign change is located by Brent's
method on the arclength inside the step (each trial a corrected point):

- fold: ``dp/ds``, the tangent's parameter component (a multiplier passes +1 there);
- period doubling: ``(-1)^(real multipliers below -1)`` times the nearest negative real
  multiplier's distance from -1, so that a second multiplier passing -1 on a branch already
  past a doubling changes its sign too;
- Neimark--Sacker: ``|mu| - 1`` of the largest complex pair (argument above 0.01 rad, so that
  the trivial and the fold multipliers, which split into a pair near +1 under finite
  differences, do not count);
- branch point: ``(-1)^(real multipliers above +1)`` times the nearest real multiplier's distance
  from +1, whose sign changes where a real one passes +1 and not where the list of small
  multipliers grows or shrinks; off a fold that is a symmetry-breaking (pitchfork) or
  transcritical bifurcation of cycles.

At a period doubling :func:`switch_at_doubling` starts the period-two branch along the
eigenvector of the multiplier -1 (:func:`~analysis.stability.periodic.doubling_direction`).

Symmetric orbits (:func:`symmetric_problem`). An orbit of a system equivariant under a
reflection ``R`` (``R^2 = I``) with ``x(t + T/2) = R x(t)`` is a fixed point of the reflected
half-period map ``H(x) = R Phi_{T/2}(x)``. Its multipliers ``lambda`` are square roots of the
Floquet multipliers (``mu = lambda^2``), so a strongly unstable orbit conditions Newton by
``sqrt(mu)`` and each map costs half a period. Along such a branch a ``fold`` is a fold of the
symmetric cycles (``lambda`` through +1) and a ``period doubling`` (``lambda`` through -1) is a
symmetry-breaking pitchfork of cycles; :func:`switch_at_doubling` then follows the asymmetric
orbits it gives, fixed points of ``H^2 = Phi_T`` off the symmetric ones.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np
import scipy.optimize
import xarray as xr

from ..dynamics.protocols import State
from ..dynamics.systems import build_system
from .equilibria import _bounded, _tangent
from .linear import active_mask, state_scales
from .periodic import (
    FlowPeriodMap,
    PeriodicOrbit,
    ShootingFailure,
    attach_multipliers,
    doubling_direction,
    shoot,
)

__all__ = [
    "Observable",
    "OrbitProblem",
    "OrbitPoint",
    "SpecialPoint",
    "OrbitBranch",
    "continue_orbits",
    "switch_at_doubling",
    "symmetric_problem",
    "factory_problem",
    "SPECIAL_KINDS",
]

#: The bifurcations located along a branch, in the order their test functions are checked.
SPECIAL_KINDS = ("fold", "period doubling", "Neimark-Sacker", "branch point")

#: Smallest argument (rad) of a complex multiplier pair that counts for Neimark--Sacker.
_NS_MIN_ANGLE = 0.01


@dataclass(frozen=True)
class Observable:
    """A component of ``State.vector()`` whose amplitude and mean are recorded along a branch."""

    index: int
    units: str = "1"
    long_name: str = ""
    #: Its sign under the reflection ``R`` of a symmetric problem (:func:`symmetric_problem`):
    #: -1 for a component that ``R`` negates, +1 for one it keeps.
    reflection: float = -1.0


@dataclass(frozen=True)
class OrbitProblem:
    """A family of periodic orbits in one parameter.

    ``period_map_at(p, returns)``: the period map (``FlowPeriodMap``, ``SteppedPeriodMap``)
    of the system at parameter ``p`` for orbits of ``returns`` times the base period (a
    stepped map takes ``returns`` times its base steps); every map it returns must share
    one template, scales and mask, so that their scaled coordinates agree. ``section``: the
    index (in those scaled active coordinates) of the phase condition ``x_s = level``, or
    ``None`` for a fixed period (a map iterated ``period`` times, a forced flow).
    ``discrete``: the system is a map (its orbits are sampled at every iteration).
    ``observables``: name -> :class:`Observable`, the components whose amplitude (half the
    range over one period) and mean are recorded. ``samples``: samples per period of a
    flow's observables (a stepped map samples every step). ``symmetric``: set by
    :func:`symmetric_problem`, the orbits are continued on the reflected half-period map.
    """

    period_map_at: Callable[[float, int], Any]
    section: int | None
    level: float = 0.0
    parameter: str = "p"
    parameter_units: str = "1"
    parameter_long_name: str = "continuation parameter"
    parameter_scale: float = 1.0
    period_units: str = "1"
    discrete: bool = False
    observables: Mapping[str, Observable] = field(default_factory=dict)
    samples: int = 200
    symmetric: bool = False

    def reflected_at(self, returns: int) -> bool:
        """Whether orbits of ``returns`` base periods are fixed points of the reflected map
        ``R Phi`` (a symmetric problem at odd ``returns``; at even ones ``R^2 = I``)."""
        return self.symmetric and returns % 2 == 1

    def __post_init__(self) -> None:
        if not (math.isfinite(self.parameter_scale) and self.parameter_scale > 0):
            raise ValueError(f"parameter_scale must be a finite scale > 0; got {self.parameter_scale!r}")
        if self.section is not None and not (isinstance(self.section, (int, np.integer)) and self.section >= 0):
            raise ValueError(f"section must be an index >= 0 or None; got {self.section!r}")
        if not (isinstance(self.samples, (int, np.integer)) and self.samples >= 4):
            raise ValueError(f"samples must be an integer >= 4; got {self.samples!r}")


@dataclass
class OrbitPoint:
    """A converged orbit of a branch: ``orbit`` (scaled ``x``, ``period``, multipliers,
    ``residual``, ``iterations``, ``evaluations``, ``parameter``), its unit ``tangent`` in the
    scaled unknowns ``(x, T / period_scale, p / parameter_scale)`` (no period entry for a
    fixed period), its ``arclength`` from the start (scaled), the ``step`` that reached it,
    ``amplitude`` and ``mean`` of each observable, and the motion's ``size`` (largest range
    of a scaled component over one period)."""

    orbit: PeriodicOrbit
    tangent: np.ndarray
    arclength: float
    step: float
    amplitude: dict[str, float]
    mean: dict[str, float]
    size: float
    nontrivial: np.ndarray
    #: The corrected unknowns ``y`` (with segments: every segment's start), where the next step begins.
    unknowns: np.ndarray | None = field(default=None, repr=False)

    @property
    def parameter(self) -> float:
        return float(self.orbit.parameter)

    @property
    def period(self) -> float:
        return float(self.orbit.period)

    @property
    def unstable(self) -> int:
        """Nontrivial multipliers outside the unit circle."""
        return int(np.sum(np.abs(self.nontrivial) > 1.0))


@dataclass(frozen=True)
class SpecialPoint:
    """A located bifurcation of a branch: ``kind`` (:data:`SPECIAL_KINDS`, or ``Hopf`` for the
    branch's end on an equilibrium), the ``parameter``,
    ``period``, scaled ``x`` and ``returns`` of the orbit there, the ``multiplier`` that marks
    it (nearest +1, the most negative, or the complex pair's), its ``arclength``, the index
    of the branch point before it (``after_point``), the ``tangent`` there and whether Brent
    converged (``located``; else the secant estimate between the two points)."""

    kind: str
    parameter: float
    period: float
    x: np.ndarray
    returns: int
    multiplier: complex
    arclength: float
    after_point: int
    tangent: np.ndarray
    located: bool = True
    #: ``False`` where Brent converged onto a jump of the test function (:data:`_CROSSING_TOL`):
    #: no multiplier crosses there, so the point is not a bifurcation.
    crossing: bool = True
    #: The Newton--Picard subspace there (``None`` for dense): the start of a switched branch.
    subspace: np.ndarray | None = field(default=None, repr=False)
    #: The corrected unknowns there (:attr:`OrbitPoint.unknowns`).
    unknowns: np.ndarray | None = field(default=None, repr=False)


@dataclass
class OrbitBranch:
    """The result of :func:`continue_orbits`: the ``problem``, its ``points`` in continuation
    order, the ``special_points`` located between them, ``returns`` (base periods per orbit),
    ``period_scale``, why it stopped (``status``: ``range``, ``max_points``, ``min_step``,
    ``max_period``, ``collapsed``; ``reason``: a sentence), and the period-map ``evaluations``."""

    problem: OrbitProblem
    points: list[OrbitPoint]
    special_points: list[SpecialPoint]
    returns: int
    period_scale: float
    status: str
    reason: str
    evaluations: int
    method: str
    state_weight: float = 1.0
    #: Shooting segments per orbit (1: single shooting).
    segments: int = 1

    def dataset(self) -> xr.Dataset:
        """The branch as a CF-1.10 dataset over ``point`` (:func:`_branch_dataset`)."""
        return _branch_dataset(self)

    @property
    def half_period_map(self) -> bool:
        """Symmetric orbits continued on ``H = R Phi_{T/2}`` (:func:`symmetric_problem`, odd
        ``returns``): each point's period is half the orbit's and its multipliers are H's
        ``lambda``. :meth:`reported` and the dataset give the whole orbit's instead."""
        return self.problem.reflected_at(self.returns)

    def reported(self, special: SpecialPoint) -> dict:
        """``special`` as the whole orbit has it: ``kind``, ``parameter``, ``period``, ``multiplier``.
        On the half-period map a ``period doubling`` (``lambda`` = -1 of H) is the whole orbit's
        symmetry-breaking pitchfork of cycles (``mu = lambda^2`` = +1): a ``branch point``."""
        if not self.half_period_map:
            return {"kind": special.kind, "parameter": special.parameter, "period": special.period,
                    "multiplier": special.multiplier}
        return {"kind": "branch point" if special.kind == "period doubling" else special.kind,
                "parameter": special.parameter, "period": 2.0 * special.period, "multiplier": special.multiplier ** 2}


def factory_problem(factory: Callable, params: Mapping[str, float], name: str, template: State, period: float, *,
                    section: int | None, spec: str = "the factory", symmetric: bool = False,
                    reflection: np.ndarray | None = None, **fields) -> OrbitProblem:
    """The :class:`OrbitProblem` of a user's system, continued in its parameter ``name``.

    ``factory(dict)`` returns ``(dynamics, state)`` (:func:`analysis.dynamics.systems.build_system`
    checks it); it is called with ``params`` and ``name`` set to each parameter value the
    continuation visits. The period maps share ``template`` (a state on or near the orbit)
    and its scales. A flow or a map gets a :class:`~analysis.stability.periodic.FlowPeriodMap`.
    A fixed-step system (``dynamics.period_map(template, steps, scales=...)`` and
    ``dynamics.dt``, e.g. the coupled wing) gets its own stepped period map with the steps
    per period fixed along the branch at ``round(period / dt)`` of the dynamics at the start
    (``returns`` times that for a multiple-period orbit). ``fields``: the other
    :class:`OrbitProblem` fields (units, observables, ...). ``symmetric``: the orbits with
    ``x(t + T/2) = R x(t)``, on the reflected half-period map (:func:`symmetric_problem`; a
    stepped map gets ``round(period / (2 dt))`` steps); the branch then starts from
    ``period / 2``. ``reflection``: ``R`` as signs over ``template.vector()`` (default -1 on
    every entry: a system odd in its whole state)."""
    scales, mask = state_scales(template), active_mask(template)
    first, _ = build_system(factory, params, spec)
    share = 0.5 if symmetric else 1.0
    steps = int(round(share * period / first.dt)) if hasattr(first, "period_map") else None

    def period_map_at(p: float, returns: int):
        dynamics, _ = build_system(factory, {**params, name: p}, spec)
        if steps is not None:
            return dynamics.period_map(template, returns * steps, scales=scales)
        return FlowPeriodMap(dynamics, template, scales=scales, mask=mask)

    problem = OrbitProblem(period_map_at, section, parameter=name, **fields)
    if not symmetric:
        return problem
    return symmetric_problem(problem, None if reflection is None else np.asarray(reflection)[mask])


# --------------------------------------------------------------------------- the shooting system
class _Segment:
    """One of ``m`` consecutive pieces of a period map: ``map`` run over ``fraction`` of the period."""

    def __init__(self, period_map: Any, fraction: float):
        self.map, self.fraction = period_map, float(fraction)

    def __call__(self, x: np.ndarray, period: float) -> np.ndarray:
        return self.map(x, self.fraction * period)


def _segments(period_map: Any, count: int) -> list[_Segment]:
    """``count`` segments whose composition is ``period_map`` (multiple shooting): a stepped map
    split into runs of whole steps (:meth:`~analysis.stability.periodic.SteppedPeriodMap.with_steps`),
    a flow's map into equal durations; a reflected map (:func:`symmetric_problem`) reflects after
    the last one only."""
    if count == 1:
        return [_Segment(period_map, 1.0)]
    reflected = isinstance(period_map, _ReflectedMap)
    inner = period_map.wrapped if reflected else period_map
    if hasattr(inner, "steps"):
        if not hasattr(inner, "with_steps"):
            raise ValueError("segments > 1 needs a stepped period map with with_steps(steps) (SteppedPeriodMap)")
        runs = [len(run) for run in np.array_split(np.arange(inner.steps), count)]
        if min(runs) < 2:
            raise ValueError(f"segments = {count} leaves fewer than 2 of the period's {inner.steps} steps a segment")
        pieces = [_Segment(inner.with_steps(k), k / inner.steps) for k in runs]
    else:
        pieces = [_Segment(inner, 1.0 / count) for _ in range(count)]
    if reflected:
        pieces[-1] = _Segment(_ReflectedMap(pieces[-1].map, period_map.signs), pieces[-1].fraction)
    return pieces


class _Shooting:
    """``G(y)`` and its linearisation for one family, one ``returns``.

    With ``segments = m > 1`` (multiple shooting) the period is cut into ``m`` segments
    (:func:`_segments`) and the unknowns hold the state at the start of each,
    ``y = (w x_0, ..., w x_{m-1}, T, p)``; the rows are ``Phi_i(x_i) - x_{i+1}`` (``x_m = x_0``)
    and the phase condition on ``x_0``. An orbit whose multiplier is ``mu`` then conditions each
    segment's rows by about ``mu^(1/m)`` instead of ``mu``."""

    def __init__(self, problem: OrbitProblem, returns: int, period_scale: float, *, epsilon: float,
                 method: str, subspace: int, picard: int, fixed_period: float | None, state_weight: float = 1.0,
                 segments: int = 1):
        self.problem, self.returns, self.period_scale = problem, int(returns), float(period_scale)
        #: ``y`` holds ``state_weight * x``: the state's share of the arclength.
        self.weight = float(state_weight)
        self.epsilon, self.method, self.subspace, self.picard = epsilon, method, subspace, picard
        self.autonomous = problem.section is not None
        self.fixed_period = fixed_period
        if not (isinstance(segments, (int, np.integer)) and segments >= 1):
            raise ValueError(f"segments must be an integer >= 1; got {segments!r}")
        if segments > 1 and (method != "dense" or problem.discrete):
            raise ValueError(f"segments = {segments} (multiple shooting) needs method='dense' and a flow's orbits; "
                             f"got method={method!r}{' and a map' if problem.discrete else ''}")
        self.segments = int(segments)
        self._maps: dict[float, Any] = {}
        self._pieces: dict[float, list[_Segment]] = {}
        self._segment_calls = 0
        #: Period maps evaluated (``segments`` segment maps count as one).
        self.evaluations = 0

    def period_map(self, p: float):
        if p not in self._maps:
            if len(self._maps) > 6:
                self._maps.clear()
            self._maps[p] = self.problem.period_map_at(float(p), self.returns)
        return self._maps[p]

    def segment_maps(self, p: float) -> list[_Segment]:
        """The segments of the period map at ``p`` (one, the whole map, for single shooting)."""
        if p not in self._pieces:
            if len(self._pieces) > 6:
                self._pieces.clear()
            self._pieces[p] = _segments(self.period_map(p), self.segments)
        return self._pieces[p]

    def states(self, y: np.ndarray) -> np.ndarray:
        """The scaled states at the segments' starts, one row each."""
        return (y[:-2 if self.autonomous else -1] / self.weight).reshape(self.segments, -1)

    def unpack(self, y: np.ndarray) -> tuple[np.ndarray, float, float]:
        """``(x_0, T, p)``: the orbit's state on the section, its period and the parameter."""
        s = float(y[-1]) * self.problem.parameter_scale
        T = float(y[-2]) * self.period_scale if self.autonomous else float(self.fixed_period)
        return self.states(y)[0], T, s

    def pack(self, x: np.ndarray, T: float, p: float) -> np.ndarray:
        """The unknowns of the orbit through ``x``; with segments the later starts are marched from it."""
        states = [np.asarray(x, dtype=np.float64)]
        for segment in self.segment_maps(p)[:-1]:
            states.append(self.phi_segment(segment, states[-1], T))
        tail = [T / self.period_scale] if self.autonomous else []
        return np.concatenate([self.weight * np.concatenate(states), tail, [p / self.problem.parameter_scale]])

    def phi_segment(self, segment: _Segment, x: np.ndarray, T: float) -> np.ndarray:
        self._segment_calls += 1
        if self._segment_calls == self.segments:
            self.evaluations += 1
            self._segment_calls = 0
        return segment(x, T)

    def phi(self, x: np.ndarray, T: float, p: float) -> np.ndarray:
        """The whole period map (:func:`_orbit_samples`' and a switch's direction)."""
        self.evaluations += 1
        return self.period_map(p)(x, T)

    def residual(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``G(y)`` and the last segment's image (the period map's, for single shooting)."""
        states, (_, T, p) = self.states(y), self.unpack(y)
        images = [self.phi_segment(segment, states[i], T) for i, segment in enumerate(self.segment_maps(p))]
        rows = [images[i] - states[(i + 1) % self.segments] for i in range(self.segments)]
        if self.autonomous:
            rows.append([states[0][self.problem.section] - self.problem.level])
        return np.concatenate(rows), images[-1]

    def linearise(self, y: np.ndarray, image: np.ndarray, basis: np.ndarray | None) -> "_Linearisation":
        if self.method == "dense":
            return _DenseLinearisation(self, y, image)
        return _PicardLinearisation(self, y, image, basis)


class _Linearisation:
    """``dG/dy`` at a point: Newton steps, the tangent, the monodromy's multipliers."""

    basis: np.ndarray | None = None

    def solve(self, G: np.ndarray, condition: float, normal: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def tangent(self, previous: np.ndarray | None) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError


class _DenseLinearisation(_Linearisation):
    """``dG/dy`` by central differences, segment by segment: block row ``i`` holds ``M_i`` on
    ``x_i`` and ``-I`` on ``x_{i+1}``; the monodromy matrix is ``M = M_{m-1} ... M_0``."""

    def __init__(self, shooting: _Shooting, y: np.ndarray, image: np.ndarray):
        states, (_, T, p) = shooting.states(y), shooting.unpack(y)
        (m, n), eps = states.shape, shooting.epsilon
        dT, dp = eps * shooting.period_scale, eps * shooting.problem.parameter_scale
        blocks, A = [], np.zeros((m * n, m * n))
        d_period, d_parameter = np.zeros(m * n), np.zeros(m * n)
        up, down = shooting.segment_maps(p + dp), shooting.segment_maps(p - dp)
        for i, segment in enumerate(shooting.segment_maps(p)):
            x, rows, after = states[i], slice(i * n, (i + 1) * n), (i + 1) % m
            columns = []
            for j in range(n):
                e = np.zeros(n)
                e[j] = eps
                columns.append((shooting.phi_segment(segment, x + e, T)
                                - shooting.phi_segment(segment, x - e, T)) / (2 * eps))
            blocks.append(np.column_stack(columns))
            A[rows, i * n:(i + 1) * n] = blocks[-1]
            A[rows, after * n:(after + 1) * n] -= np.eye(n)
            if shooting.autonomous:
                d_period[rows] = (shooting.phi_segment(segment, x, T + dT)
                                  - shooting.phi_segment(segment, x, T - dT)) / (2 * eps)
            d_parameter[rows] = (shooting.phi_segment(up[i], x, T) - shooting.phi_segment(down[i], x, T)) / (2 * eps)
        self.M = blocks[0]
        for block in blocks[1:]:
            self.M = block @ self.M
        extra = ([d_period] if shooting.autonomous else []) + [d_parameter]
        J = np.column_stack([A / shooting.weight, *extra])
        if shooting.autonomous:
            phase = np.zeros(J.shape[1])
            phase[shooting.problem.section] = 1.0 / shooting.weight
            J = np.vstack([J, phase])
        self.J = J

    def solve(self, G: np.ndarray, condition: float, normal: np.ndarray) -> np.ndarray:
        return np.linalg.solve(np.vstack([self.J, normal]), -np.concatenate([G, [condition]]))

    def tangent(self, previous: np.ndarray | None) -> np.ndarray:
        return _tangent(self.J, previous)


class _PicardLinearisation(_Linearisation):
    """Newton--Picard: ``V`` (n x k) spans the dominant multipliers; in its complement the
    Picard iteration ``dq <- Q v + Q M dq`` converges with the small ones."""

    def __init__(self, shooting: _Shooting, y: np.ndarray, image: np.ndarray, basis: np.ndarray):
        if not shooting.autonomous:
            raise ValueError("Newton-Picard needs a phase condition (section); a fixed period uses method='dense'")
        self.shooting = shooting
        x, T, p = shooting.unpack(y)
        self.x, self.T, self.p, self.image = x, T, p, image
        eps = shooting.epsilon
        V = basis
        self.V = V
        self.W = np.column_stack([self._jvp(V[:, k]) for k in range(V.shape[1])])
        dT = eps * shooting.period_scale
        b = (shooting.phi(x, T + dT, p) - image) / eps
        d = (shooting.phi(x, T, p + eps * shooting.problem.parameter_scale) - image) / eps
        self.dq_b, M_dq_b = self._picard(b)
        self.dq_d, M_dq_d = self._picard(d)
        k, s = V.shape[1], shooting.problem.section
        Jr = np.zeros((k + 1, k + 2))
        Jr[:k, :k] = V.T @ self.W - np.eye(k)
        Jr[:k, k] = V.T @ (b + M_dq_b)
        Jr[:k, k + 1] = V.T @ (d + M_dq_d)
        Jr[k, :k] = V[s, :]
        Jr[k, k], Jr[k, k + 1] = self.dq_b[s], self.dq_d[s]
        self.Jr = Jr
        self.basis, _ = np.linalg.qr(self.W)  # one subspace-iteration step: V <- orth(M V)

    def _jvp(self, d: np.ndarray) -> np.ndarray:
        norm = float(np.linalg.norm(d))
        if norm == 0.0:
            return np.zeros_like(d)
        e = self.shooting.epsilon / norm
        return (self.shooting.phi(self.x + e * d, self.T, self.p) - self.image) / e

    def _project(self, v: np.ndarray) -> np.ndarray:
        return v - self.V @ (self.V.T @ v)

    def _picard(self, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = self._project(rhs)
        dq = q.copy()
        for _ in range(max(1, self.shooting.picard)):
            dq = q + self._project(self._jvp(dq))
        return dq, self._jvp(dq)

    def _full(self, z: np.ndarray, dq: np.ndarray) -> np.ndarray:
        k = self.V.shape[1]
        return np.concatenate([self.V @ z[:k] + dq + z[k] * self.dq_b + z[k + 1] * self.dq_d, z[k:]])

    def solve(self, G: np.ndarray, condition: float, normal: np.ndarray) -> np.ndarray:
        n, s = self.x.size, self.shooting.problem.section
        r, g = G[:n], float(G[n])
        dq_r, M_dq_r = self._picard(r)
        w = self.shooting.weight
        nx = w * normal[:n]  # the normal's state part acting on x (y holds w x)
        row = np.concatenate([nx @ self.V, [nx @ self.dq_b + normal[n], nx @ self.dq_d + normal[n + 1]]])
        rhs = np.concatenate([-(self.V.T @ r) - self.V.T @ M_dq_r, [-g - dq_r[s], -condition - nx @ dq_r]])
        z = np.linalg.solve(np.vstack([self.Jr, row]), rhs)
        dy = self._full(z, dq_r)
        dy[:n] *= w
        return dy

    def tangent(self, previous: np.ndarray | None) -> np.ndarray:
        _, _, vt = np.linalg.svd(self.Jr)
        t = self._full(vt[-1], np.zeros_like(self.x))
        t[:self.x.size] *= self.shooting.weight
        t /= np.linalg.norm(t)
        if previous is None:
            return t if t[-1] >= 0 else -t
        return t if float(t @ previous) >= 0 else -t


# --------------------------------------------------------------------------- points
def _nontrivial(shooting: _Shooting, multipliers: np.ndarray) -> np.ndarray:
    """The multipliers without the trivial +1 of an autonomous flow (a map has none)."""
    if not shooting.autonomous or multipliers.size == 0:
        return multipliers
    return np.delete(multipliers, int(np.argmin(np.abs(multipliers - 1.0))))


def _real(mu: np.ndarray) -> np.ndarray:
    """The real ones among the multipliers ``mu`` (imaginary part at round-off)."""
    return mu[np.abs(mu.imag) <= 1e-9 * np.maximum(1.0, np.abs(mu))].real


def _test_value(kind: str, point: OrbitPoint) -> float | None:
    """The test function of ``kind`` at ``point`` (``None`` where it is not defined)."""
    if kind == "fold":
        return float(point.tangent[-1])
    mu = point.nontrivial
    if kind == "period doubling":
        # (-1) to the number of real multipliers below -1, times the nearest negative one's
        # distance from -1: on a branch already past one doubling (a multiplier of -9, say) it
        # still changes sign where a second real multiplier passes -1, which the most negative
        # one's distance does not; two reals below -1 merging into a complex pair leave it alone
        real = _real(mu)
        real = real[real < 0]
        return float((-1.0) ** int(np.sum(real < -1.0)) * np.min(np.abs(real + 1.0))) if real.size else None
    if kind == "branch point":
        # (-1) to the number of real multipliers above +1, times the nearest real one's distance
        # from +1: it changes sign only where a real multiplier passes +1. Complex pairs and the
        # real multipliers below +1 do not enter the sign, so a list that holds more or fewer of
        # the small ones (Ritz values against ARPACK's, or a list cut after one member of a
        # complex pair) leaves it alone
        real = _real(mu)
        return float((-1.0) ** int(np.sum(real > 1.0)) * np.min(np.abs(real - 1.0))) if real.size else None
    pairs = mu[np.abs(np.angle(mu)) > _NS_MIN_ANGLE]
    pairs = pairs[np.abs(pairs.imag) > 1e-9]
    return float(np.max(np.abs(pairs)) - 1.0) if pairs.size else None


def _marking_multiplier(kind: str, point: OrbitPoint) -> complex:
    mu = point.nontrivial
    if mu.size == 0:
        return complex("nan")
    if kind in ("fold", "branch point"):
        return complex(mu[int(np.argmin(np.abs(mu - 1.0)))])
    if kind == "period doubling":
        real = _real(mu)
        real = real[real < 0]
        return complex(real[int(np.argmin(np.abs(real + 1.0)))]) if real.size else complex("nan")
    pairs = mu[np.abs(np.angle(mu)) > _NS_MIN_ANGLE]
    return complex(pairs[int(np.argmax(np.abs(pairs)))]) if pairs.size else complex("nan")


def _orbit_samples(shooting: _Shooting, x: np.ndarray, T: float, p: float, starts: np.ndarray | None = None) -> np.ndarray:
    """``vector()`` of the orbit's state over one period (first sample = last), marched from
    ``x``, or with segments from each segment's start in ``starts`` (:meth:`_Shooting.states`),
    so that a strongly unstable orbit is sampled where it was converged."""
    problem = shooting.problem
    pieces = shooting.segment_maps(p) if starts is not None else [_Segment(shooting.period_map(p), 1.0)]
    starts = [x] if starts is None else starts
    samples = []
    for segment, start in zip(pieces, starts):
        period_map, duration = segment.map, segment.fraction * T
        if hasattr(period_map, "steps"):  # a stepped map: every step of the segment
            dynamics = period_map.dynamics(duration)
            state, count, h = period_map.state_at(start, duration), period_map.steps, dynamics.dt
        else:
            dynamics, state = period_map.dynamics, period_map.full_state(start)
            count = int(round(T)) if problem.discrete else max(1, int(round(segment.fraction * problem.samples)))
            h = 1.0 if problem.discrete else duration / count
        if samples:
            samples.pop()  # the segment before ended where this one starts
        samples.append(state.vector())
        for _ in range(count):
            state = dynamics.advance(state, h)
            samples.append(state.vector())
    shooting.evaluations += 1
    return np.asarray(samples)


def _range(shooting: _Shooting, samples: np.ndarray, p: float) -> float:
    """Largest range of a scaled active component over the ``samples`` of one period."""
    period_map = shooting.period_map(p)
    active = samples[:, period_map.mask] / period_map.active_scales
    return float(np.max(active.max(axis=0) - active.min(axis=0)))


def _size(shooting: _Shooting, x: np.ndarray, T: float, p: float) -> float:
    """The motion's size (:func:`_range`) of the orbit through ``x`` with period ``T`` at ``p``."""
    return _range(shooting, _orbit_samples(shooting, x, T, p), p)


# --------------------------------------------------------------------------- continuation
@dataclass
class _Options:
    tol: float
    max_iter: int
    n_multipliers: int
    multipliers: str
    max_turn: float


class _Continuer:
    """Correct points, make :class:`OrbitPoint` s, locate special points."""

    def __init__(self, shooting: _Shooting, options: _Options, log: Callable[[str], None] | None):
        self.shooting, self.options, self.log = shooting, options, log
        self.basis: np.ndarray | None = None

    def correct(self, y_pred: np.ndarray, normal: np.ndarray) -> tuple[np.ndarray, _Linearisation, np.ndarray,
                                                                        int, float]:
        """Newton on ``[G(y); normal . (y - y_pred)] = 0`` from ``y_pred``; the linearisation
        is taken at the converged point too (its tangent and subspace belong to it)."""
        sh, o = self.shooting, self.options
        y = y_pred.copy()
        basis = self.basis
        for iteration in range(o.max_iter + 1):
            G, image = sh.residual(y)
            condition = float(normal @ (y - y_pred))
            residual = float(max(np.max(np.abs(G)), abs(condition)))
            if not math.isfinite(residual):
                raise ShootingFailure(f"the period map gave a non-finite state at iteration {iteration}")
            lin = sh.linearise(y, image, basis)
            basis = lin.basis
            if residual < o.tol:
                return y, lin, image, iteration, residual
            if iteration == o.max_iter:
                raise ShootingFailure(f"the corrector did not converge in {o.max_iter} iterations "
                                      f"(residual {residual:.3g})")
            # bounded in the arclength's own unknowns (the weighted state): a (near-)singular
            # step would throw the iterate off the branch
            y = y + _bounded(lin.solve(G, condition, normal))
            if sh.autonomous and not sh.unpack(y)[1] > 0:
                raise ShootingFailure(f"the period left the physical range (T = {sh.unpack(y)[1]:.4g})")
        raise AssertionError("unreachable")  # pragma: no cover

    def point(self, y: np.ndarray, lin: _Linearisation, image: np.ndarray, iterations: int, residual: float,
              previous_tangent: np.ndarray | None, arclength: float, step: float, before: int) -> OrbitPoint:
        """The point at the corrected ``y``; ``before``: the period maps counted when its correction began."""
        sh, o = self.shooting, self.options
        x, T, p = sh.unpack(y)
        orbit = PeriodicOrbit(x=x.copy(), period=T, multipliers=np.zeros(0, dtype=complex), residual=residual,
                              iterations=iterations, method=sh.method, evaluations=0, parameter=p,
                              subspace=lin.basis, image=image, returns=sh.returns)
        if isinstance(lin, _DenseLinearisation):
            mu = np.linalg.eigvals(lin.M)
            orbit.multipliers = mu[np.argsort(-np.abs(mu))]
        else:
            period_map = sh.period_map(p)
            start = period_map.evaluations
            attach_multipliers(period_map, orbit, o.n_multipliers, method=o.multipliers)
            sh.evaluations += period_map.evaluations - start
        self.basis = orbit.subspace if orbit.subspace is not None else lin.basis
        samples = _orbit_samples(sh, x, T, p, sh.states(y) if sh.segments > 1 else None)
        orbit.evaluations = sh.evaluations - before
        amplitude, mean = {}, {}
        for name, observable in sh.problem.observables.items():
            values = samples[:, observable.index]
            if sh.problem.reflected_at(sh.returns):
                # the half period's samples end at R x(0): with their reflection they are the whole orbit
                values = np.concatenate([values[:-1], observable.reflection * values])
            amplitude[name] = float(0.5 * (values.max() - values.min()))
            mean[name] = float(values[:-1].mean())
        return OrbitPoint(orbit=orbit, tangent=lin.tangent(previous_tangent), arclength=arclength, step=step,
                          amplitude=amplitude, mean=mean, size=_range(sh, samples, p),
                          nontrivial=_nontrivial(sh, orbit.multipliers), unknowns=y.copy())

    def corrected_point(self, y_pred: np.ndarray, normal: np.ndarray, previous_tangent: np.ndarray | None,
                        arclength: float, step: float) -> OrbitPoint:
        before = self.shooting.evaluations
        y, lin, image, iterations, residual = self.correct(y_pred, normal)
        return self.point(y, lin, image, iterations, residual, previous_tangent, arclength, step, before)

    def locate(self, kind: str, a: OrbitPoint, y_a: np.ndarray, b: OrbitPoint, y_b: np.ndarray, index: int,
               locate_tol: float) -> SpecialPoint:
        """Brent on the arclength ``sigma`` of the predictor from ``a`` along its tangent."""
        t_a = a.tangent
        sigma_b = float(t_a @ (y_b - y_a))
        saved = self.basis
        found: dict[float, OrbitPoint] = {0.0: a, sigma_b: b}

        def test(sigma: float) -> float:
            if sigma not in found:
                found[sigma] = self.corrected_point(y_a + sigma * t_a, t_a, t_a, a.arclength + sigma, sigma)
            value = _test_value(kind, found[sigma])
            if value is None:
                raise ShootingFailure(f"the {kind} test function is undefined inside the step")
            return value

        located, crossing, note = True, True, ""
        try:
            sigma = scipy.optimize.brentq(test, 0.0, sigma_b, xtol=locate_tol, rtol=4 * np.finfo(float).eps)
            at = found[sigma] if sigma in found else self.corrected_point(y_a + sigma * t_a, t_a, t_a,
                                                                           a.arclength + sigma, sigma)
            miss = _crossing_miss(kind, at)
            if miss > _CROSSING_TOL:  # Brent found where the test function jumps, not a crossing
                located, crossing = False, False
                note = f" (not a crossing: the marking multiplier is {miss:.3g} off where it would cross)"
        except (ShootingFailure, ValueError, np.linalg.LinAlgError):
            fa, fb = _test_value(kind, a), _test_value(kind, b)
            located, note = False, " (not refined)"
            at = a if fa is None or fb is None else (a if abs(fa) <= abs(fb) else b)
        self.basis = saved
        if self.log:
            self.log(f"{kind} at {self.shooting.problem.parameter} = {at.parameter:.10g} "
                     f"(period {at.period:.8g}){note}")
        return SpecialPoint(kind=kind, parameter=at.parameter, period=at.period, x=at.orbit.x.copy(),
                            returns=self.shooting.returns, multiplier=_marking_multiplier(kind, at),
                            arclength=at.arclength, after_point=index, tangent=at.tangent.copy(), located=located,
                            crossing=crossing, subspace=at.orbit.subspace, unknowns=at.unknowns)


#: Largest distance of a located crossing's marking multiplier from its value there (+1, -1, or
#: the unit circle): Brent stops within ``locate_tol`` (1e-3 scaled arclength in the wing's
#: runs) of the root, where a multiplier moving by less than 20 per unit of arclength is within
#: 0.02. Further off, the test function jumped inside the step (a multiplier left the list, or
#: two real ones merged into a pair off the unit circle) and no multiplier crossed there.
_CROSSING_TOL = 0.02


def _crossing_miss(kind: str, point: OrbitPoint) -> float:
    """How far the multiplier that marks ``kind`` at ``point`` is from where it crosses
    (0 for a fold, whose test function is the tangent's parameter component)."""
    mu = _marking_multiplier(kind, point)
    if kind == "fold" or not np.isfinite(mu):
        return 0.0
    if kind == "Neimark-Sacker":
        return abs(abs(mu) - 1.0)
    return abs(mu - (-1.0 if kind == "period doubling" else 1.0))


def _sign_change(kind: str, a: OrbitPoint, b: OrbitPoint) -> bool:
    fa, fb = _test_value(kind, a), _test_value(kind, b)
    return fa is not None and fb is not None and fa * fb < 0


def _collapse(points: list[OrbitPoint], fraction: float) -> SpecialPoint | None:
    """The Hopf point where the branch's orbits shrink onto an equilibrium, or ``None``.

    Near a Hopf point the orbit's size is ``k |sigma - sigma_H|`` in the arclength, and the
    corrector goes through ``sigma_H`` onto the same small orbits crossing the section on
    its other side, so the size has a minimum there. A minimum at the last-but-one point,
    below ``fraction`` of the largest size of the branch, is read as that passage when the
    size's decrease over the step before, continued, reaches zero within the last step, or
    when the branch turned back in the parameter across it (the passage seen from the
    section's other side runs back along the same orbits; a fold of cycles has no minimum of
    the size). The parameter and the period there are extrapolated to zero size."""
    if len(points) < 3:
        return None
    before, a, b = points[-3:]
    if not (a.size < before.size and a.size <= b.size and a.size < fraction * max(pt.size for pt in points)):
        return None
    # the size's decrease from the point before, continued, must reach zero inside the last step
    reach = (a.arclength - before.arclength) * a.size / (before.size - a.size)
    turned = float(before.tangent[-1]) * float(b.tangent[-1]) < 0
    if reach > b.arclength - a.arclength and not turned:
        return None
    # p and T are even in the amplitude at a Hopf point: p = p_H + c size^2 through the two
    # points on the near side (the error is of order size^4).
    weight = a.size ** 2 / (before.size ** 2 - a.size ** 2)
    parameter = a.parameter - weight * (before.parameter - a.parameter)
    period = a.period - weight * (before.period - a.period)
    sigma_h = a.arclength + (a.arclength - before.arclength) * a.size / (before.size - a.size)
    return SpecialPoint(kind="Hopf", parameter=parameter, period=period, x=a.orbit.x.copy(),
                        returns=a.orbit.returns or 1, multiplier=complex(1.0), arclength=float(sigma_h),
                        after_point=len(points) - 3, tangent=a.tangent.copy(), located=False)


def _check_range(p_min: float, p_max: float, step: float, min_step: float, max_step: float) -> None:
    for name, value in (("p_min", p_min), ("p_max", p_max), ("step", step), ("min_step", min_step),
                        ("max_step", max_step)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite; got {value!r}")
    if not p_min < p_max:
        raise ValueError(f"need p_min < p_max; got p_min={p_min}, p_max={p_max}")
    if not 0 < min_step <= step <= max_step:
        raise ValueError(f"need 0 < min_step <= step <= max_step; got {min_step}, {step}, {max_step}")


def continue_orbits(problem: OrbitProblem, x0: np.ndarray, period0: float, p0: float, *, p_min: float,
                    p_max: float, direction: int = 1, returns: int = 1, step: float = 0.05, min_step: float = 1e-4,
                    max_step: float = 0.5, max_points: int = 200, tol: float = 1e-9, max_iter: int = 10,
                    method: str = "auto", dense_limit: int = 24, subspace: int = 6, picard: int = 2,
                    epsilon: float = 1e-6, n_multipliers: int = 8, multipliers: str = "ritz",
                    max_period: float | None = None, min_size: float = 1e-6, collapse_fraction: float = 0.1,
                    locate: bool = True,
                    locate_tol: float = 1e-6, max_turn: float = 0.5, period_scale: float | None = None,
                    state_weight: float | None = None, segments: int = 1,
                    tangent: np.ndarray | None = None, basis: np.ndarray | None = None,
                    log: Callable[[str], None] | None = None) -> OrbitBranch:
    """Pseudo-arclength continuation of the orbit near ``(x0, period0)`` at ``p0`` (module docstring).

    ``x0``: scaled active coordinates of the period map (``period_map.scaled(state)``);
    ``period0``: the period (for a fixed period: its value, e.g. the map's iterations).
    The branch starts towards ``direction`` (+1: increasing ``p``; ignored with ``tangent``,
    a scaled start tangent) and stops when ``p`` leaves ``[p_min, p_max]``, after
    ``max_points`` points, when the step falls below ``min_step``, when the period passes
    ``max_period`` (a homoclinic approach), or when the orbit passes through an
    equilibrium (a minimum of the motion's size, the largest range of a scaled component, below
    ``collapse_fraction`` of the branch's largest: a Hopf point, recorded as a special point
    of kind ``Hopf`` extrapolated from the last points, :func:`_collapse`); a corrected point
    of size below ``min_size`` is an equilibrium (a solution for every period) and is
    refused like a failed step. ``step``,
    ``min_step``, ``max_step``, ``locate_tol``: scaled arclength. ``tol``: the corrector's
    scaled max-norm residual. ``method``: ``dense``,
    ``newton-picard`` or ``auto`` (dense up to ``dense_limit`` unknowns). ``max_turn``: the
    largest angle (rad) between consecutive tangents. ``state_weight``: the factor of the
    scaled state in the arclength (default ``1 / max(1, size)`` of the start's motion, so that
    an orbit whose scaled components swing by thousands, the wing's lag states, does not
    leave the parameter a negligible share of each step). ``segments``: multiple shooting over
    that many segments of the period (:class:`_Shooting`; dense only, a flow's orbits), for an
    orbit so unstable that single shooting's residual has a floor above ``tol`` (the map's
    rounding times the multiplier); ``tangent`` then has every segment's entries. Raises
    :class:`ShootingFailure` (with the residual) when no orbit is found at the start."""
    _check_range(p_min, p_max, step, min_step, max_step)
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1; got {direction!r}")
    if not (isinstance(returns, (int, np.integer)) and returns >= 1):
        raise ValueError(f"returns must be an integer >= 1; got {returns!r}")
    if not (math.isfinite(period0) and period0 > 0):
        raise ValueError(f"period0 must be a finite period > 0; got {period0!r}")
    if multipliers not in ("ritz", "arnoldi"):
        raise ValueError(f"multipliers must be 'ritz' or 'arnoldi'; got {multipliers!r}")
    x0 = np.asarray(x0, dtype=np.float64)
    if method == "auto":
        method = "dense" if x0.size <= dense_limit or problem.section is None or segments > 1 else "newton-picard"
    if method not in ("dense", "newton-picard"):
        raise ValueError(f"method must be 'auto', 'dense' or 'newton-picard'; got {method!r}")
    if method == "newton-picard" and problem.section is None:
        raise ValueError("Newton-Picard needs a phase condition (section); a fixed period uses method='dense'")
    shooting = _Shooting(problem, returns, period_scale or period0, epsilon=epsilon, method=method,
                         subspace=subspace, picard=picard,
                         fixed_period=None if problem.section is not None else float(period0), segments=segments)
    if state_weight is None:
        state_weight = 1.0 / max(1.0, _size(shooting, x0, period0, p0))
    if not (math.isfinite(state_weight) and state_weight > 0):
        raise ValueError(f"state_weight must be a finite factor > 0; got {state_weight!r}")
    shooting.weight = float(state_weight)
    continuer = _Continuer(shooting, _Options(tol, max_iter, n_multipliers, multipliers, max_turn), log)
    if method == "newton-picard" and basis is None:
        # The starting basis from ARPACK, by the fixed-parameter shooting that also converges the start.
        start = shoot(shooting.period_map(p0), x0, period0, section=problem.section, level=problem.level, tol=tol,
                      method="newton-picard", subspace=subspace, picard=picard, floquet=False, parameter=p0, log=log)
        shooting.evaluations += start.evaluations
        x0, period0, basis = start.x, start.period, start.subspace
    continuer.basis = basis
    y0 = shooting.pack(x0, period0, p0)
    fixed = np.zeros_like(y0)
    fixed[-1] = 1.0  # the start at p0: the condition s = s0
    if tangent is not None:
        fixed = np.asarray(tangent, dtype=np.float64) / np.linalg.norm(tangent)
        if fixed.shape != y0.shape:
            raise ValueError(f"tangent has {fixed.size} entries; the unknowns have {y0.size} "
                             f"(segments = {shooting.segments}: every segment's state, the period, the parameter)")
    try:
        first = continuer.corrected_point(y0, fixed, fixed if tangent is not None else None, 0.0, 0.0)
        if problem.section is not None and first.size < min_size:
            raise ShootingFailure(f"it converged onto an equilibrium (the motion's size {first.size:.3g} is below "
                                  f"min_size = {min_size:g})")
    except (ShootingFailure, np.linalg.LinAlgError) as exc:
        G, _ = shooting.residual(y0)
        raise ShootingFailure(f"no periodic orbit found near the start at {problem.parameter} = {p0:g}: the "
                              f"start's scaled shooting residual is {float(np.max(np.abs(G))):.3g}, and the "
                              f"corrector failed: {exc}") from exc
    if tangent is None:
        first.tangent = first.tangent * float(direction)
    return _march(continuer, first, p_min=p_min, p_max=p_max, step=step, min_step=min_step, max_step=max_step,
                  max_points=max_points, max_period=max_period, min_size=min_size,
                  collapse_fraction=collapse_fraction, locate=locate,
                  locate_tol=locate_tol)


def _march(continuer: _Continuer, first: OrbitPoint, *, p_min: float, p_max: float, step: float, min_step: float,
           max_step: float, max_points: int, max_period: float | None, min_size: float,
           collapse_fraction: float, locate: bool,
           locate_tol: float) -> OrbitBranch:
    """The continuation loop from the converged ``first`` point."""
    sh = continuer.shooting
    name = sh.problem.parameter
    points, specials = [first], []
    y = first.unknowns
    ds = step
    moving = first.size >= min_size  # a map's fixed point does not move: no collapse to watch for
    status, reason = "max_points", f"made max_points = {max_points} points"
    while len(points) < max_points:
        a = points[-1]
        try:
            b = continuer.corrected_point(y + ds * a.tangent, a.tangent, a.tangent, a.arclength + ds, ds)
            turn = math.acos(min(1.0, float(a.tangent @ b.tangent)))
            if turn > continuer.options.max_turn:
                raise ShootingFailure(f"the tangent turned by {turn:.3g} rad in one step")
            if moving and b.size < min_size:
                # An equilibrium solves the shooting equations for every period: a step that
                # lands there has left the branch (its end, a Hopf point, shows as a minimum of the size).
                raise ShootingFailure(f"the corrector landed on an equilibrium (size {b.size:.3g})")
        except (ShootingFailure, np.linalg.LinAlgError, RuntimeError, ValueError) as exc:
            ds *= 0.5
            if continuer.log:
                continuer.log(f"step failed at {name} = {a.parameter:.8g} ({exc}); ds -> {ds:.3g}")
            if ds < min_step:
                status = "min_step"
                reason = (f"the step fell below min_step = {min_step:g} at {name} = {a.parameter:.8g}: "
                          f"{type(exc).__name__}: {exc}")
                break
            continue
        y_b = b.unknowns
        if locate:
            for kind in SPECIAL_KINDS:
                if kind == "branch point" and _sign_change("fold", a, b):
                    continue  # at a fold a multiplier passes +1 as well
                if _sign_change(kind, a, b):
                    specials.append(continuer.locate(kind, a, y, b, y_b, len(points) - 1, locate_tol))
        points.append(b)
        y = y_b
        if continuer.log:
            continuer.log(f"{name} = {b.parameter:.8g}: T = {b.period:.8g}, unstable {b.unstable}, "
                          f"size {b.size:.3g}, ds {ds:.3g}, {b.orbit.iterations} iterations")
        if not p_min <= b.parameter <= p_max:
            status, reason = "range", f"{name} = {b.parameter:.8g} left [{p_min:g}, {p_max:g}]"
            break
        if max_period is not None and b.period > max_period:
            status = "max_period"
            reason = f"the period {b.period:.6g} passed max_period = {max_period:g} (a homoclinic approach?)"
            break
        hopf = _collapse(points, collapse_fraction) if moving else None
        if hopf is not None:
            # The corrector went through the equilibrium onto the same orbits seen from the
            # section's other side: drop that point and the turn in p the passage made.
            points.pop()
            specials = [sp for sp in specials if not (sp.kind == "fold" and sp.after_point >= len(points) - 2)]
            specials.append(hopf)
            status = "collapsed"
            reason = f"the orbit shrank onto an equilibrium (a Hopf point) near {name} = {hopf.parameter:.8g}"
            break
        if b.orbit.iterations <= 3:
            ds = min(1.3 * ds, max_step)
    return OrbitBranch(problem=sh.problem, points=points, special_points=specials, returns=sh.returns,
                       period_scale=sh.period_scale, status=status, reason=reason, evaluations=sh.evaluations,
                       method=sh.method, state_weight=sh.weight, segments=sh.segments)


def switch_at_doubling(branch: OrbitBranch, special: SpecialPoint, *, displacement: float = 0.05, p_min: float,
                       p_max: float, **options) -> OrbitBranch:
    """The period-two branch born at the period doubling ``special`` of ``branch``.

    At the doubling the orbit of ``2 returns`` base periods has a branch point: the
    period-two branch leaves it along ``v``, the eigenvector of the multiplier -1. The first
    point is corrected on the hyperplane ``v . (y - y*) = displacement`` (scaled, ``v`` unit),
    which the period-one branch crosses only far away, and the branch goes on away from the
    period-one orbit. ``options`` go to :func:`continue_orbits`."""
    if special.kind != "period doubling":
        raise ValueError(f"special must be a period doubling; got a {special.kind!r}")
    options.pop("method", None)  # the period-one branch's method, below
    problem = branch.problem
    shooting = _Shooting(problem, branch.returns, branch.period_scale, epsilon=options.get("epsilon", 1e-6),
                         method=branch.method, subspace=options.get("subspace", 6), picard=options.get("picard", 2),
                         fixed_period=None if problem.section is not None else special.period,
                         state_weight=branch.state_weight, segments=branch.segments)
    y_star = (special.unknowns if special.unknowns is not None
              else shooting.pack(special.x, special.period, special.parameter))
    if branch.method == "dense":
        lin = _DenseLinearisation(shooting, y_star, shooting.residual(y_star)[1])
        values, vectors = np.linalg.eig(lin.M)
        k = int(np.argmin(np.abs(values + 1.0)))
        v = vectors[:, k].real
    else:
        at = PeriodicOrbit(x=special.x, period=special.period, multipliers=np.zeros(0), residual=0.0, iterations=0,
                           method="newton-picard", evaluations=0, parameter=special.parameter,
                           subspace=special.subspace)
        v, _, _ = doubling_direction(shooting.period_map(special.parameter), at, near=-1.0)
        options.setdefault("basis", special.subspace)
    v = v / np.linalg.norm(v)
    doubled = 2 * branch.returns
    period = 2.0 * special.period
    normal = np.concatenate([v, [0.0] * (y_star.size - v.size)])
    return continue_orbits(problem, special.x + displacement * v, period, special.parameter, p_min=p_min,
                           p_max=p_max, returns=doubled, tangent=normal, period_scale=2.0 * branch.period_scale,
                           method=branch.method, state_weight=options.pop("state_weight", branch.state_weight),
                           segments=options.pop("segments", branch.segments), **options)


class _ReflectedMap:
    """``R Phi(x)``: a period map followed by the reflection ``R`` (signs on the scaled active
    coordinates); every other attribute is the wrapped map's, its evaluation counts included."""

    def __init__(self, period_map: Any, signs: np.ndarray | None):
        self.wrapped, self.signs = period_map, signs

    def __call__(self, x: np.ndarray, period: float) -> np.ndarray:
        image = self.wrapped(x, period)
        return -image if self.signs is None else self.signs * image

    def __getattr__(self, name: str) -> Any:
        return getattr(self.wrapped, name)


def symmetric_problem(problem: OrbitProblem, signs: np.ndarray | None = None) -> OrbitProblem:
    """The orbits ``x(t + T/2) = R x(t)`` of ``problem`` as fixed points of ``H = R Phi_{T/2}``
    (module docstring). ``problem``'s period maps must run the half period: a flow's map takes
    the period it is given (the branch's ``period`` is then ``T / 2``), a stepped map must be
    built with half the steps of the whole orbit. ``signs``: ``R`` as +-1 on the scaled active
    coordinates (default ``-1`` on all: a system odd in its whole state). At an even number of
    returns the map is ``problem``'s own (``R^2 = I``), so that a pitchfork's switched branch
    is made of the asymmetric orbits of period ``T``."""
    if signs is not None:
        signs = np.asarray(signs, dtype=np.float64)
        if not np.all(np.abs(signs) == 1.0):
            raise ValueError("signs must be +1 or -1 on every scaled active coordinate")

    def period_map_at(p: float, returns: int):
        period_map = problem.period_map_at(p, returns)
        return _ReflectedMap(period_map, signs) if symmetric.reflected_at(returns) else period_map

    symmetric = dataclasses.replace(problem, period_map_at=period_map_at, symmetric=True)
    return symmetric


# --------------------------------------------------------------------------- dataset
def _branch_dataset(branch: OrbitBranch) -> xr.Dataset:
    problem, points = branch.problem, branch.points
    name, units = problem.parameter, problem.parameter_units
    # a branch on the half-period map is reported as whole orbits (OrbitBranch.reported)
    factor, power = (2.0, 2) if branch.half_period_map else (1.0, 1)
    width = max((pt.nontrivial.size for pt in points), default=0)
    mu = np.full((len(points), width), np.nan + 0j)
    for i, pt in enumerate(points):
        mu[i, :pt.nontrivial.size] = pt.nontrivial ** power
    one = {"units": "1"}
    data: dict[str, tuple] = {
        "period": ("point", [factor * pt.period for pt in points],
                   {"units": problem.period_units, "long_name": "period"}),
        "multiplier_real": (("point", "multiplier"), mu.real,
                            {**one, "long_name": "real part of a nontrivial Floquet multiplier (decreasing modulus)"}),
        "multiplier_imag": (("point", "multiplier"), mu.imag,
                            {**one, "long_name": "imaginary part of a nontrivial Floquet multiplier"}),
        "multiplier_modulus": (("point", "multiplier"), np.abs(mu),
                               {**one, "long_name": "modulus of a nontrivial Floquet multiplier"}),
        "stable": ("point", np.array([pt.unstable == 0 for pt in points], dtype=np.int8),
                   {**one, "long_name": "1: every nontrivial multiplier inside the unit circle"}),
        "unstable_multipliers": ("point", np.array([pt.unstable for pt in points], dtype=np.int32),
                                 {**one, "long_name": "nontrivial multipliers outside the unit circle"}),
        "arclength": ("point", [pt.arclength for pt in points],
                      {**one, "long_name": "pseudo-arclength from the start in the scaled unknowns"}),
        "step": ("point", [pt.step for pt in points], {**one, "long_name": "arclength step that reached the point"}),
        "dp_ds": ("point", [float(pt.tangent[-1]) for pt in points],
                  {**one, "long_name": "parameter component of the unit tangent (scaled; changes sign at a fold)"}),
        "residual": ("point", [pt.orbit.residual for pt in points],
                     {**one, "long_name": "scaled max-norm shooting residual"}),
        "newton_iterations": ("point", np.array([pt.orbit.iterations for pt in points], dtype=np.int32),
                              {**one, "long_name": "corrector iterations"}),
        "period_maps": ("point", np.array([pt.orbit.evaluations for pt in points], dtype=np.int64),
                        {**one, "long_name": "period-map evaluations of the point (corrector, multipliers, samples)"}),
        "size": ("point", [pt.size for pt in points],
                 {**one, "long_name": "largest range of a scaled state component over one period"}),
    }
    for key, observable in problem.observables.items():
        label = observable.long_name or key
        data[f"{key}_amplitude"] = ("point", [pt.amplitude[key] for pt in points],
                                    {"units": observable.units, "long_name": f"amplitude (half the range) of {label}"})
        data[f"{key}_mean"] = ("point", [pt.mean[key] for pt in points],
                               {"units": observable.units, "long_name": f"mean over one period of {label}"})
    specials = [dataclasses.replace(sp, **{key: value for key, value in branch.reported(sp).items()
                                           if key != "parameter"}) for sp in branch.special_points]
    data.update({
        "special_kind": ("special", np.array([sp.kind for sp in specials], dtype=object),
                         {"long_name": "bifurcation located on the branch (" + ", ".join(SPECIAL_KINDS)
                          + "; Hopf: the orbits' end on an equilibrium, extrapolated)"}),
        f"special_{name}": ("special", [sp.parameter for sp in specials],
                            {"units": units, "long_name": f"{problem.parameter_long_name} at the bifurcation"}),
        "special_period": ("special", [sp.period for sp in specials],
                           {"units": problem.period_units, "long_name": "period at the bifurcation"}),
        "special_multiplier_real": ("special", [sp.multiplier.real for sp in specials],
                                    {**one, "long_name": "real part of the multiplier that marks the bifurcation"}),
        "special_multiplier_imag": ("special", [sp.multiplier.imag for sp in specials],
                                    {**one, "long_name": "imaginary part of the multiplier that marks it"}),
        "special_after_point": ("special", np.array([sp.after_point for sp in specials], dtype=np.int32),
                                {**one, "long_name": "index of the branch point before the bifurcation"}),
        "special_located": ("special", np.array([1 if sp.located else (0 if sp.crossing else -1) for sp in specials],
                                                dtype=np.int8),
                            {**one, "long_name": "1: refined by Brent on the arclength; 0: the nearer end point; "
                                                 "-1: the test function jumped there and no multiplier crossed"}),
    })
    last = points[-1]
    coords = {name: ("point", [pt.parameter for pt in points], {"units": units,
                                                                "long_name": problem.parameter_long_name})}
    attrs = {"Conventions": "CF-1.10", "status": branch.status, "status_reason": branch.reason,
             "last_point": len(points) - 1, f"last_{name}": last.parameter, "last_period": factor * last.period,
             "parameter": name, "returns": branch.returns, "method": branch.method,
             "period_map_evaluations": branch.evaluations, "shooting_segments": branch.segments,
             "symmetric_orbits": int(branch.half_period_map)}
    if branch.half_period_map:
        attrs["symmetry"] = ("x(t + T/2) = R x(t), continued on H = R Phi_{T/2}; reported as whole orbits: the "
                             "period T, the multipliers mu = lambda^2 of H's lambda, H's period doubling as the "
                             "symmetry-breaking pitchfork (branch point)")
    return xr.Dataset(data, coords=coords, attrs=attrs)
