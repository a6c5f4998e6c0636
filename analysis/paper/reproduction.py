"""The paper's results R1-R14 (MODEL.md §6) against ours, and the sweep refinement they share.

From the workflow's aggregates (``results/analysis/*.nc``, made by :func:`analysis.response.summary.summarise_runs`):

- :func:`response_labels` - one label per speed of a branch (regime, period, sign of the static offset);
- :func:`refinement_plan` - one bisection round: the points to add between neighbouring points
  whose labels differ, down to the refinement step, and the runs to lengthen because they had
  not settled (the workflow's ``plan_bifurcation`` checkpoints, one per round);
- :func:`bifurcation_speeds` - pitchfork, Hopf, period-doubling and chaos-onset speeds read
  from the time-marched sweep (with brackets), for the table and the figures;
- :func:`separation_table` - the twin-separation exponent over U (``results/analysis/lyapunov.nc``);
- :func:`reproduction_table` - the rows of ``results/reproduction.csv`` / ``.md``.

Units: speeds m/s, angles rad, plunge m (positive down; the paper's static values are
magnitudes), frequencies Hz, exponents 1/s. Where the machinery for a value is missing
(e.g. the stability analysis of issue 5), the table says "not available".
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np
import xarray as xr

from solver.cli import output_path
from solver.io import atomic_path, canonical, provenance, read_dataset, read_run, write_dataset, write_text
from solver.parameters import load_yaml

from ..response.chaos import run_separation, separation_exponent
from ..response.lifetimes import lifetimes_table
from ..response.summary import read_summary

__all__ = [
    "SpeedEstimate",
    "response_labels",
    "refinement_grid",
    "refinement_plan",
    "lifetimes_plan",
    "bifurcation_speeds",
    "separation_table",
    "gust_outcomes",
    "reproduction_table",
    "write_table",
]

#: Regimes that say nothing yet about the long-time response.
UNKNOWN_REGIMES = ("unsettled", "too short", "no run")


@cache
def paper_values() -> dict:
    """The paper's numbers (``analysis/paper/paper.yaml``: MODEL.md section 6, as data)."""
    return load_yaml(resources.files("analysis.paper").joinpath("paper.yaml").read_text(encoding="utf-8"))


@cache
def explanations() -> dict[str, str]:
    """Row -> the sentence that explains its difference from the paper
    (``analysis/paper/explanations.yaml``: the readings study's evidence, issue 14 §4)."""
    data = load_yaml(resources.files("analysis.paper").joinpath("explanations.yaml").read_text(encoding="utf-8"))
    return {str(key): " ".join(str(value).split()) for key, value in (data or {}).items()}


def explained(rows: list["Row"]) -> list["Row"]:
    """``rows`` with each differing row's explanation (:func:`explanations`) added to its note;
    a row that reads "agrees" is left as it is."""
    sentences = explanations()
    for row in rows:
        if row.difference != "agrees" and row.result in sentences:
            row.note = "; ".join(filter(None, [row.note, sentences[row.result]]))
    return rows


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
    """The speeds at which to measure the lifetimes of chaotic transients (issue 17).

    The speeds of ``branch`` (the upper one, whose initial state the lifetimes' seed run
    takes) whose run was irregular (:func:`_irregular`), joined with the speeds ``also``
    (m/s; 10 significant digits). Returns ``{"U": [...], "from_sweep": [...], "also": [...],
    "branch": branch}``.
    """
    rows = _branch_rows(summary, branch)
    until = rows["aperiodic_until"].values if "aperiodic_until" in rows else np.full(rows.sizes["U"], np.nan)
    found = sorted(canonical(U) for U, regime, t in zip(rows["U"].values, rows["regime"].values.astype(str), until)
                   if _irregular(regime, float(t)))
    extra = sorted({canonical(U) for U in also})
    return {"U": sorted(set(found) | set(extra)), "from_sweep": found, "also": extra, "branch": branch}


@dataclass(frozen=True)
class SpeedEstimate:
    """A speed (m/s) read from a sweep: ``value`` with the bracket ``[low, high]`` of the
    neighbouring grid points that enclose it, and how it was obtained."""

    value: float
    low: float
    high: float
    method: str

    @property
    def found(self) -> bool:
        return math.isfinite(self.value)

    def as_dict(self) -> dict:
        return {"value": self.value, "low": self.low, "high": self.high, "method": self.method}


NOT_FOUND = SpeedEstimate(math.nan, math.nan, math.nan, "not found in the sweep")


def _branch_rows(summary: xr.Dataset, branch: float = 1.0) -> xr.Dataset:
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
    rows = _branch_rows(summary, branch)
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


# ----------------------------------------------------------------------------- twin separations
def separation_table(pairs: Sequence[tuple[str, str]]) -> xr.Dataset:
    """Twin-separation exponents over U from ``(reference run, twin run)`` file pairs.

    For each pair, ``d(t)`` over the structural state (:func:`analysis.response.chaos.run_separation`)
    and the slope of ``ln d`` over its automatically found linear region
    (:func:`analysis.response.chaos.separation_exponent`). Where ``d`` is not positive at every sample
    (both runs settled onto the same fixed point to the last bit) or does not grow, the
    exponent is NaN and ``note`` says why. Dims ``U``.
    """
    if not pairs:
        raise ValueError("pairs must hold at least one (reference, twin) pair")
    rows = []
    for reference_path, twin_path in pairs:
        reference = read_run(reference_path)
        twin = read_run(twin_path, aero=reference.attrs.get("aero_model"))
        U = float(reference["U"].values)
        if float(twin["U"].values) != U:
            raise ValueError(f"{reference_path} and {twin_path} are at different speeds")
        d = run_separation(reference, twin)
        row = {"U": U, "exponent": math.nan, "uncertainty": math.nan, "t_start": math.nan, "t_end": math.nan,
               "r_squared": math.nan, "d0": float(d.values[0]), "d_max": float(np.max(d.values)),
               "note": "", "reference": str(reference_path), "twin": str(twin_path)}
        positive = d.where(d > 0, drop=True)
        if positive.size < d.size:
            row["note"] = "the separation reaches 0 (both runs on the same state to the last bit)"
        else:
            fit = separation_exponent(d)
            row.update(exponent=fit.exponent, uncertainty=fit.uncertainty, t_start=fit.t_start,
                       t_end=fit.t_end, r_squared=fit.r_squared, note=fit.reason or "exponential growth fitted")
        rows.append(row)
    rows.sort(key=lambda r: r["U"])
    units = {"exponent": ("s-1", "largest Lyapunov exponent estimate: slope of ln d(t) over its linear region"),
             "uncertainty": ("s-1", "standard error of the exponent"),
             "t_start": ("s", "start of the fitted region"), "t_end": ("s", "end of the fitted region"),
             "r_squared": ("1", "coefficient of determination of the fit"),
             "d0": ("1", "initial separation (SI units of the state, unweighted)"),
             "d_max": ("1", "largest separation"),
             "note": ("1", "how the exponent was obtained or why it is missing"),
             "reference": ("1", "reference run file"), "twin": ("1", "twin run file")}
    data = {}
    for name, (unit, long_name) in units.items():
        values = [r[name] for r in rows]
        data[name] = ("U", np.array(values, dtype=object if isinstance(values[0], str) else float),
                      {"units": unit, "long_name": long_name})
    ds = xr.Dataset(data, coords={"U": ("U", [r["U"] for r in rows], {"units": "m s-1", "long_name": "free-stream speed"})})
    for name in ("note", "reference", "twin"):
        ds[name] = ds[name].astype(str)
    ds.attrs["title"] = "Twin-run separation exponents against the free-stream speed"
    return ds


