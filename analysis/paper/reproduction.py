"""The reproduction table: the paper's results R1-R14 (docs/model.md) against ours, one row
function per result behind one table of rows (:data:`ROWS`).

Each row function reads the measured evidence (:class:`Evidence`: the workflow's aggregates
``results/analysis/*.nc``, the equilibria, the period doublings, the lifetimes), fills the
row's cells and computes its verdict from those cells by the row's rule. The rules are data,
beside the paper's values (``analysis/paper/paper.yaml``, key ``rows``: the paper's claim in its
own words, the figure it rests on, the rule); every row prints its rule in its note, so a reader
checks the verdict against the row it stands in. A verdict is one of :data:`~analysis.paper.table.VERDICTS`:
``agrees``, ``agrees in kind at another speed (...)``, ``differs`` or ``not judged (...)``.

Units: speeds m/s, angles rad, plunge m (positive down; the paper's static values are
magnitudes), frequencies Hz, exponents 1/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache, cached_property
from importlib import resources
from typing import Callable, Iterable, Sequence

import numpy as np
import xarray as xr

from solver.io import canonical
from solver.parameters import load_yaml

from ..response.damping import SpeedEstimate, flutter_onset
from .evidence import gust_outcomes, stability_speeds
from .speeds import UNKNOWN_REGIMES, bifurcation_speeds, branch_rows
from .table import Row

__all__ = [
    "NEAREST_SPEED",
    "ROWS",
    "Evidence",
    "chaos_kind",
    "explained",
    "explanations",
    "paper_values",
    "reproduction_table",
    "row_rule",
]

#: Farthest sweep speed (m/s) that stands in for a speed the paper names (the sweep's own
#: spacing is 0.5 m/s; a row further away than this would compare different states).
NEAREST_SPEED = 1.0


@cache
def paper_values() -> dict:
    """The paper's numbers and each row's rule (``analysis/paper/paper.yaml``)."""
    return load_yaml(resources.files("analysis.paper").joinpath("paper.yaml").read_text(encoding="utf-8"))


def row_rule(result: str) -> dict:
    """``{"claim", "figure", "rule", ...}`` of one result (``R1``-``R14``) from ``paper.yaml``."""
    rules = paper_values()["rows"]
    if result not in rules:
        raise ValueError(f"no rule for result {result!r} in analysis/paper/paper.yaml; rows are {sorted(rules)}")
    return rules[result]


@cache
def explanations() -> dict[str, str]:
    """Row -> the sentence that explains its difference from the paper
    (``analysis/paper/explanations.yaml``: what the readings study measured)."""
    data = load_yaml(resources.files("analysis.paper").joinpath("explanations.yaml").read_text(encoding="utf-8"))
    return {str(key): " ".join(str(value).split()) for key, value in (data or {}).items()}


def explained(rows: list[Row]) -> list[Row]:
    """``rows`` with each non-agreeing row's explanation (:func:`explanations`) added to its
    note; a row whose verdict is "agrees" is left as it is."""
    sentences = explanations()
    for row in rows:
        if row.verdict != "agrees" and row.result in sentences:
            row.note = "; ".join(filter(None, [row.note, sentences[row.result]]))
    return rows


# ----------------------------------------------------------------------------- verdict words
def _in_kind(where: str) -> str:
    return f"agrees in kind at another speed ({where})"


def _not_judged(why: str) -> str:
    return f"not judged ({why})"


def _agrees(condition: bool) -> str:
    return "agrees" if condition else "differs"


# ----------------------------------------------------------------------------- the evidence
@dataclass
class Evidence:
    """What the table reads: the sweep summaries (``bifurcation`` dims U, branch; ``dynamics``;
    ``gust`` with gust_amplitude; ``stiffness`` with k_alpha2), the Lyapunov and lifetimes
    tables, the equilibria, the period-doubling JSON results and the speed of the twin runs
    (m/s). Any but ``bifurcation`` may be missing (None, or empty)."""

    bifurcation: xr.Dataset
    dynamics: xr.Dataset | None = None
    gust: xr.Dataset | None = None
    stiffness: xr.Dataset | None = None
    lyapunov: xr.Dataset | None = None
    equilibria: xr.Dataset | None = None
    twin_U: float = 27.0
    period_doubling: Sequence[dict] = ()
    lifetimes: xr.Dataset | None = None

    @cached_property
    def speeds(self) -> dict[str, SpeedEstimate]:
        """Bifurcation speeds of the upper branch by time marching."""
        return bifurcation_speeds(self.bifurcation, 1.0)

    @cached_property
    def onset(self) -> SpeedEstimate:
        """The flutter onset of the upper branch from the damping trend of its runs."""
        return flutter_onset(self.bifurcation, 1.0)

    @cached_property
    def stability(self) -> dict[str, float]:
        """Speeds of the stability machinery."""
        return stability_speeds(self.equilibria, self.period_doubling)

    @cached_property
    def outcomes(self) -> xr.Dataset | None:
        """Gust outcomes per (U, gust_amplitude)."""
        return gust_outcomes(self.gust) if self.gust is not None else None

    @property
    def sources(self) -> tuple[xr.Dataset | None, xr.Dataset]:
        """The long runs first, then the bifurcation sweep."""
        return self.dynamics, self.bifurcation

    @cached_property
    def lifetime_kinds(self) -> dict[float, str]:
        """``{U: kind}`` of the lifetimes table (chaotic attractor / transient chaos / regular)."""
        lt = self.lifetimes
        if lt is None or "kind" not in lt or not lt.sizes.get("U", 0):
            return {}
        return {canonical(U): str(k) for U, k in zip(lt["U"].values, lt["kind"].values)}


# ----------------------------------------------------------------------------- formatting
def _fmt(value: float, digits: int = 4) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}g}"


def _difference(ours: float, paper: float, unit: str) -> str:
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return "n/a"
    delta = ours - paper
    relative = f" ({100 * delta / paper:+.1f} %)" if paper else ""
    return f"{delta:+.3g} {unit}{relative}".replace("  ", " ")


def _used(U_used: float, U_wanted: float) -> str:
    return "" if U_used == U_wanted else f" (nearest speed in the sweep: {U_used:g} m/s)"


def _speed_text(estimate: SpeedEstimate) -> str:
    if not estimate.found:
        return "not found in the sweep"
    if math.isfinite(estimate.low):
        return f"{estimate.value:.4g} m/s (between {estimate.low:g} and {estimate.high:g}; {estimate.method})"
    return f"{estimate.value:.4g} m/s ({estimate.method})"


def _complex_text(mu: complex) -> str:
    return f"{mu.real:.3g}" if abs(mu.imag) < 1e-12 else f"{mu.real:.3g}{mu.imag:+.3g}i"


def _missing(result: str, quantity: str, paper: str, U: float) -> Row:
    return Row(result, quantity, paper, f"no run within {NEAREST_SPEED:g} m/s of {U:g} m/s in the sweeps",
               difference="n/a", verdict=_not_judged(f"no run near {U:g} m/s"))


# ----------------------------------------------------------------------------- reading the summaries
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


def _first_at(sources, U: float, **selection) -> tuple[xr.Dataset | None, float]:
    """:func:`_at` in the first summary that has a run near U."""
    for summary in sources:
        row, used = _at(summary, U, **selection)
        if row is not None:
            return row, used
    return None, math.nan


def _settled(row: xr.Dataset) -> bool:
    return str(row["regime"].values) not in UNKNOWN_REGIMES + ("failed",)


def _about_branch(row: xr.Dataset) -> bool:
    """The run settled about a static branch (its mean pitch off zero), not about zero."""
    return int(row["branch_sign"].values) != 0


def chaos_kind(row: xr.Dataset) -> str:
    """Which kind a summary row's motion is, in words, with its horizon or lifetime: a chaotic
    attractor as far as the record tells (aperiodic through it), transient chaos (aperiodic
    until it left), or regular; "" for summaries without the verdict."""
    if "aperiodic_until" not in row:
        return ""
    until, regime = float(row["aperiodic_until"]), str(row["regime"].values)
    if regime == "aperiodic":
        return f"chaotic attractor as far as its record tells (no escape within {until:.3g} s)"
    if math.isfinite(until):
        return f"transient chaos (aperiodic until {until:.3g} s, then {regime})"
    return f"regular ({regime})"


def _lifetime_words(lifetimes: xr.Dataset | None) -> dict[float, str]:
    """``{U: verdict in words}`` of a lifetimes table, by speed."""
    if lifetimes is None or "verdict" not in lifetimes:
        return {}
    return {canonical(U): str(v) for U, v in zip(lifetimes["U"].values, lifetimes["verdict"].values)}


def _survivor_exponents(lifetimes: xr.Dataset) -> dict[float, tuple[float, float, str]]:
    """``{U: (exponent, standard error, words)}`` where the lifetimes table measured Benettin's
    exponent on the runs still aperiodic through its window."""
    if "survivor_exponent" not in lifetimes:
        return {}
    out = {}
    for U, lam, se, n, pool in zip(lifetimes["U"].values, lifetimes["survivor_exponent"].values,
                                   lifetimes["survivor_exponent_se"].values, lifetimes["survivor_n"].values,
                                   lifetimes["survivor_candidates"].values):
        if math.isfinite(float(lam)):
            spread = f" +- {_fmt(float(se), 2)}" if math.isfinite(float(se)) else ""
            out[canonical(U)] = (float(lam), float(se), f", Benettin on {int(n)} of the {int(pool)} runs aperiodic "
                                                        f"through its window {_fmt(float(lam), 3)}{spread} 1/s")
    return out


def _aperiodic_note(lifetimes: xr.Dataset | None, speeds: Iterable[float]) -> str:
    """The note of a row whose runs sit at speeds that the lifetimes measured as chaotic: there
    the state a run ends in is one sample of the aperiodic motion and its escape, and the cell
    can change with round-off; empty where no such speed is in the row."""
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


def _jumps(ev: Evidence, U: float) -> tuple[str, dict[float, int], float]:
    """Outcome per gust amplitude at the sweep speed nearest to U: the words, ``{amplitude:
    outcome}`` of the settled runs (1 jumped, 0 stayed, 2 settled elsewhere) and the speed used."""
    if ev.gust is None or ev.outcomes is None:
        return "no gust runs", {}, math.nan
    row = ev.outcomes.sel(U=U, method="nearest")
    used = float(row["U"].values)
    if abs(used - U) > NEAREST_SPEED:
        return f"no gust run within {NEAREST_SPEED:g} m/s of {U:g} m/s", {}, math.nan
    amplitudes = [a for a in row["gust_amplitude"].values if a > 0 and int(row["outcome"].sel(gust_amplitude=a)) != -1]
    result = {float(a): int(row["outcome"].sel(gust_amplitude=a)) for a in amplitudes}
    at_rest = int(row["reference_sign"]) == 0
    words = {0: "no lasting effect (back to rest)" if at_rest else "no jump", 1: "jump", 2: "settles elsewhere"}
    text = "; ".join(f"{100 * a:g} %: {words[o]}" for a, o in result.items()) or "no settled gust run"
    return text, result, used


def _slope(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Least-squares slope of y against x and its standard error (NaN with fewer than 3 points)."""
    if x.size < 2:
        return math.nan, math.nan
    if x.size < 3:
        return float(np.polyfit(x, y, 1)[0]), math.nan
    coefficients, covariance = np.polyfit(x, y, 1, cov="unscaled")
    residual = y - np.polyval(coefficients, x)
    variance = float(residual @ residual) / (x.size - 2)
    return float(coefficients[0]), math.sqrt(max(variance * float(covariance[0, 0]), 0.0))


