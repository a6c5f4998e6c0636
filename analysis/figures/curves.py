"""Two-parameter bifurcation curves in the plane (U, p) (``python -m analysis curve``
outputs), with the paper's U_H, first doubling and static-again speeds marked."""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np
import xarray as xr

from solver import Parameters

from ..paper.reproduction import paper_values
from .style import DEFAULT_OPTIONS, SPEED, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Colour and label of each curve kind.
CURVE_STYLE = {
    "pitchfork": ("tab:gray", "pitchfork U_D (real eigenvalue through 0)"),
    "hopf": ("tab:red", "Hopf U_H of the static branches"),
    "restabilisation": ("tab:green", "static branches stable again"),
    "doubling": ("tab:purple", "first period doubling of the small LCO"),
    "fold": ("tab:orange", "fold of the large LCO (its lowest speed)"),
}
#: Line and marker of each model: the strip model's curves are dense, the UVLM's a few points.
MODEL_STYLE = {"strip": {"linestyle": "-", "marker": ".", "ms": 3}, "uvlm": {"linestyle": "--", "marker": "o", "ms": 5}}
#: The paper's speeds marked on the figure (key of ``paper.yaml``, label).
PAPER_MARKS = (("hopf_speed", "paper U_H"), ("period_doubling_speed", "paper period 2"),
               ("static_stable_at", "paper static again"))


def read_curves(paths: Sequence[str]) -> list[xr.Dataset]:
    """The curves' datasets; all must share one parameter (``ValueError`` naming the files otherwise)."""
    curves = [xr.load_dataset(p) for p in paths]
    names = {ds.attrs.get("parameter") for ds in curves}
    if len(names) != 1 or None in names:
        raise ValueError(f"--curves must be curves of one parameter (python -m analysis curve outputs); got "
                         f"parameters {sorted(str(n) for n in names)} in {list(paths)}")
    return curves


def curves(datasets: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """The curves in (U, p), one colour per bifurcation, one line style per model; the
    paper's speeds (``paper.yaml``) as vertical lines, the default wing's value of p as a
    horizontal one."""
    name = datasets[0].attrs["parameter"]
    paper = paper_values()
    default = float(Parameters().to_mapping()[name])
    fig, ax = subplots(1, 1, figsize=(7, 4.5))
    for ds in datasets:
        color, label = CURVE_STYLE[ds.attrs["curve"]]
        aero = ds.attrs["aero_model"]
        if ds.sizes["point"] == 0:
            continue
        ax.plot(ds["U"].values, ds[name].values, color=color, label=f"{label} ({aero})", **MODEL_STYLE[aero])
        if ds.attrs.get("status") == "lost":
            ax.plot(ds["U"].values[-1:], ds[name].values[-1:], "x", color=color, ms=8)
    for (key, label), style in zip(PAPER_MARKS, (":", "-.", "--")):
        ax.axvline(float(paper[key]), color="black", linestyle=style, lw=0.8, label=f"{label} {paper[key]:g} m/s")
    if np.isfinite(default):
        ax.axhline(default, color="tab:blue", lw=0.6, alpha=0.6, label=f"default {name} = {default:g}")
    units = datasets[0][name].attrs.get("units", "1")
    ax.set_xlabel(SPEED)
    ax.set_ylabel(f"{name} ({units})" if units != "1" else name)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(f"{options.title('Bifurcation curves')} in (U, {name}); x: a curve lost there", fontsize=10)
    fig.tight_layout()
    return fig
