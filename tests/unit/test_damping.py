"""The slowest modes of a record (solver.damping.fit_modes): rates, frequencies, limits, errors.

Noise-free records are exact sums of exponentials, so the fit recovers them to round-off:
the tolerances there (1e-9 relative) are far above the ~1e-14 measured and far below any
physical use. With white noise of standard deviation ``eps`` added, the estimate must lie
within four of its reported standard errors, and those errors must be honest: over 40
noise draws the spread of the estimates matches the mean reported error within the
sampling uncertainty of a 40-draw standard deviation (about 11 %; the band [0.7, 1.4]).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.damping import fit_modes

F = 2.15  # Hz, the wing's flutter mode
DT = 1.0 / 560.0  # s, about the solver's step at 21 m/s (c / 8U)


def _time(T: float = 20.0, dt: float = DT) -> np.ndarray:
    return np.arange(0.0, T, dt)


def test_a_damped_linear_oscillator_gives_its_rate_and_damped_frequency_exactly():
    zeta, omega_n = 0.02, 2 * math.pi * F
    t = _time()
    omega_d = omega_n * math.sqrt(1 - zeta ** 2)
    x = 0.05 + 0.01 * np.exp(-zeta * omega_n * t) * np.cos(omega_d * t + 0.3)
    fit = fit_modes(t, x)
    assert fit.measured, fit.note
    assert len(fit.modes) == 1
    assert fit.rate == pytest.approx(-zeta * omega_n, rel=1e-9)
    assert fit.frequency == pytest.approx(omega_d / (2 * math.pi), rel=1e-9)
    assert fit.limit[0] == pytest.approx(0.05, abs=1e-12)
    # the amplitude at the window's end: 0.01 exp(-zeta omega_n t_end)
    assert fit.dominant.amplitude[0] == pytest.approx(0.01 * math.exp(-zeta * omega_n * t[-1]), rel=1e-6)
    assert fit.decaying


def test_noise_the_estimate_is_within_its_error_and_the_error_is_honest():
    zeta, omega_n = 0.02, 2 * math.pi * F
    t = _time()
    omega_d = omega_n * math.sqrt(1 - zeta ** 2)
    clean = 0.05 + 0.01 * np.exp(-zeta * omega_n * t) * np.cos(omega_d * t + 0.3)
    eps = 1e-5  # rad: 1e-3 of the initial amplitude
    rng = np.random.default_rng(1)
    rates, errors, limits, limit_errors = [], [], [], []
    for _ in range(40):
        fit = fit_modes(t, clean + eps * rng.standard_normal(t.size))
        assert fit.measured and len(fit.modes) == 1, fit.note
        assert abs(fit.rate + zeta * omega_n) < 4 * fit.rate_error
        assert abs(fit.frequency - omega_d / (2 * math.pi)) < 4 * fit.frequency_error
        rates.append(fit.rate)
        errors.append(fit.rate_error)
        limits.append(fit.limit[0])
        limit_errors.append(fit.limit_error[0])
    assert 0.7 < np.std(rates, ddof=1) / np.mean(errors) < 1.4
    assert 0.7 < np.std(limits, ddof=1) / np.mean(limit_errors) < 1.4


def test_a_sum_of_an_oscillatory_and_a_real_mode_in_two_channels():
    """The records this is for: a 2.15 Hz mode decaying at 0.3 1/s riding on a slow real
    mode (0.05 1/s) that takes the mean to its limit; two channels share the modes."""
    t = _time()
    omega = 2 * math.pi * F
    alpha = 0.03 + 0.01 * np.exp(-0.3 * t) * np.cos(omega * t) + 0.002 * np.exp(-0.05 * t)
    h = -0.004 - 1e-3 * np.exp(-0.3 * t) * np.cos(omega * t + 1.0) - 3e-4 * np.exp(-0.05 * t)
    fit = fit_modes(t, np.column_stack([alpha, h]))
    assert fit.measured, fit.note
    assert len(fit.modes) == 2
    slow, fast = fit.modes  # slowest first
    assert slow.frequency == 0.0 and slow.rate == pytest.approx(-0.05, rel=1e-9)
    assert fast.frequency == pytest.approx(F, rel=1e-9) and fast.rate == pytest.approx(-0.3, rel=1e-9)
    assert fit.limit == pytest.approx((0.03, -0.004), abs=1e-12)
    assert fit.remaining() == pytest.approx(
        [0.002 * math.exp(-0.05 * t[-1]) + 0.01 * math.exp(-0.3 * t[-1]),
         3e-4 * math.exp(-0.05 * t[-1]) + 1e-3 * math.exp(-0.3 * t[-1])], rel=1e-6)


def test_a_real_exponential_approach_to_a_nonzero_limit():
    """The 19 m/s case: pitch decays monotonically to its limit at 0.0211 1/s, observed over
    only 0.4 e-foldings: the limit lies 2e-3 rad beyond the last sample and is still
    predicted to round-off."""
    t = _time(20.0)
    x = 0.01 + 0.002 * np.exp(-0.0211 * t)
    fit = fit_modes(t, x)
    assert fit.measured, fit.note
    assert fit.frequency == 0.0
    assert fit.rate == pytest.approx(-0.0211, rel=1e-8)
    assert fit.limit[0] == pytest.approx(0.01, abs=1e-12)


def test_a_growing_mode():
    t = _time(10.0)
    x = 1e-4 * np.exp(0.1 * t) * np.sin(2 * math.pi * F * t)
    fit = fit_modes(t, x)
    assert fit.measured, fit.note
    assert fit.rate == pytest.approx(0.1, rel=1e-9) and fit.rate_error < 1e-9
    assert fit.frequency == pytest.approx(F, rel=1e-9)
    assert not fit.decaying


def test_a_long_record_is_reduced_to_block_means_without_changing_the_modes():
    """600 s at the solver's step (336,000 samples) becomes 1000 block means of 336
    samples; the block mean is a linear filter, so the poles stay exact and its gain on the
    amplitudes is undone."""
    t = _time(600.0)
    x = 0.002 * np.exp(-0.0211 * t) + 1e-3 * np.exp(-0.01 * t) * np.cos(2 * math.pi * 0.2 * t)
    fit = fit_modes(t, x)
    assert fit.measured and fit.block == 336, (fit.note, fit.block)
    assert [m.frequency for m in fit.modes] == pytest.approx([0.2, 0.0], rel=1e-8)
    assert [m.rate for m in fit.modes] == pytest.approx([-0.01, -0.0211], rel=1e-8)
    assert fit.dominant.amplitude[0] == pytest.approx(1e-3 * math.exp(-0.01 * t[-1]), rel=1e-6)


@pytest.mark.parametrize("case, message", [
    ("short", "record too short"),
    ("few cycles", "too few cycles"),
    ("flat", "flat signal"),
    ("nan", "NaN"),
    ("aperiodic", "aperiodic"),
    ("uneven", "not uniformly spaced"),
    ("shape", "one row per time"),
    ("text", "numeric"),
])
def test_bad_input_is_not_measured_with_the_reason(case, message):
    t = _time(20.0)
    x = 0.01 * np.exp(-0.3 * t) * np.cos(2 * math.pi * F * t)
    if case == "short":
        t, x = t[:10], x[:10]
    elif case == "few cycles":  # 1.3 cycles of the 2.15 Hz mode
        keep = t < 0.6
        t, x = t[keep], x[keep]
    elif case == "flat":
        x = np.full(t.size, 0.05)
    elif case == "nan":
        x = x.copy()
        x[100] = np.nan
    elif case == "aperiodic":  # white noise: no sum of 8 modes fits it
        x = np.random.default_rng(0).standard_normal(t.size)
    elif case == "uneven":
        t = t.copy()
        t[50:] += 0.3 * DT
    elif case == "shape":
        x = x[:-5]
    elif case == "text":
        x = ["a"] * t.size
    fit = fit_modes(t, x)
    assert not fit.measured and message in fit.note, fit.note
    assert math.isnan(fit.rate) and math.isnan(fit.frequency) and fit.modes == ()
    assert all(math.isnan(v) for v in fit.limit)
