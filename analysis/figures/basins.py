"""Basins of attraction from a basin map (:func:`analysis.wing.basins.read_basin_map`):
the attractor reached from each initial state at one speed, per speed the share of the
initial-state grid each attractor takes, and those shares followed over U
(:func:`analysis.wing.basins.follow_attractors`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..paper.reproduction import paper_values
from ..wing.basins import attractor_fractions, follow_attractors
from .style import DEFAULT_OPTIONS, SPEED, FigureOptions, finite_speed, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Colour of each attractor label; period-k and others fall back to a cycle.
BASIN_COLORS = {"rest": "0.55", "static +": "tab:blue", "static -": "tab:red", "small LCO +": "lightskyblue",
                "small LCO -": "lightsalmon", "large symmetric LCO": "tab:orange", "aperiodic": "tab:olive",
                "not settled": "white", "failed": "black", "no run": "0.92"}
_EXTRA_COLORS = ("tab:purple", "tab:brown", "tab:pink", "tab:cyan", "tab:green", "gold", "darkviolet", "teal")


def _basin_color(label: str, seen: dict) -> str:
    if label in BASIN_COLORS:
        return BASIN_COLORS[label]
    if label not in seen:
        seen[label] = _EXTRA_COLORS[len(seen) % len(_EXTRA_COLORS)]
    return seen[label]


def _attractor_words(row: xr.Dataset, i: int) -> str:
    label = str(row["attractor_label"].values[i])
    mean = float(row["attractor_mean_alpha"].values[i])
    amplitude = float(row["attractor_alpha_amplitude"].values[i])
    detail = f"mean {mean:+.3g} rad" if "static" in label or label == "rest" else \
        f"mean {mean:+.3g}, amplitude {amplitude:.3g} rad"
    return f"{label} ({detail}), {100 * float(row['attractor_fraction'].values[i]):.0f} %"


def _cell_edges(values: np.ndarray) -> np.ndarray:
    """Edges of the cells centred on sorted grid values: midpoints, half a spacing beyond the ends."""
    values = np.asarray(values, dtype=float)
    if values.size == 1:
        return np.array([values[0] - 0.5, values[0] + 0.5]) if values[0] == 0 else values[0] * np.array([0.5, 1.5])
    mid = 0.5 * (values[1:] + values[:-1])
    return np.concatenate([[values[0] - (mid[0] - values[0])], mid, [values[-1] + (values[-1] - mid[-1])]])


@dataclass(frozen=True)
class BasinOptions(FigureOptions):
    """Options of the one-speed basin map. ``U``: the speed drawn (m/s), one of the map's;
    None is refused by :func:`basins`, which names the speeds the map has."""

    U: float | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.U is not None:
            object.__setattr__(self, "U", finite_speed("U", self.U))


def basins(basin_map: xr.Dataset, options: BasinOptions) -> Figure:
    """Beyond the paper: the attractor reached from each initial state at ``options.U``."""
    # matplotlib's artists: imported with pyplot, lazily (a heavy import, see style.pyplot)
    from matplotlib.patches import Patch, Rectangle

    speeds = ", ".join(f"{u:g}" for u in basin_map["U"].values)
    if options.U is None:
        raise ValueError(f"figure 'basins' needs U (--U, m/s), one of {speeds}")
    if not np.isclose(basin_map["U"].values, options.U).any():
        raise ValueError(f"U = {options.U:g} m/s is not a speed of the basin map; valid: {speeds}")
    row = basin_map.sel(U=options.U, method="nearest")
    xdim, ydim = [d for d in row["label"].dims]
    labels = row["label"].transpose(ydim, xdim).values.astype(str)
    attractors = row["attractor"].transpose(ydim, xdim).values
    n = int((row["attractor_label"].values.astype(str) != "").sum())
    # one colour per attractor; two attractors with one label get the label's colour, hatched
    seen: dict = {}
    colors, hatches, words = [], [], []
    used_labels: dict = {}
    for i in range(n):
        label = str(row["attractor_label"].values[i])
        colors.append(_basin_color(label, seen))
        hatches.append("" if label not in used_labels else "//")
        used_labels[label] = True
        words.append(_attractor_words(row, i))
    x, y = row[xdim].values, row[ydim].values
    fig, ax = subplots(figsize=(7.0, 6.0))
    xe, ye = _cell_edges(x), _cell_edges(y)  # grids need not be uniform
    handles = []
    for j in range(y.size):
        for i in range(x.size):
            k = attractors[j, i]
            if k >= 0:
                face, hatch = colors[k], hatches[k]
            else:
                face, hatch = _basin_color(labels[j, i], seen), ""
            ax.add_patch(Rectangle((xe[i], ye[j]), xe[i + 1] - xe[i], ye[j + 1] - ye[j], facecolor=face,
                                   hatch=hatch, edgecolor="0.3", lw=0.3))
    for k in range(n):
        handles.append(Patch(facecolor=colors[k], hatch=hatches[k], edgecolor="0.3", label=words[k]))
    for other in sorted(set(labels[attractors < 0])):
        handles.append(Patch(facecolor=_basin_color(other, seen), edgecolor="0.3", label=other))
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    names = {"alpha0": r"initial pitch $\alpha_0$ (rad)", "h0": r"initial plunge $h_0$ (m, positive down)",
             "alpha_dot0": r"initial pitch rate (rad/s)", "h_dot0": r"initial plunge rate (m/s)"}
    ax.set_xlabel(names.get(xdim, xdim))
    ax.set_ylabel(names.get(ydim, ydim))
    ax.set_title(f"{options.title('Basins of attraction')}: U = {float(row['U']):g} m/s, "
                 f"{x.size} x {y.size} initial states"
                 + ("" if {"alpha_dot0", "h_dot0"} & {xdim, ydim} else ", rates zero"), fontsize=10)
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    fig.tight_layout()
    return fig


def basin_fractions(basin_map: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Beyond the paper: per speed, the share of the initial-state grid each attractor takes;
    with two speeds or more, below it the attractors followed over U (:func:`basin_branches`'
    panels)."""
    shares = attractor_fractions(basin_map)
    speeds = list(shares)
    labels = sorted({lab for s in shares.values() for lab in s}, key=lambda lab: list(BASIN_COLORS).index(lab)
                    if lab in BASIN_COLORS else len(BASIN_COLORS))
    if len(speeds) >= 2:
        fig, (ax, top, branches) = subplots(3, 1, figsize=(8.0, 9.6), gridspec_kw={"height_ratios": [4, 1, 6]})
        _draw_branches(follow_attractors(basin_map), top, branches, options)
        top.sharex(branches)
    else:
        fig, ax = subplots(figsize=(7.5, 4.2))
    bottom = np.zeros(len(speeds))
    seen: dict = {}
    for lab in labels:
        values = np.array([shares[U].get(lab, 0.0) for U in speeds])
        color = _basin_color(lab, seen) if lab != "not settled / failed" else "white"
        ax.bar(range(len(speeds)), 100 * values, bottom=100 * bottom, color=color, edgecolor="0.3", lw=0.5, label=lab)
        bottom += values
    ax.set_xticks(range(len(speeds)), [f"{U:g}" for U in speeds])
    ax.set_xlabel(SPEED)
    ax.set_ylabel("share of the initial-state grid (%)")
    ax.set_ylim(0, 100)
    ax.set_title(f"{options.title('Attractor shares')}: fraction of initial states reaching each attractor",
                 fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.tight_layout()
    return fig


def _paper_speeds() -> list[tuple[float, str]]:
    """The paper's speeds a basin sweep is read against (m/s): the Hopf, the first doubling,
    the static state (analysis/paper/paper.yaml)."""
    paper = paper_values()
    return [(float(paper["hopf_speed"]), "$U_H$"), (float(paper["period_doubling_speed"]), "period 2"),
            (float(paper["static_stable_at"]), "static")]


def basin_branches(basin_map: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Beyond the paper: the fraction of starts reaching each attractor, followed over U
    (:func:`analysis.wing.basins.follow_attractors`), with its binomial 2 s.e.; along the top
    the attractor most starts reach; the paper's U_H, first doubling and static speed marked.
    A branch's first and last points are where it appears and vanishes (the dataset's
    ``event``)."""
    fig, (top, ax) = subplots(2, 1, figsize=(8.0, 6.2), sharex=True, gridspec_kw={"height_ratios": [1, 6]})
    _draw_branches(follow_attractors(basin_map), top, ax, options)
    fig.tight_layout()
    return fig


def _draw_branches(followed: xr.Dataset, top, ax, options: FigureOptions) -> None:
    """The followed fractions on ``ax`` and the most-reached attractor on ``top``."""
    U = followed["U"].values
    seen: dict = {}
    colors = {}
    for b in followed["branch"].values:
        label = str(followed["branch_label"].values[b])
        colors[b] = _basin_color(label, seen)
        p = followed["fraction"].isel(branch=b).values
        se = followed["fraction_se"].isel(branch=b).values
        present = np.isfinite(p)
        ax.errorbar(U[present], 100 * p[present], yerr=200 * se[present], fmt="o-", ms=4, capsize=2, lw=1,
                    color=colors[b], mec="0.2", label=f"{b}: {label}")
    unsettled = followed["unsettled_fraction"].values
    if np.any(unsettled > 0):
        ax.plot(U, 100 * unsettled, "x:", color="0.4", label="not settled / failed")
    for speed, name in _paper_speeds():
        for axis in (top, ax):
            axis.axvline(speed, color="k", ls="--", lw=0.8)
        top.text(speed, 1.05, f"paper: {name}", fontsize=7, ha="center", va="bottom", transform=top.get_xaxis_transform())
    step = np.diff(U).min()
    for u, b in zip(U, followed["leading_branch"].values):
        if b >= 0:
            top.bar(u, 1, width=0.9 * step, color=colors[int(b)], edgecolor="0.3", lw=0.4)
    top.set_yticks([])
    top.set_ylabel("most\nstarts", fontsize=7)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"starts reaching the attractor (%), $\pm$ 2 s.e.")
    ax.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    n = int(followed["n_runs"].max())
    ax.set_title(f"{options.title('Attractors followed over U')}: {n} starts per speed", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
