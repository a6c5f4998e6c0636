"""Settled responses against the cubic pitch stiffness k_alpha2, one line per speed, from the
stiffness summary (``read_summary(path, "k_alpha2")``): means (Fig. 18) and LCO peaks (Fig. 19)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import xarray as xr

from .bifurcation import known
from .style import DEFAULT_OPTIONS, K2, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _stiffness_panels(summary: xr.Dataset, quantities, title: str) -> Figure:
    fig, axes = subplots(len(quantities), 1, figsize=(7, 3.2 * len(quantities)), sharex=True, squeeze=False)
    for U in summary["U"].values:
        rows = summary.sel(U=U)
        k = rows["k_alpha2"].values
        ok = known(rows)
        for ax, (ylabel, values) in zip(axes[:, 0], quantities):
            for j, (suffix, marker) in enumerate(values):
                y = suffix(rows)
                ax.plot(k[ok], y[ok], marker + "-", ms=4, label=f"U = {U:g} m/s{'' if j == 0 else ' (min)'}")
            ax.set_ylabel(ylabel)
    axes[-1, 0].set_xlabel(K2)
    for ax in axes[:, 0]:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0, 0].set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def stiffness_means(summary: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 18: settled mean pitch and plunge against k_alpha2 at each speed."""
    return _stiffness_panels(summary, [
        (r"mean $\alpha$ (rad)", [(lambda r: r["mean_alpha"].values, "o")]),
        (r"mean $h$ (m, positive down)", [(lambda r: r["mean_h"].values, "o")]),
    ], f"{options.title('Fig. 18')}: mean values over " + r"$k_{\alpha 2}$")


def stiffness_amplitudes(summary: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 19: largest maxima and smallest minima of pitch and plunge against k_alpha2."""
    return _stiffness_panels(summary, [
        (r"$\alpha$ peaks (rad)", [(lambda r: r["alpha_max"].values, "^"), (lambda r: r["alpha_min"].values, "v")]),
        (r"$h$ peaks (m, positive down)", [(lambda r: r["h_max"].values, "^"), (lambda r: r["h_min"].values, "v")]),
    ], f"{options.title('Fig. 19')}: LCO amplitudes over " + r"$k_{\alpha 2}$")
