"""The Wagner strip model (solver.aero.WagnerStrip) and its linear stability helpers."""

from __future__ import annotations

import numpy as np
import pytest

from solver import OneMinusCosineGust, Parameters, Structure, WagnerStrip, strip_stability_boundary
from solver.aero import JONES_A, JONES_B, strip_eigenvalues, wagner_jones
from solver.integrator import HammingIntegrator

U = 18.0
RNG = np.random.default_rng(3)


def theodorsen_loads(p: Parameters, V: float, V_rate: float, x, z, q_ddot) -> tuple[float, float]:
    """Theodorsen's time-domain loads with Wagner's lag, transcribed independently
    (Bisplinghoff-Ashley-Halfman, h down, alpha nose up), times the span."""
    b, a, rho = p.semi_chord, p.elastic_axis_a, p.rho
    h_dot, alpha, alpha_dot = x[1], x[2], x[3]
    h_ddot, alpha_ddot = q_ddot
    Q = h_dot + V * alpha + b * (0.5 - a) * alpha_dot
    Q_eff = (1 - sum(JONES_A)) * Q + JONES_A[0] * JONES_B[0] * z[0] + JONES_A[1] * JONES_B[1] * z[1]
    lift = np.pi * rho * b**2 * (h_ddot + V * alpha_dot + V_rate * alpha - b * a * alpha_ddot) \
        + 2 * np.pi * rho * V * b * Q_eff
    moment = np.pi * rho * b**2 * (b * a * h_ddot - V * b * (0.5 - a) * alpha_dot + b * a * V_rate * alpha
                                   - b**2 * (0.125 + a**2) * alpha_ddot) \
        + 2 * np.pi * rho * V * b**2 * (a + 0.5) * Q_eff
    return lift * p.span, moment * p.span


@pytest.mark.parametrize("x_ea_chords", [0.158, 0.25, 0.4])
def test_loads_are_theodorsen_with_apparent_mass_at_the_accelerations_they_cause(x_ea_chords):
    """The returned L, M fed to Eq. 4 give accelerations at which Theodorsen's loads
    (apparent mass included) equal L, M again: the apparent mass is exactly on the left
    of Eq. 1. Round-off only: 1e-12 relative."""
    p = Parameters(x_ea=x_ea_chords * 0.27)
    model = WagnerStrip(p, U=U)
    structure = Structure(p)
    for _ in range(5):
        x = RNG.normal(size=4) * [0.01, 0.1, 0.05, 0.5]
        z = RNG.normal(size=2) * 0.5
        lift, moment, _ = model.loads(0.3, x, z)
        q_ddot = structure.rhs(x, lift, moment)[[1, 3]]
        expected = theodorsen_loads(p, U, 0.0, x, z, q_ddot)
        np.testing.assert_allclose([lift, moment], expected, rtol=1e-12, atol=1e-12 * abs(lift))


def test_loads_do_not_change_the_model():
    model = WagnerStrip(Parameters(), U=U)
    x, z = np.array([0.01, 0.1, 0.05, -0.2]), np.array([0.3, -0.1])
    first = model.loads(1.0, x, z)
    model.accept(1.0, x, z)
    second = model.loads(1.0, x, z)
    assert first[:2] == second[:2] and np.array_equal(first[2], second[2])
    assert model.get_state() == {} and model.n_states == 2


def test_indicial_response_is_jones_wagner_function():
    """Wing held at alpha0 from t = 0 (impulsive start, z = 0): L_c(s)/L_c(inf) follows
    Jones' phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}. The lag states are
    integrated by Hamming with ds = 0.05 (error ~ ds^3 ~ 1e-4 x small rates): 1e-7."""
    p = Parameters()
    model = WagnerStrip(p, U=U)
    x = np.array([0.0, 0.0, 0.02, 0.0])
    steady = model.rho * U * p.semi_chord * 2 * np.pi * U * 0.02 * p.span
    dt = 0.05 * p.semi_chord / U
    integ = HammingIntegrator(lambda t, z: model.loads(t, x, z)[2], dt, tol=1e-14)
    t, zs, _ = integ.integrate(0.0, [0.0, 0.0], 400)
    s = U * t / p.semi_chord
    ratio = np.array([model.circulatory_lift(ti, x, zi) for ti, zi in zip(t, zs)]) / steady
    np.testing.assert_allclose(ratio, wagner_jones(s), atol=1e-7)
    assert ratio[0] == pytest.approx(0.5)  # half the steady lift at once: phi(0) = 1/2


