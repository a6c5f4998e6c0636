"""Continuation, branch points, branch switching and equilibrium stability on systems with known branches.

The static residuals are the vector fields of small flows (``analysis.dynamics.bifurcation_models``),
and their stability is decided by :func:`analysis.stability.linear.linear_stability` on the flows'
one-step maps through the State/Dynamics protocol: the same calls the wing goes through.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import solver
from analysis.dynamics.bifurcation_models import CubicOscillator, PitchforkFlow
from analysis.dynamics.models import VectorState
from analysis.stability.equilibria import (
    StaticProblem,
    continue_branch,
    pitchfork_normal_form,
    solve_equilibrium,
    switch_branch,
)
from analysis.stability.linear import linear_stability
from analysis.wing.equilibria import wing_branches, wing_static_problem

P0 = 1.0
# Newton stops at a scaled residual of 1e-13; with |dF/dx| = 2 x^2 on the nontrivial branch
# the branch error is below 1e-13 / (2 x^2) <= 5e-10 for p - p0 >= 1e-4 (x >= 0.01), so
# 1e-8 (the required tolerance) has a margin of 20 there.
NEWTON_TOL = 1e-13


def _branches(problem: StaticProblem):
    trivial = continue_branch(problem, np.zeros(problem.n), 0.0, p_min=0.0, p_max=3.0, tol=NEWTON_TOL)
    points = [b for b in trivial.bifurcations if b.kind == "branch point"]
    assert len(points) == 1, trivial.bifurcations
    plus, minus = switch_branch(problem, points[0], p_min=0.0, p_max=3.0, tol=NEWTON_TOL)
    return trivial, points[0], plus, minus


def _check_sqrt_branches(point, plus, minus, index: int = 0) -> None:
    assert abs(point.p - P0) < 1e-9   # located to 1e-10 in scaled arclength
    for branch, sign in ((plus, 1.0), (minus, -1.0)):
        far = branch.p > P0 + 1e-4
        assert far.sum() >= 8 and branch.p.max() > 3.0  # continued through the whole range
        np.testing.assert_allclose(branch.x[far, index], sign * np.sqrt(branch.p[far] - P0), rtol=0, atol=1e-8)


def test_pitchfork_normal_form_branches_and_stability():
    trivial, point, plus, minus = _branches(pitchfork_normal_form(P0))
    _check_sqrt_branches(point, plus, minus)
    assert np.all(trivial.x == 0.0)
    # Stability from the flow's one-step map (RK4 step h = 0.01): exact lambda = (p - p0) - 3 x^2;
    # ln R(z) = z - z^5/120 + ... for RK4's R, so ln(mu)/h - lambda = -lambda^5 h^4 / 120:
    # 6e-10 for lambda = 1.5 (trivial, p = 2.5), 2e-8 for lambda = -3 (nontrivial, p = 2.5).
    for p in (0.5, 1.5, 2.5):
        flow = PitchforkFlow(p, P0)
        zero = linear_stability(flow, VectorState(0.0, [0.0]), dt=flow.dt)
        assert zero.stable == (p < P0)
        assert zero.eigenvalues[0].real == pytest.approx(p - P0, abs=1e-9)
        if p > P0:
            x = math.sqrt(p - P0)
            for branch_x in (x, -x):
                spectrum = linear_stability(flow, VectorState(0.0, [branch_x]), dt=flow.dt)
                assert spectrum.stable
                assert spectrum.eigenvalues[0].real == pytest.approx(-2 * (p - P0), abs=1e-7)


def test_cubic_oscillator_branches_and_trivial_branch_flagged_unstable():
    delta = 0.3
    problem = StaticProblem(residual=lambda x, p: CubicOscillator(p, P0, delta).rhs(x), x_scale=np.ones(2),
                            p_scale=1.0, names=("x", "x_dot"), units=("1", "1"), parameter="p")
    trivial, point, plus, minus = _branches(problem)
    _check_sqrt_branches(point, plus, minus, index=0)
    for branch in (plus, minus):
        np.testing.assert_allclose(branch.x[:, 1], 0.0, atol=1e-12)
    # the trivial branch: a stable focus before p0, a saddle (|mu| > 1) after
    for p, x in zip(trivial.p, trivial.x):
        if abs(p - P0) < 0.05 or not 0.0 <= p <= 3.0:
            continue
        flow = CubicOscillator(p, P0, delta)
        assert linear_stability(flow, VectorState(0.0, x), dt=flow.dt).stable == (p < P0), p
    # the nontrivial equilibria are stable foci with Re(lambda) = -delta / 2
    flow = CubicOscillator(2.0, P0, delta)
    spectrum = linear_stability(flow, VectorState(0.0, [1.0, 0.0]), dt=flow.dt)
    assert spectrum.stable
    np.testing.assert_allclose(spectrum.eigenvalues.real, -delta / 2, atol=1e-8)


def test_fold_is_located_and_not_taken_for_a_branch_point():
    # x' = p - x^2: a fold at p = 0, x = 0, approached from x = 1 with decreasing p
    problem = StaticProblem(residual=lambda x, p: np.array([p - x[0] ** 2]), x_scale=np.ones(1), p_scale=1.0,
                            names=("x",), units=("1",))
    branch = continue_branch(problem, [1.0], 1.0, p_min=-1.0, p_max=1.5, direction=-1, max_points=80)
    kinds = [b.kind for b in branch.bifurcations]
    assert kinds == ["fold"]
    fold = branch.bifurcations[0]
    assert abs(fold.p) < 1e-9 and abs(fold.x[0]) < 1e-4   # p ~ x^2 near the fold
    assert branch.x[-1, 0] < 0  # went round the fold onto the lower branch


def test_wing_strip_static_branch_is_the_linear_aerodynamics_one():
    # Strip aerodynamics are linear in alpha: L = q S a0 alpha, M = (x_ea - c/4) L, so the
    # pitchfork sits where q S a0 (x_ea - c/4) = k_alpha0 (the strip model's divergence
    # eigenvalue crossing, solver.strip_stability_boundary), and alpha^2 = (q S a0 arm - k_alpha0)/k_alpha2.
    params = solver.Parameters()
    found = wing_branches(params, "strip", U_min=5.0, U_max=35.0)
    boundary = solver.strip_stability_boundary(params)
    assert boundary.kind == "divergence"
    assert found.pitchfork.p == pytest.approx(boundary.speed, rel=1e-9)
    S, a0, arm = params.area, params.strip.lift_slope, params.x_ea - 0.25 * params.chord
    for U in (20.0, 30.0):
        q = 0.5 * params.rho * U * U
        alpha = math.sqrt((q * S * a0 * arm - params.k_alpha0) / params.k_alpha2)
        h, a = found.equilibrium("upper", U)
        assert a == pytest.approx(alpha, rel=1e-10)
        assert h == pytest.approx(-q * S * a0 * alpha / params.k_h0, rel=1e-10)
        np.testing.assert_allclose(found.equilibrium("lower", U), [-h, -a], rtol=1e-10)


@pytest.mark.parametrize("d", [1e-8, 1e-6])
def test_wing_strip_upper_branch_just_past_the_pitchfork_stays_on_the_branch(d):
    # At U = U_s (1 + d) the upper branch has alpha^2 = ((U/U_s)^2 - 1) k_alpha0 / k_alpha2.
    # Newton at fixed U from the linearly interpolated branch fell onto the trivial
    # equilibrium there (alpha ~ -1e-10: relative error -1, the wrong sign); the
    # continuation's corrector stays on the branch. Its error: the pitch row's slope along
    # the branch is dF/du = 2 (2 d) in the scaled pitch u = alpha / alpha_scale, so a
    # residual below the corrector's tol (1e-13) moves alpha by at most
    # tol alpha_scale / (4 d alpha) relative (1.5e-5 at d = 1e-6, 1.5e-2 at 1e-8).
    params = solver.Parameters()
    found = wing_branches(params, "strip", U_min=5.0, U_max=35.0)
    U = found.pitchfork.p * (1 + d)
    S, a0, arm = params.area, params.strip.lift_slope, params.x_ea - 0.25 * params.chord
    alpha = math.sqrt((0.5 * params.rho * U * U * S * a0 * arm - params.k_alpha0) / params.k_alpha2)
    h, a = found.equilibrium("upper", U)
    assert abs(a / alpha - 1) < 1e-13 * 0.1 / (4 * d * alpha)
    np.testing.assert_allclose(found.equilibrium("lower", U), [-h, -a], rtol=1e-12)


def test_wing_uvlm_pitchfork_is_the_calibrated_divergence_speed():
    # The calibration (solver.calibration) puts the steady-UVLM divergence at 19.0 m/s from
    # the moment slope at alpha = 1e-4; the continuation locates det(F_u) = 0 on the same
    # steady UVLM: the two agree to the calibration's linearisation error (~1e-8).
    params = solver.Parameters()
    from solver.calibration import divergence_speed, static_branch

    problem = wing_static_problem(params, "uvlm")
    trivial = continue_branch(problem, [0.0, 0.0], 15.0, p_min=15.0, p_max=21.0)
    (point,) = [b for b in trivial.bifurcations if b.kind == "branch point"]
    assert point.p == pytest.approx(divergence_speed(params), rel=1e-6)
    assert abs(point.null_vector[-1]) < 1e-6          # a pitchfork: the new branch leaves at constant U
    # just past U_s the nonlinear branch approaches the linear-aerodynamics estimate
    alpha_lin, h_lin = static_branch(params, 19.5)
    h, alpha = solve_equilibrium(problem, [h_lin, alpha_lin], 19.5)
    assert alpha == pytest.approx(alpha_lin, rel=0.02) and h == pytest.approx(h_lin, rel=0.02)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="x_scale"):
        StaticProblem(residual=lambda x, p: x, x_scale=np.array([0.0]), p_scale=1.0, names=("x",), units=("1",))
    with pytest.raises(ValueError, match="p_min < p_max"):
        continue_branch(pitchfork_normal_form(), [0.0], 0.0, p_min=2.0, p_max=1.0)
    with pytest.raises(ValueError, match="aero"):
        wing_static_problem(solver.Parameters(), "panel")


def test_the_wing_static_residual_uses_the_one_stiffness_polynomial():
    """Structure.restoring_force is kh(h) h, k_alpha(alpha) alpha with every coefficient
    (written out here), and the wing's static residual at U -> 0 is exactly it over k0."""
    params = solver.Parameters().updated({"k_h1": 30.0, "k_h2": 1e4, "k_h3": 2e5, "k_h4": 1e6,
                                          "k_alpha1": 0.5, "k_alpha3": 40.0, "k_alpha4": 90.0})
    h, alpha = 0.004, -0.12
    spring_h, spring_alpha = solver.Structure(params).restoring_force(h, alpha)
    analytic_h = sum(params.k_h[j] * h ** (j + 1) for j in range(5))
    analytic_alpha = sum(params.k_alpha[j] * alpha ** (j + 1) for j in range(5))
    # Horner against powers: a few ulps of the largest term
    assert spring_h == pytest.approx(analytic_h, rel=1e-13)
    assert spring_alpha == pytest.approx(analytic_alpha, rel=1e-13)
    problem = wing_static_problem(params, "none")  # no aerodynamic loads: the springs alone
    residual = problem.residual(np.array([h, alpha]), 10.0)
    assert residual[0] == spring_h / params.k_h0 and residual[1] == spring_alpha / params.k_alpha0


@pytest.mark.parametrize("floor, converges", [(3e-13, True), (3e-11, False)])
def test_newton_stalled_at_round_off_returns_its_best_iterate_and_no_further(floor, converges):
    """F(x) = x - 1 plus a deterministic "round-off" of size ``floor`` that no iterate can go
    below: within ROUND_OFF_ALLOWANCE x tol (1e-11 for tol 1e-13) Newton returns its best
    iterate, within ``floor`` of the root; a floor beyond that still raises."""
    from analysis.stability.equilibria import ROUND_OFF_ALLOWANCE, NewtonFailure, _newton

    def residual(x, p):  # |F| >= floor everywhere, with the root at 1 inside the jump
        return np.array([x[0] - 1.0 + (floor if x[0] >= 1.0 else -floor)])

    problem = StaticProblem(residual, np.array([1.0]), 1.0, ("x",), ("m",))
    assert floor < ROUND_OFF_ALLOWANCE * 1e-13 or not converges
    if converges:
        y, _ = _newton(problem, np.array([0.5, 1.0]), normal=None, anchor=None, tol=1e-13, max_iter=12,
                       fixed_parameter=True)
        assert abs(y[0] - 1.0) <= ROUND_OFF_ALLOWANCE * 1e-13
    else:
        with pytest.raises(NewtonFailure):
            _newton(problem, np.array([0.5, 1.0]), normal=None, anchor=None, tol=1e-13, max_iter=12,
                    fixed_parameter=True)
