"""Rows R2 and R8 of the reproduction table in the light of the basin maps
(``python -m analysis basins-table``): which initial states reach which attractor, in words.

The basin map itself is :mod:`analysis.wing.basins`; the paper's values are ``paper.yaml``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..wing.basins import attractor_fractions
from .reproduction import paper_values
from .table import Row

__all__ = ["basin_context", "basin_rows"]


def _where(basins_row: xr.Dataset, mask: np.ndarray) -> str:
    """The initial states under ``mask`` in words: ranges of each IC axis, sign of alpha0."""
    dims = list(basins_row["label"].dims)
    grids = np.meshgrid(*(basins_row[d].values for d in dims), indexing="ij")
    parts = []
    for name, grid in zip(dims, grids):
        values = grid[mask]
        units = basins_row[name].attrs.get("units", "")
        parts.append(f"{name} {values.min():.3g} to {values.max():.3g} {units}")
    if "alpha0" in dims:
        alpha0 = grids[dims.index("alpha0")][mask]
        parts.append(f"{100 * np.mean(alpha0 > 0):.0f} % with alpha0 > 0")
    return ", ".join(parts)


def basin_context(basins: xr.Dataset, U: float) -> str:
    """Which initial states reach which attractor at the grid speed nearest ``U``, in words."""
    row = basins.sel(U=U, method="nearest")
    labels = np.asarray(row["label"].values).astype(str)
    with_run = labels != "no run"
    parts = []
    for label, share in attractor_fractions(basins)[float(row["U"])].items():
        mask = np.isin(labels, ("not settled", "failed")) if label == "not settled / failed" else labels == label
        parts.append(f"{label} {100 * share:.0f} % ({_where(row, mask & with_run)})")
    text = f"{float(row['U']):g} m/s, {int(with_run.sum())} initial states: " + "; ".join(parts)
    grids = np.meshgrid(*(row[d].values for d in row["label"].dims), indexing="ij")
    at_origin = np.all([grid == 0 for grid in grids], axis=0)
    if at_origin.any() and (labels == "rest").sum() == at_origin.sum() and set(labels[at_origin]) == {"rest"}:
        text += (" (rest only from the zero start: the trivial equilibrium itself, which nothing perturbs "
                 "since a flat wing at zero incidence carries no load, stable or not)")
    return text


def basin_rows(basins: xr.Dataset) -> list:
    """Rows R2 and R8 of the reproduction table in the light of the basin maps."""
    speeds = [float(u) for u in basins["U"].values]
    rows = []
    for U in speeds:
        shares = attractor_fractions(basins)[U]
        sides = {side: sum(v for k, v in shares.items() if k.endswith(side)) for side in ("+", "-")}
        rows.append(Row("R2 (basins)", f"branches at {U:g} m/s: the side each initial state settles on",
                        "upper / lower branch from initial pitch of either sign",
                        basin_context(basins, U), "not available",
                        f"+ side {100 * sides['+']:.0f} %, - side {100 * sides['-']:.0f} %, "
                        f"neither {100 * (1 - sides['+'] - sides['-']):.0f} %",
                        note="the paper's branches are two of these basins; the rest reach other attractors"))
    R8 = paper_values()["static_points"][1]  # R8: the static equilibrium again at 32 m/s
    U32 = min(speeds, key=lambda u: abs(u - R8["U"]))
    shares = attractor_fractions(basins)[U32]
    static = sum(v for k, v in shares.items() if k.startswith("static"))
    rows.append(Row("R8 (basins)", f"{R8['U']:g} m/s: static equilibrium again, from which initial states",
                    f"static equilibrium ({R8['alpha']:g} rad / {R8['h']:g} m)", basin_context(basins, R8["U"]),
                    "not available", f"{100 * static:.0f} % of the initial states reach a static equilibrium"
                    + ("" if U32 == R8["U"] else f" (at {U32:g} m/s, the grid speed nearest {R8['U']:g})"),
                    note="the paper ran one initial state per branch"))
    return rows
