"""Periodic orbits by Poincare-section shooting, their Floquet multipliers, and their bifurcations.

A periodic orbit of period ``T`` through a point ``x`` of the section ``x_s = level`` is a
zero of the *shooting residual*::

    r(x, T) = Phi_T(x) - x = 0,        x_s - level = 0,

with ``Phi_T`` the system advanced by ``T``; the section row is the phase condition
(the Poincare section of the response analysis, ``alpha_dot = 0`` for the wing). The
unknowns are scaled (``x_i / scale_i``, :func:`analysis.stability.linear.state_scales`) and so
are the residual rows, so one tolerance fits all components.

Period maps (:class:`FlowPeriodMap`, :class:`SteppedPeriodMap`)
    ``Phi_T`` needs ``T`` as a continuous unknown. A flow whose ``advance`` takes any
    duration gives it directly. The coupled wing steps with a fixed ``dt`` (and its
    wake is made of rows ``U dt`` long), so :class:`SteppedPeriodMap` instead keeps the
    number of steps per period ``N`` fixed and sets the time step to ``dt = T / N``
    (``numerics.dt_factor`` changes by less than ``1/(2N)``): a periodic orbit is then
    an exact fixed point of the discrete map ``Phi^N`` of the full solver state
    (structure, Hamming history, wake).

Solvers (:func:`shoot`)
    ``method="dense"``: Newton on the bordered system
    ``[[M - I, dPhi/dT], [e_s^T, 0]]`` with ``M = dPhi_T/dx`` by central differences.
    ``method="newton-picard"`` (Lust, Roose, Spence & Champneys, SIAM J. Sci. Comput. 19,
    1998) for large states: ``M`` is never formed. An orthonormal basis ``V`` of its
    dominant invariant subspace (the multipliers that are not small: the trivial one,
    the structural ones) is kept by one subspace-iteration step per Newton step (the
    basis comes from ARPACK at the start). Newton is done in ``V`` (a small bordered
    system with ``V^T M V``), Picard iteration (``dq <- Q (r + b dT) + Q M dq``, contracting
    with the small multipliers; the period's part ``b = dPhi/dT`` solved separately, since
    for the wing a change of ``T`` stretches every wake row) in its complement.

Floquet multipliers (:func:`floquet_multipliers`) are the eigenvalues of ``M`` at the
converged orbit (dense LAPACK or ARPACK); one of them is the trivial ``1`` (the phase
direction). :func:`orbit_bifurcation` reads the others: a real multiplier through
``-1`` is a period doubling, through ``+1`` a fold (or symmetry breaking), a complex
pair through the unit circle a Neimark--Sacker bifurcation. :func:`locate_period_doubling`
brackets and refines (Brent) where the most negative multiplier passes ``-1``.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Sequence

import numpy as np
import scipy.sparse.linalg

from ..dynamics.protocols import Dynamics, State
from .linear import Crossing, active_mask, locate_crossing, state_scales

__all__ = [
    "FlowPeriodMap",
    "SteppedPeriodMap",
    "PeriodicOrbit",
    "ShootingFailure",
    "shoot",
    "floquet_multipliers",
    "orbit_bifurcation",
    "approach_orbit",
    "locate_period_doubling",
    "section_crossings",
    "attach_multipliers",
    "ritz_multipliers",
    "doubling_direction",
    "doubling_transient",
    "continue_with_halving",
    "most_negative_multiplier",
]


class ShootingFailure(RuntimeError):
    """Newton (or Newton--Picard) shooting did not converge."""


# --------------------------------------------------------------------------- period maps
class _PeriodMapBase:
    def __init__(self, template: State, scales: np.ndarray | None, mask: np.ndarray | None):
        self.template = template
        self.base = template.vector()
        self.mask = active_mask(template) if mask is None else np.asarray(mask, dtype=bool)
        self.scales = state_scales(template) if scales is None else np.asarray(scales, dtype=np.float64)
        if self.scales.shape != self.base.shape or self.mask.shape != self.base.shape:
            raise ValueError("scales and mask must have the shape of the template's vector()")
        self.active_scales = self.scales[self.mask]
        self.evaluations = 0
        #: Evaluations by phase of the computation (:meth:`counting`); they sum to ``evaluations``.
        self.counts: dict[str, int] = {}
        self.phase = "other"

    @contextmanager
    def counting(self, phase: str) -> Iterator[None]:
        """Count the evaluations made inside the block under ``phase`` (``counts[phase]``)."""
        outer, self.phase = self.phase, phase
        try:
            yield
        finally:
            self.phase = outer

    def _count(self) -> None:
        self.evaluations += 1
        self.counts[self.phase] = self.counts.get(self.phase, 0) + 1

    @property
    def size(self) -> int:
        return int(self.mask.sum())

    def scaled(self, state: State) -> np.ndarray:
        """Scaled active coordinates of a state."""
        return state.vector()[self.mask] / self.active_scales

    def full_state(self, x: np.ndarray) -> State:
        """The template with its active entries set from the scaled ``x``."""
        full = self.base.copy()
        full[self.mask] = np.asarray(x, dtype=np.float64) * self.active_scales
        return self.template.with_vector(full)

    def __call__(self, x: np.ndarray, period: float) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError


class FlowPeriodMap(_PeriodMapBase):
    """``Phi_T(x)`` of a dynamics whose ``advance`` takes any duration (scaled, active)."""

    def __init__(self, dynamics: Dynamics, template: State, *, scales: np.ndarray | None = None,
                 mask: np.ndarray | None = None):
        super().__init__(template, scales, mask)
        self.dynamics = dynamics

    def __call__(self, x: np.ndarray, period: float) -> np.ndarray:
        self._count()
        return self.scaled(self.dynamics.advance(self.full_state(x), float(period)))


class SteppedPeriodMap(_PeriodMapBase):
    """``Phi^N`` of a fixed-step dynamics with its step set to ``T / N``.

    ``dynamics_for(dt)`` builds the dynamics stepping with (about) ``dt``; its own
    ``dt`` attribute is used exactly. ``retime(state, dt)`` returns the state marked with
    step ``dt`` (for the solver: ``history.dt``)."""

    def __init__(self, dynamics_for: Callable[[float], Any], template: State, steps: int,
                 retime: Callable[[State, float], State], *, scales: np.ndarray | None = None,
                 mask: np.ndarray | None = None):
        if not (isinstance(steps, (int, np.integer)) and steps >= 2):
            raise ValueError(f"steps must be an integer >= 2; got {steps!r}")
        super().__init__(template, scales, mask)
        self.dynamics_for, self.steps, self.retime = dynamics_for, int(steps), retime
        self._cache: dict[float, Any] = {}

    def dynamics(self, period: float):
        """The dynamics stepping ``period / steps`` (cached)."""
        dt = float(period) / self.steps
        if dt not in self._cache:
            if len(self._cache) > 8:
                self._cache.clear()
            self._cache[dt] = self.dynamics_for(dt)
        return self._cache[dt]

    def with_steps(self, steps: int) -> "SteppedPeriodMap":
        """The same map over ``steps`` steps of the same length: called with ``period * steps /
        self.steps`` it is a segment of this one (multiple shooting)."""
        return SteppedPeriodMap(self.dynamics_for, self.template, steps, self.retime, scales=self.scales,
                                mask=self.mask)

    def state_at(self, x: np.ndarray, period: float) -> State:
        dynamics = self.dynamics(period)
        return self.retime(self.full_state(x), dynamics.dt)

    def __call__(self, x: np.ndarray, period: float) -> np.ndarray:
        dynamics = self.dynamics(period)
        state = self.retime(self.full_state(x), dynamics.dt)
        self._count()
        return self.scaled(dynamics.advance(state, self.steps * dynamics.dt))


# --------------------------------------------------------------------------- orbits
@dataclass
class PeriodicOrbit:
    """A converged periodic orbit.

    ``x``: scaled active coordinates of its point on the section; ``period`` (s, or the
    flow's time unit); ``multipliers``: Floquet multipliers found (decreasing ``|mu|``;
    all of them for ``dense``, the leading ones otherwise); ``residual``: scaled
    max-norm of the shooting residual; ``iterations`` (Newton); ``method``;
    ``evaluations`` of the period map; ``parameter``: the continuation parameter, if any.
    """

    x: np.ndarray
    period: float
    multipliers: np.ndarray
    residual: float
    iterations: int
    method: str
    evaluations: int
    parameter: float | None = None
    subspace: np.ndarray | None = field(default=None, repr=False)
    #: Section returns per period (period-k orbit), where known.
    returns: int | None = None
    #: Period-map evaluations by phase (``residual``, ``subspace``, ``newton``, ``picard``,
    #: ``multipliers``); they sum to ``evaluations``.
    counts: dict[str, int] = field(default_factory=dict, repr=False)
    #: ``Phi_T(x)`` at the converged ``x`` (scaled active coordinates), kept so the
    #: multipliers' difference quotients need not recompute it.
    image: np.ndarray | None = field(default=None, repr=False)
    #: Largest error estimate (condition number x relative eigen-residual) of the leading
    #: multipliers when they come from Rayleigh--Ritz on the subspace (:func:`ritz_multipliers`).
    ritz_error: float | None = None

    def nontrivial(self) -> np.ndarray:
        """The multipliers without the trivial one (the real one closest to 1)."""
        mu = self.multipliers
        if mu.size == 0:
            return mu
        k = int(np.argmin(np.abs(mu - 1.0)))
        return np.delete(mu, k)

    @property
    def trivial_multiplier(self) -> complex:
        mu = self.multipliers
        return complex(mu[int(np.argmin(np.abs(mu - 1.0)))])

    @property
    def stable(self) -> bool:
        """All nontrivial multipliers inside the unit circle."""
        rest = self.nontrivial()
        return bool(rest.size == 0 or np.max(np.abs(rest)) < 1.0)

    def as_dict(self) -> dict[str, Any]:
        rest = self.nontrivial()
        return {"period": self.period, "frequency": 1.0 / self.period, "residual": self.residual,
                "iterations": self.iterations, "method": self.method, "evaluations": self.evaluations,
                "trivial_multiplier": [self.trivial_multiplier.real, self.trivial_multiplier.imag],
                "multipliers_real": rest.real.tolist(), "multipliers_imag": rest.imag.tolist(),
                "multipliers_modulus": np.abs(rest).tolist(), "stable": self.stable,
                "bifurcation": orbit_bifurcation(self), "returns": self.returns,
                "evaluations_by_phase": dict(self.counts), "ritz_error": self.ritz_error}


def orbit_bifurcation(orbit: PeriodicOrbit, imag_tol: float = 1e-6) -> str:
    """What the leading nontrivial multiplier says: ``stable``, or the instability it
    marks once outside the unit circle: ``period doubling`` (real, < -1), ``fold`` (real,
    > +1: a fold or a symmetry-breaking bifurcation of cycles), ``Neimark-Sacker``
    (complex pair)."""
    rest = orbit.nontrivial()
    if rest.size == 0:
        return "stable"
    k = int(np.argmax(np.abs(rest)))
    mu = rest[k]
    if abs(mu) < 1.0:
        return "stable"
    if abs(mu.imag) > imag_tol:
        return "Neimark-Sacker"
    return "period doubling" if mu.real < 0 else "fold"


def _jvp(period_map, x: np.ndarray, T: float, d: np.ndarray, base: np.ndarray, epsilon: float) -> np.ndarray:
    """Forward-difference ``M d`` (``base = Phi_T(x)``)."""
    norm = float(np.linalg.norm(d))
    if norm == 0.0:
        return np.zeros_like(d)
    e = epsilon / norm
    return (period_map(x + e * d, T) - base) / e


def _dense_monodromy(period_map, x: np.ndarray, T: float, epsilon: float) -> tuple[np.ndarray, np.ndarray]:
    """Central-difference ``M = dPhi_T/dx`` and ``dPhi_T/dT``."""
    n = x.size
    M = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = epsilon
        M[:, j] = (period_map(x + e, T) - period_map(x - e, T)) / (2 * epsilon)
    dT = epsilon * max(1.0, abs(T))
    b = (period_map(x, T + dT) - period_map(x, T - dT)) / (2 * dT)
    return M, b


def floquet_multipliers(period_map, x: np.ndarray, period: float, *, method: str = "auto", n_eigs: int = 8,
                        dense_limit: int = 200, epsilon: float = 1e-6, tol: float = 1e-8,
                        seed: int = 0) -> np.ndarray:
    """Eigenvalues of ``M = dPhi_T/dx`` at ``(x, T)``, decreasing in modulus: all of them
    (``dense``, central differences) or the ``n_eigs`` largest (``arnoldi``, forward
    differences, ARPACK tolerance ``tol``)."""
    n = x.size
    if method == "auto":
        method = "dense" if n <= dense_limit else "arnoldi"
    if method == "dense":
        M, _ = _dense_monodromy(period_map, x, period, epsilon)
        mu = np.linalg.eigvals(M)
    elif method == "arnoldi":
        base = period_map(x, period)
        op = scipy.sparse.linalg.LinearOperator((n, n), dtype=np.float64,
                                                matvec=lambda d: _jvp(period_map, x, period, d, base, epsilon))
        mu = scipy.sparse.linalg.eigs(op, k=n_eigs, which="LM", ncv=min(n - 1, max(2 * n_eigs + 2, 16)),
                                      tol=tol, v0=np.random.default_rng(seed).standard_normal(n),
                                      return_eigenvectors=False)
    else:
        raise ValueError(f"method must be 'auto', 'dense' or 'arnoldi'; got {method!r}")
    return mu[np.argsort(-np.abs(mu))]


def _orthonormal_real(vectors: np.ndarray, size: int) -> np.ndarray:
    """Real orthonormal basis (columns) of the span of complex ``vectors`` (at most ``size``)."""
    parts = []
    for k in range(vectors.shape[1]):
        v = vectors[:, k]
        parts.append(v.real)
        if np.linalg.norm(v.imag) > 1e-12 * np.linalg.norm(v.real):
            parts.append(v.imag)
    Q, R = np.linalg.qr(np.array(parts).T)
    keep = np.abs(np.diag(R)) > 1e-10 * np.max(np.abs(np.diag(R)))
    return Q[:, keep][:, :size]


def shoot(period_map, x0: np.ndarray, period0: float, *, section: int, level: float = 0.0, tol: float = 1e-10,
          max_iter: int = 25, method: str = "auto", dense_limit: int = 24, epsilon: float = 1e-6,
          subspace: int = 6, picard: int = 2, basis: np.ndarray | None = None, floquet: bool = True,
          n_multipliers: int = 8, multipliers: str = "arnoldi", ritz_tol: float = 1e-4,
          parameter: float | None = None, log: Callable[[str], None] | None = None) -> PeriodicOrbit:
    """Newton (or Newton--Picard) shooting for the orbit through the section
    ``x[section] = level`` near ``(x0, period0)`` (module docstring).

    ``x0`` in the period map's scaled active coordinates; ``tol`` on the scaled max-norm of
    the residual. ``method``: ``dense``, ``newton-picard`` or ``auto`` (dense up to
    ``dense_limit`` unknowns: a dense iteration costs ``2 n + 2`` period maps and its
    multipliers ``2 n`` more, a Newton--Picard one about ``2 subspace + 7`` and its Ritz
    multipliers ``subspace + 1``; measured on the strip wing, 48 unknowns, 1,584 maps dense
    against 152 for its first period doubling, docs/performance.md). ``subspace``: size of the Newton subspace, ``picard``:
    Picard iterations per step in its complement, ``basis``: a starting basis
    (e.g. from a nearby orbit: no ARPACK run then). ``floquet``: compute the multipliers at
    the end (``n_multipliers`` of them for large states; ``multipliers`` and ``ritz_tol`` as
    in :func:`attach_multipliers`). ``log``: progress messages. The orbit's ``counts`` say
    which phase spent the period maps.
    """
    x = np.array(x0, dtype=np.float64)
    T = float(period0)
    n = x.size
    if not (0 <= section < n):
        raise ValueError(f"section must index the state (0 <= section < {n}); got {section!r}")
    if not (math.isfinite(T) and T > 0):
        raise ValueError(f"period0 must be a finite period > 0; got {period0!r}")
    if method == "auto":
        method = "dense" if n <= dense_limit else "newton-picard"
    if method not in ("dense", "newton-picard"):
        raise ValueError(f"method must be 'auto', 'dense' or 'newton-picard'; got {method!r}")
    start_evaluations = period_map.evaluations
    start_counts = dict(period_map.counts)
    residual = math.inf
    V = basis
    if V is not None and V.shape[0] != n:
        V = None  # a basis of another state layout: build a fresh one
    iteration = 0
    for iteration in range(max_iter + 1):
        with period_map.counting("residual"):
            image = period_map(x, T)
        r = image - x
        g = x[section] - level
        residual = float(max(np.max(np.abs(r)), abs(g)))
        if log:
            log(f"shoot {method}: iteration {iteration}, T = {T:.10g}, residual {residual:.3e}")
        if not math.isfinite(residual):
            raise ShootingFailure(f"shooting diverged (non-finite residual) at iteration {iteration}")
        if residual < tol:
            break
        if iteration == max_iter:
            raise ShootingFailure(f"shooting did not converge in {max_iter} iterations (residual {residual:.3g})")
        if method == "dense":
            with period_map.counting("newton"):
                M, b = _dense_monodromy(period_map, x, T, epsilon)
            A = np.zeros((n + 1, n + 1))
            A[:n, :n] = M - np.eye(n)
            A[:n, n] = b
            A[n, section] = 1.0
            delta = np.linalg.solve(A, -np.concatenate([r, [g]]))
            x = x + delta[:n]
            T = T + float(delta[n])
            if not T > 0:
                raise ShootingFailure(f"the period left the physical range (T = {T:.4g}) at iteration {iteration}")
            continue
        # ---- Newton--Picard
        if V is None:
            V = _dominant_subspace(period_map, x, T, image, subspace, epsilon)
        with period_map.counting("newton"):
            W = np.column_stack([_jvp(period_map, x, T, V[:, k], image, epsilon) for k in range(V.shape[1])])
            dT = epsilon * max(1.0, abs(T))
            b = (period_map(x, T + dT) - image) / dT
        S = V.T @ W
        # Picard in the complement. Q-projecting (M - I) dx + b dT = -r (with Q M V ~ 0) gives
        # dq = (I - QMQ)^-1 Q (r + b dT) = dq_r + dT dq_b: two Picard solves. The dT part
        # matters for the wing: a change of T changes dt and with it every wake row's length.
        def project(v: np.ndarray) -> np.ndarray:
            return v - V @ (V.T @ v)

        def picard_solve(rhs_vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            q = project(rhs_vector)
            d = q.copy()
            for _ in range(max(1, picard)):
                d = q + project(_jvp(period_map, x, T, d, image, epsilon))
            return d, _jvp(period_map, x, T, d, image, epsilon)

        with period_map.counting("picard"):
            dq_r, M_dq_r = picard_solve(r)
            dq_b, M_dq_b = picard_solve(b)
        p = V.shape[1]
        A = np.zeros((p + 1, p + 1))
        A[:p, :p] = S - np.eye(p)
        A[:p, p] = V.T @ (b + M_dq_b)
        A[p, :p] = V[section, :]
        A[p, p] = dq_b[section]
        rhs = np.concatenate([-(V.T @ r) - V.T @ M_dq_r, [-g - dq_r[section]]])
        sol = np.linalg.solve(A, rhs)
        x = x + V @ sol[:p] + dq_r + sol[p] * dq_b
        T = T + float(sol[p])
        if not T > 0:
            raise ShootingFailure(f"the period left the physical range (T = {T:.4g}) at iteration {iteration}")
        # one subspace-iteration step: V <- orth(M V)
        V, _ = np.linalg.qr(W)
    if method == "newton-picard" and V is None:  # a start already on the orbit: its subspace all the same
        V = _dominant_subspace(period_map, x, T, image, subspace, epsilon)
    counts = {k: v - start_counts.get(k, 0) for k, v in period_map.counts.items() if v != start_counts.get(k, 0)}
    orbit = PeriodicOrbit(x=x, period=T, multipliers=np.zeros(0, dtype=complex), residual=residual,
                          iterations=iteration, method=method, evaluations=period_map.evaluations - start_evaluations,
                          parameter=parameter, subspace=V, counts=counts, image=image)
    if floquet:
        attach_multipliers(period_map, orbit, n_multipliers, epsilon=epsilon, method=multipliers, ritz_tol=ritz_tol)
    return orbit


def _dominant_subspace(period_map, x: np.ndarray, T: float, image: np.ndarray, subspace: int,
                       epsilon: float) -> np.ndarray:
    """An orthonormal real basis of the monodromy matrix's ``subspace`` dominant eigenvectors at ``(x, T)``
    (ARPACK on difference quotients about ``image = Phi_T(x)``): the Newton--Picard subspace's start."""
    n = x.size
    op = scipy.sparse.linalg.LinearOperator((n, n), dtype=np.float64,
                                            matvec=lambda d: _jvp(period_map, x, T, d, image, epsilon))
    with period_map.counting("subspace"):
        _, vecs = scipy.sparse.linalg.eigs(op, k=subspace, which="LM", ncv=min(n - 1, 2 * subspace + 4),
                                           tol=1e-4, v0=np.random.default_rng(0).standard_normal(n))
    return _orthonormal_real(vecs, subspace + 1)


