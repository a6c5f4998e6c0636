"""Static equilibria: scaled residuals, pseudo-arclength continuation, branch points, branch switching.

A static problem is ``F(x, p) = 0`` with unknowns ``x`` (n) and one parameter ``p`` (for
the wing: ``x = [h, alpha]``, ``p = U``). :class:`StaticProblem` carries the residual and
the characteristic scales of the unknowns and of the parameter; everything below works in
the scaled variables ``u = x / x_scale``, ``s = p / p_scale`` with the residual rows
divided by ``x_scale`` as well, so that the Jacobian is of order one in every entry
(the wing's plunge is millimetres, its pitch tenths of a radian and its speed tens of
m/s: unscaled, Newton and the arclength norm would see only the speed).

Continuation (:func:`continue_branch`) is Keller's pseudo-arclength method: tangent
predictor, Newton corrector on ``[F(y); t . (y - y_pred)] = 0``, step-size control. Two
test functions are monitored between consecutive points:

- ``det [[F_u, F_s], [t^T]]`` (the augmented Jacobian): it changes sign at a simple
  branch point (pitchfork, transcritical), not at a fold;
- ``t_s``, the parameter component of the tangent: it changes sign at a fold.

A sign change is located by Brent's method (bisection safeguarded by secant steps) on
the arclength inside the step, to ``locate_tol`` in the scaled arclength.
:func:`switch_branch` starts the bifurcating branch at a branch point along the kernel
direction of ``[F_u, F_s]`` orthogonal to the current branch's tangent, on both sides
(for the wing's pitchfork these are the two mirror branches, ``alpha -> -alpha``).

The wing's static residual and its branches are :mod:`analysis.wing.equilibria`. Stability
of the equilibria is not decided here (a static Jacobian sees only divergence):
:mod:`analysis.stability.linear` linearises a one-step map at each equilibrium.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import scipy.optimize

__all__ = [
    "StaticProblem",
    "BranchPoint",
    "Branch",
    "NewtonFailure",
    "static_jacobian",
    "solve_equilibrium",
    "equilibrium_on_branch",
    "continue_branch",
    "switch_branch",
    "pitchfork_normal_form",
]

StaticResidual = Callable[[np.ndarray, float], np.ndarray]


class NewtonFailure(RuntimeError):
    """Newton's method did not converge (carries the last scaled residual norm)."""

    def __init__(self, message: str, residual: float):
        super().__init__(f"{message} (last scaled residual {residual:.3g})")
        self.residual = residual


@dataclass(frozen=True)
class StaticProblem:
    """``F(x, p) = 0`` with its scales.

    Attributes
    ----------
    residual:
        ``F(x, p)`` (n,) in the units of the unknowns (each row is a displacement-like
        residual: a force divided by its stiffness, or ``dx/dt`` for an ODE).
    x_scale:
        Characteristic size of each unknown (its unit), > 0.
    p_scale:
        Characteristic size of the parameter (its unit), > 0.
    names, units:
        Names and units of the unknowns (for datasets and messages).
    parameter, parameter_units:
        Name and unit of the parameter.
    mirror:
        Optional symmetry ``x -> S x`` with ``F(S x, p) = S F(x, p)`` (the wing's
        ``(h, alpha) -> (-h, -alpha)``); used to report, not to compute.
    """

    residual: StaticResidual
    x_scale: np.ndarray
    p_scale: float
    names: tuple[str, ...]
    units: tuple[str, ...]
    parameter: str = "p"
    parameter_units: str = "1"
    mirror: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        scale = np.asarray(self.x_scale, dtype=np.float64).ravel()
        if scale.size == 0 or not np.all(np.isfinite(scale)) or np.any(scale <= 0):
            raise ValueError(f"x_scale must be finite scales > 0, one per unknown; got {self.x_scale!r}")
        object.__setattr__(self, "x_scale", scale)
        if not (math.isfinite(self.p_scale) and self.p_scale > 0):
            raise ValueError(f"p_scale must be a finite scale > 0; got {self.p_scale!r}")
        if len(self.names) != scale.size or len(self.units) != scale.size:
            raise ValueError(f"names and units need one entry per unknown ({scale.size}); "
                             f"got {len(self.names)} names, {len(self.units)} units")

    @property
    def n(self) -> int:
        """Number of unknowns."""
        return int(self.x_scale.size)

    # -- scaled form -----------------------------------------------------------------------
    def scaled_residual(self, y: np.ndarray) -> np.ndarray:
        """Residual rows divided by ``x_scale`` at the scaled point ``y = (u, s)``."""
        x = y[:-1] * self.x_scale
        r = np.asarray(self.residual(x, float(y[-1] * self.p_scale)), dtype=np.float64)
        if r.shape != (self.n,):
            raise ValueError(f"residual returned shape {r.shape}, expected ({self.n},)")
        return r / self.x_scale

    def to_scaled(self, x: np.ndarray, p: float) -> np.ndarray:
        return np.concatenate([np.asarray(x, dtype=np.float64) / self.x_scale, [p / self.p_scale]])

    def from_scaled(self, y: np.ndarray) -> tuple[np.ndarray, float]:
        return y[:-1] * self.x_scale, float(y[-1] * self.p_scale)


