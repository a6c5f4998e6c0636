"""One run in, its numbers out: classification, static response, peaks, spectrum.

:func:`analyse_run` is what the summary applies to every run file. The pieces:

- :func:`analysis.response.classify.classify_response` - regime and settling;
- :func:`static_response` - mean alpha and h over the settled part (a whole number of
  orbits for periodic responses, so the mean carries no phase bias), with the branch sign;
- :func:`analysis.response.poincare.lco_amplitudes` - largest maximum and smallest minimum of alpha
  and h after settling (the paper's Fig. 8);
- :func:`response_spectrum` - the spectrum of alpha, by the method suited to the regime.

A run the solver stopped on its exponential approach to a fixed point (the classification's
settling criterion "exponential approach") takes its means and peaks from the predicted
limits it recorded, the values its full record would settle at.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..settings import AnalysisSettings
from .classify import APPROACH_CRITERION, Classification, approach_limits, classify_response
from .poincare import lco_amplitudes
from .runs import run_status
from .spectra import SpectralLines, power_spectrum, spectral_lines
from .transients import cut_transient

__all__ = ["RunAnalysis", "static_response", "response_spectrum", "analyse_run"]


@dataclass(frozen=True)
class RunAnalysis:
    """Numbers of one run. Angles in rad, plunge in m (positive down), frequency in Hz.

    ``branch_sign`` is the sign of ``mean_alpha`` (+1, -1, or 0 on the trivial branch,
    ``|mean_alpha|`` below the fixed-point tolerance of the record's largest pitch).
    Fields are NaN (sign 0) where the regime gives them no meaning (failed, too short,
    unsettled; the frequency of a fixed point).
    """

    classification: Classification
    status: str
    mean_alpha: float = math.nan
    mean_h: float = math.nan
    branch_sign: int = 0
    amplitudes: dict[str, float] = field(default_factory=dict)
    frequency: float = math.nan
    spectral: SpectralLines | None = None
    spectrum: xr.Dataset | None = field(default=None, repr=False)

    def as_dict(self) -> dict:
        """Plain-value summary (JSON-serialisable)."""
        out = {"status": self.status, **self.classification.as_dict(), "mean_alpha": self.mean_alpha,
               "mean_h": self.mean_h, "branch_sign": self.branch_sign, **self.amplitudes,
               "frequency": self.frequency}
        if self.spectral is not None:
            out["spectrum_resolved"] = self.spectral.resolved
            out["spectrum_message"] = self.spectral.message
            out.update({f"level_{k}": v for k, v in self.spectral.levels.items()})
        return out


def _averaging_window(record: xr.Dataset, classification: Classification) -> tuple[float, float] | None:
    """Time span (s) over which the settled response is averaged, or None."""
    settling = classification.settling
    if not settling.settled:
        return None
    end = float(record["time"].values[-1])
    if classification.period_number > 0 and classification.section is not None:
        times = classification.section["time"].values[settling.index:]
        k = classification.period_number
        orbits = (times.size - 1) // k
        if orbits >= 1:
            return float(times[0]), float(times[orbits * k])
    if classification.period_number < 0 and classification.section is not None:
        times = classification.section["time"].values[settling.index:]
        return float(times[0]), float(times[-1])
    return settling.time, end


def static_response(
    record: xr.Dataset, t_start: float, t_end: float, *, zero_tol: float
) -> tuple[float, float, int]:
    """Mean pitch (rad) and plunge (m) over ``[t_start, t_end]`` (s), and the branch sign.

    Means are trapezoidal time averages over exactly that span (end values interpolated
    between samples). ``branch_sign`` is the sign of the mean pitch,
    0 when ``|mean alpha| <= zero_tol`` (rad).
    """
    time = np.asarray(record["time"].values, dtype=np.float64)
    if not (time[0] <= t_start < t_end <= time[-1]):
        raise ValueError(f"averaging window [{t_start}, {t_end}] s must lie inside the record "
                         f"[{time[0]}, {time[-1]}] s")
    inside = (time > t_start) & (time < t_end)
    # The window ends exactly at t_start and t_end (section crossings, between samples):
    # end values by linear interpolation, whose error enters only over a fraction of a step.
    t = np.concatenate([[t_start], time[inside], [t_end]])
    means = []
    for name in ("alpha", "h"):
        values = np.asarray(record[name].values, dtype=np.float64)
        x = np.concatenate([np.interp([t_start], time, values), values[inside], np.interp([t_end], time, values)])
        means.append(float(np.trapezoid(x, t) / (t_end - t_start)))
    mean_alpha, mean_h = means
    sign = 0 if abs(mean_alpha) <= zero_tol else int(np.sign(mean_alpha))
    return mean_alpha, mean_h, sign


def response_spectrum(
    record: xr.Dataset, classification: Classification, settings: AnalysisSettings
) -> tuple[xr.Dataset, SpectralLines] | None:
    """Spectrum of ``settings.spectrum_variable`` over the settled record, and its lines.

    Periodic: one Hann periodogram over the largest whole number of orbit periods.
    Aperiodic or period>=k: Welch with segments of 1.02 ``resolution_cycles`` cycles of
    the mean crossing frequency, if at least two such segments fit (else one periodogram over
    the record, flagged as too short when it does not resolve ``f0/40``).
    None for fixed points, unsettled, failed or too short runs.
    """
    settling = classification.settling
    if classification.period_number == 0 or not settling.settled or classification.section is None:
        return None
    name = settings.spectrum_variable
    settled = record.sel(time=record["time"] >= settling.time)
    if settled.sizes["time"] < 16:
        return None
    time = settled["time"].values
    values = settled[name].values
    units = str(record[name].attrs.get("units", "1"))
    long_name = str(record[name].attrs.get("long_name", name))
    if classification.period_number > 0:
        spectrum = power_spectrum(time, values, period=classification.period, units=units, long_name=long_name)
    else:
        crossings = classification.section["time"].values[settling.index:]
        crossing_frequency = 1.0 / float(np.mean(np.diff(crossings)))
        # 2 % longer than the bare requirement, since f0 may differ from the crossing rate
        segment = 1.02 * settings.resolution_cycles / crossing_frequency
        record_length = float(time[-1] - time[0])
        if record_length >= 1.5 * segment:  # at least two half-overlapping segments
            spectrum = power_spectrum(time, values, method="welch", segment_length=segment,
                                      units=units, long_name=long_name)
        else:
            spectrum = power_spectrum(time, values, units=units, long_name=long_name)
    return spectrum, spectral_lines(spectrum, resolution_cycles=settings.resolution_cycles)


def _approach_analysis(ds: xr.Dataset, classification: Classification, status: str,
                       s: AnalysisSettings) -> RunAnalysis:
    """The numbers of a run read through its recorded exponential approach: the fixed point
    at the predicted limits, which are its means and its peaks (NaN for a variable without
    a recorded limit); the branch sign from the limit of alpha, with the usual zero
    tolerance (``fixed_point_rel_tol`` of the record's largest pitch)."""
    record = cut_transient(ds, s.transient)
    zero_tol = s.fixed_point_rel_tol * float(np.max(np.abs(record["alpha"].values)))

    def limit(name: str) -> float:
        known = approach_limits(ds, (name,))
        return known[name] if known else math.nan

    mean_alpha, mean_h = limit("alpha"), limit("h")
    sign = 0 if not abs(mean_alpha) > zero_tol else int(np.sign(mean_alpha))
    amplitudes = {f"{name}_{e}": limit(name) for name in s.amplitude_variables for e in ("max", "min")}
    return RunAnalysis(classification, status, mean_alpha, mean_h, sign, amplitudes)


def analyse_run(ds: xr.Dataset, settings: AnalysisSettings | None = None) -> RunAnalysis:
    """Classify a run and measure its static response, peaks and dominant frequency.

    ``ds`` is a run dataset (``time`` in s, ``alpha`` rad, ``h`` m, ...). Returns a
    :class:`RunAnalysis`; a failed, too short or unsettled run gives a result that says
    so with NaN numbers. Malformed input (missing variables, NaN in an ok run) raises
    ``ValueError``.
    """
    s = settings if settings is not None else AnalysisSettings()
    for name in ("alpha", "h") + tuple(s.amplitude_variables) + (s.spectrum_variable,):
        if name not in ds:
            raise ValueError(f"dataset lacks variable {name!r}; it has {sorted(ds.data_vars)}")
    classification = classify_response(ds, s)
    status = run_status(ds)
    if classification.settling.criterion == APPROACH_CRITERION:
        return _approach_analysis(ds, classification, status, s)
    window = None
    if classification.regime not in ("failed", "too short", "unsettled"):
        window = _averaging_window(cut_transient(ds, s.transient), classification)
    if window is None:
        nan_amplitudes = {f"{v}_{e}": math.nan for v in s.amplitude_variables for e in ("max", "min")}
        return RunAnalysis(classification, status, amplitudes=nan_amplitudes)
    record = cut_transient(ds, s.transient)
    zero_tol = s.fixed_point_rel_tol * float(np.max(np.abs(record["alpha"].values)))
    mean_alpha, mean_h, sign = static_response(record, window[0], window[1], zero_tol=zero_tol)
    if classification.period_number == 0:
        settled = record.sel(time=record["time"] >= classification.settling.time)
        amplitudes = {}
        for name in s.amplitude_variables:
            amplitudes[f"{name}_max"] = float(settled[name].max())
            amplitudes[f"{name}_min"] = float(settled[name].min())
        return RunAnalysis(classification, status, mean_alpha, mean_h, sign, amplitudes)
    amplitudes = lco_amplitudes(record, s.amplitude_variables, t_start=classification.settling.time)
    spectral = response_spectrum(record, classification, s)
    if spectral is None:
        return RunAnalysis(classification, status, mean_alpha, mean_h, sign, amplitudes)
    spectrum, lines = spectral
    return RunAnalysis(classification, status, mean_alpha, mean_h, sign, amplitudes,
                       lines.dominant_frequency, lines, spectrum)