def _trend(slope: float, error: float) -> int:
    """+1 / -1 for a slope beyond twice its standard error, 0 within it or unmeasured."""
    if not (math.isfinite(slope) and math.isfinite(error)) or abs(slope) <= 2 * error:
        return 0
    return 1 if slope > 0 else -1


# ----------------------------------------------------------------------------- one function per row
def row_pitchfork(ev: Evidence) -> list[Row]:
    """R1: the static (pitchfork) bifurcation speed."""
    U_s, tolerance = paper_values()["divergence_speed"], row_rule("R1")["tolerance"]
    marched = ev.speeds["pitchfork"]
    stable = ev.stability.get("pitchfork", math.nan)
    judged = stable if math.isfinite(stable) else marched.value
    difference = _difference(marched.value, U_s, "m/s")
    if math.isfinite(stable):
        difference += f"; stability {_difference(stable, U_s, 'm/s')}"
    verdict = _agrees(abs(judged - U_s) <= tolerance) if math.isfinite(judged) else _not_judged("no pitchfork found")
    note = f"x_ea is calibrated so that the steady UVLM diverges at {U_s:g} m/s"
    if ev.equilibria is None:
        note += "; stability machinery not run"
    return [Row("R1", "static (pitchfork) bifurcation speed U_s", f"{U_s:g} m/s", _speed_text(marched),
                f"{stable:.4g} m/s" if math.isfinite(stable) else "not available", difference, verdict, note)]


