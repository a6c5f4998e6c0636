"""Regime classification: fixed point, period-k, period>=k, aperiodic, or why not.

The order of the tests is part of the method:

1. ``check_run``: a failed run is "failed"; NaNs in a run marked ok raise ``ValueError``.
2. The transient cut; too few samples left is "too short".
   A run the solver stopped on its exponential-approach test (``numerics.settle_approach``,
   :mod:`solver.settling`: the reason starts with :data:`solver.settling.APPROACH` and the
   run records ``settle_rate`` and ``settle_limit_<name>`` for the state variables) is
   the fixed point at its recorded predicted limit (:func:`approach_classification`): its
   settling time is when the record's modes take the motion into step 3's band about that
   limit, which is where the full record of the approach settles.
3. Fixed point: the state stays in a narrow band about its final value
   (:func:`analysis.response.transients.fixed_point_settling`); a run that decays to zero lands
   here, never in period-1 (its section points would converge too).
4. Poincare section; fewer than ``min_points`` crossings is "too short".
5. Periodicity (:func:`find_period`): the smallest k <= k_max with
   ``|P(i+k) - P(i)| < tol`` for all settled points, cross-checked: every settled point
   must lie within tol of the final point of its phase of the k-cycle (no slow drift
   hiding under the step-to-step test) and the settled points must form at most k
   clusters.
6. Otherwise the running mean must have stopped drifting, else "unsettled"; then the
   0-1 test (only now, since on periodic data it can read K ~ 1): K above the threshold
   is "aperiodic"; otherwise, or with too few points for the test, the honest statement
   is "period>=k" with k one more than the largest period that could be tested.
7. How long the verdict held (``aperiodic_until``). An "aperiodic" verdict held through
   the end of the record. A regular verdict (fixed point, period-k, period>=k) that
   settled after at least ``zero_one_min_points`` section points is tested for an
   aperiodic phase before it: the 0-1 test on those earlier points; K above the threshold
   means the motion was aperiodic until the settling time, then left the aperiodic set (a
   chaotic transient; :attr:`Classification.verdict` reads "aperiodic until 65.2 s, then
   period-1"). The settled section, spectrum and means are those of the final regime,
   from the settling time on, so each number belongs to the part of the record its
   verdict is about.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy.cluster.hierarchy import fcluster, linkage

from solver.damping import fit_modes
from solver.settling import APPROACH, limit_attribute

from ..settings import AnalysisSettings
from .chaos import zero_one_test
from .poincare import poincare_section
from .runs import check_run
from .transients import NOT_SETTLED, Settling, cut_transient, fixed_point_settling, running_mean_settling

__all__ = ["Classification", "PeriodSearch", "find_period", "count_clusters", "section_tolerance",
           "classify_response", "classify_points", "approach_limits", "approach_classification", "MIN_SAMPLES", "REGIMES"]

#: Fewest samples left after the transient cut for any classification.
MIN_SAMPLES = 16

#: Regime words (``period-k`` and ``period≥k`` carry their k).
REGIMES = ("fixed point", "period-k", "period≥k", "aperiodic", "unsettled", "too short", "failed")

_MAX_CLUSTER_POINTS = 1024  # single-linkage on more points costs O(n^2) memory for no new information


@dataclass(frozen=True)
class Classification:
    """What a response is, and the evidence.

    regime
        "fixed point", "period-k", "period≥k", "aperiodic", "unsettled", "too short" or
        "failed".
    period_number
        k for "period-k", 0 for "fixed point", -1 otherwise.
    period
        Orbit period (s): the mean time between section points k crossings apart
        (NaN unless periodic).
    settling
        Where the response was judged settled and by which criterion.
    n_points
        Settled section points (0 for a fixed point).
    n_clusters
        Clusters among the settled section points (-1 when not computed).
    max_period_tested
        Largest k the number of points allowed testing (0 if none).
    zero_one_K
        0-1 test K (NaN when not applied).
    reason
        A sentence explaining the result (why too short, failed, unsettled, ...).
    aperiodic_until
        Time (s) until which the motion was aperiodic: the record's last section time for
        an "aperiodic" verdict (held through the end), the settling time for a regular
        verdict after an aperiodic transient, NaN when no aperiodic phase was found.
    transient_K
        0-1 test K of the section points before a regular verdict settled (NaN when not
        applied: too few points, or no regular verdict).
    section
        The Poincare section after the transient cut (dim ``crossing``), or None.
    """

    regime: str
    period_number: int = -1
    period: float = math.nan
    settling: Settling = NOT_SETTLED
    n_points: int = 0
    n_clusters: int = -1
    max_period_tested: int = 0
    zero_one_K: float = math.nan
    reason: str = ""
    aperiodic_until: float = math.nan
    transient_K: float = math.nan
    section: xr.Dataset | None = field(default=None, repr=False)

    @property
    def left_aperiodic(self) -> bool:
        """True when an aperiodic phase ended in a regular regime (a chaotic transient)."""
        return self.regime != "aperiodic" and math.isfinite(self.aperiodic_until)

    @property
    def verdict(self) -> str:
        """The regime with how long any aperiodic motion held, in words."""
        if self.regime == "aperiodic":
            return f"aperiodic through the end of the record ({self.aperiodic_until:.4g} s)"
        if self.left_aperiodic:
            return f"aperiodic until {self.aperiodic_until:.4g} s, then {self.regime}"
        return self.regime

    @property
    def settled_section(self) -> xr.Dataset | None:
        """The settled section points (from ``settling.index`` on), or None."""
        if self.section is None or not self.settling.settled or self.period_number == 0:
            return None
        return self.section.isel(crossing=slice(self.settling.index, None))

    def as_dict(self) -> dict:
        """Plain-value summary (JSON-serialisable)."""
        return {
            "regime": self.regime, "period_number": self.period_number, "period": self.period,
            "settled": self.settling.settled, "settling_time": self.settling.time,
            "settling_criterion": self.settling.criterion, "n_points": self.n_points,
            "n_clusters": self.n_clusters, "max_period_tested": self.max_period_tested,
            "zero_one_K": self.zero_one_K, "reason": self.reason, "aperiodic_until": self.aperiodic_until,
            "transient_K": self.transient_K, "verdict": self.verdict,
        }


@dataclass(frozen=True)
class PeriodSearch:
    """Result of :func:`find_period`: ``period`` (k, or None), first settled point, clusters."""

    period: int | None
    start: int
    n_clusters: int
    max_period_tested: int


def section_tolerance(record: xr.Dataset, variables: tuple[str, ...], rel_tol: float) -> np.ndarray:
    """Recurrence tolerance per variable: ``rel_tol`` x its peak-to-peak range over ``record``.

    Units of each variable. A variable that never changes gets tolerance 1 (its points
    are identical, so any positive tolerance is met).
    """
    tol = np.empty(len(variables))
    for i, name in enumerate(variables):
        x = np.asarray(record[name].values, dtype=np.float64)
        tol[i] = max(rel_tol * float(np.ptp(x)), 1e-12 * float(np.max(np.abs(x))))
    tol[tol == 0] = 1.0
    return tol


def count_clusters(points: np.ndarray, tol: np.ndarray) -> int:
    """Clusters among section points: single linkage, points within ``tol`` (max-norm) join.

    ``points`` (n, m), ``tol`` (m,) in the columns' units. Uses the last 1024 points.
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    p = p[-_MAX_CLUSTER_POINTS:] / np.asarray(tol, dtype=np.float64)
    if p.shape[0] < 2:
        return int(p.shape[0])
    labels = fcluster(linkage(p, method="single", metric="chebyshev"), t=1.0, criterion="distance")
    return int(labels.max())


