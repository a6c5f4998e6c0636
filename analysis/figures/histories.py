"""Time histories of pitch and plunge: over U (Fig. 6), at a high speed (Fig. 11), after
gusts (Figs. 13-16) and over the cubic pitch stiffness (Fig. 17). Each takes run datasets
(:func:`solver.io.read_run`) and draws one row per run."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import xarray as xr

from .style import ALPHA, DEFAULT_OPTIONS, PLUNGE, TIME, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def speed_of(ds: xr.Dataset) -> float:
    """The run's (or summary row's) flow speed U (m/s)."""
    return float(ds["U"].values)


def run_label(ds: xr.Dataset, *fields: str) -> str:
    """The run in words: its ``U``, ``gust`` and/or ``k_alpha2``, and its status unless ok."""
    parts = []
    for name in fields:
        if name == "U":
            parts.append(f"U = {speed_of(ds):g} m/s")
        elif name == "gust":
            amplitude = float(ds["gust_amplitude"].values)
            parts.append("no gust" if amplitude == 0 else f"gust {100 * amplitude:g} % U")
        elif name == "k_alpha2":
            parts.append(rf"$k_{{\alpha 2}}$ = {float(ds['k_alpha2'].values):g}")
    status = str(ds.attrs.get("status", "ok"))
    if status != "ok":
        parts.append(f"[{status[:40]}]")
    return ", ".join(parts)


def _histories(runs: Sequence[xr.Dataset], fields: Sequence[str], title: str,
               front_time: float | None = None) -> Figure:
    fig, axes = subplots(len(runs), 2, figsize=(10, 1.9 * len(runs) + 1), sharex=True, squeeze=False)
    for row, ds in zip(axes, runs):
        t = ds["time"].values
        row[0].plot(t, ds["alpha"].values, lw=0.8)
        row[1].plot(t, ds["h"].values, lw=0.8, color="tab:orange")
        row[0].set_ylabel(ALPHA)
        row[1].set_ylabel(PLUNGE)
        row[0].set_title(run_label(ds, *fields), fontsize=9, loc="left")
        if front_time is not None:
            for ax in row:
                ax.axvline(front_time, color="0.5", ls=":", lw=1)
    for ax in axes[-1]:
        ax.set_xlabel(TIME)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def _require_runs(runs: Sequence[xr.Dataset], kind: str) -> None:
    if not runs:
        raise ValueError(f"figure {kind!r} needs at least one run")


def time_histories(runs: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 6: pitch and plunge time histories at several speeds (sorted by U)."""
    _require_runs(runs, "time_histories")
    return _histories(sorted(runs, key=speed_of), ("U",), f"{options.title('Fig. 6')}: time histories over U")


def decay(runs: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 11: time history at a high speed (the paper's 32 m/s: back to a static equilibrium)."""
    _require_runs(runs, "decay")
    return _histories(runs, ("U",), f"{options.title('Fig. 11')}: time history at U = {speed_of(runs[0]):g} m/s")


def gust_response(runs: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Figs. 13-16: responses at one speed to one-minus-cosine gusts of several amplitudes
    (sorted by amplitude; the dotted line is the gust front's arrival at the leading edge)."""
    _require_runs(runs, "gust_response")
    runs = sorted(runs, key=lambda ds: float(ds["gust_amplitude"].values))
    front = float(runs[-1].attrs.get("gust.front_time", math.nan))
    return _histories(runs, ("gust",), f"{options.title('Gust')}: gust responses at U = {speed_of(runs[0]):g} m/s "
                      f"(dotted: gust front at the leading edge, t = {front:g} s)",
                      front_time=front if math.isfinite(front) else None)


def stiffness_histories(runs: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 17: time histories for several cubic pitch stiffnesses at one speed (sorted by k_alpha2)."""
    _require_runs(runs, "stiffness_histories")
    runs = sorted(runs, key=lambda ds: float(ds["k_alpha2"].values))
    return _histories(runs, ("k_alpha2",), f"{options.title('Fig. 17')}: time histories over "
                      rf"$k_{{\alpha 2}}$ at U = {speed_of(runs[0]):g} m/s")