def _hopf_text(stability: dict[str, float]) -> str:
    located = "located to 0.01 m/s, " if stability.get("hopf_located") else ""
    text = (f"{stability['hopf']:.4g} m/s ({located}upper branch stable at {stability['hopf_bracket_low']:.6g}, "
            f"unstable at {stability['hopf_bracket_high']:.6g})")
    if "hopf_frequency" in stability:
        text += f", {stability['hopf_frequency']:.4g} Hz"
    return text


#: Largest relative gap between the time-marched flutter onset and the eigenvalues' Hopf speed
#: that counts as the two methods agreeing: the onset's own 95 % interval on the default sweep is
#: about 0.01 % wide, so 0.5 % leaves room for the grid of speeds it is fitted on.
ONSET_AGREEMENT = 0.005


def _onset_text(onset: SpeedEstimate, labels: SpeedEstimate) -> str:
    """R2's time-marching cell: the damping trend's zero, then the bracket of the regime labels."""
    bracket = f"regimes change between {labels.low:g} and {labels.high:g} m/s" if math.isfinite(labels.low) else ""
    if not onset.found:
        return "; ".join(filter(None, [f"damping trend {onset.method}", bracket]))
    return "; ".join(filter(None, [f"{onset.value:.4g} m/s (zero of the damping trend, 95 % {onset.low:.5g}-"
                                   f"{onset.high:.5g}; {onset.method})", bracket]))


