"""Damping: the growth/decay rate of a run, and the flutter onset from its trend over U.

- :func:`growth_rate` fits the slowest modes of one run (:func:`solver.damping.fit_modes`,
  the project's one implementation, shared with the solver's early stop) on the
  **post-transient record's fixed-point window**: the record after the transient cut
  (:func:`analysis.response.transients.cut_transient`, ``settings.transient``), its final
  ``settings.fixed_point_window`` fraction (20 %), the window whose motion the
  fixed-point test of :func:`analysis.response.transients.fixed_point_settling` judges.
  The state variables of the section (``settings.section_state``: alpha, h, h_dot) are
  fitted together, with shared modes. A late window keeps the large-amplitude start (the
  impulsive start, the nonlinear approach to the static branch) out of a fit whose model
  is linear; the runs are precise enough (1e-9 in the state) for a 4-s window of a 20-s
  run to give a rate to better than 1e-4 1/s.
- :func:`flutter_onset` reads one branch of a bifurcation summary (dims ``U``, ``branch``,
  with the ``growth_*`` variables of :func:`analysis.response.summary.run_summary`) and
  returns the speed where the flutter mode's rate crosses zero, as flight-flutter testing
  extrapolates the measured damping to zero: a straight line through the measured rates
  of the oscillatory mode against U, nearest the crossing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.stats import t as student_t

from solver.damping import ModeFit, fit_modes

from ..settings import AnalysisSettings
from .runs import check_run
from .transients import cut_transient

__all__ = ["SpeedEstimate", "growth_rate", "growth_window", "oscillatory_mode", "flutter_onset"]


def growth_window(ds: xr.Dataset, settings: AnalysisSettings | None = None) -> xr.Dataset:
    """The part of a run the growth rate is fitted on (module docstring): the final
    ``fixed_point_window`` fraction of the record after the transient cut."""
    s = settings if settings is not None else AnalysisSettings()
    record = cut_transient(ds, s.transient)
    if record.sizes.get("time", 0) == 0:
        return record
    time = np.asarray(record["time"].values, dtype=np.float64)
    start = time[-1] - s.fixed_point_window * (time[-1] - time[0])
    return record.isel(time=np.nonzero(time >= start)[0])


def growth_rate(ds: xr.Dataset, settings: AnalysisSettings | None = None) -> ModeFit:
    """The slowest modes of a run over :func:`growth_window` (units: 1/s, Hz; the limit in
    the units of each of ``settings.section_state``). A failed run, a window too short, a
    flat or aperiodic record: ``measured`` False and the reason in ``note``."""
    s = settings if settings is not None else AnalysisSettings()
    state = tuple(s.section_state)
    try:
        problem = check_run(ds, state)
    except ValueError as err:
        problem = str(err)
    if problem is not None:
        return ModeFit(False, problem)
    window = growth_window(ds, s)
    if window.sizes.get("time", 0) == 0:
        return ModeFit(False, "record too short: nothing left after the transient cut")
    values = np.column_stack([np.asarray(window[name].values, dtype=np.float64) for name in state])
    return fit_modes(window["time"].values, values)


@dataclass(frozen=True)
class SpeedEstimate:
    """A speed (m/s) measured on a sweep: ``value`` with the interval ``[low, high]`` that
    encloses it (the neighbouring grid points of a bracket, or a 95 % interval of a fit),
    ``method`` in words (or why it was not found), and ``n_points``, the number of runs a
    fit rests on (0 for a bracket read from the grid, or when not measured)."""

    value: float
    low: float
    high: float
    method: str
    n_points: int = 0

    @property
    def found(self) -> bool:
        return math.isfinite(self.value)

    def as_dict(self) -> dict:
        return {"value": self.value, "low": self.low, "high": self.high, "method": self.method,
                "n_points": self.n_points}


def _not_measured(reason: str) -> SpeedEstimate:
    return SpeedEstimate(math.nan, math.nan, math.nan, f"not measured: {reason}", 0)


def oscillatory_mode(fit: ModeFit):
    """The slowest oscillatory mode of a fit (the flutter mode's candidate), or None."""
    return next((mode for mode in fit.modes if mode.oscillatory), None)


def flutter_onset(summary: xr.Dataset, branch: float = 1.0, *, points: int = 4, degree: int | None = None,
                  U_range: tuple[float, float] | None = None) -> SpeedEstimate:
    """Where the flutter mode's rate crosses zero on one branch of a speed sweep.

    ``summary`` has dims ``U`` (m/s) and, optionally, ``branch`` (``branch`` selects one;
    default the upper, +1) and the per-run variables ``oscillation_rate`` (1/s),
    ``oscillation_rate_standard_error`` and ``oscillation_frequency`` (Hz): the slowest
    oscillatory mode of each run (:func:`analysis.response.summary.run_summary`; a summary
    with only ``growth_rate``, ``growth_rate_standard_error`` and ``growth_frequency``, the
    slowest mode of any kind, is read through those, its real modes left out).

    The runs used have a measured oscillatory mode that is not neutral (``|rate|`` above
    three standard errors: a limit cycle's oscillation has rate 0 and says nothing of the
    linear growth), inside ``U_range`` (m/s) if given. Where the rate changes sign from decay
    to growth, the ``points`` runs nearest the first change are fitted (interpolation);
    where every rate is negative, the ``points`` least damped runs (extrapolation to zero
    damping, as in flight-flutter testing). The fit is a polynomial in U of ``degree`` (1 or
    2; default 2 when at least 4 runs are used, else 1: near a Hopf point the rate is
    smooth in U but not straight, its slope grows by about 10 % per 0.3 m/s on the UVLM
    wing), by least squares; the onset is its zero (the one nearest the runs where the rate
    grows with U). Its standard error is propagated to first order from the fit's
    covariance, scaled by the scatter about the fit (at least the rates' own standard
    errors; with as many runs as coefficients, those alone); ``low`` and ``high`` are the
    95 % interval, Student's t quantile for the scatter's degrees of freedom times that
    error (2 when the rates' errors scale it). Fewer runs than
    coefficients, no zero where the rate grows, or a summary without the variables: not
    measured, with the reason.
    """
    for prefix in ("oscillation", "growth"):
        needed = (f"{prefix}_rate", f"{prefix}_rate_standard_error", f"{prefix}_frequency")
        if all(name in summary for name in needed):
            break
    else:
        return _not_measured("the summary lacks oscillation_rate, oscillation_rate_standard_error and "
                             "oscillation_frequency (analysis.response.summary.run_summary writes them)")
    if "U" not in summary.dims:
        return _not_measured("the summary has no U dimension")
    if degree not in (None, 1, 2):
        return _not_measured(f"degree must be 1 or 2 (or None: automatic), got {degree!r}")
    rows = summary
    if "branch" in summary.dims:
        if branch not in summary["branch"].values:
            return _not_measured(f"branch {branch:g} is not in the summary ({summary['branch'].values.tolist()})")
        rows = summary.sel(branch=branch)
    U = np.asarray(rows["U"].values, dtype=np.float64)
    rate, error, frequency = (np.asarray(rows[name].values, dtype=np.float64) for name in needed)
    usable = np.isfinite(rate) & np.isfinite(error) & (frequency > 0) & (np.abs(rate) > 3.0 * error)
    if U_range is not None:
        usable &= (U >= U_range[0]) & (U <= U_range[1])
    order = np.argsort(U, kind="stable")
    U, rate, error = U[order][usable[order]], rate[order][usable[order]], error[order][usable[order]]
    if U.size < 2:
        return _not_measured(f"{U.size} run(s) with a measured, non-neutral oscillatory mode; need at least 2")
    up = np.nonzero((rate[:-1] < 0) & (rate[1:] > 0))[0]
    if up.size:
        i = int(up[0])
        crossing = U[i] - rate[i] * (U[i + 1] - U[i]) / (rate[i + 1] - rate[i])
        chosen = np.argsort(np.abs(U - crossing), kind="stable")[:points]
        how = "interpolated between decaying and growing runs"
    elif np.all(rate < 0):
        chosen = np.argsort(-rate, kind="stable")[:points]
        how = "extrapolated from the least damped runs"
    else:
        return _not_measured("the rates do not change sign from decay to growth along U, and not all decay")
    chosen = np.sort(chosen)
    u, r, e = U[chosen], rate[chosen], error[chosen]
    n = int(np.unique(u).size)
    order_fit = degree if degree is not None else (2 if n >= 4 else 1)
    if n < order_fit + 1:
        return _not_measured(f"{n} speed(s) for a degree-{order_fit} fit; need at least {order_fit + 1}")
    centre = float(u.mean())
    design = np.vander(u - centre, order_fit + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(design, r, rcond=None)
    slope_coef = coef[1:] * np.arange(1, order_fit + 1)
    roots = np.roots(coef[::-1])
    roots = roots[np.abs(roots.imag) < 1e-12].real
    rising = [x for x in roots if np.polyval(slope_coef[::-1], x) > 0]
    if not rising:
        return _not_measured(f"the degree-{order_fit} fit of the rate has no zero where it grows with U")
    x0 = min(rising, key=lambda x: abs(x - (u.max() - centre)))
    residual = r - design @ coef
    dof = u.size - design.shape[1]
    scatter = float(np.sum(residual ** 2) / dof) if dof > 0 else 0.0
    variance = max(scatter, float(np.mean(e ** 2)))
    cov = variance * np.linalg.inv(design.T @ design)
    gradient = x0 ** np.arange(order_fit + 1)  # d p(x0) / d coef
    slope = float(np.polyval(slope_coef[::-1], x0))
    standard_error = float(math.sqrt(max(gradient @ cov @ gradient, 0.0))) / slope
    value = centre + float(x0)
    # a 95 % interval: Student's t for the scatter's degrees of freedom, 2 when the rates'
    # own errors alone scale it
    quantile = float(student_t.ppf(0.975, dof)) if dof > 0 and scatter >= float(np.mean(e ** 2)) else 2.0
    words = {1: "straight line", 2: "parabola"}[order_fit]
    method = (f"zero of a {words} through the flutter mode's rate against U, {how} "
              f"({u.size} runs, {u.min():g}-{u.max():g} m/s; slope {slope:.4g} 1/s per m/s at the zero; "
              f"low/high: a 95 % interval, -/+ {quantile:.3g} standard errors)")
    return SpeedEstimate(value, value - quantile * standard_error, value + quantile * standard_error, method,
                         int(u.size))
