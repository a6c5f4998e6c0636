"""A run's growth rate (analysis.response.damping.growth_rate, the summary's growth_* and
oscillation_* variables) and the flutter onset from the rates' trend over U (flutter_onset)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from analysis.response.damping import SpeedEstimate, flutter_onset, growth_rate, growth_window
from analysis.response.summary import run_summary
from analysis.settings import AnalysisSettings

F = 2.15  # Hz
DT = 1e-3  # s


def _run(alpha, t, status="ok", U=20.0):
    """A run dataset as the solver writes it, for a pitch history (plunge follows pitch)."""
    alpha_dot = np.gradient(alpha, t) if np.ptp(alpha) > 0 else np.zeros(t.size)
    variables = {"alpha": alpha, "alpha_dot": alpha_dot, "h": -0.1 * alpha, "h_dot": -0.1 * alpha_dot}
    units = {"alpha": "rad", "alpha_dot": "rad s-1", "h": "m", "h_dot": "m s-1"}
    ds = xr.Dataset({k: ("time", v, {"units": units[k]}) for k, v in variables.items()},
                    coords={"time": ("time", t, {"units": "s"}), "U": U, "gust_amplitude": 0.0, "k_alpha2": 500.0})
    ds.attrs["status"] = status
    return ds


def _decay(rate, t, mean=0.05, amplitude=0.01):
    return mean + amplitude * np.exp(rate * t) * np.cos(2 * math.pi * F * t)


def test_growth_rate_is_fitted_on_the_final_fixed_point_window():
    t = np.arange(0, 20, DT)
    # a fast transient in the first half, the slow mode alone in the final 20 %
    alpha = _decay(-0.2, t) + 0.02 * np.exp(-3.0 * t) * np.cos(2 * math.pi * 3.1 * t)
    ds = _run(alpha, t)
    window = growth_window(ds)
    assert float(window["time"][0]) == pytest.approx(16.0, abs=DT)
    fit = growth_rate(ds)
    assert fit.measured, fit.note
    assert fit.rate == pytest.approx(-0.2, rel=1e-6) and fit.frequency == pytest.approx(F, rel=1e-6)
    settings = AnalysisSettings().replace(transient=10.0, fixed_point_window=0.5)
    assert float(growth_window(ds, settings)["time"][0]) == pytest.approx(15.0, abs=DT)


def test_the_summary_records_the_rates_with_units():
    t = np.arange(0, 20, DT)
    summary = run_summary(_run(_decay(-0.1, t), t))
    assert float(summary["growth_rate"]) == pytest.approx(-0.1, rel=1e-6)
    assert float(summary["oscillation_rate"]) == pytest.approx(-0.1, rel=1e-6)
    assert float(summary["growth_frequency"]) == pytest.approx(F, rel=1e-6)
    assert 0 < float(summary["growth_rate_standard_error"]) < 1e-6
    assert str(summary["growth_rate_note"].values) == ""
    assert summary["growth_rate"].attrs["units"] == "s-1"
    assert summary["growth_frequency"].attrs["units"] == "Hz"
    assert "fixed_point_window" in summary["growth_rate"].attrs["long_name"]


def test_the_summary_says_why_a_rate_is_not_measured():
    t = np.arange(0, 20, DT)
    flat = run_summary(_run(np.full(t.size, 0.05), t))
    assert math.isnan(float(flat["growth_rate"])) and math.isnan(float(flat["oscillation_rate"]))
    assert "flat signal" in str(flat["growth_rate_note"].values)
    failed = run_summary(_run(_decay(-0.1, t), t, status="failed: corrector did not converge at t=3 s"))
    assert "run status" in str(failed["growth_rate_note"].values)
    # a real mode slower than the oscillation: the growth rate is the real one, the
    # oscillation rate the oscillatory one
    both = _decay(-0.3, t, amplitude=0.01) + 0.002 * np.exp(-0.05 * t)
    summary = run_summary(_run(both, t))
    assert float(summary["growth_frequency"]) == 0.0
    assert float(summary["growth_rate"]) == pytest.approx(-0.05, rel=1e-6)
    assert float(summary["oscillation_rate"]) == pytest.approx(-0.3, rel=1e-6)


# ---------------------------------------------------------------- the flutter onset
def _summary(U, rate, error=1e-6, frequency=F, branch=None):
    U = np.asarray(U, dtype=float)
    rate = np.asarray(rate, dtype=float)
    data = {"oscillation_rate": ("U", rate), "oscillation_rate_standard_error": ("U", np.full(U.size, error)),
            "oscillation_frequency": ("U", np.broadcast_to(np.asarray(frequency, dtype=float), U.shape).copy())}
    ds = xr.Dataset(data, coords={"U": U})
    if branch is not None:
        ds = ds.expand_dims(branch=[branch])
    return ds


def test_a_linear_trend_crossing_zero_between_runs_is_interpolated():
    U = np.array([20.0, 20.5, 21.0, 21.5])
    summary = _summary(U, 0.6 * (U - 20.9))  # decaying below 20.9 m/s, growing above
    onset = flutter_onset(summary, degree=1)
    assert isinstance(onset, SpeedEstimate) and onset.found
    assert onset.value == pytest.approx(20.9, abs=1e-9)
    assert onset.low <= 20.9 <= onset.high and onset.n_points == 4
    assert "interpolated" in onset.method and "straight line" in onset.method


def test_a_curved_trend_is_extrapolated_from_the_least_damped_runs():
    """Below the crossing only (flight-flutter testing): the rates of the UVLM wing's
    upper branch curve upwards; the parabola through 4 runs finds the zero exactly."""
    U = np.array([19.0, 20.0, 20.3, 20.5, 20.7])
    rate = 0.66 * (U - 20.896) + 0.2 * (U - 20.896) ** 2
    onset = flutter_onset(_summary(U, rate))
    assert onset.value == pytest.approx(20.896, abs=1e-9)
    assert onset.n_points == 4 and "parabola" in onset.method and "extrapolated" in onset.method
    line = flutter_onset(_summary(U, rate), degree=1)  # the straight line misses by its curvature
    assert 20.896 < line.value < 21.1 and line.low < 20.896 < line.high


def test_neutral_and_real_modes_and_the_other_branch_are_left_out():
    U = np.array([20.0, 20.5, 21.0, 21.5, 22.0])
    rate = np.array([-0.5, -0.25, 1e-7, 2e-7, 0.3])  # 21 and 21.5 m/s: a limit cycle's neutral mode
    frequency = np.array([F, F, F, F, 0.0])  # 22 m/s: a real mode
    upper = _summary(U, rate, frequency=frequency, branch=1.0)
    lower = _summary(U, -np.ones(U.size), branch=-1.0)
    onset = flutter_onset(xr.concat([upper, lower], dim="branch"), branch=1.0)
    assert onset.n_points == 2 and onset.value == pytest.approx(21.0, abs=1e-9)


@pytest.mark.parametrize("case, message", [
    ("missing", "lacks"),
    ("one run", "need at least 2"),
    ("growing only", "do not change sign"),
    ("falling", "no zero where it grows"),
    ("degree", "degree must be"),
    ("branch", "branch"),
])
def test_not_measured_says_why(case, message):
    U = np.array([20.0, 20.5, 21.0])
    summary, kwargs = _summary(U, [-0.5, -0.3, -0.1]), {}
    if case == "missing":
        summary = summary.drop_vars("oscillation_rate")
    elif case == "one run":
        summary = _summary(U, [-0.5, 1e-9, 1e-9])
    elif case == "growing only":
        summary = _summary(U, [0.1, 0.2, 0.3])
    elif case == "falling":
        summary = _summary(U, [-0.1, -0.3, -0.5])
    elif case == "degree":
        kwargs = {"degree": 3}
    elif case == "branch":
        summary, kwargs = summary.expand_dims(branch=[1.0]), {"branch": -1.0}
    onset = flutter_onset(summary, **kwargs)
    assert not onset.found and onset.method.startswith("not measured") and message in onset.method, onset.method
    assert onset.n_points == 0 and math.isnan(onset.low) and math.isnan(onset.high)
