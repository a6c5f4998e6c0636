"""The wing's static equilibria: steady loads, the static residual, its continued branches.

The wing's static residual (:func:`wing_static_problem`) is the steady aeroelastic
balance of Eq. 1 with steady loads::

    F_h     = (k_h(h) h + L(alpha, U)) / k_h0           (m)
    F_alpha = (k_alpha(alpha) alpha - M(alpha, U)) / k_alpha0   (rad)

with ``L``, ``M`` (moment about the elastic axis) the aerodynamic model's
:meth:`~solver.aero.AerodynamicModel.steady_loads`: the steady UVLM
(:func:`solver.uvlm.steady`, the configured lattice) or the Wagner strip model at its
steady state (lag states at rest, circulatory lift at the quarter chord), and the
springs' :meth:`solver.structure.Structure.restoring_force`. Dividing
by the linear stiffness makes the rows displacements; dividing again by the unknowns'
scales makes them of order one. The continuation, branch points and branch switching
are the generic ones of :mod:`analysis.stability.equilibria`. Stability of the
equilibria is not decided here (a static Jacobian sees only divergence):
:mod:`analysis.wing.stability` linearises the coupled one-step map at each equilibrium.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.aero import AerodynamicModel
from solver.coupled import aero_model_type
from solver.structure import Structure

from ..stability.equilibria import (
    Branch,
    BranchPoint,
    NewtonFailure,
    StaticProblem,
    continue_branch,
    equilibrium_on_branch,
    switch_branch,
)

__all__ = ["wing_static_problem", "WING_BRANCHES", "WingBranches", "wing_branches"]


def wing_static_problem(params, aero: str | AerodynamicModel = "uvlm", *, h_scale: float = 0.01,
                        alpha_scale: float = 0.1, U_scale: float = 10.0) -> StaticProblem:
    """The wing's steady aeroelastic balance (module docstring) as a :class:`StaticProblem`
    in ``x = [h (m, down), alpha (rad, nose up)]`` and ``p = U`` (m/s).

    ``aero``: a model name of :data:`solver.coupled.AERO_MODELS` or a model, whose
    :meth:`~solver.aero.AerodynamicModel.steady_loads` give ``L`` and ``M``. Scales
    (defaults: 0.01 m, 0.1 rad, 10 m/s) are the sizes of the paper's static deflections
    and of its speed range."""
    for name, value in (("h_scale", h_scale), ("alpha_scale", alpha_scale), ("U_scale", U_scale)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite scale > 0; got {value!r}")
    loads = aero_model_type(aero).steady_loads(params)
    structure = Structure(params)
    k_h0, k_alpha0 = params.k_h0, params.k_alpha0

    def residual(x: np.ndarray, U: float) -> np.ndarray:
        h, alpha = float(x[0]), float(x[1])
        if not U > 0:
            raise NewtonFailure(f"speed left the physical range (U = {U} m/s)", math.inf)
        lift, moment = loads(h, alpha, U)
        spring_h, spring_alpha = structure.restoring_force(h, alpha)
        return np.array([(spring_h + lift) / k_h0, (spring_alpha - moment) / k_alpha0])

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


