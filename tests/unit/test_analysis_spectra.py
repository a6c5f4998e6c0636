"""Spectra: whole-period Hann periodogram, Welch, sub-bin lines, dB levels (analysis.response.spectra)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.models import synthetic_run
from analysis.response.response import analyse_run
from analysis.response.spectra import hann_amplitude_response, power_spectrum, spectral_lines

F0 = 2.2137  # Hz: near the paper's 2.2 Hz, deliberately not a round number of bins
W = 2 * np.pi * F0
# amplitudes (rad) of the fundamental, f/2, f/4, 2f, 3f -> levels re fundamental
LINES = {"f": 0.05, "f/2": 0.005, "f/4": 0.0015, "2f": 0.01, "3f": 0.004}
LEVELS = {k: 20 * math.log10(v / LINES["f"]) for k, v in LINES.items() if k != "f"}  # -20, -30.46, -13.98, -21.94 dB


def _period_four(t):
    phase = {"f": (1.0, 0.0), "f/2": (0.5, 0.7), "f/4": (0.25, 1.1), "2f": (2.0, 0.3), "3f": (3.0, 1.0)}
    alpha = 0.02 + sum(LINES[k] * np.cos(m * W * t + p) for k, (m, p) in phase.items())
    alpha_dot = sum(-LINES[k] * m * W * np.sin(m * W * t + p) for k, (m, p) in phase.items())
    return alpha, alpha_dot


def test_period_four_signal_lines_at_their_levels():
    # The whole pipeline: section -> period-4 -> periodogram over whole orbits -> lines.
    # The window holds 16 orbits (t_end 30 s), so every line sits on a bin and the
    # Hann window leaks nothing between lines 4+ bins apart: the levels are exact but
    # for the orbit period estimated from the crossings (error ~1e-12 s) and the window
    # edge rounded to a sample (<= dt/2 of a 29 s window: 2e-5 bin, < 1e-6 dB).
    t = np.arange(0.0, 30.0, 1e-3)
    alpha, alpha_dot = _period_four(t)
    ds = synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot)
    result = analyse_run(ds)
    assert result.classification.regime == "period-4"
    assert result.classification.period == pytest.approx(4 / F0, rel=1e-9)
    lines = result.spectral
    assert lines.resolved
    assert result.frequency == pytest.approx(F0, abs=1e-6)
    assert lines.dominant_amplitude == pytest.approx(LINES["f"], rel=1e-5)
    for label, level in LEVELS.items():
        assert lines.levels[label] == pytest.approx(level, abs=0.01), label
        ratio = {"f/2": 0.5, "f/4": 0.25, "2f": 2.0, "3f": 3.0}[label]
        assert lines.frequencies[label] == pytest.approx(ratio * F0, abs=1e-4)
    assert result.spectrum["power_spectral_density"].attrs["units"] == "(rad)2 Hz-1"
    assert result.spectrum["frequency"].attrs["units"] == "Hz"


def test_off_bin_lines_by_two_bin_interpolation():
    # An arbitrary 25.3 s record: the lines fall between bins. The Hann two-bin ratio
    # formula is exact for an isolated tone; neighbouring lines (>= 14 bins away here)
    # leak through sidelobes falling as 1/k^3, < 1e-4 of their amplitude: so frequencies
    # to 1e-3 bin and levels to 0.02 dB. A plain peak-bin reading would be off by up to
    # 1.4 dB (Hann scalloping) and half a bin.
    t = np.arange(0.0, 25.3, 1e-3)
    alpha, _ = _period_four(t)
    spectrum = power_spectrum(t, alpha)
    lines = spectral_lines(spectrum)
    df = spectrum.attrs["frequency_resolution"]
    assert lines.dominant_frequency == pytest.approx(F0, abs=1e-3 * df)
    assert lines.dominant_amplitude == pytest.approx(LINES["f"], rel=2e-3)
    for label, level in LEVELS.items():
        assert lines.levels[label] == pytest.approx(level, abs=0.02), label


def test_welch_averaging_and_its_resolution():
    # A tone in white noise: Welch with 41-cycle segments (18.5 s) resolves f0/40 and
    # finds the line; the average over ~2*120/18.5 - 1 ~ 12 segments keeps the noise low.
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 120.0, 4e-3)
    x = 0.05 * np.cos(W * t) + 0.01 * rng.standard_normal(t.size)
    spectrum = power_spectrum(t, x, method="welch", segment_length=41 / F0)
    assert spectrum.attrs["n_segments"] >= 10
    lines = spectral_lines(spectrum)
    assert lines.resolved
    assert lines.dominant_frequency == pytest.approx(F0, abs=0.1 * spectrum.attrs["frequency_resolution"])
    # noise: 0.01^2 * 2 / fs per Hz; the line's amplitude is recovered to a few percent
    assert lines.dominant_amplitude == pytest.approx(0.05, rel=0.05)


def test_too_short_record_is_flagged():
    t = np.arange(0.0, 10.0, 1e-3)
    alpha, _ = _period_four(t)
    lines = spectral_lines(power_spectrum(t, alpha))
    assert not lines.resolved
    assert "too short" in lines.message and f"{40 / F0:.4g} s" in lines.message


def test_hann_response_and_input_checks():
    assert hann_amplitude_response(0.0) == pytest.approx(1.0)
    assert hann_amplitude_response(0.5) == pytest.approx((2 / math.pi) / 0.75)  # -1.42 dB scalloping
    assert hann_amplitude_response(1.0) == pytest.approx(0.5)
    t = np.arange(0.0, 1.0, 0.01)
    with pytest.raises(ValueError, match="uniformly"):
        power_spectrum(np.r_[t, 2.0], np.zeros(t.size + 1))
    with pytest.raises(ValueError, match="method"):
        power_spectrum(t, np.zeros(t.size), method="fft")
    with pytest.raises(ValueError, match="finite"):
        power_spectrum(t, np.full(t.size, np.nan))