def ritz_multipliers(period_map, orbit: PeriodicOrbit, *, epsilon: float = 1e-6, tol: float = 1e-4,
                     floor: float = 1e-2, max_sweeps: int = 3) -> bool:
    """The leading Floquet multipliers of a Newton--Picard ``orbit`` by Rayleigh--Ritz on its
    own Newton subspace ``V`` (``p`` columns): ``W = M V`` at the converged orbit (``p``
    period maps, the orbit's stored image as the base of the difference quotients) and the
    eigenvalues ``mu`` of ``V^T W = Y diag(mu) Y^-1``.

    Each Ritz pair's error is estimated as ``kappa_j r_j``: ``r_j = |W y_j - mu_j V y_j| / |y_j|``
    is its eigen-residual, measured on ``M`` itself, and ``kappa_j = |y_j| |(Y^-1)_j|`` the
    condition number of ``mu_j`` in the subspace (first-order perturbation theory; a
    non-normal ``M`` has ``kappa >> 1``: measured ~50 on the strip wing's LCO, where a residual
    of 2e-7 left the multiplier 1e-5 from ARPACK's). The subspace is what the Newton
    iterations kept by subspace iteration (and the continuation carried from the previous
    orbit), so it spans the dominant multipliers to the ratio of the first neglected one to
    them, and one application of ``M`` usually suffices. While the largest estimate among the
    multipliers with ``|mu| >= floor`` is above ``tol``, the basis is iterated once more
    (``V <- orth(W)``, ``p`` more maps), up to ``max_sweeps`` applications, and not after an
    estimate that did not halve (the difference quotients' noise, ~1e-6 relative, is the
    floor). Sets ``orbit.multipliers`` (all ``p`` Ritz values, decreasing ``|mu|``),
    ``orbit.ritz_error`` (the largest estimate) and the improved ``orbit.subspace``, counts
    the maps under ``multipliers``; returns whether ``tol`` was met (else the caller falls
    back to ARPACK)."""
    if orbit.subspace is None:
        raise ValueError("Rayleigh-Ritz multipliers need a Newton-Picard orbit (orbit.subspace)")
    x, T, V = orbit.x, orbit.period, orbit.subspace
    previous = math.inf
    with period_map.counting("multipliers"):
        base = orbit.image if orbit.image is not None else period_map(x, T)
        for _ in range(max(1, max_sweeps)):
            W = np.column_stack([_jvp(period_map, x, T, V[:, k], base, epsilon) for k in range(V.shape[1])])
            values, Y = np.linalg.eig(V.T @ W)
            norms = np.linalg.norm(Y, axis=0)
            residuals = np.linalg.norm(W @ Y - (V @ Y) * values, axis=0) / norms
            kappa = norms * np.linalg.norm(np.linalg.inv(Y), axis=1)
            leading = np.abs(values) >= floor
            worst = float(np.max((kappa * residuals)[leading])) if np.any(leading) else 0.0
            orbit.multipliers = values[np.argsort(-np.abs(values))]
            orbit.ritz_error = worst
            orbit.subspace = V
            if worst <= tol or worst > 0.5 * previous:
                break
            previous = worst
            V, _ = np.linalg.qr(W)
    return worst <= tol


