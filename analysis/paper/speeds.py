"""Reading bifurcation speeds from a time-marched speed sweep, and the sweep refinement they share.

From a sweep's summary (:func:`analysis.response.summary.summarise_runs`, dims ``U`` and ``branch``):

- :func:`response_labels` - one label per speed of a branch (regime, period, sign of the static offset);
- :func:`refinement_plan` - one bisection round: the points to add between neighbouring points
  whose labels differ, down to the refinement step, and the runs to lengthen because they had
  not settled (the workflow's ``plan_bifurcation`` checkpoints, one per round);
- :func:`lifetimes_plan` - the speeds whose motion was irregular, for the lifetimes measurement;
- :func:`bifurcation_speeds` - pitchfork, Hopf, period-doubling and chaos-onset speeds read
  from the sweep (with brackets), for the reproduction table and the figures.

Units: speeds m/s, angles rad.
"""

from __future__ import annotations

import json
import math
from typing import Iterable

import numpy as np
import xarray as xr

from solver.io import canonical

from ..response.damping import SpeedEstimate

__all__ = [
    "NOT_FOUND",
    "UNKNOWN_REGIMES",
    "SpeedEstimate",
    "bifurcation_speeds",
    "branch_rows",
    "lifetimes_plan",
    "plan_to_json",
    "refinement_grid",
    "refinement_plan",
    "response_labels",
]

#: Regimes that say nothing yet about the long-time response.
UNKNOWN_REGIMES = ("unsettled", "too short", "no run")


def _label(regime: str, period_number: int, branch_sign: int) -> str | None:
    if regime in UNKNOWN_REGIMES:
        return None
    if regime == "failed":
        return "failed"
    if period_number == 0:
        return f"fixed point, sign {branch_sign:+d}" if branch_sign else "fixed point, trivial"
    if period_number > 0:
        return f"period-{period_number}, sign {branch_sign:+d}" if branch_sign else f"period-{period_number}, symmetric"
    return "not periodic"


def response_labels(summary: xr.Dataset, branch: float) -> list[tuple[float, str | None]]:
    """``[(U, label), ...]`` of one branch, sorted by U; label None where the run is unsettled,
    too short or missing. The label joins the regime (fixed point / period-k / not periodic /
    failed) with the sign of the settled mean pitch, so a pitchfork, a Hopf bifurcation, a
    period doubling and a change of branch all change it."""
    if "branch" in summary.dims:
        summary = summary.sel(branch=branch)
    out = []
    for U in summary["U"].values:
        row = summary.sel(U=U)
        out.append((float(U), _label(str(row["regime"].values), int(row["period_number"].values),
                                     int(row["branch_sign"].values))))
    return out


def refinement_grid(coarse_U: Iterable[float], step: float) -> list[list[float]]:
    """The points a refinement may add, per interval of the coarse grid: ``[U0, U0 + step, ...,
    U1]`` for each pair of neighbouring coarse speeds ``U0 < U1`` (m/s), the added points
    strictly inside and at least ``step / 2`` below ``U1`` (10 significant digits), as the
    0.1 m/s grid refinement placed them. ``step = 0``: the coarse intervals alone."""
    speeds = sorted({canonical(u) for u in coarse_U})
    grids = []
    for low, high in zip(speeds, speeds[1:]):
        count = int(math.floor((high - low) / step - 0.5)) if step > 0 else 0
        grids.append([low] + [canonical(low + j * step) for j in range(1, count + 1)] + [high])
    return grids


def _known_rows(summary: xr.Dataset, branch: float) -> list[tuple[float, str | None]]:
    """:func:`response_labels` of the speeds of ``branch`` that have a run (a refined point is
    run on the branch whose boundary it bisects only; the other branch reads "no run")."""
    rows = summary.sel(branch=branch) if "branch" in summary.dims else summary
    has_run = np.asarray(rows["regime"].values).astype(str) != "no run"
    return [row for row, run in zip(response_labels(summary, branch), has_run) if run]