def test_harmonic_lift_follows_theodorsen_function():
    """Frequency response of the lag states, probed through the model: C(k) within the
    accuracy of Jones' two-term fit (2 % in magnitude, 1.5 deg in phase) of Theodorsen's
    C(k) tabulated (solver.theory.THEODORSEN_TABLE)."""
    p = Parameters()
    model = WagnerStrip(p, U=U)
    b = p.semi_chord
    zero = np.zeros(2)
    unit_q = np.array([0.0, 1.0, 0.0, 0.0])  # h_dot = 1: downwash Q = 1
    A_z = np.column_stack([model.loads(0, np.zeros(4), e)[2] for e in np.eye(2)])
    B_z = model.loads(0, unit_q, zero)[2]
    d = model.circulatory_lift(0, unit_q, zero)
    c = np.array([model.circulatory_lift(0, np.zeros(4), e) for e in np.eye(2)])
    steady = d + c @ np.linalg.solve(-A_z, B_z)
    table = {0.1: 0.8319 - 0.1723j, 0.2: 0.7276 - 0.1886j, 0.3: 0.6650 - 0.1793j, 0.5: 0.5979 - 0.1507j}
    for k, exact in table.items():
        omega = k * U / b
        response = (d + c @ np.linalg.solve(1j * omega * np.eye(2) - A_z, B_z)) / steady
        assert abs(response) == pytest.approx(abs(exact), rel=0.02), k
        assert np.degrees(np.angle(response / exact)) == pytest.approx(0.0, abs=1.5), k


def test_steady_lift_and_the_gust():
    """Steady state (z_j = Q/beta_j): L_c = q S a0 alpha. Inside the gust at its peak with
    z = 0 the circulatory lift scales with V^2 = (U (1 + amplitude))^2; before the gust
    the model gives exactly the no-gust loads."""
    p = Parameters()
    alpha = 0.03
    x = np.array([0.0, 0.0, alpha, 0.0])
    plain = WagnerStrip(p, U=U)
    z_steady = U * alpha / np.array(JONES_B)
    q_area = 0.5 * p.rho * U**2 * p.area
    assert plain.circulatory_lift(0.0, x, z_steady) == pytest.approx(q_area * 2 * np.pi * alpha, rel=1e-14)
    gust = OneMinusCosineGust(amplitude=0.1, front_time=1.0, U=U)
    gusty = WagnerStrip(p, U=U, gust=gust)
    t_peak = 1.0 + (0.25 * p.chord + gust.wavelength / 2) / U  # peak at the quarter chord
    ratio = gusty.circulatory_lift(t_peak, x, np.zeros(2)) / plain.circulatory_lift(t_peak, x, np.zeros(2))
    assert ratio == pytest.approx(1.1**2, rel=1e-12)
    assert gusty.loads(0.9, x, z_steady)[:2] == plain.loads(0.9, x, z_steady)[:2]


def test_gust_terms_in_the_loads():
    """Inside the gust the loads use V = U + U_G(c/4) and the d(V alpha)/dt apparent-mass term."""
    p = Parameters(x_ea=0.3 * 0.27)
    gust = OneMinusCosineGust(amplitude=0.08, front_time=0.2, U=U)
    model = WagnerStrip(p, U=U, gust=gust)
    t = 0.2 + (0.25 * p.chord + 0.3 * gust.wavelength) / U
    V, V_rate = U + gust.speed(0.25 * p.chord, t), gust.speed_rate(0.25 * p.chord, t)
    assert V_rate > 0
    x, z = np.array([0.004, 0.05, 0.04, 0.3]), np.array([0.2, 0.1])
    lift, moment, _ = model.loads(t, x, z)
    q_ddot = Structure(p).rhs(x, lift, moment)[[1, 3]]
    np.testing.assert_allclose([lift, moment], theodorsen_loads(p, V, V_rate, x, z, q_ddot), rtol=1e-12)


@pytest.mark.parametrize("pitching_moment", ["as_derived", "reversed"])
def test_state_matrix_is_the_jacobian_of_the_coupled_right_hand_side(pitching_moment):
    """Central differences with eps = 1e-6 are exact for the linear part; the cubic spring
    contributes k_alpha2 eps^2 ~ 5e-10, far below the 1e-7 tolerance. With the moment
    reversed too: the two share the reversal of the apparent-mass moment."""
    p = Parameters().updated({"load_method.pitching_moment": pitching_moment})
    model = WagnerStrip(p, U=U)
    structure = Structure(p)

    def rhs(y):
        lift, moment, dz = model.loads(0.0, y[:4], y[4:])
        return np.concatenate([structure.rhs(y[:4], lift, moment), dz])

    eps = 1e-6
    J = np.column_stack([(rhs(eps * e) - rhs(-eps * e)) / (2 * eps) for e in np.eye(6)])
    A = model.state_matrix()
    np.testing.assert_allclose(A, J, rtol=0, atol=1e-7 * np.abs(A).max())


