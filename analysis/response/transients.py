"""Transients: a configurable cut, and automatic detection of where the response has settled.

Two questions are kept apart:

- :func:`cut_transient` drops a fixed, user-chosen time from the start of a run
  (:attr:`analysis.settings.AnalysisSettings.transient`, s).
- The settling detectors decide, inside what is left, from where on the response no
  longer drifts, and say which criterion decided:

  * :func:`fixed_point_settling` - the state stays in a band around its final value
    (static equilibria);
  * Poincare recurrence (:func:`analysis.response.classify.find_period`) - successive section points
    repeat to a tolerance (periodic responses);
  * :func:`running_mean_settling` - the running mean of the section points stops
    drifting (aperiodic responses).

  The result is reported as a :class:`Settling` with the classification.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
import xarray as xr

__all__ = ["Settling", "cut_transient", "fixed_point_settling", "running_mean_settling", "NOT_SETTLED"]


@dataclass(frozen=True)
class Settling:
    """Where a response is judged settled.

    ``time`` (s) is the first settled instant, ``index`` the first settled sample (fixed
    point) or section point (oscillations); ``criterion`` names the test that decided
    ("fixed-point band", "Poincare recurrence", "running mean", or "none").
    """

    settled: bool
    time: float
    index: int
    criterion: str
    detail: str = ""


NOT_SETTLED = Settling(False, math.nan, -1, "none")

# A fixed point's residual motion must shrink across the final window: its late half may
# keep at most this fraction of the early half's peak-to-peak range. Passing the band test
# needs ~7 e-foldings over the record, so a genuine decay shrinks by far more (e^-0.7 over
# half of a 20 % window) while a limit cycle keeps a ratio of 1.
_DECAY_RATIO = 0.95



def cut_transient(ds: xr.Dataset, transient: float) -> xr.Dataset:
    """The run without its first ``transient`` seconds (``time >= time[0] + transient``).

    ``transient`` >= 0 (s). The result may be empty when the cut exceeds the run; callers
    report that as "too short".
    """
    if not (isinstance(transient, (int, float)) and math.isfinite(transient) and transient >= 0):
        raise ValueError(f"transient must be a finite number of seconds >= 0, got {transient!r}")
    if ds.sizes.get("time", 0) == 0:
        return ds
    time = np.asarray(ds["time"].values, dtype=np.float64)
    return ds.isel(time=np.nonzero(time >= time[0] + transient)[0])


def fixed_point_settling(
    time: np.ndarray, series: Mapping[str, np.ndarray], *, rel_tol: float, window: float, floor: float = 1e-6
) -> Settling:
    """Settled at a fixed point when every series stays in a band about its final value.

    For each series ``x`` the band half-width is ``rel_tol`` times its largest excursion
    from the final value, ``max |x - x[-1]|``, over the whole record (units of ``x``).
    The response is a fixed point if, over the final ``window`` fraction of the record,
    every series stays inside its band and its residual motion is dying out (the late half
    of the window moves less than 0.95 of the early half), so a small limit cycle after a
    large transient is not taken for a fixed point; motion below ``floor`` times the
    excursion counts as numerical noise, decaying or not. It has
    settled from the first sample after the last excursion outside any band. A constant
    series is inside its band trivially.
    """
    t = np.asarray(time, dtype=np.float64)
    if t.size < 2:
        return Settling(False, math.nan, -1, "none", "fewer than 2 samples")
    t_window = t[-1] - window * (t[-1] - t[0])
    in_window = t >= t_window
    last_outside = -1
    for name, values in series.items():
        x = np.asarray(values, dtype=np.float64)
        deviation = np.abs(x - x[-1])
        band = rel_tol * deviation.max()
        outside = deviation > band
        if outside[in_window].any():
            return Settling(False, math.nan, -1, "none", f"{name} still moves in the final window")
        # Inside the band, yet a fixed point only if the motion is dying out: a small limit
        # cycle after a large transient keeps its amplitude across the window.
        window_values = x[in_window]
        half = window_values.size // 2
        early, late = np.ptp(window_values[:half]), np.ptp(window_values[half:])
        if half >= 2 and late > max(_DECAY_RATIO * early, floor * deviation.max()):
            return Settling(False, math.nan, -1, "none",
                            f"{name} keeps a small oscillation in the final window (not decaying)")
        if outside.any():
            last_outside = max(last_outside, int(np.nonzero(outside)[0][-1]))
    first = last_outside + 1
    return Settling(True, float(t[first]), first, "fixed-point band",
                    f"all of {sorted(series)} within {rel_tol:g} of their excursion from the final value")


def running_mean_settling(
    points: np.ndarray, tol: np.ndarray, *, n_windows: int, z: float, min_window: int = 4
) -> Settling:
    """Settled where the windowed means of the section points stop drifting.

    ``points`` (n, m) are section points (units per column), ``tol`` (m,) the recurrence
    tolerance of each column. The points are split into ``n_windows`` consecutive windows
    (fewer if a window would hold fewer than ``min_window`` points). The response is
    settled from the first window ``b`` such that every window from ``b`` on has a mean
    within ``z`` standard errors (combined with the last window's) plus ``tol`` of the
    last window's mean; at least three windows must agree. ``time`` is NaN in the
    result (the caller maps ``index`` to a crossing time).
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    n = p.shape[0]
    count = min(int(n_windows), n // min_window)
    if count < 3:
        return Settling(False, math.nan, -1, "none", f"{n} section points are too few for the running-mean test")
    windows = np.array_split(np.arange(n), count)
    means = np.array([p[w].mean(axis=0) for w in windows])
    errors = np.array([p[w].std(axis=0, ddof=1) / math.sqrt(w.size) for w in windows])
    allowed = z * np.sqrt(errors**2 + errors[-1] ** 2) + np.asarray(tol, dtype=np.float64)
    agree = np.all(np.abs(means - means[-1]) <= allowed, axis=1)
    disagree = np.nonzero(~agree)[0]
    first = int(disagree[-1]) + 1 if disagree.size else 0
    if count - first < 3:
        return Settling(False, math.nan, -1, "none",
                        f"running mean of the section points still drifts (only {count - first} of {count} windows agree)")
    return Settling(True, math.nan, int(windows[first][0]), "running mean",
                    f"means of {count - first} of {count} windows agree within {z:g} standard errors")