# ----------------------------------------------------------------------------- gusts
def gust_outcomes(gust: xr.Dataset) -> xr.Dataset:
    """Per (U, gust_amplitude): did the gust move the wing to the other static branch?

    ``outcome``: 1 jumped to the other branch (settled branch sign opposite to the no-gust
    run's at that speed), 0 stayed (the same branch sign; where the no-gust run settles on
    the trivial branch, as below U_s, the same regime too: the gust left no lasting effect),
    2 settled elsewhere (another regime, or a sign of 0 where the reference has one), -1
    unknown (no run, or it or the reference not settled). ``reference_sign`` is the no-gust
    run's settled branch sign.
    """
    if "gust_amplitude" not in gust.dims:
        raise ValueError("the gust summary needs a gust_amplitude dimension")
    if 0.0 not in gust["gust_amplitude"].values:
        raise ValueError("the gust summary needs the no-gust reference (gust_amplitude = 0)")
    sign = gust["branch_sign"].astype(int)
    regime = gust["regime"].astype(str)
    reference = gust.sel(gust_amplitude=0.0)
    ref_sign = reference["branch_sign"].astype(int)
    ref_regime = reference["regime"].astype(str)
    ref_known = ~ref_regime.isin(UNKNOWN_REGIMES + ("failed",))
    known = ~regime.isin(UNKNOWN_REGIMES + ("failed",))
    # From a branch the question is the side; from rest (sign 0) a symmetric LCO has sign 0
    # too, so there the regime must match as well.
    on_branch = xr.where(sign == ref_sign, 0, xr.where(sign == -ref_sign, 1, 2))
    from_rest = xr.where((sign == 0) & (regime == ref_regime), 0, 2)
    outcome = xr.where(ref_sign != 0, on_branch, from_rest)
    outcome = xr.where(known & ref_known, outcome, -1).astype(np.int8)
    outcome.attrs = {"units": "1", "long_name": "gust outcome: 1 jumped branch, 0 stayed, 2 settled elsewhere, -1 unknown"}
    ref_sign = ref_sign.astype(np.int8)
    ref_sign.attrs = {"units": "1", "long_name": "settled branch sign without gust"}
    return xr.Dataset({"outcome": outcome, "reference_sign": ref_sign})


# ----------------------------------------------------------------------------- the table
@dataclass
class Row:
    """One row of the reproduction table."""

    result: str
    quantity: str
    paper: str
    ours: str
    stability: str = "not available"
    difference: str = ""
    note: str = ""

    FIELDS = ("result", "quantity", "paper", "ours", "stability", "difference", "note")

    def as_dict(self) -> dict:
        return {name: getattr(self, name) for name in self.FIELDS}


def _fmt(value: float, digits: int = 4) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}g}"


def _difference(ours: float, paper: float, unit: str) -> str:
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return "n/a"
    delta = ours - paper
    relative = f" ({100 * delta / paper:+.1f} %)" if paper else ""
    return f"{delta:+.3g} {unit}{relative}".replace("  ", " ")


#: Farthest sweep speed (m/s) that stands in for a speed the paper names (the sweep's own
#: spacing is 0.5 m/s; a row further away than this would compare different states).
NEAREST_SPEED = 1.0


def _at(summary: xr.Dataset | None, U: float, **selection) -> tuple[xr.Dataset | None, float]:
    """The summary row nearest to speed U (m/s) and the speed used; (None, nan) when the
    summary has no speed within NEAREST_SPEED of U."""
    if summary is None or summary.sizes.get("U", 0) == 0:
        return None, math.nan
    for dim, value in selection.items():
        if dim in summary.dims:
            if value not in summary[dim].values:
                return None, math.nan
            summary = summary.sel({dim: value})
    row = summary.sel(U=U, method="nearest")
    used = float(row["U"].values)
    if abs(used - U) > NEAREST_SPEED:
        return None, math.nan
    return row, used


def chaos_kind(row: xr.Dataset) -> str:
    """Issue 17: which kind a summary row's motion is, in words, with its horizon or lifetime:
    a chaotic attractor as far as the record tells (aperiodic through it), transient chaos
    (aperiodic until it left), or regular; "" for summaries without the verdict."""
    if "aperiodic_until" not in row:
        return ""
    until, regime = float(row["aperiodic_until"]), str(row["regime"].values)
    if regime == "aperiodic":
        return f"chaotic attractor as far as its record tells (no escape within {until:.3g} s)"
    if math.isfinite(until):
        return f"transient chaos (aperiodic until {until:.3g} s, then {regime})"
    return f"regular ({regime})"


def _chaotic_speeds(sources) -> list[str]:
    """Each speed of the first summary that has runs where the motion was aperiodic, with its kind."""
    out = []
    for summary in sources:
        if summary is None or "aperiodic_until" not in summary or summary.sizes.get("U", 0) == 0:
            continue
        rows = summary.sel(branch=1.0) if "branch" in summary.dims and 1.0 in summary["branch"].values else summary
        if "branch" in rows.dims:
            continue
        for U in rows["U"].values:
            row = rows.sel(U=U)
            if math.isfinite(float(row["aperiodic_until"])):
                out.append(f"{float(U):g} m/s {chaos_kind(row)}")
        if out:
            return out
    return out


def _lifetime_kinds(lifetimes: xr.Dataset | None) -> dict[float, str]:
    """``{U: verdict}`` of a lifetimes table (:func:`analysis.response.lifetimes.lifetimes_table`), by speed."""
    if lifetimes is None or "verdict" not in lifetimes:
        return {}
    return {canonical(U): str(v) for U, v in zip(lifetimes["U"].values, lifetimes["verdict"].values)}