def attach_multipliers(period_map, orbit: PeriodicOrbit, n_multipliers: int, *, epsilon: float = 1e-6,
                       method: str = "arnoldi", ritz_tol: float = 1e-4) -> None:
    """Set the Floquet multipliers of a converged ``orbit`` by the method that shot it: dense
    LAPACK after dense Newton; after Newton--Picard ARPACK (``method="arnoldi"``, the
    ``n_multipliers`` largest) or Rayleigh--Ritz on the orbit's Newton subspace
    (``method="ritz"``, :func:`ritz_multipliers` to the error estimate ``ritz_tol``, ARPACK if
    that is not met; 1e-4 moves a located period doubling by 1e-4 / |d mu / dU|, ~1e-4 m/s for
    the wing, a hundredth of its 0.01 m/s tolerance). Their period maps count in its
    ``evaluations`` (``counts["multipliers"]``)."""
    if method not in ("arnoldi", "ritz"):
        raise ValueError(f"multipliers must be 'arnoldi' or 'ritz'; got {method!r}")
    before = period_map.evaluations
    done = False
    if orbit.method != "dense" and method == "ritz":
        done = ritz_multipliers(period_map, orbit, epsilon=epsilon, tol=ritz_tol)
    if not done:
        with period_map.counting("multipliers"):
            orbit.multipliers = floquet_multipliers(period_map, orbit.x, orbit.period,
                                                    method="dense" if orbit.method == "dense" else "arnoldi",
                                                    n_eigs=n_multipliers, epsilon=epsilon)
    spent = period_map.evaluations - before
    orbit.evaluations += spent
    orbit.counts["multipliers"] = orbit.counts.get("multipliers", 0) + spent


