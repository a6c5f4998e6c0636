"""The UVLM against theory and published cases.

The tolerances come from convergence studies (docs/verification.md): each is the
discretisation error observed at the lattice used here plus the spread between the
reference's own approximations, rounded up.
"""

import numpy as np
import pytest

from solver.theory import KUSSNER_TABLE, THEODORSEN_TABLE, WAGNER_TABLE, helmbold_lift_slope, kussner, theodorsen
from solver.uvlm import RectangularWing, prescribed
from solver.verification import TWO_D_SPAN, first_harmonic, gust_2d, heave_2d, impulsive_start, lift_slope

LATTICES = [(4, 16), (8, 32), (16, 64)]


@pytest.mark.parametrize("aspect_ratio", [1.7, 4.0, 4.81, 9.6])
def test_steady_lift_slope_converges_below_helmbold(aspect_ratio):
    slopes = np.array([lift_slope(aspect_ratio, nc, ns) for nc, ns in LATTICES])
    d1, d2 = np.abs(np.diff(slopes))
    # Monotone convergence at an observed order near one (uniform lattices carry the
    # leading-edge and tip singularities, so first order is the expected rate).
    assert d2 < d1
    order = np.log2(d1 / d2)
    assert 0.6 < order < 1.6
    extrapolated = slopes[-1] - d2 / (2**order - 1)
    helmbold = float(helmbold_lift_slope(aspect_ratio))
    # Helmbold's formula assumes elliptic loading; rectangular lifting-surface values lie
    # below it, by more at moderate AR (docs/verification.md reports 3-8 %).
    assert 0.0 < (helmbold - extrapolated) / helmbold < 0.10


def test_impulsive_start_approaches_wagner_as_aspect_ratio_grows():
    s_check = np.array(sorted(WAGNER_TABLE))
    table = np.array([WAGNER_TABLE[s] for s in s_check])
    deviations = []
    for ar, ns in ((4, 16), (8, 24), (12, 32), (20, 40)):
        s, ratio = impulsive_start(ar, 8, ns)
        deviations.append(np.abs(np.interp(s_check, s, ratio) - table))
    deviations = np.array(deviations)
    assert np.all(np.diff(deviations, axis=0) < 0), deviations  # closer at every s as AR grows
    s, ratio = impulsive_start(TWO_D_SPAN, 32, 2)
    error = np.abs(np.interp(s_check, s, ratio) - table)
    # 2-D limit: halving the panels moved phi(1) by 0.010 (16 -> 32 panels, first order),
    # and the tabulated values differ from Jones' fit by up to 0.007.
    assert np.all(error < [0.02, 0.015, 0.01, 0.01]), error


@pytest.mark.parametrize("k", sorted(THEODORSEN_TABLE))
def test_heave_2d_matches_theodorsen(k):
    assert complex(theodorsen(k)) == pytest.approx(THEODORSEN_TABLE[k], abs=1e-4)
    uvlm, theory = heave_2d(k)
    assert abs(uvlm) / abs(theory) == pytest.approx(1.0, abs=0.03)
    assert abs(np.degrees(np.angle(uvlm / theory))) < 3.0


def test_sharp_edged_gust_follows_kussner():
    s_check = np.array(sorted(KUSSNER_TABLE))
    table = np.array([KUSSNER_TABLE[v] for v in s_check])
    errors = []
    for n_chord in (32, 64):
        s, ratio = gust_2d(lambda penetration: (penetration >= 0).astype(float), n_chord=n_chord)
        errors.append(np.abs(np.interp(s_check, s, ratio) - table))
    # The sharp front crosses one control point per step: the lift while it is on the
    # chord (s <= 2) converges at first order towards Kussner (0.047 -> 0.031 at s = 2
    # for 32 -> 64 panels; docs/verification.md). Once the front has passed, the
    # circulatory lag dominates and the lattice is accurate to < 0.01.
    assert np.all(errors[1][:2] < errors[0][:2])
    assert np.all(errors[1] < [0.02, 0.035, 0.012, 0.01]), errors[1]
    assert np.all(np.abs(np.interp(s_check, s, ratio) - kussner(s_check)) < 0.035)


def test_one_minus_cosine_gust_matches_kussner_duhamel_integral():
    gust_length = 8.0  # semi-chords
    def profile(p):
        return np.where((p >= 0) & (p <= gust_length), 0.5 * (1 - np.cos(2 * np.pi * p / gust_length)), 0.0)
    s, ratio = gust_2d(profile, s_end=16.0)
    # Linear theory: CL/(2 pi w0/U) = int_0^s w'(sigma) psi(s - sigma) d sigma.
    sigma = np.linspace(0, 16, 16001)
    dw = np.gradient(profile(sigma), sigma)
    duhamel = np.array([np.trapezoid(dw[sigma <= v] * kussner(v - sigma[sigma <= v]), sigma[sigma <= v])
                        for v in s])
    peak = np.max(duhamel)
    # Two errors enter through the convolution: the exponential fit of psi (up to 0.011
    # off the tabulated values) and the first-order penetration error of the lattice
    # (0.03-0.05 at 32 panels while a front is on the chord, test above): 4 % of the peak.
    assert np.max(np.abs(ratio - duhamel)) < 0.04 * peak
    assert s[np.argmax(ratio)] == pytest.approx(s[np.argmax(duhamel)], abs=0.5)


def test_time_step_convergence_of_a_free_wake_heaving_wing():
    # 3-D heave at k = 0.3 (AR 4, free wake). The CL first harmonic over the second
    # period for dt = T/40, T/80, T/160 converges at the observed order.
    wing = RectangularWing(1.0, 4.0, 4, 8)
    k = 0.3
    omega = 2 * k
    period = 2 * np.pi / omega
    h0 = 0.1
    amplitudes = []
    for n in (40, 80, 160):
        ds = prescribed(wing, lambda t: (h0 * np.sin(omega * t), h0 * omega * np.cos(omega * t), 0.05, 0.0),
                        1.0, period / n, 2 * period, free_rows=None, max_rows=None)
        t = ds.time.values
        last = t >= period
        amplitudes.append(first_harmonic(t[last], ds.CL.values[last], omega))
    d1, d2 = abs(amplitudes[1] - amplitudes[0]), abs(amplitudes[2] - amplitudes[1])
    order = np.log2(d1 / d2)
    # First order: the K&P backward difference for dG/dt and the forward-Euler wake
    # convection are both O(dt). For a first-order method the error left at T/160 is
    # about d2 (3 % here at k = 0.3; it scales with k dt, see docs/verification.md).
    assert d2 < d1 and 0.7 < order < 1.5, (d1, d2, order)
    assert d2 < 0.05 * abs(amplitudes[-1])