def _aperiodic_note(lifetimes: xr.Dataset | None, speeds: Iterable[float]) -> str:
    """The note of a row whose runs sit at speeds that the lifetimes measured as chaotic
    (issue 17): there the state a run ends in is one sample of the aperiodic motion's escape,
    and the cell can change with round-off; empty where no such speed is in the row."""
    if lifetimes is None or "kind" not in lifetimes or not lifetimes.sizes.get("U", 0):
        return ""
    measured = {canonical(float(U)): (str(kind), float(tau)) for U, kind, tau in
                zip(lifetimes["U"].values, lifetimes["kind"].values, lifetimes["lifetime"].values)}
    parts = []
    for U in sorted({canonical(float(u)) for u in speeds if math.isfinite(float(u))}):
        kind, tau = measured.get(U, ("regular", math.nan))  # a speed not measured reads regular, as in the figures
        if kind != "regular":
            parts.append(f"{U:g} m/s {kind}" + (f" (tau = {_fmt(tau, 3)} s)" if math.isfinite(tau) else ""))
    if not parts:
        return ""
    return (f"at {', '.join(parts)} (lifetimes) the state a run ends in is one sample of the aperiodic motion and its "
            "escape, not a number with a numerical error: round-off can change this cell")


def _survivor_exponents(lifetimes: xr.Dataset) -> dict[float, str]:
    """``{U: ", Benettin on survivors ..."}`` where the lifetimes table measured the exponent on
    the runs still aperiodic through the Benettin window (issue 17 §3)."""
    if "survivor_exponent" not in lifetimes:
        return {}
    out = {}
    for U, lam, se, n, pool in zip(lifetimes["U"].values, lifetimes["survivor_exponent"].values,
                                   lifetimes["survivor_exponent_se"].values, lifetimes["survivor_n"].values,
                                   lifetimes["survivor_candidates"].values):
        if math.isfinite(float(lam)):
            spread = f" +- {_fmt(float(se), 2)}" if math.isfinite(float(se)) else ""
            out[canonical(U)] = (f", Benettin on {int(n)} of the {int(pool)} runs aperiodic through its window "
                                 f"{_fmt(float(lam), 3)}{spread} 1/s")
    return out


def _first_at(sources, U: float, **selection) -> tuple[xr.Dataset | None, float]:
    """:func:`_at` in the first summary that has a run near U."""
    for summary in sources:
        row, used = _at(summary, U, **selection)
        if row is not None:
            return row, used
    return None, math.nan


def _missing(result: str, quantity: str, paper: str, U: float) -> "Row":
    return Row(result, quantity, paper, f"no run within {NEAREST_SPEED:g} m/s of {U:g} m/s in the sweeps",
               difference="n/a")


def _speed_text(estimate: SpeedEstimate) -> str:
    if not estimate.found:
        return "not found in the sweep"
    if math.isfinite(estimate.low):
        return f"{estimate.value:.4g} m/s (between {estimate.low:g} and {estimate.high:g}; {estimate.method})"
    return f"{estimate.value:.4g} m/s ({estimate.method})"


def _used(U_used: float, U_wanted: float) -> str:
    return "" if U_used == U_wanted else f" (nearest speed in the sweep: {U_used:g} m/s)"


def _equilibria_speeds(equilibria: xr.Dataset | None) -> dict[str, float]:
    """Bifurcation speeds from issue 5's ``equilibria.nc``: the pitchfork speed of the steady
    continuation (attribute ``pitchfork_speed``), and the Hopf speed and frequency where the
    upper static branch turns unstable: located by bisection when the file was made with
    ``--locate`` (attributes ``hopf_speed``, ``hopf_frequency``, ``restabilisation_speed``,
    ``pitchfork_speed_map``, each to 0.01 m/s), else the middle of the grid's bracket."""
    if equilibria is None:
        return {}
    out: dict[str, float] = {}
    for name in ("pitchfork_speed", "U_s"):
        if name in equilibria.attrs and math.isfinite(float(equilibria.attrs[name])):
            out["pitchfork"] = float(equilibria.attrs[name])
            break
    if "branch" in equilibria.dims and "upper" in equilibria["branch"].values and "stable" in equilibria:
        upper = equilibria.sel(branch="upper")
        stable = np.asarray(upper["stable"].values).astype(int)
        U = np.asarray(upper["U"].values, dtype=float)
        exists = np.isfinite(np.asarray(upper["alpha"].values, dtype=float))
        for i in range(1, U.size):
            if exists[i - 1] and exists[i] and stable[i - 1] == 1 and stable[i] == 0:
                out["hopf"] = 0.5 * (U[i - 1] + U[i])
                out["hopf_bracket_low"], out["hopf_bracket_high"] = float(U[i - 1]), float(U[i])
                if "frequency" in upper:
                    out["hopf_frequency"] = float(np.asarray(upper["frequency"].values)[i, 0])
                break
    # speeds located by bisection (`equilibria --locate`) replace the grid's brackets
    for key, name in (("pitchfork_map", "pitchfork_speed_map"), ("hopf", "hopf_speed"),
                      ("restabilisation", "restabilisation_speed")):
        value = float(equilibria.attrs.get(name, math.nan))
        if math.isfinite(value):
            out[key] = value
            bracket = np.asarray(equilibria.attrs.get(f"{name}_bracket", [math.nan, math.nan]), dtype=float).ravel()
            if bracket.size == 2 and key == "hopf":
                out["hopf_bracket_low"], out["hopf_bracket_high"] = float(bracket[0]), float(bracket[1])
                out["hopf_located"] = 1.0
            frequency = float(equilibria.attrs.get(name.replace("_speed", "_frequency"), math.nan))
            if key == "hopf" and math.isfinite(frequency):
                out["hopf_frequency"] = frequency
    return out