# --------------------------------------------------------------------------- initial guesses
def section_crossings(dynamics: Dynamics, current: State, *, section: int, level: float, direction: int,
                       sample: float, needed: int, t0: float, limit: float, components: slice
                       ) -> tuple[list[float], np.ndarray, State, float]:
    """March from ``current`` (time ``t0``) in steps of ``sample`` until ``needed`` crossings
    of the section (or ``limit``). Returns the crossing times, the interpolated section
    points, the sampled state nearest the last crossing and the size of the motion."""
    v_old = current.vector()
    g_old = float(v_old[section] - level)
    times: list[float] = []
    points: list[np.ndarray] = []
    nearest: State = current
    low, high = v_old[components].copy(), v_old[components].copy()
    t = t0
    while t < limit and len(times) < needed:
        nxt = dynamics.advance(current, sample)
        t += sample
        v = nxt.vector()
        low, high = np.minimum(low, v[components]), np.maximum(high, v[components])
        g = float(v[section] - level)
        if (direction < 0 and g_old > 0 >= g) or (direction > 0 and g_old < 0 <= g):
            frac = g_old / (g_old - g)
            times.append(t - sample + frac * sample)
            points.append((1 - frac) * v_old[components] + frac * v[components])
            nearest = current if abs(g_old) < abs(g) else nxt
        current, g_old, v_old = nxt, g, v
    if len(times) < needed:
        raise ShootingFailure(f"found {len(times)} section crossings by t = {limit:g}; need {needed} "
                              "(the motion decays or the section is not crossed)")
    P = np.array(points)
    spread = float(np.max(high - low))  # the size of the motion, the scale of the repeat test
    if spread <= 1e-12 * max(1.0, float(np.max(np.abs(P)))):
        raise ShootingFailure("the state does not move: the motion has settled on an equilibrium")
    return times, P, nearest, spread


