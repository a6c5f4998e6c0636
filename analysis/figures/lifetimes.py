"""The survival of the wing's chaotic transients at one speed, from a lifetimes
dataset (``python -m analysis lifetimes``; :func:`analysis.paper.evidence.read_lifetimes`
checks one speed's file, :func:`read_survival` what this figure reads)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from solver.io import read_dataset

from .style import DEFAULT_OPTIONS, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def read_survival(path: str | Path) -> xr.Dataset:
    """A lifetimes dataset with its survival curve, read whole."""
    return read_dataset(path, "a lifetimes dataset (python -m analysis lifetimes)",
                        variables=("survival_time", "survival"))


def survival(ds: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Beyond the paper: the fraction of runs still aperiodic against time, log
    axis, with the fitted exponential tail beyond t0."""
    t, S = ds["survival_time"].values, ds["survival"].values
    horizon = float(ds.attrs["fit_horizon"])
    fig, ax = subplots(figsize=(6.5, 4.2))
    # Kaplan-Meier steps, drawn to the horizon; the axis ends at half of one run's share,
    # and a survival of zero (every run escaped) is drawn on that edge
    floor = 0.5 / ds.sizes["run"]
    steps_t = np.append(t, horizon)
    steps_s = np.maximum(np.append(S, S[-1]), floor)
    ax.step(steps_t, steps_s, where="post", color="k", label="runs still aperiodic (Kaplan-Meier)")
    censored = ds["escaped"].values == 0
    if censored.any():
        ax.plot(ds["escape_time"].values[censored], np.full(censored.sum(), max(S[-1], 1e-3)), "|", color="tab:blue",
                ms=10, label=f"censored: {int(censored.sum())} never escaped")
    t0, kappa = float(ds.attrs["fit_t0"]), float(ds.attrs["fit_escape_rate"])
    if kappa > 0:
        s0 = float(S[np.searchsorted(t, t0, side="right") - 1])
        tt = np.linspace(t0, min(horizon, t0 + math.log(s0 / floor) / kappa), 100)
        ax.plot(tt, s0 * np.exp(-kappa * (tt - t0)), "--", color="tab:red",
                label=rf"fit beyond $t_0$ = {t0:g} s: $\tau$ = {float(ds.attrs['fit_lifetime']):.3g} "
                      rf"$\pm$ {float(ds.attrs['fit_lifetime_se']):.2g} s")
    ax.set_yscale("log")
    ax.set_ylim(floor, 1.5)
    ax.set_xlabel(r"time since the start on the aperiodic set (s)")
    ax.set_ylabel("fraction still aperiodic")
    # all escaped: end the axis after the last escape rather than at an empty horizon
    ax.set_xlim(0, horizon if censored.any() else min(horizon, 1.1 * float(ds["escape_time"].max())))
    U = float(ds["U"]) if "U" in ds.coords else math.nan
    ax.set_title(f"{options.title('Chaotic transients')}: U = {U:g} m/s ({ds.attrs.get('aero_model', '')}), "
                 f"{ds.sizes['run']} runs", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
