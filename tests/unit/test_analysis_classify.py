"""Regime classification, settling detection and the edge cases (analysis.response.classify, .transients)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.models import synthetic_run
from analysis.response.classify import classify_points, classify_response, count_clusters, find_period
from analysis.response.transients import cut_transient, fixed_point_settling, running_mean_settling
from analysis.settings import AnalysisSettings

F = 2.2  # Hz
W = 2 * np.pi * F


def _run(alpha, alpha_dot, t, **kwargs):
    """A run whose plunge follows the pitch (h = -0.1 alpha)."""
    return synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot, **kwargs)


def _lco(t_end=20.0, dt=2e-3, mean=0.05, amplitude=0.02, **kwargs):
    t = np.arange(0.0, t_end, dt)
    return _run(mean + amplitude * np.cos(W * t), -amplitude * W * np.sin(W * t), t, **kwargs)


# ----------------------------------------------------------------- sequences

def test_find_period_of_a_period_three_sequence_after_a_transient():
    rng = np.random.default_rng(3)
    cycle = np.array([[0.1, 1.0], [0.5, 2.0], [0.3, 3.0]])
    points = np.tile(cycle, (20, 1)) + 1e-6 * rng.standard_normal((60, 2))
    points[:7] += np.geomspace(0.2, 0.01, 7)[:, None]  # a decaying transient
    search = find_period(points, tol=np.array([1e-3, 1e-3]))
    assert search.period == 3
    assert search.start == 7
    assert search.n_clusters == 3


def test_slow_drift_under_the_step_tolerance_is_not_a_period():
    # Each step moves 0.5 tol, so |P(i+1) - P(i)| < tol everywhere, but the points drift
    # by 50 tol in all: the phase-compactness check must refuse period 1 (and 2, 3, ...).
    points = 1.0 + 0.5e-3 * np.arange(100.0)
    search = find_period(points[:, None], np.array([1e-3]))
    assert search.period is None
    assert search.max_period_tested == 25  # 100 points / min_cycles 4


def test_quasi_periodic_sequence_has_no_period():
    points = np.cos(2 * np.pi * 0.5 * (math.sqrt(5) - 1) * np.arange(300))[:, None]  # golden rotation
    assert find_period(points, np.array([1e-3])).period is None


def _logistic_orbit(r, n=3000, skip=20000, x=0.3):
    for _ in range(skip):
        x = r * x * (1 - x)
    orbit = np.empty(n)
    for i in range(n):
        x = r * x * (1 - x)
        orbit[i] = x
    return orbit


@pytest.mark.parametrize("r, regime", [
    (3.2, "period-2"), (3.5, "period-4"), (3.56, "period-8"),
    # Feigenbaum's accumulation point r_inf: periods 2^n without end. Splittings shrink by
    # alpha = 2.50 per doubling, so max |P(i+64) - P(i)| is still 4.1e-3 x range (measured;
    # 1.6e-3 at 128, 6.5e-4 at 256), above the 1e-3 tolerance: no period <= 64 is found,
    # the 0-1 test reads regular (zero Lyapunov exponent), and the answer is the lower
    # bound, not a forced period.
    (3.5699456718695445, "period≥65"),
    (3.9, "aperiodic"),
])
def test_logistic_map_cascade_and_accumulation_point(r, regime):
    orbit = _logistic_orbit(r)
    result = classify_points(orbit, np.array([1e-3 * np.ptp(orbit)]))
    assert result.regime == regime
    if regime == "period≥65":
        assert result.zero_one_K < 0.1
    if regime == "aperiodic":
        assert result.zero_one_K > 0.9


def test_count_clusters():
    points = np.array([[0.0], [0.0004], [1.0], [1.0002], [5.0]])
    assert count_clusters(points, np.array([1e-3])) == 3


def test_running_mean_settling_detects_drift_and_stationarity():
    rng = np.random.default_rng(0)
    stationary = rng.standard_normal((400, 1))
    settled = running_mean_settling(stationary, np.array([1e-3]), n_windows=8, z=4.0)
    assert settled.settled and settled.index == 0
    drifting = stationary + np.linspace(0.0, 5.0, 400)[:, None]
    assert not running_mean_settling(drifting, np.array([1e-3]), n_windows=8, z=4.0).settled
    late = stationary.copy()
    late[:100] += 3.0  # the first two windows are off: settled from window 2 (point 100)
    result = running_mean_settling(late, np.array([1e-3]), n_windows=8, z=4.0)
    assert result.settled and result.index == 100


def test_fixed_point_settling_band():
    t = np.linspace(0.0, 30.0, 3001)
    x = 0.057 * (1 - np.exp(-t))
    result = fixed_point_settling(t, {"alpha": x}, rel_tol=1e-3, window=0.2)
    assert result.settled
    # first time with |x - x_end| <= 1e-3 * 0.057: exp(-t) <= 1e-3 -> t ~ 6.9 s
    assert result.time == pytest.approx(-math.log(1e-3), abs=0.02)


def test_cut_transient():
    ds = _lco(t_end=10.0)
    cut = cut_transient(ds, 4.0)
    assert cut["time"].values[0] == pytest.approx(4.0)
    assert cut_transient(ds, 20.0).sizes["time"] == 0
    with pytest.raises(ValueError, match="transient"):
        cut_transient(ds, -1.0)


# ----------------------------------------------------------------- runs

def test_period_one_lco():
    result = classify_response(_lco())
    assert result.regime == "period-1" and result.period_number == 1
    assert result.period == pytest.approx(1 / F, rel=1e-9)
    assert result.settling.criterion == "Poincare recurrence"


def test_period_two_lco_with_transient():
    t = np.arange(0.0, 30.0, 2e-3)
    envelope = 1 - np.exp(-t / 2.0)
    alpha = 0.05 + 0.02 * np.cos(W * t) + 0.004 * envelope * np.cos(W / 2 * t + 0.3)
    alpha_dot = (-0.02 * W * np.sin(W * t) - 0.002 * W * envelope * np.sin(W / 2 * t + 0.3)
                 + 0.002 * np.exp(-t / 2.0) * np.cos(W / 2 * t + 0.3))
    result = classify_response(_run(alpha, alpha_dot, t))
    assert result.regime == "period-2"
    assert result.period == pytest.approx(2 / F, rel=1e-6)
    # the subharmonic grows as 1 - exp(-t/2): its section points stop moving by
    # 1e-3 x range (~5e-5 rad) once 0.004 exp(-t/2) < ~5e-5, i.e. t ~ 9 s
    assert 5.0 < result.settling.time < 14.0


def test_run_that_decays_to_zero_is_a_fixed_point_not_period_one():
    t = np.arange(0.0, 30.0, 2e-3)
    decay = np.exp(-0.8 * t)
    alpha = 0.01 * decay * np.cos(W * t)
    alpha_dot = 0.01 * decay * (-0.8 * np.cos(W * t) - W * np.sin(W * t))
    result = classify_response(_run(alpha, alpha_dot, t))
    assert result.regime == "fixed point" and result.period_number == 0
    # |alpha| falls below 1e-3 of its excursion when exp(-0.8 t) < 1e-3: t ~ 8.6 s
    assert result.settling.time == pytest.approx(math.log(1e3) / 0.8, abs=0.5)


def test_small_lco_after_a_large_transient_is_not_a_fixed_point():
    # The LCO (2e-4 rad) is below 1e-3 of the 0.5 rad start-up excursion, so it sits
    # inside the fixed-point band; its amplitude does not decay, so it is a period-1 LCO.
    t = np.arange(0.0, 30.0, 2e-3)
    alpha = 0.5 * np.exp(-t) + 2e-4 * np.cos(W * t)
    alpha_dot = -0.5 * np.exp(-t) - 2e-4 * W * np.sin(W * t)
    result = classify_response(_run(alpha, alpha_dot, t))
    assert result.regime == "period-1"
    # ... unless declared numerical noise: its largest relative motion is h_dot's,
    # 5.5e-4 m/s peak-to-peak over a 0.05 m/s excursion (1.1 %), so a 2 % floor covers it
    noise = AnalysisSettings(fixed_point_floor=2e-2, fixed_point_rel_tol=5e-2)
    assert classify_response(_run(alpha, alpha_dot, t), noise).regime == "fixed point"


def test_slow_decay_is_unsettled_not_periodic():
    # Decay rate 0.003 /s: section points move ~3e-5 rad per cycle, below the 4e-5 rad
    # recurrence tolerance, but they drift by 1.2e-3 rad over the run. Neither
    # "period-1" (drift) nor "fixed point" (still oscillating) nor "aperiodic" is true.
    t = np.arange(0.0, 20.0, 2e-3)
    decay = np.exp(-0.003 * t)
    alpha = 0.05 + 0.02 * decay * np.cos(W * t)
    alpha_dot = 0.02 * decay * (-0.003 * np.cos(W * t) - W * np.sin(W * t))
    result = classify_response(_run(alpha, alpha_dot, t))
    assert result.regime == "unsettled"
    assert "drift" in result.reason


def test_quasi_periodic_run_is_not_called_periodic_or_chaotic():
    # Two incommensurate frequencies: the section points fill a closed curve. No period
    # <= 64 exists and the 0-1 test reads regular, so the honest answer is period>=k.
    t = np.arange(0.0, 120.0, 4e-3)
    w2 = W * (math.sqrt(5) - 1) / 2
    alpha = 0.05 + 0.02 * np.cos(W * t) + 0.003 * np.cos(w2 * t)
    alpha_dot = -0.02 * W * np.sin(W * t) - 0.003 * w2 * np.sin(w2 * t)
    result = classify_response(_run(alpha, alpha_dot, t))
    assert result.regime.startswith("period≥")
    assert int(result.regime.split("≥")[1]) == result.max_period_tested + 1
    assert result.zero_one_K < 0.5


def test_failed_run_is_reported_not_classified():
    ds = _lco(status="failed: corrector diverged at t=3.2 s")
    result = classify_response(ds)
    assert result.regime == "failed"
    assert "corrector diverged at t=3.2 s" in result.reason


def test_nan_in_an_ok_run_raises():
    ds = _lco()
    alpha = ds["alpha"].values.copy()
    alpha[5000] = np.nan
    ds["alpha"] = ("time", alpha, ds["alpha"].attrs)
    with pytest.raises(ValueError, match=r"'alpha' is not finite at time 10"):
        classify_response(ds)


def test_nan_after_failure_is_just_failed():
    ds = _lco(status="failed: loads non-finite at t=10 s")
    alpha = ds["alpha"].values.copy()
    alpha[5000:] = np.nan
    ds["alpha"] = ("time", alpha, ds["alpha"].attrs)
    assert classify_response(ds).regime == "failed"


def test_too_short_runs():
    # 10 samples: nothing to classify
    assert classify_response(_lco(t_end=0.02)).regime == "too short"
    # a transient cut longer than the run
    result = classify_response(_lco(t_end=5.0), AnalysisSettings(transient=10.0))
    assert result.regime == "too short" and "transient" in result.reason
    # an oscillation with only 3 cycles: too few section crossings for period-1 (needs 8)
    result = classify_response(_lco(t_end=1.5))
    assert result.regime == "too short" and "crossings" in result.reason


def test_missing_variable_raises():
    ds = _lco().drop_vars("h_dot")
    with pytest.raises(ValueError, match="h_dot"):
        classify_response(ds)


def test_settings_are_validated_with_the_name_and_range():
    with pytest.raises(ValueError, match=r"'recurrence_rel_tol': 0.0 is out of range; valid: \(0, 0.5\]"):
        AnalysisSettings(recurrence_rel_tol=0.0)
    with pytest.raises(ValueError, match=r"'k_max': 0 is out of range; valid: an integer in \[1, 1024\]"):
        AnalysisSettings(k_max=0)
    with pytest.raises(ValueError, match="section_direction"):
        AnalysisSettings(section_direction=2)
    with pytest.raises(ValueError, match="unknown analysis setting 'kmax'"):
        AnalysisSettings.from_overrides(["kmax=3"])
    assert AnalysisSettings.from_overrides(["section_state=x,y", "k_max=8"]).section_state == ("x", "y")


# ----------------------------------------------------------------- how long a verdict held

def _modulated(amplitudes, cycles_after, mean=0.05):
    """Pitch a(t) cos(W t) whose maxima follow ``amplitudes`` cycle by cycle, then stay at the
    last one for ``cycles_after`` cycles. a(t) is piecewise linear with knots at the minima
    (t = (n + 1/2)/F), so it is smooth at the maxima, where the section (alpha_dot = 0
    downwards) is taken."""
    values = np.concatenate([amplitudes, np.full(cycles_after, amplitudes[-1])])
    knots = (np.arange(values.size) - 0.5) / F
    t = np.arange(0.0, (values.size - 1) / F, 2e-3)
    a = np.interp(t, knots, values)
    slope = np.interp(t, knots[:-1] + 0.5 / F, np.diff(values) * F)  # a'(t), constant between knots
    alpha = mean + a * np.cos(W * t)
    alpha_dot = slope * np.cos(W * t) - a * W * np.sin(W * t)
    return _run(alpha, alpha_dot, t)


def _logistic(n, x=0.3):
    out = np.empty(n)
    for i in range(n):
        x = 4.0 * x * (1.0 - x)
        out[i] = x
    return out


def test_aperiodic_then_periodic_says_until_when():
    """400 cycles whose maxima follow the logistic map at r = 4 (chaotic), then a constant
    amplitude: period-1 from cycle ~400 on, and the verdict says the motion was aperiodic
    until then (within two cycles: where the recurrence test takes the first settled point)."""
    result = classify_response(_modulated(0.01 + 0.01 * _logistic(400), cycles_after=120))
    assert result.regime == "period-1"
    assert result.left_aperiodic and result.transient_K > 0.5
    assert abs(result.aperiodic_until - 400 / F) <= 2 / F
    assert result.verdict.startswith("aperiodic until ") and result.verdict.endswith("then period-1")
    # the numbers of the period-1 verdict come from after the escape
    assert float(result.settled_section["time"].values[0]) >= result.aperiodic_until


def test_regular_approach_is_not_an_aperiodic_transient():
    """A slow monotone approach (amplitude 0.02 + 0.01 exp(-n/150)) settles after more than
    zero_one_min_points crossings; the 0-1 test reads it regular, so no aperiodic phase."""
    n = np.arange(500)
    result = classify_response(_modulated(0.02 + 0.01 * np.exp(-n / 150.0), cycles_after=100))
    assert result.regime == "period-1"
    assert math.isnan(result.aperiodic_until) and result.transient_K < 0.5
    assert result.verdict == "period-1"


def test_aperiodic_through_the_end():
    result = classify_response(_modulated(0.01 + 0.01 * _logistic(600), cycles_after=2))
    assert result.regime == "aperiodic"
    assert result.aperiodic_until == pytest.approx(float(result.section["time"].values[-1]))
    assert result.verdict.startswith("aperiodic through the end")


def test_chaos_kind_names_the_three_kinds():
    """R7 and the figures' words for a summary row (analysis.paper.reproduction.chaos_kind)."""
    import xarray as xr

    from analysis.paper.reproduction import chaos_kind

    def row(regime, until):
        return xr.Dataset({"regime": ((), regime), "aperiodic_until": ((), until)})

    assert chaos_kind(row("aperiodic", 150.0)).startswith("chaotic attractor") and "150 s" in chaos_kind(
        row("aperiodic", 150.0))
    assert chaos_kind(row("period-1", 65.2)) == "transient chaos (aperiodic until 65.2 s, then period-1)"
    assert chaos_kind(row("period-1", math.nan)) == "regular (period-1)"
    assert chaos_kind(xr.Dataset({"regime": ((), "aperiodic")})) == ""  # a summary older than the verdict