def test_divergence_speed_matches_the_static_formula():
    """Elastic axis aft of the quarter chord: statically only the pitch balance matters,
    k_alpha0 = q S a0 (x_ea - c/4), so U_D = sqrt(2 k_alpha0 / (rho S a0 (x_ea - c/4)))."""
    p = Parameters(x_ea=0.35 * 0.27)
    boundary = strip_stability_boundary(p, U_min=1.0, U_max=60.0)
    expected = np.sqrt(2 * p.k_alpha0 / (p.rho * p.area * 2 * np.pi * (p.x_ea - 0.25 * p.chord)))
    assert boundary.kind == "divergence" and boundary.frequency == 0.0
    assert boundary.speed == pytest.approx(expected, rel=1e-9)


def test_flutter_boundary_is_where_the_eigenvalues_cross():
    # x_ea = c/4: no divergence (the strip lift acts at the axis), flutter instead.
    p = Parameters().replace(x_ea=0.25 * Parameters().chord)
    boundary = strip_stability_boundary(p)
    assert boundary.kind == "flutter" and 1.0 < boundary.frequency < 3.0
    assert strip_eigenvalues(p, 0.999 * boundary.speed).real.max() < 0
    assert strip_eigenvalues(p, 1.001 * boundary.speed).real.max() > 0
    with pytest.raises(ValueError, match="no loss of stability"):
        strip_stability_boundary(p, U_max=0.9 * boundary.speed)


def test_steady_loads_and_states_at_rest_are_the_closed_form():
    """At rest Q = U alpha, z_j = Q / beta_j, Q_eff = Q: L = rho U^2 b a0 e alpha span and
    M = (x_ea - c/4) L, whatever h; the lag states at rest are Q / beta_j."""
    p = Parameters().updated({"strip.finite_span_factor": 0.8})
    loads = WagnerStrip.steady_loads(p)
    for h, alpha, speed in ((0.0, 0.05, U), (0.01, -0.1, 25.0)):
        lift, moment = loads(h, alpha, speed)
        expected = p.rho * speed**2 * p.semi_chord * 2 * np.pi * 0.8 * alpha * p.span
        # the same products in another order: a few ulps
        assert lift == pytest.approx(expected, rel=1e-14)
        assert moment == pytest.approx((p.x_ea - 0.25 * p.chord) * expected, rel=1e-14)
        x = np.array([h, 0.0, alpha, 0.0])
        z = WagnerStrip(p, U=speed).states_at_rest(0.0, x)
        # Newton from z = 0 on a linear rate: exact to its stopping test (1e-14 relative)
        assert z == pytest.approx(speed * alpha / np.array(JONES_B), rel=1e-12)


@pytest.mark.parametrize("x_ea_chords", [0.158, 0.3175])
def test_a_reversed_moment_is_theodorsen_s_moment_reversed_and_leaves_the_lift(x_ea_chords):
    """load_method.pitching_moment = reversed: the structure sees minus Theodorsen's moment
    (apparent mass included) at the accelerations that Eq. 4 gives with the returned loads,
    and Theodorsen's lift there; the steady loads are (L, -M) exactly. Round-off: 1e-12."""
    p = Parameters(x_ea=x_ea_chords * 0.27)
    reversed_p = p.updated({"load_method.pitching_moment": "reversed"})
    model = WagnerStrip(reversed_p, U=U)
    structure = Structure(reversed_p)
    for _ in range(5):
        x = RNG.normal(size=4) * [0.01, 0.1, 0.05, 0.5]
        z = RNG.normal(size=2) * 0.5
        lift, moment, dz = model.loads(0.3, x, z)
        q_ddot = structure.rhs(x, lift, moment)[[1, 3]]
        lift_expected, moment_expected = theodorsen_loads(p, U, 0.0, x, z, q_ddot)
        np.testing.assert_allclose([lift, -moment], [lift_expected, moment_expected], rtol=1e-12,
                                   atol=1e-12 * abs(lift))
        np.testing.assert_array_equal(dz, WagnerStrip(p, U=U).loads(0.3, x, z)[2])  # the lag states see no moment
    derived, slipped = WagnerStrip.steady_loads(p)(0.0, 0.05, U), WagnerStrip.steady_loads(reversed_p)(0.0, 0.05, U)
    assert slipped == (derived[0], -derived[1]) and derived[1] != 0


def test_the_strip_model_refuses_a_dgamma_dt_slip_it_has_no_term_for():
    p = Parameters().updated({"load_method.circulation_rate_term": "reversed"})
    with pytest.raises(ValueError, match="'load_method.circulation_rate_term'.*UVLM only"):
        WagnerStrip(p, U=U)