def find_period(
    points: np.ndarray, tol: np.ndarray, *, k_max: int = 64, min_cycles: int = 4, min_points: int = 8
) -> PeriodSearch:
    """Smallest period k of a sequence of section points, with the first settled point.

    For k = 1, 2, ...: the settled tail starts after the last i with
    ``max_c |P(i+k)_c - P(i)_c| / tol_c >= 1`` and after the last point farther than
    ``tol`` from the final point of its phase (so a drift slower than ``tol`` per cycle
    is not taken for a period); k is accepted if the tail holds at least
    ``max(min_points, min_cycles k)`` points and forms at most k clusters. k stops at
    ``k_max`` or where the points are too few to test it (``max_period_tested``).

    ``points`` (n, m) in the columns' units; ``tol`` (m,) the tolerances.
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    tol = np.asarray(tol, dtype=np.float64)
    if tol.shape != (p.shape[1],) or not np.all(tol > 0):
        raise ValueError(f"tol must hold {p.shape[1]} positive tolerances, got {tol!r}")
    scaled = p / tol
    n = scaled.shape[0]
    tested = 0
    for k in range(1, int(k_max) + 1):
        need = max(int(min_points), int(min_cycles) * k)
        if n < need:
            break
        tested = k
        step = np.max(np.abs(scaled[k:] - scaled[:-k]), axis=1)
        bad = np.nonzero(step >= 1.0)[0]
        start = int(bad[-1]) + 1 if bad.size else 0
        # Compactness: every settled point must lie within tol of the final point of its
        # phase, so a drift slower than tol per cycle cannot pass as a period.
        index = np.arange(n)
        final_of_phase = n - k + (index - n) % k
        deviation = np.max(np.abs(scaled - scaled[final_of_phase]), axis=1)
        far = np.nonzero(deviation >= 1.0)[0]
        if far.size:
            start = max(start, int(far[-1]) + 1)
        if n - start < need:
            continue
        tail = scaled[start:]
        clusters = count_clusters(tail, np.ones(tail.shape[1]))
        if clusters > k:
            continue
        return PeriodSearch(k, start, clusters, tested)
    return PeriodSearch(None, -1, -1, tested)


#: The settling criterion of a run read through its recorded exponential approach.
APPROACH_CRITERION = "exponential approach"


def approach_limits(ds: xr.Dataset, names) -> dict[str, float] | None:
    """The predicted limits ``{name: value}`` (units of each variable) a run stopped on the
    solver's exponential-approach test recorded for ``names``, or None when it was not so
    stopped (or lacks one of them)."""
    if not str(ds.attrs.get("settle_stop", "")).startswith(APPROACH):
        return None
    try:
        limits = {name: float(ds.attrs[limit_attribute(name)]) for name in names}
        rate = float(ds.attrs["settle_rate"])
    except (KeyError, TypeError, ValueError):
        return None
    if not (rate < 0 and all(math.isfinite(v) for v in limits.values())):
        return None
    return limits


def approach_classification(record: xr.Dataset, limits: dict[str, float], rate: float, rel_tol: float) -> Classification:
    """The fixed point at ``limits`` of a record stopped on its exponential approach (the
    recorded slowest rate ``rate`` < 0, 1/s).

    Its settling time is where step 3's band test would find the full record settled: the
    first time after which every variable stays within ``rel_tol`` of its largest excursion
    from its limit. Within the record when the record gets there; else predicted, as the
    time the modes of the record's last quarter (:func:`solver.damping.fit_modes`), each
    decaying at its own rate from its amplitude there, take the sum of their amplitudes
    into the band (with the recorded rate alone, from the largest deviation over the last
    quarter, if that fit fails or finds a mode that does not decay). Measured against the full records: within 1.5 % (the UVLM
    at 19 m/s, 260.6 s against 261.0 s; the strip wing at 15, 16.3 and 17.9 m/s).
    """
    time = np.asarray(record["time"].values, dtype=np.float64)
    end = float(time[-1])
    last = time >= end - 0.25 * (end - float(time[0]))
    names = list(limits)
    values = np.column_stack([np.asarray(record[name].values, dtype=np.float64) for name in names])
    fit = fit_modes(time[last], values[last])
    settle, index, predicted = float(time[0]), 0, False
    for j, name in enumerate(names):
        deviation = np.abs(values[:, j] - limits[name])
        band = rel_tol * float(deviation.max())
        if fit.measured and all(mode.rate < 0 for mode in fit.modes):
            amplitudes = np.array([mode.amplitude[j] for mode in fit.modes])
            rates = np.array([mode.rate for mode in fit.modes])
        else:
            amplitudes, rates = np.array([float(deviation[last].max())]), np.array([rate])
        if float(amplitudes.sum()) > band and float(deviation[last].max()) > band:
            # the envelope sum_k a_k exp(rate_k (t - end)) reaches the band after the end
            predicted = True
            low, high = 0.0, max(math.log(float(amplitudes.sum()) / band) / -float(rates.max()), 1e-9)
            for _ in range(100):
                middle = 0.5 * (low + high)
                low, high = (middle, high) if np.sum(amplitudes * np.exp(rates * middle)) > band else (low, middle)
            settle, index = max(settle, end + high), time.size
        elif not predicted:
            outside = np.nonzero(deviation > band)[0]
            if outside.size and int(outside[-1]) + 1 > index:
                index = min(int(outside[-1]) + 1, time.size - 1)
                settle = max(settle, float(time[index]))
    where = "predicted beyond the record's end" if predicted else "within the record"
    detail = (f"stopped on its exponential approach (rate {rate:.4g} 1/s): the fixed point at the recorded "
              f"predicted limit ({', '.join(f'{k}={v:.4g}' for k, v in limits.items())}); "
              f"within {rel_tol:g} of each excursion from {settle:.4g} s ({where})")
    settling = Settling(True, settle, index, APPROACH_CRITERION, detail)
    return Classification("fixed point", period_number=0, settling=settling, reason=detail)


def classify_response(ds: xr.Dataset, settings: AnalysisSettings | None = None) -> Classification:
    """Classify the long-time response of a run (or of any dataset over ``time``).

    ``settings`` (default :class:`AnalysisSettings`) names the section and state
    variables, so the same code classifies the wing (``alpha_dot = 0``, state
    ``alpha, h, h_dot``) and reference systems (e.g. Rossler with ``x_dot = 0``, state
    ``x, y, z``). See the module docstring for the order of the tests.

    Raises ``ValueError`` for malformed input (missing variables, NaN in a run marked ok);
    a failed, too short, or unsettled run is a result, not an error.
    """
    s = settings if settings is not None else AnalysisSettings()
    state = tuple(s.section_state)
    needed = tuple(dict.fromkeys(state + (s.section_variable,)))
    problem = check_run(ds, needed)
    if problem is not None:
        return Classification("failed", reason=problem)
    record = cut_transient(ds, s.transient)
    n_samples = record.sizes["time"]
    if n_samples < MIN_SAMPLES:
        return Classification("too short", reason=(
            f"{n_samples} samples remain after the {s.transient:g} s transient cut; need at least {MIN_SAMPLES}"))
    limits = approach_limits(ds, state)
    if limits is not None:
        return approach_classification(record, limits, float(ds.attrs["settle_rate"]), s.fixed_point_rel_tol)
    time = np.asarray(record["time"].values, dtype=np.float64)
    fixed = fixed_point_settling(time, {v: record[v].values for v in state},
                                 rel_tol=s.fixed_point_rel_tol, window=s.fixed_point_window,
                                 floor=s.fixed_point_floor)
    if fixed.settled:
        result = Classification("fixed point", period_number=0, settling=fixed, reason=fixed.detail)
        before = record.sel(time=record["time"] <= fixed.time)
        if before.sizes["time"] < MIN_SAMPLES:
            return result
        early = poincare_section(before, variable=s.section_variable, direction=s.section_direction,
                                 level=s.section_level, state=state)
        return _transient_phase(result, early[state[0]].values, fixed.time, s)

    section = poincare_section(record, variable=s.section_variable, direction=s.section_direction,
                               level=s.section_level, state=state)
    points = np.column_stack([section[v].values for v in state])
    tol = section_tolerance(record, state, s.recurrence_rel_tol)
    result = classify_points(points, tol, s, times=section["time"].values)
    if result.regime == "too short":
        result = dataclasses.replace(result, reason=(
            f"the response still moves but only {points.shape[0]} section crossings follow the transient cut; "
            f"need at least {s.min_points}"))
    return dataclasses.replace(result, section=section)


def classify_points(
    points: np.ndarray, tol: np.ndarray, settings: AnalysisSettings | None = None, *, times: np.ndarray | None = None
) -> Classification:
    """Classify a sequence of section points (steps 5 and 6 of the module docstring).

    ``points`` (n, m) are successive Poincare points (units per column) or the iterates of
    a map, ``tol`` (m,) the recurrence tolerance per column (same units), ``times`` (n,)
    their times (s; default the index, for maps). The 0-1 test uses the first column.
    Returns "period-k", "period≥k", "aperiodic", "unsettled" or "too short" (fewer than
    ``settings.min_points`` points); never "fixed point", which needs the time series.
    """
    s = settings if settings is not None else AnalysisSettings()
    points = np.asarray(points, dtype=np.float64)
    if points.ndim == 1:
        points = points[:, None]
    n = points.shape[0]
    crossing_times = np.arange(n, dtype=np.float64) if times is None else np.asarray(times, dtype=np.float64)
    if crossing_times.shape != (n,):
        raise ValueError(f"times must hold one time per point ({n}), got shape {crossing_times.shape}")
    if n < s.min_points:
        return Classification("too short", reason=f"only {n} section points; need at least {s.min_points}")
    search = find_period(points, tol, k_max=s.k_max, min_cycles=s.min_cycles, min_points=s.min_points)
    if search.period is not None:
        k = search.period
        settled_times = crossing_times[search.start:]
        period = float(np.mean(settled_times[k:] - settled_times[:-k]))
        settling = Settling(True, float(crossing_times[search.start]), search.start, "Poincare recurrence",
                            f"|P(i+{k}) - P(i)| < {s.recurrence_rel_tol:g} x range from crossing {search.start} on")
        result = Classification(
            f"period-{k}", period_number=k, period=period, settling=settling, n_points=n - search.start,
            n_clusters=search.n_clusters, max_period_tested=search.max_period_tested,
            reason=f"{n - search.start} settled section points repeat every {k} crossing(s)")
        return _transient_phase(result, points[:search.start, 0], float(crossing_times[search.start]), s)

    drift = running_mean_settling(points, tol, n_windows=s.stationarity_windows, z=s.stationarity_z)
    bound = f"period≥{search.max_period_tested + 1}"
    if not drift.settled:
        return Classification("unsettled", max_period_tested=search.max_period_tested,
                              reason=drift.detail + "; lengthen the run or the transient cut")
    settling = Settling(True, float(crossing_times[drift.index]), drift.index, drift.criterion, drift.detail)
    settled = points[drift.index:]
    n_settled = settled.shape[0]
    common = dict(settling=settling, n_points=n_settled, max_period_tested=search.max_period_tested,
                  n_clusters=count_clusters(settled, tol))
    if n_settled < s.zero_one_min_points:
        return Classification(bound, reason=(
            f"no period <= {search.max_period_tested} in {n_settled} settled section points, too few "
            f"(< {s.zero_one_min_points}) for the 0-1 test"), **common)
    K = zero_one_test(settled[:, 0], n_frequencies=s.zero_one_frequencies, seed=s.seed).K
    if K > s.zero_one_threshold:
        return Classification("aperiodic", zero_one_K=K, aperiodic_until=float(crossing_times[-1]), reason=(
            f"no period <= {search.max_period_tested}; 0-1 test K = {K:.3f} > {s.zero_one_threshold:g}"), **common)
    result = Classification(bound, zero_one_K=K, reason=(
        f"no period <= {search.max_period_tested}, but the 0-1 test reads regular (K = {K:.3f}): "
        "a longer period, quasi-periodic motion, or an accumulation point of period doublings"), **common)
    return _transient_phase(result, points[:drift.index, 0], settling.time, s)


def _transient_phase(result: Classification, before: np.ndarray, until: float,
                     s: AnalysisSettings) -> Classification:
    """Step 7: was the motion before a regular verdict settled at ``until`` (s) aperiodic?
    ``before`` holds the first state variable at the section crossings before it."""
    start = len(before)
    if start < s.zero_one_min_points:
        return result
    K = zero_one_test(np.asarray(before, dtype=np.float64), n_frequencies=s.zero_one_frequencies, seed=s.seed).K
    if K <= s.zero_one_threshold:
        return dataclasses.replace(result, transient_K=K)
    until = float(until)
    return dataclasses.replace(result, transient_K=K, aperiodic_until=until, reason=(
        f"{result.reason}; before, aperiodic until {until:.4g} s ({start} section points, 0-1 test K = {K:.3f})"))