def refinement_plan(summary: xr.Dataset, coarse_U: Iterable[float], step: float, round_: int = 1) -> dict:
    """One bisection round of the refinement of a speed sweep, and the runs to lengthen.

    ``summary`` holds every run of the sweep so far (coarse, lengthened and refined; dims U,
    branch), ``coarse_U`` the coarse grid (m/s). On each branch, for each pair of neighbouring
    speeds that have a run and whose labels (:func:`response_labels`) differ, or where either
    is unknown (not settled), the middle point of :func:`refinement_grid` between them is
    added, on that branch only; a pair with no grid point between them is a located boundary
    (bracketed to ``step``). Round 1 also lists the coarse runs that are unsettled or too short
    for lengthening, and leaves the pairs next to them to the next round, which reads their
    lengthened runs. With one change of label per coarse interval the rounds end on the same
    bracket as running every grid point (the grid refinement): an interval of m grid gaps takes
    ceil(log2 m) rounds and at most that many runs per branch, against m - 1 on each branch.
    Two changes that restore the label between two points already run are not seen (the
    grid refinement would see them if they were ``step`` apart or more).

    Returns ``{"round": round_, "refine": [[U, branch], ...], "extend": [[U, branch], ...],
    "boundaries": [{"branch", "between", "from", "to", "located"}, ...], "step": step}``.
    """
    if not (math.isfinite(step) and step >= 0):
        raise ValueError(f"step must be a speed >= 0 m/s, got {step!r}")
    if round_ < 1:
        raise ValueError(f"round must be >= 1, got {round_!r}")
    grids = refinement_grid(coarse_U, step)
    coarse = {canonical(u) for u in coarse_U}
    branches = summary["branch"].values.tolist() if "branch" in summary.dims else [float(summary["branch"].values)]
    refine: list[list[float]] = []
    extend: list[list[float]] = []
    boundaries = []
    for branch in branches:
        labels = [(canonical(U), label) for U, label in _known_rows(summary, branch)]
        pending = {U for U, label in labels if label is None and U in coarse} if round_ == 1 else set()
        extend += [[U, int(branch)] for U in sorted(pending)]
        for (U0, a), (U1, b) in zip(labels, labels[1:]):
            if a is not None and a == b:
                continue
            grid = next((g for g in grids if g[0] <= U0 and U1 <= g[-1]), None)
            if grid is None or U0 not in grid or U1 not in grid:
                raise ValueError(f"speeds {U0:g} and {U1:g} m/s of branch {int(branch)} are not neighbours on the "
                                 f"refinement grid of step {step:g} m/s: a summary of another coarse grid or step?")
            i0, i1 = grid.index(U0), grid.index(U1)
            located = i1 - i0 < 2
            boundaries.append({"branch": int(branch), "between": [U0, U1], "from": a, "to": b, "located": located})
            if not located and not ({U0, U1} & pending):
                refine.append([grid[(i0 + i1) // 2], int(branch)])
    return {"round": round_, "refine": sorted(refine), "extend": extend, "boundaries": boundaries, "step": step}


def _irregular(regime: str, aperiodic_until: float) -> bool:
    """Aperiodic motion somewhere in the record: an aperiodic verdict, an aperiodic phase
    before a regular one, or no period found up to k_max (``period≥k``: too few section
    points for the 0-1 test, as in short coarse runs)."""
    return regime == "aperiodic" or regime.startswith("period≥") or math.isfinite(aperiodic_until)


def lifetimes_plan(summary: xr.Dataset, also: Iterable[float] = (), branch: float = 1.0) -> dict:
    """The speeds at which to measure the lifetimes of chaotic transients.

    The speeds of ``branch`` (the upper one, whose initial state the lifetimes' seed run
    takes) whose run was irregular (:func:`_irregular`), joined with the speeds ``also``
    (m/s; 10 significant digits). Returns ``{"U": [...], "from_sweep": [...], "also": [...],
    "branch": branch}``.
    """
    rows = branch_rows(summary, branch)
    until = rows["aperiodic_until"].values if "aperiodic_until" in rows else np.full(rows.sizes["U"], np.nan)
    found = sorted(canonical(U) for U, regime, t in zip(rows["U"].values, rows["regime"].values.astype(str), until)
                   if _irregular(regime, float(t)))
    extra = sorted({canonical(U) for U in also})
    return {"U": sorted(set(found) | set(extra)), "from_sweep": found, "also": extra, "branch": branch}


NOT_FOUND = SpeedEstimate(math.nan, math.nan, math.nan, "not found in the sweep")


def branch_rows(summary: xr.Dataset, branch: float = 1.0) -> xr.Dataset:
    if "branch" in summary.dims:
        if branch not in summary["branch"].values:
            branch = float(summary["branch"].values[0])
        return summary.sel(branch=branch)
    return summary


def _first(U: np.ndarray, mask: np.ndarray, after: float = -math.inf) -> int | None:
    hits = np.nonzero(mask & (U > after))[0]
    return int(hits[0]) if hits.size else None


def bifurcation_speeds(summary: xr.Dataset, branch: float = 1.0) -> dict[str, SpeedEstimate]:
    """Bifurcation speeds of one branch of a time-marched speed sweep (``bifurcation.nc``).

    - ``pitchfork`` (R1): the static deflection starts. Near a supercritical pitchfork
      ``alpha_s^2`` is linear in the dynamic pressure, so a straight-line fit of
      ``mean_alpha^2`` against ``U^2`` over the static fixed points extrapolated to zero
      gives the speed (needs two such points inside their bracket, else the bracket's middle).
    - ``hopf`` (R2): the static branch starts to oscillate. Near a supercritical Hopf the
      squared LCO amplitude is linear in U; a fit over the first (up to three) periodic
      points gives the speed, else the bracket's middle.
    - ``period_2``, ``period_4`` (R6): first speeds with period 2 and 4 (bracket middles).
    - ``aperiodic`` (R7): first speed whose response is not periodic.
    - ``restabilisation`` (R8): first speed past the Hopf speed at which the response is a
      fixed point again.
    """
    rows = branch_rows(summary, branch)
    U = np.asarray(rows["U"].values, dtype=float)
    period = np.asarray(rows["period_number"].values, dtype=int)
    regime = np.asarray(rows["regime"].values).astype(str)
    sign = np.asarray(rows["branch_sign"].values, dtype=int)
    known = ~np.isin(regime, UNKNOWN_REGIMES + ("failed",))
    fixed_trivial = known & (period == 0) & (sign == 0)
    fixed_static = known & (period == 0) & (sign != 0)
    periodic = known & (period > 0)
    out: dict[str, SpeedEstimate] = {}

    def bracket(index: int | None, before: np.ndarray, method: str) -> SpeedEstimate:
        if index is None:
            return NOT_FOUND
        earlier = np.nonzero(before[:index])[0]
        low = float(U[earlier[-1]]) if earlier.size else math.nan
        high = float(U[index])
        value = 0.5 * (low + high) if math.isfinite(low) else high
        return SpeedEstimate(value, low, high, method if math.isfinite(low) else "first grid point (no point before)")

    i_static = _first(U, fixed_static | (periodic & (sign != 0)))
    pitchfork = bracket(i_static, fixed_trivial, "middle of the bracket")
    if i_static is not None:
        mean_alpha = np.asarray(rows["mean_alpha"].values, dtype=float)
        static = np.nonzero(fixed_static)[0]
        if static.size >= 2:
            slope, intercept = np.polyfit(U[static] ** 2, mean_alpha[static] ** 2, 1)
            if slope > 0 and intercept < 0:
                estimate = math.sqrt(-intercept / slope)
                if (not math.isfinite(pitchfork.low) or pitchfork.low - 1e-9 <= estimate) and estimate <= pitchfork.high + 1e-9:
                    pitchfork = SpeedEstimate(estimate, pitchfork.low, pitchfork.high,
                                              f"alpha_s^2 linear in U^2 over {static.size} static points")
    out["pitchfork"] = pitchfork

    i_hopf = _first(U, periodic & (sign != 0)) if i_static is not None else None
    hopf = bracket(i_hopf, fixed_static, "middle of the bracket")
    if i_hopf is not None and math.isfinite(hopf.low):
        amplitude = 0.5 * (np.asarray(rows["alpha_max"].values, dtype=float) - np.asarray(rows["alpha_min"].values, dtype=float))
        lco = [i for i in range(i_hopf, min(i_hopf + 3, U.size)) if periodic[i] and sign[i] != 0]
        if len(lco) >= 2:
            slope, intercept = np.polyfit(U[lco], amplitude[lco] ** 2, 1)
            if slope > 0:
                estimate = -intercept / slope
                if hopf.low - 1e-9 <= estimate <= hopf.high + 1e-9:
                    hopf = SpeedEstimate(estimate, hopf.low, hopf.high,
                                         f"LCO amplitude^2 linear in U over {len(lco)} points")
    out["hopf"] = hopf
    out["period_2"] = bracket(_first(U, known & (period == 2)), known & (period == 1), "middle of the bracket")
    out["period_4"] = bracket(_first(U, known & (period == 4)), known & (period == 2), "middle of the bracket")
    out["aperiodic"] = bracket(_first(U, known & (period < 0)), periodic, "middle of the bracket")
    after = hopf.high if hopf.found else math.inf
    i_rest = _first(U, known & (period == 0), after=after)
    out["restabilisation"] = bracket(i_rest, known & (period != 0) & (U > after - 1e-9), "middle of the bracket") \
        if i_rest is not None else NOT_FOUND
    return out



def plan_to_json(plan: dict) -> str:
    """A refinement or lifetimes plan as JSON (NaN-free)."""
    return json.dumps(plan, indent=1, sort_keys=True)
