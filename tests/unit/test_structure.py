"""The 2-DOF structure (solver.structure): Eq. 1 vs Eq. 4, linear modes, free decay."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solver import NoAerodynamics, Parameters, Structure, simulate
from solver.structure import modes_from_eigenvalues

finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(
    x=st.lists(st.floats(-0.5, 0.5, **finite), min_size=4, max_size=4),
    lift=st.floats(-500, 500, **finite),
    moment=st.floats(-50, 50, **finite),
    x_alpha=st.floats(-1.0, 1.0, **finite),
    k_alpha2=st.floats(0, 2000, **finite),
    k_h2=st.floats(0, 1e5, **finite),
)
def test_first_order_form_is_the_inverse_mass_matrix_applied_to_eq1(x, lift, moment, x_alpha, k_alpha2, k_h2):
    """Eq. 4 as written in the paper equals mass^-1 (F - C q' - K(q) q) (docs/model.md, equations of motion).
    Both are a handful of flops on O(1..1e4) numbers: agreement to 1e-12 relative to the
    largest term."""
    params = Parameters(x_alpha=x_alpha, k_alpha2=k_alpha2, k_h2=k_h2)
    s = Structure(params)
    a = s.rhs(np.array(x), lift, moment)
    b = s.rhs_matrix_form(np.array(x), lift, moment)
    scale = max(1.0, np.abs(a).max())
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * scale)


def test_restoring_force_is_the_paper_polynomial():
    s = Structure(Parameters())
    h, alpha = 0.01, 0.2
    spring_h, spring_alpha = s.restoring_force(h, alpha)
    assert spring_h == pytest.approx(2844.4 * h, rel=1e-15)
    assert spring_alpha == pytest.approx(6.833 * alpha + 500.0 * alpha**3, rel=1e-15)


def test_uncoupled_modes_match_single_oscillators():
    """x_alpha = 0 decouples plunge and pitch: omega_n = sqrt(k/m), zeta = c/(2 sqrt(k m))."""
    p = Parameters(x_alpha=0.0)
    modes = Structure(p).modes()
    expected_f = sorted([np.sqrt(p.k_h0 / p.m_total), np.sqrt(p.k_alpha0 / p.I_alpha)])
    np.testing.assert_allclose(modes.natural_frequency, np.array(expected_f) / (2 * np.pi), rtol=1e-12)
    zeta_h = p.c_h / (2 * np.sqrt(p.k_h0 * p.m_total))
    zeta_alpha = p.c_alpha / (2 * np.sqrt(p.k_alpha0 * p.I_alpha))
    np.testing.assert_allclose(modes.damping_ratio, [zeta_alpha, zeta_h], rtol=1e-12)


def test_modes_from_eigenvalues_handles_real_and_complex():
    lam = np.array([-1 + 2j, -1 - 2j, -3.0, -0.5])
    m = modes_from_eigenvalues(lam)
    assert m.damped_frequency[0] == pytest.approx(2 / (2 * np.pi))
    assert m.damping_ratio[0] == pytest.approx(1 / np.sqrt(5))
    np.testing.assert_allclose(m.eigenvalues[1:].real, [-3.0, -0.5])


def _peaks(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Local maxima of a sampled signal, refined by a parabola through 3 samples."""
    i = np.nonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]))[0] + 1
    y0, y1, y2 = s[i - 1], s[i], s[i + 1]
    shift = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    dt = t[1] - t[0]
    return t[i] + shift * dt, y1 - 0.25 * (y0 - y2) * shift


@pytest.mark.parametrize("mode", [0, 1])
def test_free_decay_matches_the_linearised_eigenvalues(mode):
    """Aerodynamics off, started on one linear mode (real part of its eigenvector, 1e-3
    amplitude so the cubic spring shifts the frequency by ~3/8 k_alpha2 alpha^2/k_alpha0
    ~ 3e-5): the measured damped frequency (peak spacing) is within 0.1 % and the damping
    ratio (log decrement of the peaks) within 1 % of Eq. 4 linearised. Peak refinement
    by a parabola errs by ~(omega dt)^2/100 ~ 1e-5 relative at omega dt ~ 0.04; the
    integrator by far less."""
    params = Parameters()
    structure = Structure(params)
    lam, vectors = np.linalg.eig(structure.state_matrix())
    order = np.argsort(np.abs(lam.imag) - 1e9 * (lam.imag <= 0))  # positive-imaginary, by frequency
    k = [j for j in order if lam[j].imag > 0][mode]
    v = vectors[:, k]
    v = v / v[np.argmax(np.abs(v[[0, 2]])) * 2]  # the dominant displacement is real, 1
    scale = 1e-3 / np.abs(v[[0, 2]]).max()
    x0 = (v * scale).real
    T = 12 * 2 * np.pi / lam[k].imag  # twelve periods
    ds = simulate(params, U=20.0, t_end=T, initial_state=x0, aero=NoAerodynamics())
    assert ds.attrs["status"] == "ok"
    component = "h" if abs(x0[0]) >= abs(x0[2]) else "alpha"  # the displacement set to 1e-3
    t_peak, value = _peaks(ds.time.values, ds[component].values)
    period = np.polyfit(np.arange(len(t_peak)), t_peak, 1)[0]
    decay = -np.polyfit(t_peak, np.log(value), 1)[0]
    omega_d = 2 * np.pi / period
    zeta = decay / np.hypot(decay, omega_d)
    lam_k = lam[k]
    zeta_exact = -lam_k.real / abs(lam_k)
    print(f"mode {mode}: frequency error {omega_d / lam_k.imag - 1:.2e}, damping-ratio error {zeta / zeta_exact - 1:.2e}")
    assert omega_d == pytest.approx(lam_k.imag, rel=1e-3)
    assert zeta == pytest.approx(zeta_exact, rel=1e-2)