def static_jacobian(problem: StaticProblem, y: np.ndarray, step: float = 1e-6) -> np.ndarray:
    """Central-difference Jacobian ``[F_u, F_s]`` (n x (n+1)) of the scaled residual at ``y``.

    ``step`` is in scaled units (1e-6: truncation ~1e-12 of an O(1) Jacobian, round-off
    ~1e-10 relative for a residual computed to ~1e-16)."""
    n1 = y.size
    J = np.empty((n1 - 1, n1))
    for j in range(n1):
        e = np.zeros(n1)
        e[j] = step
        J[:, j] = (problem.scaled_residual(y + e) - problem.scaled_residual(y - e)) / (2 * step)
    return J


def _tangent(J: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
    """Unit kernel vector of ``J`` (n x (n+1)), oriented along ``previous`` (or +s)."""
    if previous is None:
        _, _, vt = np.linalg.svd(J)
        t = vt[-1]
        if t[-1] < 0:
            t = -t
        return t / np.linalg.norm(t)
    A = np.vstack([J, previous])
    rhs = np.zeros(J.shape[1])
    rhs[-1] = 1.0
    try:
        t = np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        # Exactly at a branch point the kernel is 2-D and A is singular: keep the part of
        # the previous tangent that lies in the kernel.
        _, _, vt = np.linalg.svd(J)
        kernel = vt[-2:]
        t = kernel.T @ (kernel @ previous)
    return t / np.linalg.norm(t)


#: Largest Newton step (max-norm, scaled units): half the unknowns' characteristic size. A
#: step beyond it comes from a (near-)singular Jacobian, e.g. at the pitchfork where
#: ``F_u`` is singular, and would throw the iterate far off the branch (the cubic springs
#: then overflow); bounded, Newton keeps its quadratic convergence near a root (steps there
#: are of the size of the error) and moves at most a scale per iteration elsewhere.
MAX_NEWTON_STEP = 0.5


def _bounded(delta: np.ndarray, bound: float = MAX_NEWTON_STEP) -> np.ndarray:
    """``delta`` shortened to max-norm ``bound`` (direction kept)."""
    size = float(np.max(np.abs(delta)))
    return delta * (bound / size) if size > bound else delta


#: A Newton that has used its iterations without reaching ``tol`` still returns its best
#: iterate when that one's residual is below this many times ``tol``: the iteration has
#: stalled at the residual's round-off floor, which grows with the loads (the wing read with
#: twice the span stalled at a scaled residual of 1.7e-13 against the corrector's 1e-13).
#: Only a Newton that would otherwise raise takes this path, so every result within ``tol`` is unchanged.
ROUND_OFF_ALLOWANCE = 100.0


def _newton(problem: StaticProblem, y0: np.ndarray, *, normal: np.ndarray | None, anchor: np.ndarray | None,
            tol: float, max_iter: int, fixed_parameter: bool = False) -> tuple[np.ndarray, int]:
    """Newton on ``F = 0`` plus one scalar condition, steps bounded by :data:`MAX_NEWTON_STEP`.

    ``fixed_parameter``: the condition is ``s = s0`` (plain Newton in ``u``); otherwise it
    is the hyperplane ``normal . (y - anchor) = 0`` (pseudo-arclength). After ``max_iter``
    iterations the best iterate is returned if its residual is within
    :data:`ROUND_OFF_ALLOWANCE` x ``tol`` (stalled at round-off), else :class:`NewtonFailure`."""
    y = y0.copy()
    residual = math.inf
    best, best_residual = y.copy(), math.inf
    for iteration in range(1, max_iter + 1):
        F = problem.scaled_residual(y)
        condition = 0.0 if fixed_parameter else float(normal @ (y - anchor))
        residual = float(max(np.max(np.abs(F)), abs(condition)))
        if not math.isfinite(residual):
            break
        if residual < tol:
            return y, iteration - 1
        if residual < best_residual:
            best, best_residual = y.copy(), residual
        J = static_jacobian(problem, y)
        if fixed_parameter:
            y[:-1] += _bounded(np.linalg.solve(J[:, :-1], -F))
        else:
            A = np.vstack([J, normal])
            y += _bounded(np.linalg.solve(A, -np.concatenate([F, [condition]])))
    if best_residual < ROUND_OFF_ALLOWANCE * tol:
        return best, max_iter
    raise NewtonFailure(f"Newton did not converge in {max_iter} iterations", residual)


def solve_equilibrium(problem: StaticProblem, x0: Sequence[float], p: float, *, tol: float = 1e-12,
                      max_iter: int = 30) -> np.ndarray:
    """The equilibrium ``x`` (units of the unknowns) near ``x0`` at fixed parameter ``p``
    (Newton on the scaled residual; ``tol`` on its max-norm)."""
    y, _ = _newton(problem, problem.to_scaled(np.asarray(x0, dtype=np.float64), p), normal=None, anchor=None,
                   tol=tol, max_iter=max_iter, fixed_parameter=True)
    return problem.from_scaled(y)[0]


@dataclass(frozen=True)
class BranchPoint:
    """A located bifurcation on a branch.

    ``kind``: ``"branch point"`` (det of the augmented Jacobian changes sign: pitchfork or
    transcritical) or ``"fold"`` (the tangent's parameter component changes sign).
    ``x``, ``p`` in the problem's units; ``tangent`` (scaled, unit) of the branch there;
    ``null_vector`` (scaled, unit): for a branch point the kernel direction of
    ``[F_u, F_s]`` orthogonal to ``tangent`` (the bifurcating branch's direction).
    """

    kind: str
    x: np.ndarray
    p: float
    tangent: np.ndarray
    null_vector: np.ndarray | None = None


@dataclass
class Branch:
    """Points of one continued branch, in the problem's units, in continuation order.

    ``x`` (n_points, n), ``p`` (n_points,), ``tangents`` (scaled, unit), ``det_jx`` the
    determinant of the scaled ``F_u`` (its sign flips at every static bifurcation),
    ``bifurcations`` the located :class:`BranchPoint` s, ``label`` a name.
    """

    x: np.ndarray
    p: np.ndarray
    tangents: np.ndarray
    det_jx: np.ndarray
    bifurcations: list[BranchPoint] = field(default_factory=list)
    label: str = ""


def _augmented_det(J: np.ndarray, t: np.ndarray) -> float:
    return float(np.linalg.det(np.vstack([J, t])))


def _corrected_at(problem: StaticProblem, y_a: np.ndarray, t_a: np.ndarray, sigma: float, tol: float,
                  max_iter: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Point at arclength ``sigma`` from ``y_a`` along ``t_a`` (corrected), its Jacobian and tangent."""
    anchor = y_a + sigma * t_a
    y, _ = _newton(problem, anchor, normal=t_a, anchor=anchor, tol=tol, max_iter=max_iter)
    J = static_jacobian(problem, y)
    return y, J, _tangent(J, t_a)


def _locate(problem: StaticProblem, y_a: np.ndarray, t_a: np.ndarray, sigma_b: float, which: str,
            tol: float, locate_tol: float, max_iter: int) -> BranchPoint:
    def test(sigma: float) -> float:
        if sigma == 0.0:
            y, J, t = y_a, static_jacobian(problem, y_a), t_a
        else:
            y, J, t = _corrected_at(problem, y_a, t_a, sigma, tol, max_iter)
        return _augmented_det(J, t) if which == "branch point" else float(t[-1])

    sigma = scipy.optimize.brentq(test, 0.0, sigma_b, xtol=locate_tol, rtol=4 * np.finfo(float).eps)
    y, J, t = _corrected_at(problem, y_a, t_a, sigma, tol, max_iter) if sigma else (
        y_a, static_jacobian(problem, y_a), t_a)
    null = None
    if which == "branch point":
        _, _, vt = np.linalg.svd(J)
        kernel = vt[-2:]                     # the 2-D (near-)kernel at a simple branch point
        proj = kernel.T @ (kernel @ t)       # the tangent's part in it
        candidates = [v - (v @ proj) / (proj @ proj) * proj for v in kernel]
        null = max(candidates, key=np.linalg.norm)
        null = null / np.linalg.norm(null)
    x, p = problem.from_scaled(y)
    return BranchPoint(kind=which, x=x, p=p, tangent=t, null_vector=null)


def continue_branch(
    problem: StaticProblem,
    x0: Sequence[float],
    p0: float,
    *,
    p_min: float,
    p_max: float,
    step: float = 0.05,
    max_step: float = 0.2,
    min_step: float = 1e-6,
    max_points: int = 400,
    direction: float = 1.0,
    tangent: np.ndarray | None = None,
    tol: float = 1e-11,
    locate_tol: float = 1e-10,
    max_iter: int = 12,
    label: str = "",
) -> Branch:
    """Pseudo-arclength continuation from the equilibrium near ``(x0, p0)`` until ``p``
    leaves ``[p_min, p_max]`` or ``max_points`` points are made.

    ``step``, ``max_step``, ``min_step``: arclength steps in the scaled variables (a step
    of 0.1 moves the speed by about 0.1 ``p_scale`` on a flat branch). ``direction``: +1 to
    start towards increasing ``p`` (ignored when ``tangent``, a scaled start tangent, is
    given). ``tol``: Newton tolerance on the scaled residual's max-norm. Branch points
    and folds between points are located to ``locate_tol`` in scaled arclength.
    """
    for name, value in (("p_min", p_min), ("p_max", p_max), ("step", step), ("max_step", max_step)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite; got {value!r}")
    if not p_min < p_max:
        raise ValueError(f"need p_min < p_max; got {p_min}, {p_max}")
    if not (0 < min_step <= step <= max_step):
        raise ValueError(f"need 0 < min_step <= step <= max_step; got {min_step}, {step}, {max_step}")
    if direction not in (1.0, -1.0, 1, -1):
        raise ValueError(f"direction must be +1 or -1; got {direction!r}")
    y0 = problem.to_scaled(np.asarray(x0, dtype=np.float64), p0)
    if tangent is None:
        y, _ = _newton(problem, y0, normal=None, anchor=None, tol=tol, max_iter=max_iter, fixed_parameter=True)
        J = static_jacobian(problem, y)
        t = _tangent(J, None) * float(direction)
    else:
        t = np.asarray(tangent, dtype=np.float64) / np.linalg.norm(tangent)
        y, _ = _newton(problem, y0, normal=t, anchor=y0, tol=tol, max_iter=max_iter)
        J = static_jacobian(problem, y)
        t = _tangent(J, t)
    points, tangents, dets = [y.copy()], [t.copy()], [float(np.linalg.det(J[:, :-1]))]
    bifurcations: list[BranchPoint] = []
    aug = _augmented_det(J, t)
    ds = step
    s_min, s_max = p_min / problem.p_scale, p_max / problem.p_scale
    while len(points) < max_points:
        predicted = y + ds * t
        try:
            y_new, iterations = _newton(problem, predicted, normal=t, anchor=predicted, tol=tol, max_iter=max_iter)
        except (NewtonFailure, np.linalg.LinAlgError):
            ds *= 0.5
            if ds < min_step:
                break
            continue
        J_new = static_jacobian(problem, y_new)
        t_new = _tangent(J_new, t)
        aug_new = _augmented_det(J_new, t_new)
        sigma_b = float(t @ (y_new - y))
        if np.sign(aug_new) != np.sign(aug) and aug != 0.0:
            bifurcations.append(_locate(problem, y, t, sigma_b, "branch point", tol, locate_tol, max_iter))
        if np.sign(t_new[-1]) != np.sign(t[-1]) and t[-1] != 0.0:
            bifurcations.append(_locate(problem, y, t, sigma_b, "fold", tol, locate_tol, max_iter))
        y, t, aug = y_new, t_new, aug_new
        points.append(y.copy())
        tangents.append(t.copy())
        dets.append(float(np.linalg.det(J_new[:, :-1])))
        if not s_min <= y[-1] <= s_max:
            break
        if iterations <= 3:
            ds = min(1.3 * ds, max_step)
    Y = np.array(points)
    return Branch(x=Y[:, :-1] * problem.x_scale, p=Y[:, -1] * problem.p_scale, tangents=np.array(tangents),
                  det_jx=np.array(dets), bifurcations=bifurcations, label=label)


def equilibrium_on_branch(problem: StaticProblem, branch: Branch, p: float, *, tol: float = 1e-13,
                          max_iter: int = 12) -> np.ndarray | None:
    """The equilibrium ``x`` of ``branch`` at parameter ``p``, or ``None`` where the branch
    does not reach ``p`` (the first segment that brackets it).

    The point is found the way the continuation made the branch: on the segment from point
    ``k`` (scaled ``y_k``, tangent ``t_k``) the pseudo-arclength corrector on the hyperplane
    ``t_k . (y - y_k) = sigma`` gives a point of the branch for each ``sigma``, and Brent's
    method finds the ``sigma`` whose point has parameter ``p``. Unlike Newton at fixed ``p``
    from an interpolated guess, this stays on the branch next to a branch point: there
    ``F_u`` is singular, the branch is a parabola in ``p`` that linear interpolation misses,
    and fixed-``p`` Newton falls onto the other branch (the wing at 2e-7 m/s above its
    pitchfork gave the trivial equilibrium for the upper one). The augmented Jacobian of the
    corrector is regular on the branch, so each correction converges quadratically.
    ``tol`` (scaled residual; tighter than the continuation's 1e-11 because next to a
    pitchfork the branch is ill-determined: with ``dF/du = 2 eps`` there, ``eps`` the
    relative distance in ``p``, a residual ``r`` moves the point by ``r / (2 eps)``). The
    parameter is met to ``1e-12`` of the segment's arclength (a segment end within
    ``1e-9 p_scale`` is returned as stored)."""
    s = p / problem.p_scale
    for k in range(len(branch.p) - 1):
        a, b = branch.p[k], branch.p[k + 1]
        if not (min(a, b) <= p <= max(a, b)) or a == b:
            continue
        for end, value in ((k, a), (k + 1, b)):
            if abs(value - p) <= 1e-9 * problem.p_scale:
                return branch.x[end].copy()
        y_a = problem.to_scaled(branch.x[k], a)
        t_a = branch.tangents[k]
        sigma_b = float(t_a @ (problem.to_scaled(branch.x[k + 1], b) - y_a))
        found: dict[float, np.ndarray] = {0.0: y_a}

        def corrected(sigma: float) -> np.ndarray:
            if sigma not in found:
                anchor = y_a + sigma * t_a
                found[sigma] = _newton(problem, anchor, normal=t_a, anchor=anchor, tol=tol, max_iter=max_iter)[0]
            return found[sigma]

        sigma = scipy.optimize.brentq(lambda q: corrected(q)[-1] - s, 0.0, sigma_b, xtol=1e-12 * abs(sigma_b),
                                      rtol=4 * np.finfo(float).eps)
        return problem.from_scaled(corrected(sigma))[0]
    return None


def switch_branch(problem: StaticProblem, point: BranchPoint, *, p_min: float, p_max: float, step: float = 0.02,
                  labels: tuple[str, str] = ("+", "-"), **options) -> tuple[Branch, Branch]:
    """The bifurcating branch at a simple branch point, continued on both sides.

    Start: ``y_bp +- step * phi`` (``phi`` the point's ``null_vector``), corrected on the
    hyperplane ``phi . (y - y_bp) = +-step``, then :func:`continue_branch` with the start
    tangent ``+-phi``. ``options`` go to :func:`continue_branch`."""
    if point.kind != "branch point" or point.null_vector is None:
        raise ValueError(f"point must be a located branch point with a null vector; got kind {point.kind!r}")
    y_bp = problem.to_scaled(point.x, point.p)
    branches = []
    for sign, label in zip((1.0, -1.0), labels):
        phi = sign * point.null_vector
        start = y_bp + step * phi
        y, _ = _newton(problem, start, normal=phi, anchor=start, tol=options.get("tol", 1e-11),
                       max_iter=options.get("max_iter", 12))
        x, p = problem.from_scaled(y)
        branch = continue_branch(problem, x, p, p_min=p_min, p_max=p_max, tangent=phi, label=label,
                                 step=step, **{k: v for k, v in options.items() if k != "step"})
        # prepend the branch point itself so the branch starts where it bifurcates
        branch.x = np.vstack([point.x, branch.x])
        branch.p = np.concatenate([[point.p], branch.p])
        branch.tangents = np.vstack([phi, branch.tangents])
        branch.det_jx = np.concatenate([[0.0], branch.det_jx])
        branches.append(branch)
    return branches[0], branches[1]


# --------------------------------------------------------------------------- reference problem
def pitchfork_normal_form(p0: float = 1.0) -> StaticProblem:
    """``dx/dt = (p - p0) x - x^3``: branches ``x = 0`` and ``x = +-sqrt(p - p0)``, a
    supercritical pitchfork at ``p0``."""
    return StaticProblem(residual=lambda x, p: np.array([(p - p0) * x[0] - x[0] ** 3]),
                         x_scale=np.array([1.0]), p_scale=1.0, names=("x",), units=("1",),
                         parameter="p", mirror=lambda x: -x)