def row_hopf(ev: Evidence) -> list[Row]:
    """R2: the Hopf speed of the static branches."""
    U_H, tolerance = paper_values()["hopf_speed"], row_rule("R2")["tolerance"]
    onset = ev.onset
    marched = onset.value if onset.found else ev.speeds["hopf"].value
    stable = ev.stability.get("hopf", math.nan)
    judged = stable if math.isfinite(stable) else marched
    difference = _difference(marched, U_H, "m/s")
    note = "both branches are in bifurcation.nc (branch = +1, -1)"
    if math.isfinite(stable):
        difference += f"; stability {_difference(stable, U_H, 'm/s')}"
        if onset.found:
            gap = (onset.value - stable) / stable
            note += (f"; the damping trend's zero against the eigenvalues: {100 * gap:+.2f} % "
                     f"({'within' if abs(gap) <= ONSET_AGREEMENT else 'beyond'} {100 * ONSET_AGREEMENT:g} %)")
    verdict = _agrees(abs(judged - U_H) <= tolerance) if math.isfinite(judged) else _not_judged("no Hopf found")
    return [Row("R2", "Hopf speed U_H of the static branches", f"{U_H:g} m/s", _onset_text(onset, ev.speeds["hopf"]),
                _hopf_text(ev.stability) if math.isfinite(stable) else "not available", difference, verdict, note)]


def row_oscillation_at_22(ev: Evidence) -> list[Row]:
    """R3: the mean pitch and plunge of the oscillation at 22 m/s."""
    point, rule = paper_values()["static_points"][0], row_rule("R3")
    title, paper = f"mean pitch / plunge magnitude at {point['U']:g} m/s", f"{point['alpha']:g} rad / {point['h']:g} m"
    row, used = _at(ev.bifurcation, point["U"], branch=1.0)
    if row is None:
        return [_missing("R3", title, paper, point["U"])]
    a, h = abs(float(row["mean_alpha"])), abs(float(row["mean_h"]))
    if not _settled(row):
        verdict = _not_judged(f"the run is {row['regime'].values}")
    else:
        oscillates = int(row["period_number"]) != 0 and _about_branch(row)
        verdict = _agrees(oscillates and abs(a - point["alpha"]) <= rule["tolerance_alpha"]
                          and abs(h - point["h"]) <= rule["tolerance_h"])
    return [Row("R3", title, paper, f"{_fmt(a)} rad / {_fmt(h)} m ({row['regime'].values}){_used(used, point['U'])}",
                _equilibrium_at(ev.equilibria, point["U"]),
                f"{_difference(a, point['alpha'], 'rad')} / {_difference(h, point['h'], 'm')}", verdict,
                "the plunge magnitude needs S C_La ~ 0.95 m2 (docs/model.md); expect the largest gap there")]


def row_mean_trends(ev: Evidence) -> list[Row]:
    """R4: past U_H, |mean pitch| falls and |mean plunge| rises with U."""
    title = "beyond U_H: |mean pitch| falls, |mean plunge| rises with U"
    hopf = ev.speeds["hopf"]
    if not hopf.found:
        return [Row("R4", title, "trend", "no Hopf bifurcation found in the sweep", difference="n/a",
                    verdict=_not_judged("no Hopf found in the sweep"))]
    upper = branch_rows(ev.bifurcation, 1.0)
    past = upper.where((upper["U"] > hopf.value) & (upper["U"] <= 25.0) & (upper["branch_sign"] != 0), drop=True)
    past = past.where(np.isfinite(past["mean_alpha"]), drop=True) if past.sizes.get("U", 0) else past
    if past.sizes.get("U", 0) < 3:
        return [Row("R4", title, "trend", "fewer than 3 settled points between U_H and 25 m/s", difference="n/a",
                    verdict=_not_judged("fewer than 3 settled runs past U_H"))]
    Us = np.asarray(past["U"].values, dtype=float)
    mean_h = np.asarray(past["mean_h"].values, dtype=float)
    slope_a, se_a = _slope(Us, np.abs(np.asarray(past["mean_alpha"].values, dtype=float)))
    slope_h, se_h = _slope(Us, np.abs(mean_h))
    signed_h, signed_se = _slope(Us, mean_h)
    pitch, plunge = _trend(slope_a, se_a), _trend(slope_h, se_h)
    verdict = ("agrees" if (pitch, plunge) == (-1, 1) else
               _not_judged("a slope within twice its standard error") if 0 in (pitch, plunge) else "differs")
    ours = (f"d|alpha|/dU = {slope_a:+.3g} +- {se_a:.2g} rad/(m/s), d|h|/dU = {slope_h:+.3g} +- {se_h:.2g} m/(m/s) over "
            f"{Us.min():g}-{Us.max():g} m/s ({Us.size} runs)")
    other = (f"on Eq. 1's axes (h positive down): d(mean h)/dU = {signed_h:+.3g} +- {signed_se:.2g} m/(m/s), so the "
             f"plunge trend would read {'agrees' if _trend(signed_h, signed_se) == 1 else 'differs'} on that reading")
    return [Row("R4", title, "trend", ours, "not available", "n/a", verdict, other)]


def row_lco_at_24(ev: Evidence) -> list[Row]:
    """R5: the period-1 LCO at 24 m/s and its frequency."""
    paper, rule = paper_values(), row_rule("R5")
    f_paper, tolerance = paper["hopf_frequency"], rule["tolerance"]
    title, paper_text = "24 m/s: period-1 LCO, dominant frequency with harmonics", f"period-1, {f_paper:g} Hz"
    row, used = _first_at(ev.sources, 24.0, branch=1.0)
    if row is None:
        return [_missing("R5", title, paper_text, 24.0)]
    f = float(row["frequency"])
    levels = ", ".join(f"{k} {float(row[v]):.3g} dB" for k, v in (("2f", "level_2f"), ("3f", "level_3f"))
                       if math.isfinite(float(row[v])))
    stability = ev.stability
    f_text = f"Hopf frequency {stability['hopf_frequency']:.4g} Hz" if "hopf_frequency" in stability else "not available"
    orbit = _continued_orbit(ev.period_doubling, 24.0)
    if orbit is not None:
        f_text = _orbit_text(orbit, 24.0) + "; " + f_text
    if not _settled(row):
        verdict = _not_judged(f"the run is {row['regime'].values}")
    elif int(row["period_number"]) == 1 and _about_branch(row) and abs(f - f_paper) <= tolerance:
        verdict = "agrees"
    elif ("hopf" in stability and "period_2" in stability and "hopf_frequency" in stability
          and abs(stability["hopf_frequency"] - f_paper) <= tolerance and stability["period_2"] > stability["hopf"]):
        verdict = _in_kind(f"stable period-1 LCO about the branch from {stability['hopf']:.4g} to "
                           f"{stability['period_2']:.4g} m/s, {stability['hopf_frequency']:.4g} Hz at U_H")
    else:
        verdict = "differs"
    regime = f"{row['regime'].values}{', about zero' if not _about_branch(row) else ''}"
    return [Row("R5", title, paper_text, f"{regime}, {_fmt(f)} Hz{'; ' + levels if levels else ''}{_used(used, 24.0)}",
                f_text, _difference(f, f_paper, "Hz"), verdict)]


def row_period_doublings(ev: Evidence) -> list[Row]:
    """R6: period 2 at 25 m/s and period 4 at 26 m/s."""
    paper = paper_values()
    rows = []
    for U, paper_k, key, which in ((paper["period_doubling_speed"], 2, "period_2", "first"),
                                   (paper["period_four_speed"], 4, "period_4", "second")):
        title = f"period at {U:g} m/s (first period-{paper_k} speed)"
        row, used = _first_at(ev.sources, U, branch=1.0)
        if row is None:
            rows.append(_missing("R6", title, f"period {paper_k}", U))
            continue
        onset = ev.stability.get(key, math.nan)
        stab_text = f"onset {onset:.5g} m/s (Floquet multiplier through -1)" if math.isfinite(onset) else "not available"
        if not _settled(row):
            verdict = _not_judged(f"the run is {row['regime'].values}")
        elif int(row["period_number"]) == paper_k:
            verdict = "agrees"
        elif math.isfinite(onset):
            verdict = _in_kind(f"{which} doubling at {onset:.4g} m/s, Floquet")
        else:
            verdict = "differs"
        rows.append(Row("R6", title, f"period {paper_k}",
                        f"{row['regime'].values}{_used(used, U)}; first period-{paper_k} speed: "
                        f"{_speed_text(ev.speeds[key])}", stab_text, "n/a", verdict))
    return rows


def _twin_text(lyapunov: xr.Dataset, U: float) -> tuple[str, float]:
    """The twin-separation and single-trajectory Benettin cells at the speed nearest U, and the speed used."""
    lrow = lyapunov.sel(U=U, method="nearest")
    lam, err = float(lrow["exponent"]), float(lrow["uncertainty"])
    departure = f", after the departure at {float(lrow['departure_time']):.3g} s" if "departure_time" in lrow else ""
    text = (f"twin separation lambda = {_fmt(lam, 3)} +- {_fmt(err, 2)} 1/s over {float(lrow['t_start']):.3g}-"
            f"{float(lrow['t_end']):.3g} s{departure}" if math.isfinite(lam) else
            f"twin separation: no exponential growth ({lrow['note'].values})")
    if "benettin_exponent" in lyapunov and math.isfinite(float(lrow["benettin_exponent"])):
        text += (f"; Benettin (renormalised twin) {_fmt(float(lrow['benettin_exponent']), 3)} +- "
                 f"{_fmt(float(lrow['benettin_standard_error']), 2)} 1/s")
        if "benettin_aperiodic_through_window" in lyapunov:
            text += (" (its trajectory still aperiodic through the window)"
                     if int(lrow["benettin_aperiodic_through_window"]) == 1 else
                     " (its trajectory settled inside the window: not an aperiodic set's exponent)")
    return text, float(lrow["U"])


def _chaotic_with_positive_exponent(ev: Evidence) -> list[float]:
    """Speeds where the lifetimes found a chaotic attractor with a survivors' exponent positive
    by more than twice its standard error."""
    if ev.lifetimes is None:
        return []
    exponents = _survivor_exponents(ev.lifetimes)
    return [U for U, kind in ev.lifetime_kinds.items() if kind == "chaotic attractor" and U in exponents
            and exponents[U][0] > 0 and math.isfinite(exponents[U][1]) and exponents[U][0] - 2 * exponents[U][1] > 0]


def row_chaos(ev: Evidence) -> list[Row]:
    """R7: chaos at 27 m/s, a positive Lyapunov exponent."""
    U = ev.twin_U
    title = f"{U:g} m/s: chaotic attractor, twin separation from d0 = 1e-6 m grows exponentially"
    parts, used = [], U
    if ev.lyapunov is not None and ev.lyapunov.sizes.get("U", 0) and "exponent" in ev.lyapunov:
        twin, used = _twin_text(ev.lyapunov, U)
        parts.append(twin)
    row, _ = _first_at(ev.sources, used, branch=1.0)
    if row is not None:
        kind = ev.lifetime_kinds.get(canonical(used)) or chaos_kind(row)
        parts.append(f"regime {row['regime'].values}" + (f"; in this model: {kind}" if kind else ""))
    words = _lifetime_words(ev.lifetimes)
    exponents = _survivor_exponents(ev.lifetimes) if ev.lifetimes is not None else {}
    if words:
        parts.append("lifetimes (N runs from the aperiodic set): " + "; ".join(
            f"{u:g} m/s {w}{exponents.get(u, (0, 0, ''))[2]}" for u, w in words.items()))
    chaotic = _chaotic_with_positive_exponent(ev)
    if canonical(used) not in ev.lifetime_kinds:
        verdict = _not_judged(f"no lifetimes at {used:g} m/s")
    elif canonical(used) in chaotic:
        verdict = "agrees"
    elif chaotic:
        verdict = _in_kind(", ".join(f"{u:g}" for u in chaotic) + " m/s: chaotic attractor, survivors' exponent > 0 "
                           "by more than 2 SE")
    else:
        verdict = "differs"
    return [Row("R7", title, "lambda > 0 (7-15 s)", "; ".join(parts) + _used(used, U), "not available", "n/a", verdict)]


def row_static_at_32(ev: Evidence) -> list[Row]:
    """R8: the static equilibrium again at 32 m/s."""
    point, rule = paper_values()["static_points"][1], row_rule("R8")
    title, paper = f"{point['U']:g} m/s: static equilibrium again", f"{point['alpha']:g} rad / {point['h']:g} m"
    row, used = _at(ev.bifurcation, point["U"], branch=1.0)
    if row is None:
        return [_missing("R8", title, paper, point["U"])]
    a, h = abs(float(row["mean_alpha"])), abs(float(row["mean_h"]))
    stability = _equilibrium_at(ev.equilibria, point["U"])
    if "restabilisation" in ev.stability:
        stability += f"; the static branches regain stability at {ev.stability['restabilisation']:.4g} m/s"
    if not _settled(row):
        verdict = _not_judged(f"the run is {row['regime'].values}")
    elif (int(row["period_number"]) == 0 and _about_branch(row) and abs(a - point["alpha"]) <= rule["tolerance_alpha"]
          and abs(h - point["h"]) <= rule["tolerance_h"]):
        verdict = "agrees"
    else:
        static = [U for U in _static_speeds_past_hopf(ev) if U != used]
        verdict = _in_kind(f"fixed point off zero at {', '.join(f'{u:g}' for u in static)} m/s") if static else "differs"
    return [Row("R8", title, paper, f"{row['regime'].values}: {_fmt(a)} rad / {_fmt(h)} m{_used(used, point['U'])}",
                stability, f"{_difference(a, point['alpha'], 'rad')} / {_difference(h, point['h'], 'm')}", verdict,
                "which initial states reach it: results/reproduction_basins.md (snakemake basins, docs/basins.md)")]


def _static_speeds_past_hopf(ev: Evidence) -> list[float]:
    """Upper-branch speeds past the time-marched U_H whose run settled on a fixed point off zero."""
    hopf = ev.speeds["hopf"]
    if not hopf.found:
        return []
    upper = branch_rows(ev.bifurcation, 1.0)
    return [float(U) for U, k, s, r in zip(upper["U"].values, upper["period_number"].values,
                                           upper["branch_sign"].values, upper["regime"].values.astype(str))
            if U > hopf.high and int(k) == 0 and int(s) != 0 and r not in UNKNOWN_REGIMES + ("failed",)]


#: The gust rows: speed (m/s), the paper's words and the outcome it states per amplitude
#: (0: stays / no lasting effect, 1: moves to the other branch).
GUST_CLAIMS = {"R9": (19.0, "no lasting effect (5, 8, 10 %)", {0.05: 0, 0.08: 0, 0.10: 0}),
               "R10": (21.0, "jump only near 13 % (5, 10 %: no jump)", {0.05: 0, 0.10: 0, 0.13: 1}),
               "R11": (22.0, "jump at about 10 % (5, 8 %: no jump)", {0.05: 0, 0.08: 0, 0.10: 1})}


def row_gust(result: str) -> Callable[[Evidence], list[Row]]:
    """R9-R11: the outcome of each of the paper's gust amplitudes at one speed."""
    U, paper_text, expected = GUST_CLAIMS[result]

    def row(ev: Evidence) -> list[Row]:
        text, got, used = _jumps(ev, U)
        missing = [a for a in expected if a not in got]
        if missing:
            verdict = _not_judged("no settled run at " + ", ".join(f"{100 * a:g} %" for a in missing))
        else:
            verdict = _agrees(all(got[a] == outcome for a, outcome in expected.items()))
        return [Row(result, f"gust at {U:g} m/s", paper_text, text + _used(used, U), "not available", "n/a", verdict)]

    row.__doc__ = f"{result}: the gusts at {U:g} m/s."
    return row


def row_gust_thresholds(ev: Evidence) -> list[Row]:
    """R12: the smallest jumping amplitude is lower at 24 than at 22 m/s."""
    smallest, used = {}, {}
    for U in (22.0, 24.0):
        _, got, used[U] = _jumps(ev, U)
        jumping = [a for a, o in got.items() if o == 1]
        smallest[U] = min(jumping) if jumping else math.nan
    none = [f"{U:g} m/s" for U in (22.0, 24.0) if not math.isfinite(smallest[U])]
    verdict = (_not_judged(f"no gust run jumps at {' or '.join(none)}: the claim compares two jumping amplitudes")
               if none else _agrees(smallest[24.0] < smallest[22.0]))
    return [Row("R12", "gust at 24 m/s jumps at lower amplitudes than at 22 m/s", "3, 5, 10 %: lower than 22 m/s",
                f"smallest jumping amplitude: 24 m/s {_fmt(100 * smallest[24.0], 3)} %, "
                f"22 m/s {_fmt(100 * smallest[22.0], 3)} %", "not available", "n/a", verdict,
                _aperiodic_note(ev.lifetimes, used.values()))]


def row_gust_regimes(ev: Evidence) -> list[Row]:
    """R13: a gust changes mean values, not the regime."""
    title = "a gust changes mean values, not the regime"
    if ev.gust is None:
        return [Row("R13", title, "trend", "no gust runs", difference="n/a", verdict=_not_judged("no gust runs"))]
    regime = ev.gust["period_number"].astype(int)
    reference = regime.sel(gust_amplitude=0.0)
    known = ~ev.gust["regime"].astype(str).isin(UNKNOWN_REGIMES + ("failed",)) & (ev.gust["gust_amplitude"] > 0)
    same, total = int(((regime == reference) & known).sum()), int(known.sum())
    verdict = _agrees(same == total) if total else _not_judged("no settled gust run")
    note = "; ".join(filter(None, ["a branch jump keeps the regime (mirror image)",
                                   _aperiodic_note(ev.lifetimes, ev.gust["U"].values)]))
    return [Row("R13", title, "trend", f"{same} of {total} settled gust runs keep the no-gust period number",
                "not available", "n/a", verdict, note)]


def row_stiffness(ev: Evidence) -> list[Row]:
    """R14: a larger k_alpha2 lowers static deflections and LCO amplitudes, more at 24 than 22 m/s."""
    title = "larger k_alpha2 lowers static deflections and LCO amplitudes, more at 24 than 22 m/s"
    stiffness = ev.stiffness
    if stiffness is None or "k_alpha2" not in stiffness.dims or stiffness.sizes["k_alpha2"] < 2:
        return [Row("R14", title, "trend", "no stiffness sweep", difference="n/a", verdict=_not_judged("no stiffness sweep"))]
    parts, lowers, ranges, short = [], [], {}, []
    for U in stiffness["U"].values:
        srow = stiffness.sel(U=U)
        k = np.asarray(srow["k_alpha2"].values, dtype=float)
        mean = np.abs(np.asarray(srow["mean_alpha"].values, dtype=float))
        amplitude = 0.5 * (np.asarray(srow["alpha_max"].values, dtype=float) - np.asarray(srow["alpha_min"].values, dtype=float))
        ok, okA = np.isfinite(mean), np.isfinite(amplitude)
        if ok.sum() < 2:
            parts.append(f"{U:g} m/s: too few settled runs")
            short.append(f"{U:g} m/s")
            continue
        slope_mean = float(np.polyfit(k[ok], mean[ok], 1)[0])
        slope_amp = float(np.polyfit(k[okA], amplitude[okA], 1)[0]) if okA.sum() >= 2 else math.nan
        ranges[float(U)] = float(np.nanmax(mean) - np.nanmin(mean))
        lowers.append(slope_mean < 0 and (not math.isfinite(slope_amp) or slope_amp <= 0))
        parts.append(f"{U:g} m/s: d|alpha_s|/dk = {slope_mean:+.3g}, dA/dk = {_fmt(slope_amp, 3)} rad/(N m rad-3)")
    if 22.0 in ranges and 24.0 in ranges:
        parts[-1] += f"; the change is larger at {24.0 if ranges[24.0] > ranges[22.0] else 22.0:g} m/s"
    if short or not {22.0, 24.0} <= set(ranges):
        verdict = _not_judged("fewer than 2 settled runs at " + (", ".join(short) or "22 or 24 m/s"))
    else:
        verdict = _agrees(all(lowers) and ranges[24.0] > ranges[22.0])
    return [Row("R14", title, "trend", "; ".join(parts), "not available", "n/a", verdict,
                _aperiodic_note(ev.lifetimes, stiffness["U"].values))]


#: The table: result -> the function that makes its rows from the evidence.
ROWS: dict[str, Callable[[Evidence], list[Row]]] = {
    "R1": row_pitchfork, "R2": row_hopf, "R3": row_oscillation_at_22, "R4": row_mean_trends,
    "R5": row_lco_at_24, "R6": row_period_doublings, "R7": row_chaos, "R8": row_static_at_32,
    "R9": row_gust("R9"), "R10": row_gust("R10"), "R11": row_gust("R11"),
    "R12": row_gust_thresholds, "R13": row_gust_regimes, "R14": row_stiffness,
}


def with_rule(row: Row) -> Row:
    """``row`` with its rule (``paper.yaml``) at the head of its note."""
    rule = row_rule(row.result)
    row.note = "; ".join(filter(None, [f"Rule ({rule['figure']}): {rule['rule']}", row.note]))
    return row


def reproduction_table(bifurcation: xr.Dataset, dynamics: xr.Dataset | None = None, gust: xr.Dataset | None = None,
                       stiffness: xr.Dataset | None = None, lyapunov: xr.Dataset | None = None,
                       equilibria: xr.Dataset | None = None, twin_U: float = 27.0,
                       period_doubling: Sequence[dict] = (), lifetimes: xr.Dataset | None = None) -> list[Row]:
    """The rows R1-R14 from the evidence (:class:`Evidence` names each input), in order, each
    with its rule and, where it does not agree, its explanation (:func:`explained`) in its note."""
    evidence = Evidence(bifurcation, dynamics, gust, stiffness, lyapunov, equilibria, twin_U, period_doubling, lifetimes)
    rows = [with_rule(row) for make in ROWS.values() for row in make(evidence)]
    return explained(rows)