def read_period_doublings(paths: Sequence[str] | None) -> list[dict]:
    """The JSON results of ``python -m analysis floquet --system wing --pd`` (ValueError
    naming a missing or wrong file)."""
    out = []
    for path in paths or ():
        try:
            result = json.loads(Path(path).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ValueError(f"file not found: {path}") from None
        if "period_doubling" not in result:
            raise ValueError(f"{path} holds no period_doubling result (python -m analysis floquet --pd)")
        out.append(result)
    return out


def stability_speeds(equilibria: xr.Dataset | None, period_doubling: Sequence[dict] = ()) -> dict[str, float]:
    """Every speed the stability machinery gives (m/s): from ``equilibria.nc`` (see
    :func:`_equilibria_speeds`) and the period doublings, in order of speed as
    ``period_2`` and ``period_4``."""
    out = _equilibria_speeds(equilibria)
    doublings = sorted(float(d["period_doubling"]["speed"]) for d in period_doubling)
    for key, value in zip(("period_2", "period_4"), doublings):
        out[key] = value
    return out


def _continued_orbit(period_doubling: Sequence[dict], U: float) -> dict | None:
    """The period-1 orbit continued nearest to ``U`` (m/s) by ``floquet --continue-to``
    (within :data:`NEAREST_SPEED`), or None."""
    orbits = [d["continued"] for d in period_doubling if "continued" in d]
    orbits = [o for o in orbits if abs(float(o["U"]) - U) <= NEAREST_SPEED]
    return min(orbits, key=lambda o: abs(float(o["U"]) - U)) if orbits else None


def _orbit_text(orbit: dict, U: float) -> str:
    """The R5 stability cell: the period-1 orbit about the branch, and whether anything reaches it."""
    if "error" in orbit:
        return f"period-1 LCO about the branch not continued to {float(orbit['U']):g} m/s ({orbit['error']})"
    moduli = orbit["multipliers_modulus"]
    leading = complex(orbit["multipliers_real"][0], orbit["multipliers_imag"][0]) if moduli else None
    if leading is None:
        verdict = "multipliers not computed"
    elif orbit["stable"]:
        verdict = f"stable (leading Floquet multiplier {_complex_text(leading)})"
    else:
        verdict = (f"unstable (leading Floquet multiplier {_complex_text(leading)}, |mu| = {abs(leading):.3g}): "
                   f"no initial state settles on it")
    return (f"period-1 LCO about the branch (shooting, continued from the LCO born at U_H): "
            f"{float(orbit['frequency']):.4g} Hz, pitch {orbit['alpha_min']:.3g} to {orbit['alpha_max']:.3g} rad, "
            f"{verdict}{_used(float(orbit['U']), U)}")


def _complex_text(mu: complex) -> str:
    return f"{mu.real:.3g}" if abs(mu.imag) < 1e-12 else f"{mu.real:.3g}{mu.imag:+.3g}i"


def _equilibrium_at(equilibria: xr.Dataset | None, U: float) -> str:
    """The upper static equilibrium nearest to U, in words, for the R3/R8 rows."""
    if equilibria is None or "branch" not in equilibria.dims or "upper" not in equilibria["branch"].values:
        return "not available"
    row = equilibria.sel(branch="upper").sel(U=U, method="nearest")
    if abs(float(row["U"]) - U) > NEAREST_SPEED:
        return f"no equilibrium computed within {NEAREST_SPEED:g} m/s of {U:g} m/s"
    alpha, h = float(row["alpha"]), float(row["h"])
    if not math.isfinite(alpha):
        return f"no upper equilibrium at {float(row['U']):g} m/s"
    flag = {1: "stable", 0: "unstable", -1: "stability not computed"}[int(row["stable"])]
    return f"{abs(alpha):.4g} rad / {abs(h):.4g} m, {flag}{_used(float(row['U']), U)}"


def _jumps(gust: xr.Dataset | None, outcomes: xr.Dataset | None, U: float) -> tuple[str, dict[float, int], float]:
    """Outcome per gust amplitude at the sweep speed nearest to U."""
    if gust is None or outcomes is None:
        return "no gust runs", {}, math.nan
    row = outcomes.sel(U=U, method="nearest")
    used = float(row["U"].values)
    if abs(used - U) > NEAREST_SPEED:
        return f"no gust run within {NEAREST_SPEED:g} m/s of {U:g} m/s", {}, math.nan
    amplitudes = [a for a in row["gust_amplitude"].values if a > 0 and int(row["outcome"].sel(gust_amplitude=a)) != -1]
    result = {float(a): int(row["outcome"].sel(gust_amplitude=a)) for a in amplitudes}
    at_rest = int(row["reference_sign"]) == 0
    words = {0: "no lasting effect (back to rest)" if at_rest else "no jump", 1: "jump", 2: "settles elsewhere"}
    text = "; ".join(f"{100 * a:g} %: {words[o]}" for a, o in result.items()) or "no settled gust run"
    return text, result, used


def reproduction_table(
    bifurcation: xr.Dataset,
    dynamics: xr.Dataset | None = None,
    gust: xr.Dataset | None = None,
    stiffness: xr.Dataset | None = None,
    lyapunov: xr.Dataset | None = None,
    equilibria: xr.Dataset | None = None,
    twin_U: float = 27.0,
    period_doubling: Sequence[dict] = (),
    lifetimes: xr.Dataset | None = None,
) -> list[Row]:
    """The rows R1-R14 (MODEL.md §6): paper value, ours from time marching, ours from the
    stability machinery where ``equilibria`` (and ``period_doubling``: the JSON results of
    ``python -m analysis floquet --system wing --pd``) are given, and the difference.
    ``lifetimes`` (:func:`analysis.response.lifetimes.lifetimes_table`) gives R7 each speed's kind
    from its measured lifetimes, in place of the single runs' verdicts. A row that does not
    agree carries its explanation in its note (:func:`explained`)."""
    speeds = bifurcation_speeds(bifurcation, 1.0)
    stability = stability_speeds(equilibria, period_doubling)
    eq_note = "" if equilibria is not None else "stability machinery (issue 5) not run"
    rows: list[Row] = []

    def stab(key: str, paper: float) -> tuple[str, str]:
        if key not in stability:
            return "not available", ""
        return f"{stability[key]:.4g} m/s", _difference(stability[key], paper, "m/s")

    paper = paper_values()
    U_s, U_H = paper["divergence_speed"], paper["hopf_speed"]
    (R3, R8) = ({"U": p["U"], "alpha": p["alpha"], "h": p["h"]} for p in paper["static_points"])
    s_text, s_diff = stab("pitchfork", U_s)
    rows.append(Row("R1", "static (pitchfork) bifurcation speed U_s", f"{U_s:g} m/s", _speed_text(speeds["pitchfork"]),
                    s_text, _difference(speeds["pitchfork"].value, U_s, "m/s") + (f"; stability {s_diff}" if s_diff else ""),
                    f"x_ea is calibrated so that the steady UVLM diverges at {U_s:g} m/s" + (f"; {eq_note}" if eq_note else "")))
    h_text, h_diff = stab("hopf", U_H)
    if "hopf" in stability:
        located = "located to 0.01 m/s, " if stability.get("hopf_located") else ""
        h_text = (f"{stability['hopf']:.4g} m/s ({located}upper branch stable at {stability['hopf_bracket_low']:.6g}, "
                  f"unstable at {stability['hopf_bracket_high']:.6g})")
        if "hopf_frequency" in stability:
            h_text += f", {stability['hopf_frequency']:.4g} Hz"
    rows.append(Row("R2", "Hopf speed U_H of the static branches", f"{U_H:g} m/s", _speed_text(speeds["hopf"]), h_text,
                    _difference(speeds["hopf"].value, U_H, "m/s") + (f"; stability {h_diff}" if h_diff else ""),
                    "both branches are in bifurcation.nc (branch = +1, -1)"))

    row, used = _at(bifurcation, R3["U"], branch=1.0)
    r3_title, r3_paper = f"mean pitch / plunge magnitude at {R3['U']:g} m/s", f"{R3['alpha']:g} rad / {R3['h']:g} m"
    if row is None:
        rows.append(_missing("R3", r3_title, r3_paper, R3["U"]))
    else:
        a, h = abs(float(row["mean_alpha"])), abs(float(row["mean_h"]))
        rows.append(Row("R3", r3_title, r3_paper,
                        f"{_fmt(a)} rad / {_fmt(h)} m ({row['regime'].values}){_used(used, R3['U'])}",
                        _equilibrium_at(equilibria, R3["U"]),
                        f"{_difference(a, R3['alpha'], 'rad')} / {_difference(h, R3['h'], 'm')}",
                        "the plunge magnitude needs S C_La ~ 0.95 m2 (MODEL.md §6); expect the largest gap there"))

    upper = _branch_rows(bifurcation, 1.0)
    if speeds["hopf"].found:
        past = upper.where((upper["U"] > speeds["hopf"].value) & (upper["U"] <= 25.0) & (upper["branch_sign"] != 0), drop=True)
        past = past.where(np.isfinite(past["mean_alpha"]), drop=True) if past.sizes.get("U", 0) else past
        if past.sizes.get("U", 0) >= 2:
            Us = past["U"].values
            slope_a = float(np.polyfit(Us, np.abs(past["mean_alpha"].values), 1)[0])
            slope_h = float(np.polyfit(Us, np.abs(past["mean_h"].values), 1)[0])
            agrees = slope_a < 0 < slope_h
            rows.append(Row("R4", "beyond U_H: |mean pitch| falls, |mean plunge| rises with U", "trend",
                            f"d|alpha|/dU = {slope_a:+.3g} rad/(m/s), d|h|/dU = {slope_h:+.3g} m/(m/s) over "
                            f"{Us.min():g}-{Us.max():g} m/s", "not available", "agrees" if agrees else "differs"))
        else:
            rows.append(Row("R4", "beyond U_H: |mean pitch| falls, |mean plunge| rises with U", "trend",
                            "fewer than 2 settled points between U_H and 25 m/s", difference="n/a"))
    else:
        rows.append(Row("R4", "beyond U_H: |mean pitch| falls, |mean plunge| rises with U", "trend",
                        "no Hopf bifurcation found in the sweep", difference="n/a"))

    sources = (dynamics, bifurcation)  # the long runs first
    row, used = _first_at(sources, 24.0, branch=1.0)
    if row is None:
        rows.append(_missing("R5", "24 m/s: period-1 LCO, dominant frequency with harmonics",
                             f"period-1, {paper['hopf_frequency']:g} Hz", 24.0))
    else:
        f = float(row["frequency"])
        levels = ", ".join(f"{k} {float(row[v]):.3g} dB" for k, v in (("2f", "level_2f"), ("3f", "level_3f"))
                           if math.isfinite(float(row[v])))
        f_text = "not available"
        if "hopf_frequency" in stability:
            f_text = f"Hopf frequency {stability['hopf_frequency']:.4g} Hz"
        orbit = _continued_orbit(period_doubling, 24.0)
        if orbit is not None:
            f_text = _orbit_text(orbit, 24.0) + "; " + f_text
        rows.append(Row("R5", "24 m/s: period-1 LCO, dominant frequency with harmonics",
                        f"period-1, {paper['hopf_frequency']:g} Hz",
                        f"{row['regime'].values}, {_fmt(f)} Hz{'; ' + levels if levels else ''}{_used(used, 24.0)}",
                        f_text, _difference(f, paper["hopf_frequency"], "Hz")))
    for U, paper_k in ((paper["period_doubling_speed"], 2), (paper["period_four_speed"], 4)):
        row, used = _first_at(sources, U, branch=1.0)
        if row is None:
            rows.append(_missing("R6", f"period at {U:g} m/s", f"period {paper_k}", U))
            continue
        k = int(row["period_number"])
        key = "period_2" if paper_k == 2 else "period_4"
        stab_text = (f"onset {stability[key]:.5g} m/s (Floquet multiplier through -1)" if key in stability
                     else "not available")
        rows.append(Row("R6", f"period at {U:g} m/s (first period-{paper_k} speed)", f"period {paper_k}",
                        f"{row['regime'].values}{_used(used, U)}; first period-{paper_k} speed: {_speed_text(speeds[key])}",
                        stab_text, "agrees" if k == paper_k else "differs"))
    if lyapunov is not None and lyapunov.sizes.get("U", 0) and "exponent" in lyapunov:
        lrow = lyapunov.sel(U=twin_U, method="nearest")
        lam, err = float(lrow["exponent"]), float(lrow["uncertainty"])
        benettin_text = ""
        if "benettin_exponent" in lyapunov and math.isfinite(float(lrow["benettin_exponent"])):
            benettin_text = (f"; Benettin (renormalised twin) {_fmt(float(lrow['benettin_exponent']), 3)} +- "
                             f"{_fmt(float(lrow['benettin_standard_error']), 2)} 1/s")
        used = float(lrow["U"])
        regime_text = ""
        row, _ = _first_at(sources, used, branch=1.0)
        measured = _lifetime_kinds(lifetimes)
        if row is not None:
            regime_text = f"; regime {row['regime'].values}, 0-1 K = {_fmt(float(row['zero_one_K']), 3)}"
            kind = measured.get(canonical(used)) or chaos_kind(row)
            if kind:
                regime_text += f"; in this model: {kind}"
        if measured:
            on_survivors = _survivor_exponents(lifetimes)
            regime_text += "; lifetimes (N runs from the aperiodic set): " + "; ".join(
                f"{U:g} m/s {words}{on_survivors.get(U, '')}" for U, words in measured.items())
        else:
            chaotic = _chaotic_speeds(sources)
            if chaotic:
                regime_text += "; speeds with aperiodic motion: " + "; ".join(chaotic)
        if "benettin_aperiodic_through_window" in lyapunov and math.isfinite(float(lrow.get("benettin_exponent", math.nan))):
            benettin_text += (" (its trajectory still aperiodic through the window)"
                              if int(lrow["benettin_aperiodic_through_window"]) == 1 else
                              " (its trajectory settled inside the window: not an aperiodic set's exponent)")
        window = (f" over {float(lrow['t_start']):.3g}-{float(lrow['t_end']):.3g} s"
                  if math.isfinite(lam) else f" ({lrow['note'].values})")
        rows.append(Row("R7", f"twin separation from d0 = 1e-6 m at {twin_U:g} m/s grows exponentially", "lambda > 0 (7-15 s)",
                        f"lambda = {_fmt(lam, 3)} +- {_fmt(err, 2)} 1/s{window}{benettin_text}{regime_text}"
                        f"{_used(used, twin_U)}",
                        "not available", "agrees" if math.isfinite(lam) and lam - 2 * err > 0 else "differs"))
    row, used = _at(bifurcation, R8["U"], branch=1.0)
    r8_title, r8_paper = f"{R8['U']:g} m/s: static equilibrium again", f"{R8['alpha']:g} rad / {R8['h']:g} m"
    if row is None:
        rows.append(_missing("R8", r8_title, r8_paper, R8["U"]))
    else:
        a, h = abs(float(row["mean_alpha"])), abs(float(row["mean_h"]))
        rows.append(Row("R8", r8_title, r8_paper,
                        f"{row['regime'].values}: {_fmt(a)} rad / {_fmt(h)} m{_used(used, R8['U'])}",
                        _equilibrium_at(equilibria, R8["U"]) + (
                            f"; the static branches regain stability at {stability['restabilisation']:.4g} m/s"
                            if "restabilisation" in stability else ""),
                        f"{_difference(a, R8['alpha'], 'rad')} / {_difference(h, R8['h'], 'm')}",
                        "which initial states reach it: results/reproduction_basins.md (snakemake basins, docs/basins.md)"))

    outcomes = gust_outcomes(gust) if gust is not None else None
    paper_jumps = {"R9": (19.0, "no lasting effect (5, 8, 10 %)", {0.05: 0, 0.08: 0, 0.10: 0}),
                   "R10": (21.0, "jump only near 13 % (5, 10 %: no jump)", {0.05: 0, 0.10: 0, 0.13: 1}),
                   "R11": (22.0, "jump at about 10 % (5, 8 %: no jump)", {0.05: 0, 0.08: 0, 0.10: 1})}
    for result, (U, paper_text, expected) in paper_jumps.items():
        text, got, used = _jumps(gust, outcomes, U)
        compared = [a for a in expected if a in got]
        # R9 asks for no lasting effect (outcome 0 exactly); R10 and R11 only whether it jumps
        agree = compared and all(got[a] == expected[a] if result == "R9" else (got[a] == 1) == (expected[a] == 1)
                                 for a in compared)
        rows.append(Row(result, f"gust at {U:g} m/s", paper_text, text + _used(used, U), "not available",
                        ("agrees" if agree else "differs") if compared else "n/a"))
    smallest = {}
    for U in (22.0, 24.0):
        _, got, used = _jumps(gust, outcomes, U)
        jumping = [a for a, o in got.items() if o == 1]
        smallest[U] = (min(jumping) if jumping else math.nan, used)
    s22, s24 = smallest[22.0][0], smallest[24.0][0]
    rows.append(Row("R12", "gust at 24 m/s jumps at lower amplitudes than at 22 m/s", "3, 5, 10 %: lower than 22 m/s",
                    f"smallest jumping amplitude: 24 m/s {_fmt(100 * s24, 3)} %, 22 m/s {_fmt(100 * s22, 3)} %",
                    "not available",
                    "n/a (no jump at either speed)" if not (math.isfinite(s24) or math.isfinite(s22)) else
                    "agrees" if math.isfinite(s24) and (not math.isfinite(s22) or s24 < s22) else "differs",
                    _aperiodic_note(lifetimes, [smallest[22.0][1], smallest[24.0][1]])))
    if gust is not None:
        regime = gust["period_number"].astype(int)
        reference = regime.sel(gust_amplitude=0.0)
        known = ~gust["regime"].astype(str).isin(UNKNOWN_REGIMES + ("failed",)) & (gust["gust_amplitude"] > 0)
        same = int(((regime == reference) & known).sum())
        total = int(known.sum())
        rows.append(Row("R13", "a gust changes mean values, not the regime", "trend",
                        f"{same} of {total} settled gust runs keep the no-gust period number", "not available",
                        "agrees" if total and same == total else "differs" if total else "n/a",
                        "; ".join(filter(None, ["a branch jump keeps the regime (mirror image)",
                                                _aperiodic_note(lifetimes, gust["U"].values)]))))

    if stiffness is not None and "k_alpha2" in stiffness.dims and stiffness.sizes["k_alpha2"] >= 2:
        parts, verdicts, magnitudes = [], [], {}
        for U in stiffness["U"].values:
            srow = stiffness.sel(U=U)
            k = srow["k_alpha2"].values
            mean = np.abs(srow["mean_alpha"].values)
            amplitude = 0.5 * (srow["alpha_max"].values - srow["alpha_min"].values)
            ok = np.isfinite(mean)
            if ok.sum() < 2:
                parts.append(f"{U:g} m/s: too few settled runs")
                continue
            slope_mean = float(np.polyfit(k[ok], mean[ok], 1)[0])
            okA = np.isfinite(amplitude)
            slope_amp = float(np.polyfit(k[okA], amplitude[okA], 1)[0]) if okA.sum() >= 2 else math.nan
            magnitudes[float(U)] = float(np.nanmax(mean) - np.nanmin(mean))
            verdicts.append(slope_mean < 0 and (not math.isfinite(slope_amp) or slope_amp <= 0))
            parts.append(f"{U:g} m/s: d|alpha_s|/dk = {slope_mean:+.3g}, dA/dk = {_fmt(slope_amp, 3)} rad/(N m rad-3)")
        more = ""
        if 22.0 in magnitudes and 24.0 in magnitudes:
            larger = 24.0 if magnitudes[24.0] > magnitudes[22.0] else 22.0
            more = f"; the change is larger at {larger:g} m/s"
        rows.append(Row("R14", "larger k_alpha2 lowers static deflections and LCO amplitudes, more at 24 than 22 m/s",
                        "trend", "; ".join(parts) + more, "not available",
                        "agrees" if verdicts and all(verdicts) and "larger at 24" in more else "differs",
                        _aperiodic_note(lifetimes, stiffness["U"].values)))
    return explained(rows)


def read_table(path: str | Path) -> list[Row]:
    """The rows of a reproduction CSV (:func:`write_table`), e.g. another reading's full run."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"file not found: {path} (a results/reproduction.csv of another reading's full run)")
    with open(path, newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        if reader.fieldnames is None or tuple(reader.fieldnames) != Row.FIELDS:
            raise ValueError(f"{path} is not a reproduction table: columns {reader.fieldnames}, expected {Row.FIELDS}")
        return [Row(**entry) for entry in reader]


def matching_row(row: Row, occurrence: int, others: Sequence[Row]) -> Row | None:
    """The row of ``others`` that answers the same result as ``row``: the same result and
    quantity, else the ``occurrence``-th row (from 0) with the same result (a quantity that
    names another speed), else None."""
    same = [o for o in others if o.result == row.result]
    exact = [o for o in same if o.quantity == row.quantity]
    if exact:
        return exact[0]
    return same[occurrence] if occurrence < len(same) else None


def write_table(rows: Iterable[Row], csv_path: str | Path, md_path: str | Path, *, header: str = "",
                label: str = "ours", compare: dict[str, Sequence[Row]] | None = None) -> None:
    """Write the rows as CSV (one column per field) and as a Markdown table. ``label`` names
    this run's reading in the Markdown's column titles; ``compare`` (label -> rows of other
    readings, :func:`read_table`) adds each one's time-marching and stability columns beside
    this run's, row by row (:func:`matching_row`). The CSV holds this run's rows only."""
    rows = list(rows)
    compare = dict(compare or {})
    with atomic_path(csv_path) as partial, open(partial, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=Row.FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow(row.as_dict())
    titles = ["#", "what", "paper", f"{label} (time marching)", f"{label} (stability)"]
    for other in compare:
        titles += [f"{other} (time marching)", f"{other} (stability)"]
    titles += [f"difference ({label})" if compare else "difference", "note"]
    lines = [header.rstrip() + "\n" if header else "", "| " + " | ".join(titles) + " |",
             "|" + "---|" * len(titles)]
    seen: dict[str, int] = {}
    for row in rows:
        occurrence = seen.get(row.result, 0)
        seen[row.result] = occurrence + 1
        values = [row.result, row.quantity, row.paper, row.ours, row.stability]
        for other_rows in compare.values():
            match = matching_row(row, occurrence, other_rows)
            values += [match.ours, match.stability] if match is not None else ["n/a", "n/a"]
        values += [row.difference, row.note]
        cells = [str(v).replace("|", "\\|").replace("\n", " ") for v in values]
        lines.append("| " + " | ".join(cells) + " |")
    write_text(md_path, "\n".join(line for line in lines if line is not None) + "\n")


def plan_to_json(plan: dict) -> str:
    """The refinement plan as JSON (NaN-free)."""
    return json.dumps(plan, indent=1, sort_keys=True)


# ----------------------------------------------------------------------------- command line
def read_equilibria(path: str | Path) -> xr.Dataset:
    """An equilibria file (``python -m analysis equilibria``), read whole; another file is
    refused naming it (:func:`solver.io.read_dataset`)."""
    return read_dataset(path, "equilibrium branches (python -m analysis equilibria)", variables=("stable",),
                        dims=("U", "branch"))


def read_lyapunov_table(path: str | Path) -> xr.Dataset:
    """A Lyapunov table (:func:`lyapunov_table`, ``python -m analysis lyapunov-table``), read whole."""
    return read_dataset(path, "a Lyapunov table (python -m analysis lyapunov-table)", dims=("U",))


def read_lifetimes(path: str | Path) -> xr.Dataset:
    """One speed's lifetimes (``python -m analysis lifetimes``), read whole."""
    return read_dataset(path, "the lifetimes at one speed (python -m analysis lifetimes)", variables=("U", "escaped"))


def read_lifetimes_table(path: str | Path) -> xr.Dataset:
    """The lifetimes over U (``python -m analysis lifetimes-table``), read whole."""
    return read_dataset(path, "a lifetimes table (python -m analysis lifetimes-table)", variables=("kind",), dims=("U",))


def _optional(read, path: str | None, *dims: str) -> xr.Dataset | None:
    return None if path is None else read(path, *dims)


def cmd_plan_refinement(args) -> int:
    """``plan-refinement``: the refinement plan of a coarse bifurcation summary, as JSON."""
    summary = _optional(read_summary, args.summary)
    coarse = read_summary(args.coarse) if args.coarse else summary
    plan = refinement_plan(summary, coarse["U"].values, args.step, args.round)
    write_text(args.out, plan_to_json(plan) + "\n")
    located = sum(b["located"] for b in plan["boundaries"])
    print(f"wrote {args.out}: round {args.round}, {len(plan['refine'])} points to add, {len(plan['extend'])} runs "
          f"to lengthen, {located} of {len(plan['boundaries'])} boundaries located to {args.step:g} m/s",
          file=__import__("sys").stderr)
    return 0


def cmd_plan_lifetimes(args) -> int:
    """``plan-lifetimes``: the speeds of the lifetimes measurement, as JSON."""
    summary = _optional(read_summary, args.summary)
    plan = (lifetimes_plan(summary, args.also or []) if summary is not None else
            {"U": sorted({canonical(U) for U in args.also or []}), "from_sweep": [],
             "also": sorted({canonical(U) for U in args.also or []}), "branch": 1.0})
    write_text(args.out, plan_to_json(plan) + "\n")
    print(f"wrote {args.out}: {len(plan['U'])} speeds ({len(plan['from_sweep'])} irregular in the sweep)",
          file=__import__("sys").stderr)
    return 0


def cmd_lifetimes_table(args) -> int:
    """``lifetimes-table``: the lifetimes of many speeds over U (none: a table of zero speeds)."""
    table = lifetimes_table([read_lifetimes(path) for path in args.lifetimes or []])
    table.attrs.update(provenance(parameters={"lifetimes": list(args.lifetimes or [])}))
    write_dataset(table, args.out)
    print(f"wrote {args.out}: {table.sizes['U']} speeds", file=__import__("sys").stderr)
    return 0


def lyapunov_table(pairs: Sequence[tuple[str, str]] = (), benettin: Sequence[str] = ()) -> xr.Dataset:
    """``results/analysis/lyapunov.nc``: over ``U``, the twin-separation exponent of the run
    pairs (:func:`separation_table`: ``exponent``, ``uncertainty``, ...) and Benettin's
    exponent from ``python -m analysis lyapunov --model wing --out`` files
    (``benettin_exponent``, ``benettin_std``, ...), outer-joined on ``U`` (NaN where one of
    the two was not computed)."""
    if not pairs and not benettin:
        raise ValueError("give run pairs (--pairs) or Benettin files (--benettin), or both")
    for path in [p for pair in pairs for p in pair] + list(benettin):
        if not Path(path).is_file():
            raise ValueError(f"file not found: {path}")
    parts = [separation_table(pairs)] if pairs else []
    if benettin:
        rows = [read_dataset(path, "a Benettin exponent (python -m analysis lyapunov --model wing --out)",
                             variables=("benettin_exponent",), dims=("U",)) for path in benettin]
        joined = xr.concat(rows, dim="U", combine_attrs="drop_conflicts").sortby("U")
        if np.unique(joined["U"].values).size != joined.sizes["U"]:
            raise ValueError(f"--benettin files repeat a speed: {joined['U'].values.tolist()}")
        keep = {k: v for k, v in joined.attrs.items() if k.startswith("benettin_")}
        joined.attrs = keep
        parts.append(joined)
    table = xr.merge(parts, join="outer", combine_attrs="override") if len(parts) > 1 else parts[0]
    for name in ("note", "reference", "twin"):
        if name in table:
            table[name] = table[name].fillna("").astype(str)
    table.attrs["title"] = "Largest Lyapunov exponent against the free-stream speed (twin separation, Benettin)"
    return table


def cmd_lyapunov_table(args) -> int:
    """``lyapunov-table``: twin-separation and Benettin exponents over U."""
    pairs_files = args.pairs or []
    if len(pairs_files) % 2:
        raise ValueError(f"--pairs needs REFERENCE TWIN pairs; got {len(pairs_files)} files")
    pairs = list(zip(pairs_files[0::2], pairs_files[1::2]))
    table = lyapunov_table(pairs, args.benettin or [])
    table.attrs.update(provenance(parameters={"pairs": [list(p) for p in pairs], "benettin": list(args.benettin or [])}))
    write_dataset(table, args.out)
    print(f"wrote {args.out}: {table.sizes['U']} speeds", file=__import__("sys").stderr)
    return 0


def cmd_reproduce(args) -> int:
    """``reproduce``: results/reproduction.csv and .md from the aggregates."""
    # the other readings first: a bad --compare is refused before any work
    sources: dict[str, str] = {}
    for entry in args.compare or []:
        name, sep, path = entry.partition("=")
        if not sep or not name or not path:
            raise ValueError(f"--compare takes LABEL=PATH (a reproduction CSV); got {entry!r}")
        if name == args.label or name in sources:
            raise ValueError(f"--compare label {name!r} repeats a column's label; give each reading its own")
        sources[name] = path
    compare = {name: read_table(path) for name, path in sources.items()}
    bifurcation = _optional(read_summary, args.bifurcation)
    doublings = read_period_doublings(args.period_doubling)
    rows = reproduction_table(bifurcation, _optional(read_summary, args.dynamics),
                              _optional(read_summary, args.gust, "gust_amplitude"),
                              _optional(read_summary, args.stiffness, "k_alpha2"),
                              _optional(read_lyapunov_table, args.lyapunov),
                              _optional(read_equilibria, args.equilibria), twin_U=args.twin_U, period_doubling=doublings,
                              lifetimes=_optional(read_lifetimes_table, args.lifetimes))
    readings = "".join(f"; beside it, {name}: {path}" for name, path in sources.items())
    header = ("Reproduction of Ghommem et al. (2012), results R1-R14 of MODEL.md §6. "
              f"Aerodynamic model of the sweep: {bifurcation.attrs.get('aero_model', _aero_of(bifurcation))}. "
              f"This run's reading: {args.label}{readings}. "
              "Made by `python -m analysis reproduce` (the workflow's `reproduction` rule).")
    write_table(rows, args.csv, args.md, header=header, label=args.label, compare=compare)
    print(f"wrote {args.csv} and {args.md}: {len(rows)} rows", file=__import__("sys").stderr)
    return 0


def _aero_of(summary: xr.Dataset) -> str:
    """The aerodynamic model of the runs of a summary (from their stored parameters)."""
    try:
        parameters = np.asarray(summary["parameters"].values).reshape(-1)
        models = {json.loads(str(p)).get("aero", "?") for p in parameters if str(p)}
        return ", ".join(sorted(models)) or "unknown"
    except (KeyError, ValueError):
        return "unknown"


def register(sub, set_help: str) -> None:
    """Add ``plan-refinement``, ``plan-lifetimes``, ``lifetimes-table``, ``lyapunov-table`` and ``reproduce``
    to ``python -m analysis``."""
    p = sub.add_parser("plan-refinement", help="one bisection round of the refinement of a speed sweep: points to "
                       "add between neighbours whose responses differ, runs to lengthen (JSON)")
    p.add_argument("--summary", required=True, metavar="SWEEP.nc", help="summary of the sweep so far, dims U, branch")
    p.add_argument("--coarse", metavar="COARSE.nc", help="summary of the coarse sweep, whose U is the coarse grid "
                   "(default: --summary)")
    p.add_argument("--step", type=float, required=True, help="tolerance of the located boundaries in m/s: the "
                   "spacing of the refinement grid (0: no refinement)")
    p.add_argument("--round", type=int, default=1, help="bisection round, from 1 (round 1 also lengthens the "
                   "unsettled coarse runs)")
    p.add_argument("--out", type=output_path, required=True, metavar="PLAN.json")
    p.set_defaults(func=cmd_plan_refinement)

    p = sub.add_parser("plan-lifetimes", help="speeds at which to measure the lifetimes of chaotic transients: the "
                       "coarse sweep's irregular upper-branch speeds and any named (JSON)")
    p.add_argument("--summary", metavar="COARSE.nc", help="summary with dims U (and branch); omit for --also only")
    p.add_argument("--also", nargs="*", type=float, metavar="U", help="speeds (m/s) to add whatever the sweep found")
    p.add_argument("--out", type=output_path, required=True, metavar="PLAN.json")
    p.set_defaults(func=cmd_plan_lifetimes)

    p = sub.add_parser("lifetimes-table", help="the lifetimes of many speeds (`lifetimes --out` files) over U, with "
                       "each speed's kind: chaotic attractor / transient chaos / regular")
    p.add_argument("--lifetimes", nargs="*", metavar="LIFETIMES_U.nc", help="one file per speed (none: zero speeds)")
    p.add_argument("--out", type=output_path, required=True, metavar="LIFETIMES.nc")
    p.set_defaults(func=cmd_lifetimes_table)

    p = sub.add_parser("lyapunov-table", help="largest Lyapunov exponent (1/s) against U: twin-separation slopes of run "
                       "pairs and Benettin estimates")
    p.add_argument("--pairs", nargs="+", metavar="RUN.nc", help="REFERENCE TWIN [REFERENCE TWIN ...]")
    p.add_argument("--benettin", nargs="+", metavar="LYAPUNOV_U.nc",
                   help="`python -m analysis lyapunov --model wing --out` files, one speed each")
    p.add_argument("--out", type=output_path, required=True, metavar="LYAPUNOV.nc")
    p.set_defaults(func=cmd_lyapunov_table)

    p = sub.add_parser("reproduce", help="the table R1-R14: the paper's values against ours (CSV and Markdown)")
    p.add_argument("--bifurcation", required=True, metavar="BIFURCATION.nc")
    p.add_argument("--dynamics", metavar="DYNAMICS.nc")
    p.add_argument("--gust", metavar="GUST.nc")
    p.add_argument("--stiffness", metavar="STIFFNESS.nc")
    p.add_argument("--lyapunov", metavar="LYAPUNOV.nc")
    p.add_argument("--equilibria", metavar="EQUILIBRIA.nc", help="issue 5's equilibria (optional)")
    p.add_argument("--twin-U", type=float, default=27.0, help="speed of the twin runs of R7 in m/s (default 27)")
    p.add_argument("--lifetimes", metavar="LIFETIMES.nc",
                   help="`lifetimes-table` output: R7 names each speed's kind from its lifetimes (optional)")
    p.add_argument("--period-doubling", nargs="+", metavar="PD.json",
                   help="period-doubling speeds from `python -m analysis floquet --system wing --pd` (optional)")
    p.add_argument("--label", default="ours", help="this run's reading, in the column titles (default ours)")
    p.add_argument("--compare", action="append", metavar="LABEL=TABLE.csv",
                   help="another reading's reproduction CSV (its own full run), shown beside this one; repeatable")
    p.add_argument("--csv", type=output_path, required=True, metavar="TABLE.csv")
    p.add_argument("--md", type=output_path, required=True, metavar="TABLE.md")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help + " (recorded only)")
    p.set_defaults(func=cmd_reproduce)