def approach_orbit(dynamics: Dynamics, state: State, *, section: int, level: float = 0.0, direction: int = -1,
                   sample: float, transient: float, returns: int | None = None, max_returns: int = 8,
                   repeat_tol: float = 0.02, max_time: float | None = None,
                   components: slice = slice(0, 4)) -> tuple[State, float, int]:
    """March ``state`` (in steps of ``sample``) past ``transient``, then collect crossings of
    ``vector()[section] = level`` in ``direction`` (-1: downwards, e.g. pitch maxima).

    The section point of each crossing is the linear interpolation of
    ``vector()[components]`` (default the structural state). With ``returns=None`` the
    number of crossings per period is the smallest ``k <= max_returns`` for which the
    section points repeat (``max |P(i+k) - P(i)| < repeat_tol`` times the range of the
    motion, over ``2 max_returns + 1`` crossings); otherwise ``k = returns``. Returns the sampled state
    nearest the last crossing, the period of ``k`` returns (time between crossings) and
    ``k``. ``max_time`` (default ``10 transient + 1000 sample``) bounds the march.
    Raises :class:`ShootingFailure` if the motion decays (no crossings, or section points
    that do not move) or does not repeat."""
    if direction not in (-1, 1):
        raise ValueError(f"direction must be -1 or +1; got {direction!r}")
    if returns is not None and not (isinstance(returns, (int, np.integer)) and returns >= 1):
        raise ValueError(f"returns must be an integer >= 1 or None; got {returns!r}")
    limit = max_time if max_time is not None else 10.0 * transient + 1000.0 * sample
    needed = (returns + 1) if returns is not None else (2 * max_returns + 1)
    current = state
    for _ in range(int(round(transient / sample))):
        current = dynamics.advance(current, sample)
    times, P, nearest, spread = section_crossings(dynamics, current, section=section, level=level,
                                                   direction=direction, sample=sample, needed=needed,
                                                   t0=transient, limit=limit, components=components)
    if returns is None:
        for k in range(1, max_returns + 1):
            if float(np.max(np.abs(P[k:] - P[:-k]))) < repeat_tol * spread:
                returns = k
                break
        else:
            raise ShootingFailure(f"the section points do not repeat within {max_returns} returns (aperiodic?)")
    # the last k returns: the period and the state nearest the last crossing
    return nearest, times[-1] - times[-1 - returns], returns


