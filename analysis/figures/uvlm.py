"""The UVLM alone: the free wake (Fig. 3), the steady polar (Fig. 4) and the plunging wing (Fig. 5)."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from solver.coupled import checkpoint_run
from solver.io import read_dataset

from .style import DEFAULT_OPTIONS, FigureOptions, new_figure, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: What a heave run is, in the words of the readers' errors.
PRESCRIBED = "a prescribed-motion UVLM run (python -m solver prescribed)"


@dataclass(frozen=True)
class WakeSnapshot:
    """The wake and the wing at the end of a UVLM run (a solver state file).

    ``nodes``: wake lattice nodes (rows x spanwise nodes x 3, m; x downstream, z up);
    ``h``, ``alpha``: plunge (m, positive down) and pitch (rad); ``time`` (s); ``config``:
    the run's configuration mapping (``chord``, ``span``, ``x_ea``, ``U``, ``lattice``)."""

    nodes: np.ndarray
    h: float
    alpha: float
    time: float
    config: dict


def read_wake_snapshot(path: str | Path) -> WakeSnapshot:
    """The :class:`WakeSnapshot` of a UVLM run's state file; another file (e.g. a strip-model
    checkpoint, which holds no wake) is refused naming it."""
    checkpoint_run(path, aero="uvlm")
    with np.load(path, allow_pickle=False) as data:
        y = np.array(data["state/y"])[0]
        return WakeSnapshot(nodes=np.array(data["aero/wake_nodes"]), h=float(y[0]), alpha=float(y[2]),
                            time=float(data["state/t0"]) + int(data["state/step"]) * float(data["state/dt"]),
                            config=json.loads(str(data["checkpoint/meta"]))["config"])


def read_polar(path: str | Path) -> xr.Dataset:
    """A steady UVLM polar (``python -m solver polar``), read whole."""
    return read_dataset(path, "a steady UVLM polar (python -m solver polar)", variables=("CL",), dims=("alpha",))


def read_heave(path: str | Path) -> xr.Dataset:
    """A prescribed-motion UVLM run (``python -m solver prescribed``) with its ``omega``, read whole."""
    ds = read_dataset(path, PRESCRIBED, variables=("CL", "wake_rows"), dims=("time",))
    if "omega" not in ds.attrs:
        raise ValueError(f"file {str(path)!r} has no 'omega' attribute; expected {PRESCRIBED}, which records it")
    return ds


def wake(snapshots: Sequence[WakeSnapshot], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 3: the free wake behind the wing at the end of UVLM runs, one panel per snapshot."""
    if not snapshots:
        raise ValueError("figure 'wake' needs at least one state file")
    fig = new_figure(figsize=(6.5 * len(snapshots), 4.3))
    for i, snap in enumerate(snapshots):
        nodes, config = snap.nodes, snap.config
        chord, span, x_ea = config["chord"], config["span"], config["x_ea"]
        symmetric = config["lattice"]["symmetric"]
        h, alpha = snap.h, snap.alpha
        ax = fig.add_subplot(1, len(snapshots), i + 1, projection="3d")
        sides = (1.0, -1.0) if symmetric else (1.0,)
        for side in sides:
            for j in range(nodes.shape[1]):  # streamwise lines, one per spanwise node
                ax.plot(nodes[:, j, 0], side * nodes[:, j, 1], nodes[:, j, 2], color="tab:blue", lw=0.5)
            for r in range(0, nodes.shape[0], 2):  # every other spanwise line
                ax.plot(nodes[r, :, 0], side * nodes[r, :, 1], nodes[r, :, 2], color="tab:blue", lw=0.3, alpha=0.6)
        # the wing: chord line rotated by alpha about the elastic axis, at plunge h (down)
        x_le = x_ea - x_ea * math.cos(alpha)
        z_le = -h + x_ea * math.sin(alpha)
        x_te = x_ea + (chord - x_ea) * math.cos(alpha)
        z_te = -h - (chord - x_ea) * math.sin(alpha)
        y_tip = span / 2 if symmetric else span
        y_root = -span / 2 if symmetric else 0.0
        wing = np.array([[x_le, y_root, z_le], [x_te, y_root, z_te], [x_te, y_tip, z_te], [x_le, y_tip, z_le],
                         [x_le, y_root, z_le]])
        ax.plot(wing[:, 0], wing[:, 1], wing[:, 2], color="k", lw=1.5)
        ax.set_xlabel("x (m, downstream)")
        ax.set_ylabel("y (m, span)")
        ax.set_title(f"U = {config['U']:g} m/s, t = {snap.time:.3g} s\n"
                     f"h = {h:.3g} m, alpha = {alpha:.3g} rad; {nodes.shape[0]} wake rows")
        # true x : y scale; z stretched so that the sheet's shape shows (stated in the label)
        extent = np.ptp(np.concatenate([nodes.reshape(-1, 3), wing]), axis=0)
        z_stretch = max(1.0, 0.2 * extent[0] / max(extent[2], 1e-12))
        ax.set_box_aspect((extent[0], 2 * extent[1] if symmetric else extent[1], extent[2] * z_stretch))
        ax.set_zlabel(f"z (m, up; scale x{z_stretch:.0f})" if z_stretch > 1.5 else "z (m, up)")
        ax.view_init(elev=20, azim=-60)
    fig.suptitle(f"{options.title('Fig. 3')}: free wake behind the wing (UVLM)")
    fig.tight_layout()
    return fig


def polar(ds: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 4: steady CL against the angle of attack (``ds``: :func:`read_polar`)."""
    fig, ax = subplots(figsize=(5.5, 4.2))
    alpha_deg = np.degrees(ds["alpha"].values)
    ax.plot(alpha_deg, ds["CL"].values, "o-", label=f"UVLM, {ds.attrs.get('camber', '')} mean line, "
            f"{ds.attrs.get('n_chord', '?')} x {ds.attrs.get('n_span', '?')} panels")
    if alpha_deg.size >= 2:
        slope = np.polyfit(np.radians(alpha_deg), ds["CL"].values, 1)[0]
        ax.text(0.03, 0.9, rf"$dC_L/d\alpha$ = {slope:.3f} /rad", transform=ax.transAxes)
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel(r"$C_L$")
    ax.set_title(f"{options.title('Fig. 4')}: rectangular wing, AR {ds.attrs.get('aspect_ratio', '?')}")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    return fig


def heave(runs: Sequence[xr.Dataset], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 5: CL of a plunging wing against the phase omega t over the last period
    (``runs``: :func:`read_heave`, one per reduced frequency)."""
    if not runs:
        raise ValueError("figure 'heave' needs at least one heave run")
    fig, ax = subplots(figsize=(6, 4.2))
    for ds in runs:
        omega = float(ds.attrs["omega"])
        period = 2 * math.pi / omega
        t = ds["time"].values
        last = t >= t[-1] - period
        phase = np.degrees(omega * t[last]) % 360.0
        order = np.argsort(phase)
        ax.plot(phase[order], ds["CL"].values[last][order], label=f"k = {float(ds.attrs['reduced_frequency']):g}")
    first = runs[0].attrs
    ax.set_xlabel(r"$\omega t$ (deg), last period")
    ax.set_ylabel(r"$C_L$")
    ax.set_title(f"{options.title('Fig. 5')}: plunging wing, AR {first.get('aspect_ratio', '?')}, "
                 rf"$\alpha$ = {first.get('alpha', '?')}$^\circ$, h = {first.get('plunge_amplitude', '?')} c sin $\omega t$")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig
