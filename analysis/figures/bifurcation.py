"""Diagrams over the flow speed U from sweep summaries (:func:`analysis.response.summary.read_summary`):
the static bifurcation diagram (Fig. 7), the LCO amplitudes (Fig. 8), the orbit diagram
and the gust jump map, with the marks they share (bifurcation speeds, the chaos verdicts
and the measured lifetimes' kinds, also used by :mod:`analysis.figures.chaos`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..paper.evidence import gust_outcomes, stability_speeds
from ..paper.speeds import UNKNOWN_REGIMES, bifurcation_speeds
from .style import BRANCH_STYLE, DEFAULT_OPTIONS, SPEED, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

SPEED_MARKS = {"pitchfork": ("U$_s$", "0.35"), "hopf": ("U$_H$", "tab:green"), "period_2": ("PD$_1$", "tab:purple"),
               "period_4": ("PD$_2$", "tab:brown"), "aperiodic": ("chaos", "tab:olive")}


# ----------------------------------------------------------------------------- shared marks
def mark_speeds(axes, speeds: dict, equilibria_speeds: dict | None = None) -> None:
    """Vertical lines at the bifurcation speeds found by time marching (dotted) and by the
    stability machinery (dash-dot), labelled once."""
    for key, (label, color) in SPEED_MARKS.items():
        estimate = speeds.get(key)
        if estimate is not None and estimate.found:
            for i, ax in enumerate(axes):
                ax.axvline(estimate.value, color=color, ls=":", lw=1,
                           label=f"{label} = {estimate.value:.3g} m/s (time marching)" if i == 0 else None)
        if equilibria_speeds and key in equilibria_speeds:
            for i, ax in enumerate(axes):
                ax.axvline(equilibria_speeds[key], color=color, ls="-.", lw=1,
                           label=f"{label} = {equilibria_speeds[key]:.3g} m/s (stability)" if i == 0 else None)


def branches(summary: xr.Dataset) -> list[float]:
    """The summary's branch signs (``[1.0]`` for a summary without a branch dimension)."""
    return [float(b) for b in summary["branch"].values] if "branch" in summary.dims else [1.0]


def branch_rows(summary: xr.Dataset, branch: float) -> xr.Dataset:
    """The rows of one branch that have a run (the whole summary if it has no branch
    dimension). The refinement runs a point on the branch whose boundary it bisects only,
    so the other branch's row reads "no run": dropped, it would break a branch's line."""
    rows = summary.sel(branch=branch) if "branch" in summary.dims else summary
    if "regime" not in rows or "U" not in rows.dims:
        return rows
    return rows.isel(U=np.nonzero(np.asarray(rows["regime"].values).astype(str) != "no run")[0])


def known(rows: xr.Dataset) -> np.ndarray:
    """Rows whose regime was classified (not unknown, not failed)."""
    return ~np.isin(np.asarray(rows["regime"].values).astype(str), UNKNOWN_REGIMES + ("failed",))


def segments(mask: np.ndarray) -> list[slice]:
    """Runs of consecutive True entries."""
    out, start = [], None
    for i, flag in enumerate(list(mask) + [False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            out.append(slice(start, i))
            start = None
    return out


def mark_verdicts(ax, summary: xr.Dataset) -> None:
    """Along the top, each run whose motion was aperiodic: through the end of its
    record (a chaotic attractor as far as the record tells; triangle up, with the record's
    length) or only until it left for a regular regime (transient chaos; triangle down,
    with the time it left). Summaries written before the verdict existed carry nothing."""
    if "aperiodic_until" not in summary:
        return
    top = ax.get_xaxis_transform()  # x in data, y in axes fraction
    seen = set()
    for branch in branches(summary):
        rows = branch_rows(summary, branch)
        until = np.asarray(rows["aperiodic_until"].values, dtype=float)
        regime = np.asarray(rows["regime"].values).astype(str)
        for U, t, r in zip(np.asarray(rows["U"].values, dtype=float), until, regime):
            if not math.isfinite(t):
                continue
            through = r == "aperiodic"
            kind = "aperiodic through the record" if through else "aperiodic, then left (transient chaos)"
            marker, color = ("^", "tab:olive") if through else ("v", "tab:red")
            ax.plot(U, 0.97 if through else 0.93, marker, transform=top, ms=5, ls="none", color=color, clip_on=False)
            _legend_entry(ax, seen, kind, marker, color)
            ax.text(U, 0.90 if through else 0.86, f"{t:.0f} s", transform=top, fontsize=5, ha="center", va="top")


def _legend_entry(ax, seen: set, label: str, marker: str, color, ms: float = 5) -> None:
    """One legend entry per label, drawn by an empty proxy with its own marker size: the
    orbit diagram's 1.5-point Poincare dots need a larger one to be legible, and the legend's
    `markerscale` (once 4 for them) would have scaled every other entry too, the kinds' 5-point
    marks to 20 points."""
    if label not in seen:
        ax.plot([], [], marker, ms=ms, color=color, ls="none", label=label)
        seen.add(label)


def lifetime_text(lifetime: float, standard_error: float) -> str:
    """tau +- SE in seconds, the SE to two significant digits and tau to the same decimal
    place (45.2 +- 22.6 s -> "45±23 s", 2.43 +- 1.09 s -> "2.4±1.1 s")."""
    if not (math.isfinite(standard_error) and standard_error > 0):
        return f"{lifetime:.3g} s"
    decimals = max(0, 1 - math.floor(math.log10(standard_error)))
    return f"{lifetime:.{decimals}f}±{standard_error:.{decimals}f} s"


#: Marker, colour and row (axes fraction) of each kind of :data:`analysis.response.lifetimes.KINDS`.
_KIND_STYLE = {"chaotic attractor": ("^", "tab:olive", 0.97), "transient chaos": ("v", "tab:red", 0.93),
               "regular": ("o", "0.5", 0.97)}


def mark_kinds(ax, table: xr.Dataset, speeds) -> None:
    """From the measured lifetimes (`lifetimes-table`): along the top, each speed of
    the table as a chaotic attractor (triangle up, with the horizon that no run escaped
    within), transient chaos (triangle down, with tau +- SE) or regular (every run settled
    within t0), and each other speed in ``speeds`` as regular (small grey dot: the sweep
    found no aperiodic motion there, so no lifetimes were measured)."""
    top = ax.get_xaxis_transform()  # x in data, y in axes fraction
    measured = {float(U): i for i, U in enumerate(table["U"].values)}
    seen = set()
    texts = 0
    for U in sorted({float(u) for u in speeds} | set(measured)):
        if U not in measured:
            ax.plot(U, 0.97, ".", ms=2, color="0.6", transform=top, ls="none", clip_on=False)
            _legend_entry(ax, seen, "regular (no aperiodic motion in the sweep)", ".", "0.6", ms=2)
            continue
        row = table.isel(U=measured[U])
        kind = str(row["kind"].values)
        marker, color, y = _KIND_STYLE[kind]
        if kind == "transient chaos":
            text = lifetime_text(float(row["lifetime"]), float(row["lifetime_se"]))
        elif kind == "chaotic attractor":
            text = f">{float(row['horizon']):.0f} s"
        else:
            text = ""
        label = {"chaotic attractor": "chaotic attractor: no escape within the horizon",
                 "transient chaos": r"transient chaos: mean lifetime $\tau$ $\pm$ s.e.",
                 "regular": "regular: every lifetime run settled within t0"}[kind]
        ax.plot(U, y, marker, ms=5, color=color, transform=top, ls="none", clip_on=False)
        _legend_entry(ax, seen, label, marker, color)
        if text:
            # neighbouring speeds' texts on alternate rows: 0.5 m/s apart they would overlap
            ax.text(U, 0.89 - 0.035 * (texts % 2), text, transform=top, fontsize=5, ha="center", va="top")
            texts += 1


# ----------------------------------------------------------------------------- figures
def bifurcation(summary: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS, *,
                equilibria: xr.Dataset | None = None, period_doublings: Sequence[dict] = ()) -> Figure:
    """Fig. 7: mean pitch and plunge against U on both branches of the sweep ``summary``.
    Time marching: static equilibria (fixed points) solid with dots, means of oscillating
    responses as open circles. With ``equilibria``
    (:func:`analysis.paper.evidence.read_equilibria`): equilibrium branches, stable solid,
    unstable dashed. The speeds of the stability machinery (``equilibria`` and the
    ``period_doublings``, :func:`analysis.paper.evidence.read_period_doublings`) are marked."""
    fig, axes = subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for branch in branches(summary):
        rows = branch_rows(summary, branch)
        style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
        U = rows["U"].values
        classified = known(rows)
        fixed = classified & (rows["period_number"].values == 0)
        moving = classified & (rows["period_number"].values != 0)
        for ax, name in zip(axes, ("mean_alpha", "mean_h")):
            values = rows[name].values
            for k, part in enumerate(segments(fixed)):
                ax.plot(U[part], values[part], "-o", ms=3, color=style["color"],
                        label=f"{style['label']}: static (time marching)" if k == 0 and ax is axes[0] else None)
            ax.plot(U[moving], values[moving], "o", mfc="none", ms=5, color=style["color"],
                    label=f"{style['label']}: mean of the oscillation" if ax is axes[0] and moving.any() else None)
    if equilibria is not None:
        # equilibria.nc: branch labels trivial/upper/lower, stable 1/0 (-1 not computed)
        drawn: set[str] = set()
        for branch in [str(b) for b in equilibria["branch"].values]:
            rows = equilibria.sel(branch=branch)
            stable = np.asarray(rows["stable"].values).astype(int)
            U = rows["U"].values
            for ax, name in zip(axes, ("alpha", "h")):
                values = rows[name].values
                for flag, style, word in ((1, "-", "stable"), (0, "--", "unstable"), (-1, ":", "stability not computed")):
                    for part in segments((stable == flag) & np.isfinite(values)):
                        # extend each piece to its neighbour so that the branch is drawn without gaps
                        piece = slice(part.start, min(part.stop + 1, U.size))
                        label = f"equilibria (steady loads), {word}" if word not in drawn and ax is axes[0] else None
                        drawn.add(word) if label else None
                        ax.plot(U[piece], values[piece], style, color="k", lw=1.1, label=label)
    mark_speeds(axes, bifurcation_speeds(summary), stability_speeds(equilibria, period_doublings))
    axes[0].set_ylabel(r"mean $\alpha$ (rad)")
    axes[1].set_ylabel(r"mean $h$ (m, positive down)")
    axes[1].set_xlabel(SPEED)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    note = "" if equilibria is not None else " (unstable branches need the stability machinery)"
    axes[0].set_title(f"{options.title('Fig. 7')}: static bifurcation diagram{note}", fontsize=10)
    fig.tight_layout()
    return fig


@dataclass(frozen=True)
class LcoAmplitudeOptions(FigureOptions):
    """Options of Fig. 8. ``U_range``: ``(low, high)`` in m/s, the speeds drawn (None: all),
    with ``low < high``."""

    U_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.U_range is None:
            return
        values = tuple(self.U_range)
        if (len(values) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
                or not values[0] < values[1]):
            raise ValueError(f"U_range needs (LOW, HIGH) in m/s with LOW < HIGH, got {self.U_range!r}")
        object.__setattr__(self, "U_range", (float(values[0]), float(values[1])))


def lco_amplitudes(summary: xr.Dataset, options: LcoAmplitudeOptions = LcoAmplitudeOptions(), *,
                   period_doublings: Sequence[dict] = ()) -> Figure:
    """Fig. 8: largest maxima and smallest minima of pitch and plunge of the settled
    oscillations against U, over ``options.U_range``; the period doublings of the stability
    machinery marked."""
    low, high = options.U_range if options.U_range else (-math.inf, math.inf)
    fig, axes = subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for branch in branches(summary):
        rows = branch_rows(summary, branch)
        style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
        U = rows["U"].values
        chosen = known(rows) & (rows["period_number"].values != 0) & (U >= low) & (U <= high)
        for ax, name in zip(axes, ("alpha", "h")):
            ax.plot(U[chosen], rows[f"{name}_max"].values[chosen], "^", color=style["color"], ms=4,
                    label=f"{style['label']}: max" if ax is axes[0] else None)
            ax.plot(U[chosen], rows[f"{name}_min"].values[chosen], "v", color=style["color"], ms=4, mfc="none",
                    label=f"{style['label']}: min" if ax is axes[0] else None)
    mark_speeds(axes, bifurcation_speeds(summary), stability_speeds(None, period_doublings))
    axes[0].set_ylabel(r"$\alpha$ peaks (rad)")
    axes[1].set_ylabel(r"$h$ peaks (m, positive down)")
    axes[1].set_xlabel(SPEED)
    if math.isfinite(low):
        axes[1].set_xlim(low - 0.5, high + 0.5)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"{options.title('Fig. 8')}: LCO peak amplitudes over U", fontsize=10)
    fig.tight_layout()
    return fig


def orbit_diagram(summary: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS, *,
                  dynamics: xr.Dataset | None = None, period_doublings: Sequence[dict] = (),
                  lifetimes: xr.Dataset | None = None) -> Figure:
    """Beyond the paper: Poincare points (alpha at alpha_dot = 0, downward) against U, the
    settled points of every run of the bifurcation sweep ``summary`` (and of the long runs,
    the summary ``dynamics``). Along the top: each speed's kind from the measured
    ``lifetimes`` table (:func:`analysis.paper.evidence.read_lifetimes_table`) where given,
    else the single runs' verdicts."""
    fig, ax = subplots(figsize=(8, 5))
    seen: set = set()
    sources = [(summary, False)]
    if dynamics is not None:
        sources.append((dynamics, True))
    for ds, long_runs in sources:
        for b, branch in enumerate(branches(ds)):
            rows = branch_rows(ds, branch)
            style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
            color = "k" if long_runs else style["color"]
            points = rows["poincare_alpha"].values
            U = np.broadcast_to(rows["U"].values[:, None], points.shape)
            ok = np.isfinite(points)
            label = ("long runs (dynamics sweep)" if b == 0 else None) if long_runs else style["label"]
            marker, ms = ("_", 4) if long_runs else (".", 1.5)
            ax.plot(U[ok], points[ok], marker, ms=ms, color=color, ls="none")
            if label:
                _legend_entry(ax, seen, label, marker, color, ms=4 * ms)  # the 1.5-point dots, legible
            fixed = known(rows) & (rows["period_number"].values == 0)
            ax.plot(rows["U"].values[fixed], rows["mean_alpha"].values[fixed], "s", ms=2.5, color=color, ls="none")
    mark_speeds([ax], bifurcation_speeds(summary), stability_speeds(None, period_doublings))
    if lifetimes is not None:
        mark_kinds(ax, lifetimes, summary["U"].values)
    else:
        for ds, _ in sources:
            mark_verdicts(ax, ds)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"$\alpha$ at the section $\dot\alpha = 0$, downward (rad)")
    ax.set_title(f"{options.title('Orbit diagram')}: Poincare points against U (squares: static equilibria)",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def gust_jump_map(gust: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Beyond the paper: for each (U, gust amplitude) of the gust summary, did the gust move
    the wing to the other branch (:func:`analysis.paper.evidence.gust_outcomes`)?"""
    outcomes = gust_outcomes(gust)["outcome"].transpose("gust_amplitude", "U")
    colors = {-1: "0.9", 0: "tab:blue", 1: "tab:red", 2: "tab:orange"}
    words = {-1: "no run / not settled", 0: "stays on its branch (or back to rest)", 1: "jumps to the other branch",
             2: "settles elsewhere (other regime)"}
    U = gust["U"].values
    amplitudes = gust["gust_amplitude"].values
    fig, ax = subplots(figsize=(7, 4.5))
    values = outcomes.values
    has_run = (gust["regime"].astype(str) != "no run").transpose("gust_amplitude", "U").values
    for code, color in colors.items():
        mask = (values == code) & has_run & (amplitudes[:, None] > 0)
        if mask.any():
            i, j = np.nonzero(mask)
            ax.scatter(U[j], 100 * amplitudes[i], s=160, marker="s", color=color, edgecolor="k", lw=0.5,
                       label=words[code])
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"gust amplitude $U_G/U$ (%)")
    ax.set_title(f"{options.title('Gust jump map')}: upper branch, one-minus-cosine gust", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig
