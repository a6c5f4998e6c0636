"""Linearisation of the coupled one-step map, bifurcation speeds and Hopf criticality (analysis.stability)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import solver
from analysis.stability.linear import (
    active_mask,
    first_lyapunov_coefficient,
    hopf_amplitude_fit,
    locate_crossing,
    state_scales,
)
from analysis.wing.reference import lee_price_wong_parameters
from analysis.wing.stability import structural_steps, wing_dynamics, wing_equilibrium_state, wing_spectrum

PARAMS = solver.Parameters()


def _reference(U: float) -> np.ndarray:
    lam = solver.strip_eigenvalues(PARAMS, U)
    lam = lam[lam.imag >= 0]
    return lam[np.argsort(-lam.real)]


@pytest.mark.parametrize("U", [12.0, 18.0])
def test_dense_one_step_map_gives_the_strip_model_eigenvalues(U):
    # The one-step map of the whole solver state (Hamming history + lag states, 48 entries)
    # has the continuous eigenvalues as lambda = ln(mu)/dt up to Hamming's error:
    # |lambda dt| <= 0.06 here, and the principal root's error (O((lambda dt)^5) per step)
    # gives ~1e-7 relative; 1e-5 leaves room for the finite differences (~1e-9).
    spectrum, info = wing_spectrum(PARAMS, U, aero="strip")
    assert spectrum.method == "dense" and spectrum.size == 48
    assert spectrum.fixed_point_residual == 0.0 and info.steps >= 3
    lead = spectrum.leading(4)
    np.testing.assert_allclose(lead, _reference(U), rtol=1e-5)
    assert spectrum.stable == bool(np.all(_reference(U).real < 0))


def test_arnoldi_on_phi_m_agrees_with_the_dense_spectrum():
    # ARPACK on Phi^m (m = a quarter of the shortest structural period) with forward
    # differences (1e-7) and tolerance 1e-7: the leading eigenvalues agree with the dense
    # LAPACK ones to ~1e-6 relative; the one-step Rayleigh quotients pick the right branch
    # of ln(mu_m) (the 4.67 rad/s pair would alias to 57 rad/s without them).
    dense, _ = wing_spectrum(PARAMS, 18.0, aero="strip", method="dense")
    arnoldi, _ = wing_spectrum(PARAMS, 18.0, aero="strip", method="arnoldi", n_eigs=8)
    assert arnoldi.steps == structural_steps(wing_dynamics(PARAMS, 18.0, "strip")) > 1
    np.testing.assert_allclose(arnoldi.leading(3), dense.leading(3), rtol=1e-5)
    assert arnoldi.stable == dense.stable is False


def test_state_mask_and_scales_of_the_uvlm_state():
    dynamics = wing_dynamics(PARAMS, 20.0, "uvlm")
    state = dynamics.initial_state([0.0, 0.0, 0.01, 0.0])
    mask, scales = active_mask(state), state_scales(state)
    layout = {name: sl for name, sl, _ in state.vector_layout()}
    assert not mask[layout["aero/time"]].any() and mask.sum() == mask.size - 1  # only the clock is left out
    assert np.all(scales > 0)
    assert scales[layout["history.y"]][2] == 0.01       # pitch: 0.01 rad
    assert np.all(scales[layout["aero/wake_nodes"]] == 0.003)


def test_lee_price_wong_flutter_speed():
    # Lee, Price & Wong (1999): mu = 100, a_h = -0.5, x_alpha = 0.25, r_alpha = 0.5,
    # omega_bar = 0.2, no damping, Jones' Wagner coefficients: U* = U/(b omega_alpha) = 6.2851.
    # Through the Wagner strip model, its one-step map's eigenvalues and locate_crossing.
    params = lee_price_wong_parameters(semi_chord=0.5, pitch_frequency=20.0)

    def margin(U: float):
        return wing_spectrum(params, U, aero="strip")[0].growth("complex")

    crossing = locate_crossing(margin, 50.0, 70.0, tol=1e-4, grid=[55.0, 60.0, 65.0])
    reduced = crossing.speed / (0.5 * 20.0)
    assert reduced == pytest.approx(6.2851, rel=1e-3)
    assert crossing.frequency > 0 and crossing.high - crossing.low <= 1e-4


def test_locate_crossing_brackets_and_refines():
    crossing = locate_crossing(lambda p: (p - 1.2345, complex(p - 1.2345, 2.0)), 0.0, 3.0, tol=1e-6)
    assert crossing.speed == pytest.approx(1.2345, abs=1e-6)
    assert crossing.frequency == pytest.approx(2.0 / (2 * math.pi))
    with pytest.raises(ValueError, match="no loss of stability"):
        locate_crossing(lambda p: (-1.0, 0j), 0.0, 1.0)
    with pytest.raises(ValueError, match="already unstable"):
        locate_crossing(lambda p: (1.0, 0j), 0.0, 1.0)


def test_first_lyapunov_coefficient_of_the_hopf_normal_form():
    # x' = -w y + a x r^2, y' = w x + a y r^2. With Kuznetsov's normalisation <q, q> = 1,
    # q = (1, -i)/sqrt(2), the cubic form is C(q, q, qb) = 2a [2 (q.qb) q + (q.q) qb] = 4a q
    # (q.q = 0, q.qb = 1) and B = 0, so l1 = Re(4a) / (2 w) = 2a / w (his Eq. 3.20); its sign
    # is that of a: a < 0 supercritical.
    omega = 1.7
    for a in (-0.8, 0.5):
        def rhs(x, a=a):
            r2 = x[0] ** 2 + x[1] ** 2
            return np.array([-omega * x[1] + a * x[0] * r2, omega * x[0] + a * x[1] * r2])

        l1, lam = first_lyapunov_coefficient(rhs, np.zeros(2), step=1e-2)
        assert lam.imag == pytest.approx(omega, rel=1e-9)
        assert l1 == pytest.approx(2 * a / omega, rel=1e-6)   # cubic field: the differences are exact


def test_hopf_amplitude_fit():
    U = np.array([21.2, 21.6, 22.0])
    fit = hopf_amplitude_fit(U, 0.02 * np.sqrt(U - 21.0), 21.0)
    assert fit.criticality == "supercritical" and fit.slope == pytest.approx(0.02) and abs(fit.intercept) < 1e-12
    assert hopf_amplitude_fit(U, 0.3 + 0.01 * (U - 21.0), 21.0).criticality.startswith("subcritical")
    with pytest.raises(ValueError):
        hopf_amplitude_fit([20.5, 21.5], [0.1, 0.2], 21.0)


def test_wing_equilibrium_state_is_a_fixed_point_of_the_coupled_map():
    # strip model on the upper static branch: the clamped march finds the lag states at rest
    # and the Hamming history at rest, so one step maps the state onto itself (to round-off)
    from analysis.wing.equilibria import wing_branches

    U = 22.0
    x = wing_branches(PARAMS, "strip", U_max=25.0).equilibrium("upper", U)
    dynamics = wing_dynamics(PARAMS, U, "strip")
    state, info = wing_equilibrium_state(dynamics, x)
    assert info.static_residual < 1e-12
    after = dynamics.advance(state, 5 * dynamics.dt)
    np.testing.assert_allclose(after.vector(), state.vector(), rtol=0, atol=1e-12)