def most_negative_multiplier(orbit: PeriodicOrbit) -> float:
    """The most negative real nontrivial Floquet multiplier of ``orbit`` (``inf`` when none is
    real): the one whose passage through -1 is a period doubling."""
    rest = orbit.nontrivial()
    real = rest[np.abs(rest.imag) <= 1e-9 * np.maximum(1.0, np.abs(rest))].real
    return float(np.min(real)) if real.size else math.inf


def locate_period_doubling(orbit_at: Callable[[float], PeriodicOrbit], low: float, high: float, *,
                           tol: float = 1e-6, grid: Sequence[float] | None = None) -> Crossing:
    """Parameter where the most negative real nontrivial multiplier of ``orbit_at(p)``
    passes ``-1`` (going down) in ``[low, high]``, by :func:`analysis.stability.linear.locate_crossing`
    on the test function ``-1 - mu_min`` (< 0 before the doubling)."""
    def margin(p: float) -> tuple[float, complex]:
        mu = most_negative_multiplier(orbit_at(p))
        return -1.0 - mu, complex(mu)

    crossing = locate_crossing(margin, low, high, tol=tol, grid=grid)
    return crossing


def doubling_direction(period_map, orbit: PeriodicOrbit, *, epsilon: float = 1e-6,
                       structural: slice = slice(0, 4), near: float | None = None) -> tuple[np.ndarray, float, float]:
    """Eigenvector of the most negative real Floquet multiplier of a converged ``orbit``
    (with ``near``, of the real negative one nearest ``near``: -1 at a located doubling on a
    branch that already has a multiplier below -1): the direction in which a period doubling
    sends the motion.

    In the period map's scaled active coordinates, normalised so that its largest entry
    among ``structural`` (for the wing's state: ``h, h_dot, alpha, alpha_dot`` of the
    current step) is 1. For a dense orbit (small state) from the eigenvectors of the
    central-difference monodromy matrix (``2 n + 2`` period maps); for a Newton--Picard
    orbit by Rayleigh--Ritz on its Newton subspace (``p + 1`` period maps), whose basis
    spans the dominant multipliers, the -1 one included. Returns the vector, the
    multiplier and the relative eigen-residual ``|M v - mu v| / |v|`` (small when the
    subspace holds the eigenvector). Raises ``ValueError`` when no multiplier is real and
    negative."""
    x, T = orbit.x, orbit.period
    if orbit.subspace is None:
        M, _ = _dense_monodromy(period_map, x, T, epsilon)
        values, vectors = np.linalg.eig(M)
        images = M @ vectors
    else:
        V = orbit.subspace
        base = period_map(x, T)
        W = np.column_stack([_jvp(period_map, x, T, V[:, k], base, epsilon) for k in range(V.shape[1])])
        values, Y = np.linalg.eig(V.T @ W)
        vectors, images = V @ Y, W @ Y
    real = np.abs(values.imag) <= 1e-9 * np.maximum(1.0, np.abs(values))
    candidates = np.flatnonzero(real & (values.real < 0))
    if candidates.size == 0:
        raise ValueError(f"the orbit has no real negative multiplier (found {np.round(values, 4)})")
    distance = values.real[candidates] if near is None else np.abs(values.real[candidates] - near)
    k = int(candidates[np.argmin(distance)])
    mu = float(values[k].real)
    v = vectors[:, k].real
    scale = v[structural][int(np.argmax(np.abs(v[structural])))]
    residual = float(np.linalg.norm(images[:, k].real - mu * v) / np.linalg.norm(v))
    return v / scale, mu, residual


def doubling_transient(period: float, multiplier: float, *, growth: float = 100.0, settle: int = 20) -> float:
    """Time (the period's unit) for a displacement along the doubling direction to grow by
    ``growth`` (``ln growth / ln |mu|`` periods of the period-1 orbit, whose multiplier
    ``mu < -1`` amplifies it each period) plus ``settle`` periods to settle onto the
    period-2 orbit."""
    if not (math.isfinite(multiplier) and multiplier < -1.0):
        raise ValueError(f"the orbit must be past a period doubling (a multiplier < -1); got {multiplier!r}")
    return period * (math.log(growth) / math.log(-multiplier) + settle)


def continue_with_halving(known: dict, target: float, step: Callable[[Any, float], Any], *, max_halvings: int = 3,
                          log: Callable[[str], None] | None = None, _depth: int = 0) -> None:
    """Natural-parameter continuation with step halving: add ``known[target]`` by
    ``step(known[nearest], target)`` from the nearest known parameter. Where a step raises a
    ``RuntimeError`` (shooting diverged, or a trial state made the integrator or the UVLM
    fail), the midpoint is reached first and the step retried from there, up to
    ``max_halvings`` levels deep; then :class:`ShootingFailure` names both parameters."""
    nearest = min(known, key=lambda q: abs(q - target))
    if nearest == target:
        return
    try:
        known[target] = step(known[nearest], target)
        return
    except RuntimeError as exc:  # ShootingFailure, solver.IntegrationFailure, SolutionDiverged
        if _depth >= max_halvings:
            raise ShootingFailure(f"continuation from {nearest:.6g} to {target:.6g} failed after {max_halvings} "
                                  f"step halvings: {exc}") from exc
        failure = exc
    middle = 0.5 * (nearest + target)
    if log:
        log(f"continuation {nearest:.6g} -> {target:.6g} failed ({type(failure).__name__}); via {middle:.6g}")
    # Outside the handler: a deeper level that gives up is not caught here again.
    continue_with_halving(known, middle, step, max_halvings=max_halvings, log=log, _depth=_depth + 1)
    continue_with_halving(known, target, step, max_halvings=max_halvings, log=log, _depth=_depth + 1)


