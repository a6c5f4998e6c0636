"""One run -> its numbers: static response, branch sign, LCO peaks (analysis.response)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.models import synthetic_run
from analysis.response.response import analyse_run
from analysis.settings import AnalysisSettings

W = 2 * np.pi * 2.2


def _run(alpha, alpha_dot, t, **kwargs):
    return synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot, **kwargs)


@pytest.mark.parametrize("sign", [1, -1])
def test_static_branch(sign):
    # The paper's 22 m/s-like static deflection reached through a damped oscillation.
    t = np.arange(0.0, 40.0, 2e-3)
    decay = np.exp(-0.5 * t)
    alpha = sign * 0.057 * (1 - np.exp(-t)) + 0.01 * decay * np.cos(W * t)
    alpha_dot = sign * 0.057 * np.exp(-t) + 0.01 * decay * (-0.5 * np.cos(W * t) - W * np.sin(W * t))
    result = analyse_run(_run(alpha, alpha_dot, t))
    assert result.classification.regime == "fixed point"
    # after settling the state is within 1e-3 of its excursion from the final value
    assert result.mean_alpha == pytest.approx(sign * 0.057, abs=1e-4)
    assert result.mean_h == pytest.approx(-sign * 0.0057, abs=1e-5)
    assert result.branch_sign == sign
    assert result.amplitudes["alpha_max"] - result.amplitudes["alpha_min"] < 1e-4
    assert math.isnan(result.frequency) and result.spectral is None


def test_decay_to_zero_is_the_trivial_branch():
    t = np.arange(0.0, 30.0, 2e-3)
    decay = np.exp(-0.8 * t)
    alpha = 0.01 * decay * np.cos(W * t)
    alpha_dot = 0.01 * decay * (-0.8 * np.cos(W * t) - W * np.sin(W * t))
    result = analyse_run(_run(alpha, alpha_dot, t))
    assert result.classification.regime == "fixed point"
    assert result.branch_sign == 0
    assert abs(result.mean_alpha) < 1e-5


def test_lco_mean_over_whole_orbits_and_peaks():
    # A 2.2 Hz LCO with a 2nd harmonic about 0.05 rad; the record (17.3 s) is not a whole
    # number of periods. Averaging exactly between section crossings a whole number of
    # orbits apart (trapezoid, which is spectrally accurate over whole periods; end values
    # interpolated) measured 3e-12 rad off; a plain mean of the record is 3.6e-5 rad off.
    t = np.arange(0.0, 17.3, 1e-3)
    alpha = 0.05 + 0.02 * np.cos(W * t) + 0.005 * np.cos(2 * W * t + 0.5)
    alpha_dot = -0.02 * W * np.sin(W * t) - 0.01 * W * np.sin(2 * W * t + 0.5)
    result = analyse_run(_run(alpha, alpha_dot, t, U=24.0))
    assert result.classification.regime == "period-1"
    assert result.mean_alpha == pytest.approx(0.05, abs=1e-9)
    assert result.mean_h == pytest.approx(-0.005, abs=1e-10)
    assert result.branch_sign == 1
    dense = np.linspace(0.0, 1 / 2.2, 100001)
    exact = 0.05 + 0.02 * np.cos(W * dense) + 0.005 * np.cos(2 * W * dense + 0.5)
    assert result.amplitudes["alpha_max"] == pytest.approx(exact.max(), abs=1e-9)
    assert result.amplitudes["alpha_min"] == pytest.approx(exact.min(), abs=1e-9)
    assert result.amplitudes["h_max"] == pytest.approx(-0.1 * exact.min(), abs=1e-9)
    assert result.frequency == pytest.approx(2.2, abs=1e-6)
    assert result.spectral.levels["2f"] == pytest.approx(20 * math.log10(0.25), abs=0.01)
    # 17.3 s hold 38 cycles < 40: the spectrum says the run is too short for df <= f0/40
    assert not result.spectral.resolved


def test_failed_and_too_short_runs_have_no_numbers():
    t = np.arange(0.0, 20.0, 2e-3)
    alpha, alpha_dot = 0.05 + 0.02 * np.cos(W * t), -0.02 * W * np.sin(W * t)
    failed = analyse_run(_run(alpha, alpha_dot, t, status="failed: corrector diverged at t=3.2 s"))
    assert failed.classification.regime == "failed" and failed.status.startswith("failed")
    assert math.isnan(failed.mean_alpha) and math.isnan(failed.amplitudes["alpha_max"])
    short = analyse_run(_run(alpha, alpha_dot, t), AnalysisSettings(transient=19.0))
    assert short.classification.regime == "too short" and math.isnan(short.frequency)
    as_dict = failed.as_dict()
    assert as_dict["regime"] == "failed" and "corrector diverged" in as_dict["reason"]
