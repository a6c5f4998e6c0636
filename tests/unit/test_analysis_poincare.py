"""Hermite-located Poincare crossings (solver.hermite) and peaks (analysis.response.poincare)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from analysis.dynamics.models import synthetic_run
from analysis.response.poincare import lco_amplitudes, peak_values, poincare_section
from analysis.response.runs import finite_difference
from solver.hermite import hermite, hermite_crossings, hermite_interpolate, hermite_stationary

OMEGA = 2 * np.pi * 2.2  # rad/s: the wing's LCO frequency


def pitch(t):
    return 0.1 * np.sin(OMEGA * t) + 0.03 * np.sin(2 * OMEGA * t + 0.4)


def pitch_rate(t):
    return 0.1 * OMEGA * np.cos(OMEGA * t) + 0.06 * OMEGA * np.cos(2 * OMEGA * t + 0.4)


def pitch_acceleration(t):
    return -0.1 * OMEGA**2 * np.sin(OMEGA * t) - 0.12 * OMEGA**2 * np.sin(2 * OMEGA * t + 0.4)


def plunge(t):
    return 0.01 * np.cos(OMEGA * t + 1.0)


def plunge_rate(t):
    return -0.01 * OMEGA * np.sin(OMEGA * t + 1.0)


def _errors(dt: float, exact_acceleration: bool) -> tuple[float, float, float]:
    """Max errors of crossing time (s), alpha (rad) and h (m) at alpha_dot = 0 (downward)."""
    t = np.arange(0.0, 5.0, dt)
    g_dot = pitch_acceleration(t) if exact_acceleration else finite_difference(pitch_rate(t), dt)
    times, index, fraction = hermite_crossings(t, pitch_rate(t), g_dot, direction=-1)
    exact = np.array([brentq(pitch_rate, t[i], t[i + 1], xtol=1e-15) for i in index])
    alpha = hermite_interpolate(t, pitch(t), pitch_rate(t), index, fraction)
    h = hermite_interpolate(t, plunge(t), plunge_rate(t), index, fraction)
    return (np.abs(times - exact).max(), np.abs(alpha - pitch(exact)).max(), np.abs(h - plunge(exact)).max())


@pytest.mark.parametrize("exact_acceleration", [True, False], ids=["stored alpha_ddot", "4th-order FD alpha_ddot"])
def test_hermite_crossing_error_falls_as_dt4(exact_acceleration):
    # Cubic Hermite interpolation is exact for cubics, so its error is O(dt^4); a
    # 4th-order finite-difference slope adds an O(dt^5) value error, keeping order 4.
    # dt from 40 to 320 samples per cycle: asymptotic, and errors stay far above round-off.
    steps = np.array([0.0114, 0.0057, 0.00285, 0.001425])
    errors = np.array([_errors(dt, exact_acceleration) for dt in steps])
    for column, label in enumerate(("time", "alpha", "h")):
        order = np.polyfit(np.log(steps), np.log(errors[:, column]), 1)[0]
        assert 3.5 < order < 4.5, f"observed order {order:.2f} for the crossing {label}"
    # and the finest level is accurate in absolute terms (100+ samples per cycle)
    assert errors[-1, 0] < 1e-8


def test_directions_and_level():
    t = np.linspace(0.0, 10.0, 2001)  # 10 periods of a unit sine at 1 Hz
    g, g_dot = np.sin(2 * np.pi * t), 2 * np.pi * np.cos(2 * np.pi * t)
    down, _, _ = hermite_crossings(t, g, g_dot, direction=-1)
    up, _, _ = hermite_crossings(t, g, g_dot, direction=+1)
    both, _, _ = hermite_crossings(t, g, g_dot, direction=0)
    np.testing.assert_allclose(down, np.arange(10) + 0.5, atol=1e-9)
    # t = 0 lies exactly on the level and opens the record: no interval ends there
    np.testing.assert_allclose(up, np.arange(1, 10), atol=1e-9)
    assert both.size == down.size + up.size
    half, _, _ = hermite_crossings(t, g, g_dot, level=0.5, direction=+1)
    np.testing.assert_allclose(half, np.arange(10) + 1.0 / 12.0, atol=1e-9)


def test_sample_on_the_level_counts_once():
    t = np.arange(5.0)
    g = np.array([1.0, 0.0, -1.0, 0.0, 1.0])
    g_dot = np.array([-1.0, -1.0, 0.0, 1.0, 1.0])
    times, _, _ = hermite_crossings(t, g, g_dot, direction=-1)
    np.testing.assert_allclose(times, [1.0])


@pytest.mark.parametrize(
    "time, g, message",
    [
        (np.array([0.0, 1.0, 1.0, 2.0]), np.zeros(4), "strictly increasing"),
        (np.arange(4.0), np.array([1.0, np.nan, -1.0, 0.0]), "non-finite"),
        (np.arange(4.0), np.zeros(3), "samples like time"),
    ],
)
def test_bad_input_raises(time, g, message):
    with pytest.raises(ValueError, match=message):
        hermite_crossings(time, g, np.zeros(time.size))


def test_bad_direction_raises():
    with pytest.raises(ValueError, match="direction"):
        hermite_crossings(np.arange(4.0), np.zeros(4), np.zeros(4), direction=2)


def _run(dt=1e-3, t_end=6.0):
    t = np.arange(0.0, t_end, dt)
    h, h_dot = plunge(t), plunge_rate(t)
    return synthetic_run(t, h=h, h_dot=h_dot, alpha=pitch(t), alpha_dot=pitch_rate(t))


def test_section_of_a_run_gives_the_state_at_pitch_maxima():
    ds = _run()
    section = poincare_section(ds)  # alpha_dot = 0, alpha_ddot < 0 (alpha_ddot and h_ddot by FD)
    period = 1 / 2.2
    dense = np.linspace(0.0, 6.0, 600001)
    rate = pitch_rate(dense)
    assert section.sizes["crossing"] == np.count_nonzero((rate[:-1] > 0) & (rate[1:] <= 0))
    np.testing.assert_allclose(np.diff(section["time"].values), period, atol=1e-9)
    t = section["time"].values
    # dt = 1e-3 s is 450 samples per cycle: Hermite errors ~1e-11, FD ones smaller still
    np.testing.assert_allclose(section["alpha"].values, pitch(t), atol=1e-9)
    np.testing.assert_allclose(section["h"].values, plunge(t), atol=1e-9)
    np.testing.assert_allclose(section["h_dot"].values, plunge_rate(t), atol=1e-7)
    assert section["alpha"].attrs["units"] == "rad" and section["h"].attrs["units"] == "m"
    assert section["time"].attrs["units"] == "s"
    later = poincare_section(ds, t_start=3.0)
    assert later["time"].values.min() >= 3.0


def test_section_refuses_unknown_variables():
    with pytest.raises(ValueError, match="theta"):
        poincare_section(_run(), variable="theta")
    with pytest.raises(ValueError, match="theta"):
        poincare_section(_run(), state=("alpha", "theta"))


def test_peaks_and_lco_amplitudes():
    ds = _run()
    t_dense = np.linspace(0.0, 1 / 2.2, 200001)
    true_max, true_min = pitch(t_dense).max(), pitch(t_dense).min()  # to ~1e-11 rad
    maxima = peak_values(ds, "alpha", kind="max")
    minima = peak_values(ds, "alpha", kind="min")
    np.testing.assert_allclose(maxima.values, true_max, atol=1e-9)
    np.testing.assert_allclose(minima.values, true_min, atol=1e-9)
    amplitudes = lco_amplitudes(ds, ("alpha", "h"), t_start=1.0)
    assert amplitudes["alpha_max"] == pytest.approx(true_max, abs=1e-9)
    assert amplitudes["h_max"] == pytest.approx(0.01, abs=1e-9)
    assert amplitudes["h_min"] == pytest.approx(-0.01, abs=1e-9)
    with pytest.raises(ValueError, match="kind"):
        peak_values(ds, "alpha", kind="mean")


def test_the_interpolant_is_exact_for_cubics_and_its_stationary_point_is_the_cubic_s():
    # y = (t - 0.3)^2 (t + 1) on [0, 1]: a cubic, reproduced to round-off (1e-15: a few
    # ulps of values of order 1); its slope (t - 0.3)(3t + 1.7) vanishes at t = 0.3 only,
    # inside the step, where the quadratic formula is exact to round-off
    def y(t):
        return (t - 0.3) ** 2 * (t + 1.0)

    def dy(t):
        return 2.0 * (t - 0.3) * (t + 1.0) + (t - 0.3) ** 2

    s = np.linspace(0.0, 1.0, 11)
    assert np.max(np.abs(hermite(s, 1.0, y(0.0), dy(0.0), y(1.0), dy(1.0)) - y(s))) < 1e-15
    assert hermite_stationary(y(0.0), dy(0.0), y(1.0), dy(1.0), 1.0) == pytest.approx(0.3, abs=1e-14)
    # on a step of h = 0.5 the fraction is that of the stationary time
    t0, h = 0.1, 0.5
    s_star = hermite_stationary(y(t0), dy(t0), y(t0 + h), dy(t0 + h), h)
    assert t0 + s_star * h == pytest.approx(0.3, abs=1e-14)
