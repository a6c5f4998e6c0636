"""The wing's static equilibria: steady loads, the static residual, its continued branches.

The wing's static residual (:func:`wing_static_problem`) is the steady aeroelastic
balance of Eq. 1 with steady loads::

    F_h     = (k_h(h) h + L(alpha, U)) / k_h0           (m)
    F_alpha = (k_alpha(alpha) alpha - M(alpha, U)) / k_alpha0   (rad)

with ``L``, ``M`` (moment about the elastic axis) from the steady UVLM
(:func:`solver.uvlm.steady`, the configured lattice) or from the Wagner strip model at
its steady state (lag states at rest, circulatory lift at the quarter chord). Dividing
by the linear stiffness makes the rows displacements; dividing again by the unknowns'
scales makes them of order one. The continuation, branch points and branch switching
are the generic ones of :mod:`analysis.stability.equilibria`. Stability of the
equilibria is not decided here (a static Jacobian sees only divergence):
:mod:`analysis.wing.stability` linearises the coupled one-step map at each equilibrium.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from solver.aero import JONES_B, WagnerStrip
from solver.aero_uvlm import wing_from
from solver.uvlm import steady

from ..stability.equilibria import (
    Branch,
    BranchPoint,
    NewtonFailure,
    StaticProblem,
    continue_branch,
    equilibrium_on_branch,
    switch_branch,
)

__all__ = ["steady_loads_function", "wing_static_problem", "WING_BRANCHES", "WingBranches", "wing_branches"]


def _polynomial(coefficients: Sequence[float], value: float) -> float:
    result = 0.0
    for c in reversed(tuple(coefficients)):
        result = result * value + c
    return result


def steady_loads_function(params, aero: str = "uvlm") -> Callable[[float, float], tuple[float, float]]:
    """``(alpha rad, U m/s) -> (lift N, moment N m about the elastic axis)`` of the steady
    wing at rest: the steady UVLM on the configured lattice (``aero="uvlm"``), or the
    Wagner strip model with its lag states at rest (``aero="strip"``). Steady loads do
    not depend on the plunge (a rigid translation)."""
    if aero == "uvlm":
        wing = wing_from(params)
        cache: dict[float, tuple[float, float]] = {}

        def coefficients(alpha: float) -> tuple[float, float]:
            # CL, CM of the steady potential flow do not depend on U: cache them by alpha,
            # the finite differences in U then cost nothing.
            if alpha not in cache:
                if len(cache) > 4096:
                    cache.clear()
                ds = steady(wing, [alpha], U=1.0, rho=params.rho, x_ref=params.x_ea)
                cache[alpha] = (float(ds.CL[0]), float(ds.CM[0]))
            return cache[alpha]

        def loads(alpha: float, U: float) -> tuple[float, float]:
            CL, CM = coefficients(float(alpha))
            q_area = 0.5 * params.rho * U * U * wing.area
            return CL * q_area, CM * q_area * wing.chord

        return loads
    if aero == "strip":
        models: dict[float, WagnerStrip] = {}

        def loads(alpha: float, U: float) -> tuple[float, float]:
            model = models.get(U)
            if model is None:
                if len(models) > 64:
                    models.clear()
                model = models[U] = WagnerStrip(params, U=U)
            # At rest the downwash is Q = U alpha and the lag states sit at z_j = Q / beta_j.
            downwash = U * alpha
            z = np.array([downwash / JONES_B[0], downwash / JONES_B[1]])
            lift = model.circulatory_lift(0.0, np.array([0.0, 0.0, alpha, 0.0]), z)
            return lift, model.ac_arm * lift

        return loads
    raise ValueError(f"aero must be 'uvlm' or 'strip' for steady loads; got {aero!r}")


def wing_static_problem(params, aero: str = "uvlm", *, h_scale: float = 0.01, alpha_scale: float = 0.1,
                        U_scale: float = 10.0) -> StaticProblem:
    """The wing's steady aeroelastic balance (module docstring) as a :class:`StaticProblem`
    in ``x = [h (m, down), alpha (rad, nose up)]`` and ``p = U`` (m/s).

    Scales (defaults: 0.01 m, 0.1 rad, 10 m/s) are the sizes of the paper's static
    deflections and of its speed range."""
    for name, value in (("h_scale", h_scale), ("alpha_scale", alpha_scale), ("U_scale", U_scale)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite scale > 0; got {value!r}")
    loads = steady_loads_function(params, aero)
    k_h, k_alpha = params.k_h, params.k_alpha

    def residual(x: np.ndarray, U: float) -> np.ndarray:
        h, alpha = float(x[0]), float(x[1])
        if not U > 0:
            raise NewtonFailure(f"speed left the physical range (U = {U} m/s)", math.inf)
        lift, moment = loads(alpha, U)
        return np.array([(_polynomial(k_h, h) * h + lift) / k_h[0],
                         (_polynomial(k_alpha, alpha) * alpha - moment) / k_alpha[0]])

    return StaticProblem(residual=residual, x_scale=np.array([h_scale, alpha_scale]), p_scale=U_scale,
                         names=("h", "alpha"), units=("m", "rad"), parameter="U", parameter_units="m s-1",
                         mirror=lambda x: -np.asarray(x))


#: Branch labels of the wing's equilibria dataset, in order.
WING_BRANCHES = ("trivial", "upper", "lower")


@dataclass
class WingBranches:
    """The wing's continued branches: ``trivial`` (``alpha = 0``), ``upper`` (nose up,
    ``alpha > 0``) and ``lower``; ``pitchfork`` the located branch point (or ``None``)."""

    problem: StaticProblem
    branches: dict[str, Branch]
    pitchfork: BranchPoint | None

    def equilibrium(self, branch: str, U: float) -> np.ndarray | None:
        """``[h, alpha]`` on ``branch`` at speed ``U`` (:func:`equilibrium_on_branch`: the
        continuation's corrector at that speed), or ``None`` where the branch does not exist."""
        if branch == "trivial":
            return np.zeros(2)
        line = self.branches.get(branch)
        if line is None or self.pitchfork is None or U <= self.pitchfork.p:
            return None
        return equilibrium_on_branch(self.problem, line, U)


def wing_branches(params, aero: str = "uvlm", *, U_min: float = 5.0, U_max: float = 40.0,
                  U_start: float | None = None, step: float = 0.05) -> WingBranches:
    """Continue the wing's trivial branch from ``U_start`` (default ``U_min``) to ``U_max``
    (m/s), locate the pitchfork and switch onto both mirror branches."""
    problem = wing_static_problem(params, aero)
    trivial = continue_branch(problem, [0.0, 0.0], U_min if U_start is None else U_start, p_min=U_min,
                              p_max=U_max, step=step, label="trivial")
    points = [b for b in trivial.bifurcations if b.kind == "branch point"]
    branches = {"trivial": trivial}
    pitchfork = points[0] if points else None
    if pitchfork is not None:
        upper, lower = switch_branch(problem, pitchfork, p_min=U_min, p_max=U_max, labels=("upper", "lower"))
        if upper.x[-1, 1] < 0:  # name the branches by the sign of their pitch
            upper, lower = lower, upper
            upper.label, lower.label = "upper", "lower"
        branches.update(upper=upper, lower=lower)
    return WingBranches(problem=problem, branches=branches, pitchfork=pitchfork)


