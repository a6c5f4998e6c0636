"""Power spectra, dominant frequency with sub-bin interpolation, harmonic and subharmonic levels.

Method:

- the mean is removed and a periodic Hann window applied;
- periodic responses: one periodogram over a whole number of orbit periods (the window
  then holds every line on a bin: no scalloping, no leakage between lines);
- aperiodic responses: Welch averaging of Hann segments with 50 % overlap;
- the dominant line is located between bins by the exact Hann two-bin ratio formula
  (Grandke 1983): with ``r = |X(k+1)|/|X(k)|`` the offset is ``d = (2r - 1)/(r + 1)``,
  and the amplitude is corrected by the Hann response ``W(d) = sinc(d)/(1 - d^2)``;
- levels of harmonics ``n f0`` and subharmonics ``f0/2``, ``f0/4`` are amplitude ratios
  in dB relative to the fundamental, ``20 log10(A / A0)``;
- the frequency resolution must satisfy ``df <= f0 / 40`` (a record, or Welch segment,
  of 40 fundamental cycles); :class:`SpectralLines` says when a run is too short.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy.signal import get_window, welch

__all__ = ["power_spectrum", "SpectralLines", "spectral_lines", "hann_amplitude_response"]


def hann_amplitude_response(offset: np.ndarray | float) -> np.ndarray | float:
    """Normalised amplitude response of the Hann window at ``offset`` bins from a line: sinc(d)/(1-d^2)."""
    d = np.asarray(offset, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        response = np.where(np.abs(np.abs(d) - 1.0) < 1e-12, 0.5, np.sinc(d) / (1.0 - d * d))
    return np.abs(response) if response.ndim else float(abs(response))


def power_spectrum(
    time: np.ndarray,
    values: np.ndarray,
    *,
    method: str = "periodogram",
    period: float | None = None,
    segment_length: float | None = None,
    units: str = "1",
    long_name: str = "signal",
) -> xr.Dataset:
    """One-sided power spectral density of a uniformly sampled signal, Hann window, mean removed.

    Parameters
    ----------
    time
        Sample times (s), uniform spacing.
    values
        The signal (``units``).
    method
        "periodogram" (one window over the record) or "welch" (averaged Hann segments,
        50 % overlap).
    period
        For a periodic response: the orbit period (s). The periodogram then uses the last
        whole number of periods of the record, so every harmonic of ``1/period`` lies on
        a bin. Ignored by Welch.
    segment_length
        Welch segment length (s, rounded up to whole samples); default the whole record.
    units, long_name
        Of the signal, for the attributes.

    Returns
    -------
    xarray.Dataset
        ``power_spectral_density`` (units^2/Hz) over ``frequency`` (Hz); attributes
        ``method``, ``window``, ``frequency_resolution`` (Hz), ``enbw`` (equivalent noise
        bandwidth, Hz), ``record_length`` (s, of the part used), ``n_segments``.
    """
    t = np.asarray(time, dtype=np.float64)
    x = np.asarray(values, dtype=np.float64)
    if t.ndim != 1 or x.shape != t.shape:
        raise ValueError(f"time and values must be 1-D of equal length, got {t.shape} and {x.shape}")
    if t.size < 16:
        raise ValueError(f"need at least 16 samples for a spectrum, got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise ValueError("time and values must be finite")
    steps = np.diff(t)
    dt = float(steps.mean())
    if not (dt > 0 and np.allclose(steps, dt, rtol=1e-6, atol=0)):
        raise ValueError("time must be uniformly sampled and increasing")
    fs = 1.0 / dt
    if method not in ("periodogram", "welch"):
        raise ValueError(f"method must be 'periodogram' or 'welch', got {method!r}")

    if method == "periodogram":
        n = t.size
        periods_used = math.nan
        if period is not None:
            if not (math.isfinite(period) and period > 0):
                raise ValueError(f"period must be > 0 s, got {period!r}")
            whole = math.floor(n * dt / period + 1e-9)
            if whole >= 1:
                n = min(int(round(whole * period / dt)), t.size)
                periods_used = float(whole)
        segment = x[-n:] - x[-n:].mean()
        window = get_window("hann", n, fftbins=True)
        spectrum = np.fft.rfft(window * segment)
        psd = 2.0 * np.abs(spectrum) ** 2 / (fs * np.sum(window**2))
        psd[0] /= 2.0
        if n % 2 == 0:
            psd[-1] /= 2.0
        frequency = np.fft.rfftfreq(n, dt)
        n_segments = 1
        extra = {"periods_in_window": periods_used}
    else:
        nperseg = t.size if segment_length is None else int(math.ceil(segment_length / dt - 1e-9))
        if nperseg < 16 or nperseg > t.size:
            raise ValueError(
                f"segment_length must give 16..{t.size} samples (record {t.size * dt:g} s), got {segment_length!r}")
        n = t.size
        window = get_window("hann", nperseg, fftbins=True)
        frequency, psd = welch(x, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                               detrend="constant", scaling="density")
        n_segments = 1 + (t.size - nperseg) // (nperseg - nperseg // 2)
        extra = {}
    n_window = window.size
    enbw = fs * np.sum(window**2) / np.sum(window) ** 2
    return xr.Dataset(
        {"power_spectral_density": ("frequency", psd,
                                    {"units": f"({units})2 Hz-1" if units != "1" else "Hz-1",
                                     "long_name": f"power spectral density of {long_name}"})},
        coords={"frequency": ("frequency", frequency, {"units": "Hz", "long_name": "frequency"})},
        attrs={"method": method, "window": "hann (periodic), mean removed",
               "frequency_resolution": fs / n_window, "enbw": enbw, "record_length": n * dt,
               "segment_length": n_window * dt, "n_segments": int(n_segments), "signal_units": units, **extra},
    )


@dataclass(frozen=True)
class SpectralLines:
    """Lines of a spectrum.

    ``dominant_frequency`` (Hz) and ``dominant_amplitude`` (signal units, sinusoid
    amplitude) of the largest line; ``frequency_resolution`` (Hz); ``resolved`` is False
    when ``df > f0 / resolution_cycles`` and ``message`` then says how long a record is
    needed. ``levels`` maps "2f", "3f", "f/2", "f/4" (as requested) to the line's
    amplitude relative to the fundamental in dB; ``frequencies`` to where it was found (Hz).
    """

    dominant_frequency: float
    dominant_amplitude: float
    frequency_resolution: float
    resolved: bool
    message: str
    levels: dict[str, float] = field(default_factory=dict)
    frequencies: dict[str, float] = field(default_factory=dict)


def _line(psd: np.ndarray, k: int, enbw: float) -> tuple[float, float]:
    """(bin offset, amplitude) of a line peaking at bin ``k``, Hann two-bin interpolation."""
    centre = math.sqrt(psd[k])
    if centre == 0:
        return 0.0, 0.0
    left = math.sqrt(psd[k - 1]) if k >= 1 else 0.0
    right = math.sqrt(psd[k + 1]) if k + 1 < psd.size else 0.0
    ratio = max(left, right) / centre
    offset = (2.0 * ratio - 1.0) / (ratio + 1.0)
    offset = min(max(offset, 0.0), 0.5)  # the peak bin is the nearer one by construction
    if left > right:
        offset = -offset
    amplitude = math.sqrt(2.0 * enbw * psd[k]) / hann_amplitude_response(offset)
    return offset, amplitude


def spectral_lines(
    spectrum: xr.Dataset,
    *,
    fundamental: float | None = None,
    harmonics: tuple[int, ...] = (2, 3),
    subharmonics: tuple[int, ...] = (2, 4),
    resolution_cycles: float = 40.0,
) -> SpectralLines:
    """Dominant line and the levels of its harmonics and subharmonics (dB re fundamental).

    ``spectrum`` comes from :func:`power_spectrum`. The fundamental is the largest line
    above the second bin (mean and drift leakage sit below), unless ``fundamental`` (Hz)
    is given. Each other line is the largest bin within one bin of its expected frequency,
    interpolated the same way; with no line there, its level is the leakage floor.
    """
    psd = np.asarray(spectrum["power_spectral_density"].values, dtype=np.float64)
    freq = np.asarray(spectrum["frequency"].values, dtype=np.float64)
    df = float(spectrum.attrs["frequency_resolution"])
    enbw = float(spectrum.attrs["enbw"])
    if psd.size < 4:
        raise ValueError("spectrum has fewer than 4 bins")

    def peak_near(f_expected: float) -> int:
        centre = f_expected / df
        lo = max(int(math.floor(centre)) - 1, 1)
        hi = min(int(math.ceil(centre)) + 1, psd.size - 1)
        return lo + int(np.argmax(psd[lo : hi + 1]))

    k0 = peak_near(fundamental) if fundamental is not None else 2 + int(np.argmax(psd[2:]))
    offset0, amplitude0 = _line(psd, k0, enbw)
    f0 = (k0 + offset0) * df
    levels: dict[str, float] = {}
    found: dict[str, float] = {}
    wanted = [(f"{n}f", n * f0) for n in harmonics] + [(f"f/{n}", f0 / n) for n in subharmonics]
    for label, f_expected in wanted:
        if f_expected >= freq[-1] or f_expected < 2 * df:
            levels[label], found[label] = math.nan, math.nan
            continue
        k = peak_near(f_expected)
        offset, amplitude = _line(psd, k, enbw)
        with np.errstate(divide="ignore"):
            levels[label] = float(20.0 * np.log10(amplitude / amplitude0)) if amplitude0 > 0 else math.nan
        found[label] = (k + offset) * df
    needed = f0 / resolution_cycles
    resolved = bool(df <= needed * (1 + 1e-9))
    if resolved:
        message = f"df = {df:.4g} Hz <= f0/{resolution_cycles:g} = {needed:.4g} Hz"
    else:
        span = "segment" if spectrum.attrs.get("method") == "welch" else "record"
        message = (f"run too short for the spectrum: the {span} of {spectrum.attrs['segment_length']:.4g} s gives "
                   f"df = {df:.4g} Hz > f0/{resolution_cycles:g} = {needed:.4g} Hz; "
                   f"need a {span} of at least {resolution_cycles / f0:.4g} s")
    return SpectralLines(f0, amplitude0, df, resolved, message, levels, found)
