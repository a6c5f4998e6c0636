"""Figures of the workflow (results/figures/), drawn from run files and aggregates.

One function per figure kind; :func:`draw` dispatches by name and writes a PNG and a PDF
with the same stem. The command line is ``python -m analysis figure KIND --out FIG.png ...``
(:func:`register`). Conventions of the paper: ``h`` positive down (m), ``alpha`` positive
nose up (rad), time in s, speeds in m/s, frequencies in Hz, spectra in dB.

Kinds (paper figure in brackets): ``wake`` [3], ``polar`` [4], ``heave`` [5],
``time_histories`` [6], ``bifurcation`` [7], ``lco_amplitudes`` [8], ``dynamics`` [9],
``separation`` [10], ``decay`` [11], ``gust_response`` [13-16], ``stiffness_histories``
[17], ``stiffness_means`` [18], ``stiffness_amplitudes`` [19], and beyond the paper
``orbit_diagram``, ``lyapunov``, ``gust_jump_map``, the basin maps ``basins`` (one
speed) and ``basin_fractions`` (issue 8), and ``lifetimes``, the survival of chaotic
transients (issue 17).

The numbers drawn come from :mod:`analysis` (summaries, :func:`analysis.response.analyse_run`,
:mod:`analysis.reproduction`); nothing here changes them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import xarray as xr

from solver.cli import output_path
from solver.coupled import checkpoint_run
from solver.io import atomic_path, read_dataset, read_run

from .paper.reproduction import (
    UNKNOWN_REGIMES, bifurcation_speeds, gust_outcomes, read_equilibria, read_lifetimes_table, read_lyapunov_table,
)
from .response.summary import read_summary
from .settings import AnalysisSettings
from .wing.basins import read_basin_map

#: matplotlib.pyplot, imported (with the Agg backend) by :func:`draw` only, so that
#: ``python -m analysis`` commands that draw nothing do not pay for it.
plt = None


def _pyplot():
    global plt
    if plt is None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as pyplot

        plt = pyplot
    return plt

__all__ = ["FIGURE_KINDS", "draw", "register"]

ALPHA = r"$\alpha$ (rad)"
ALPHA_DOT = r"$\dot\alpha$ (rad/s)"
PLUNGE = r"$h$ (m, positive down)"
TIME = r"$t$ (s)"
SPEED = r"$U$ (m/s)"
K2 = r"$k_{\alpha 2}$ (N m/rad$^3$)"
BRANCH_STYLE = {1.0: {"color": "tab:blue", "label": "upper branch (initial pitch > 0)"},
                -1.0: {"color": "tab:red", "label": "lower branch (initial pitch < 0)"}}
SPEED_MARKS = {"pitchfork": ("U$_s$", "0.35"), "hopf": ("U$_H$", "tab:green"), "period_2": ("PD$_1$", "tab:purple"),
               "period_4": ("PD$_2$", "tab:brown"), "aperiodic": ("chaos", "tab:olive")}


# ----------------------------------------------------------------------------- helpers
PRESCRIBED = "a prescribed-motion UVLM run (python -m solver prescribed)"


def _require(value, option: str, kind: str):
    if not value:
        raise ValueError(f"figure {kind!r} needs {option}")
    return value


def _save(fig: plt.Figure, out: str | Path, dpi: int) -> list[Path]:
    """PNG at ``dpi`` and a PDF beside it (same stem); no timestamps, so reruns give equal files."""
    out = Path(out)
    if out.suffix.lower() != ".png":
        raise ValueError(f"--out must end in .png (the PDF is written beside it), got {out}")
    pdf = out.with_suffix(".pdf")
    # atomic, each: a killed job leaves no figure that looks complete; the temporary name
    # ends in .part, so the format is given
    with atomic_path(out) as partial:
        fig.savefig(partial, format="png", dpi=dpi, metadata={"Software": None})
    with atomic_path(pdf) as partial:
        fig.savefig(partial, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)
    return [out, pdf]


def _speed_of(ds: xr.Dataset) -> float:
    return float(ds["U"].values)


def _run_label(ds: xr.Dataset, *fields: str) -> str:
    parts = []
    for name in fields:
        if name == "U":
            parts.append(f"U = {_speed_of(ds):g} m/s")
        elif name == "gust":
            amplitude = float(ds["gust_amplitude"].values)
            parts.append("no gust" if amplitude == 0 else f"gust {100 * amplitude:g} % U")
        elif name == "k_alpha2":
            parts.append(rf"$k_{{\alpha 2}}$ = {float(ds['k_alpha2'].values):g}")
    status = str(ds.attrs.get("status", "ok"))
    if status != "ok":
        parts.append(f"[{status[:40]}]")
    return ", ".join(parts)


def _mark_speeds(axes, speeds: dict, equilibria_speeds: dict | None = None) -> None:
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


def _branches(summary: xr.Dataset) -> list[float]:
    return [float(b) for b in summary["branch"].values] if "branch" in summary.dims else [1.0]


def _branch(summary: xr.Dataset, branch: float) -> xr.Dataset:
    return summary.sel(branch=branch) if "branch" in summary.dims else summary


def _known(rows: xr.Dataset) -> np.ndarray:
    return ~np.isin(np.asarray(rows["regime"].values).astype(str), UNKNOWN_REGIMES + ("failed",))


def _segments(mask: np.ndarray) -> list[slice]:
    """Runs of consecutive True entries."""
    out, start = [], None
    for i, flag in enumerate(list(mask) + [False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            out.append(slice(start, i))
            start = None
    return out


# ----------------------------------------------------------------------------- UVLM alone
def figure_wake(args) -> plt.Figure:
    """Fig. 3: the free wake behind the wing at the end of UVLM runs (solver state files)."""
    states = _require(args.states, "--states STATE.npz ...", "wake")
    fig = plt.figure(figsize=(6.5 * len(states), 4.3))
    for path in states:
        checkpoint_run(path, aero="uvlm")  # only a UVLM run's checkpoint holds a wake
    for i, path in enumerate(states):
        with np.load(path, allow_pickle=False) as data:
            nodes = np.array(data["aero/wake_nodes"])
            y = np.array(data["state/y"])[0]
            meta = json.loads(str(data["checkpoint/meta"]))
        config = meta["config"]
        chord, span, x_ea = config["chord"], config["span"], config["x_ea"]
        symmetric = config["lattice"]["symmetric"]
        h, alpha = float(y[0]), float(y[2])
        ax = fig.add_subplot(1, len(states), i + 1, projection="3d")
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
        ax.set_title(f"U = {config['U']:g} m/s, t = {float(data_time(path)):.3g} s\n"
                     f"h = {h:.3g} m, alpha = {alpha:.3g} rad; {nodes.shape[0]} wake rows")
        # true x : y scale; z stretched so that the sheet's shape shows (stated in the label)
        extent = np.ptp(np.concatenate([nodes.reshape(-1, 3), wing]), axis=0)
        z_stretch = max(1.0, 0.2 * extent[0] / max(extent[2], 1e-12))
        ax.set_box_aspect((extent[0], 2 * extent[1] if symmetric else extent[1], extent[2] * z_stretch))
        ax.set_zlabel(f"z (m, up; scale x{z_stretch:.0f})" if z_stretch > 1.5 else "z (m, up)")
        ax.view_init(elev=20, azim=-60)
    fig.suptitle(f"{args.label or 'Fig. 3'}: free wake behind the wing (UVLM)")
    fig.tight_layout()
    return fig


def data_time(state_path: str | Path) -> float:
    """Time (s) of a solver state file (a run checkpoint): t0 + step dt."""
    with np.load(state_path, allow_pickle=False) as data:
        return float(data["state/t0"]) + int(data["state/step"]) * float(data["state/dt"])


def figure_polar(args) -> plt.Figure:
    """Fig. 4: steady CL against the angle of attack."""
    ds = read_dataset(_require(args.polar, "--polar POLAR.nc", "polar"), "a steady UVLM polar (python -m solver polar)",
                      variables=("CL",), dims=("alpha",))
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    alpha_deg = np.degrees(ds["alpha"].values)
    ax.plot(alpha_deg, ds["CL"].values, "o-", label=f"UVLM, {ds.attrs.get('camber', '')} mean line, "
            f"{ds.attrs.get('n_chord', '?')} x {ds.attrs.get('n_span', '?')} panels")
    if alpha_deg.size >= 2:
        slope = np.polyfit(np.radians(alpha_deg), ds["CL"].values, 1)[0]
        ax.text(0.03, 0.9, rf"$dC_L/d\alpha$ = {slope:.3f} /rad", transform=ax.transAxes)
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel(r"$C_L$")
    ax.set_title(f"{args.label or 'Fig. 4'}: rectangular wing, AR {ds.attrs.get('aspect_ratio', '?')}")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    return fig


def figure_heave(args) -> plt.Figure:
    """Fig. 5: CL of a plunging wing against the phase omega t over the last period."""
    runs = [read_dataset(p, PRESCRIBED, variables=("CL", "wake_rows"), dims=("time",))
            for p in _require(args.runs, "--runs HEAVE.nc ...", "heave")]
    for path, ds in zip(args.runs, runs):
        if "omega" not in ds.attrs:
            raise ValueError(f"file {str(path)!r} has no 'omega' attribute; expected {PRESCRIBED}, which records it")
    fig, ax = plt.subplots(figsize=(6, 4.2))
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
    ax.set_title(f"{args.label or 'Fig. 5'}: plunging wing, AR {first.get('aspect_ratio', '?')}, "
                 rf"$\alpha$ = {first.get('alpha', '?')}$^\circ$, h = {first.get('plunge_amplitude', '?')} c sin $\omega t$")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- time histories
def _histories(runs: Sequence[xr.Dataset], fields: Sequence[str], title: str,
               front_time: float | None = None) -> plt.Figure:
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 1.9 * len(runs) + 1), sharex=True, squeeze=False)
    for row, ds in zip(axes, runs):
        t = ds["time"].values
        row[0].plot(t, ds["alpha"].values, lw=0.8)
        row[1].plot(t, ds["h"].values, lw=0.8, color="tab:orange")
        row[0].set_ylabel(ALPHA)
        row[1].set_ylabel(PLUNGE)
        row[0].set_title(_run_label(ds, *fields), fontsize=9, loc="left")
        if front_time is not None:
            for ax in row:
                ax.axvline(front_time, color="0.5", ls=":", lw=1)
    for ax in axes[-1]:
        ax.set_xlabel(TIME)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def figure_time_histories(args) -> plt.Figure:
    """Fig. 6: pitch and plunge time histories at several speeds."""
    runs = sorted((read_run(p) for p in _require(args.runs, "--runs RUN.nc ...", "time_histories")), key=_speed_of)
    return _histories(runs, ("U",), f"{args.label or 'Fig. 6'}: time histories over U")


def figure_decay(args) -> plt.Figure:
    """Fig. 11: time history at a high speed (the paper's 32 m/s: back to a static equilibrium)."""
    runs = [read_run(p) for p in _require(args.runs, "--runs RUN.nc", "decay")]
    return _histories(runs, ("U",), f"{args.label or 'Fig. 11'}: time history at U = {_speed_of(runs[0]):g} m/s")


def figure_gust_response(args) -> plt.Figure:
    """Figs. 13-16: responses at one speed to one-minus-cosine gusts of several amplitudes."""
    runs = sorted((read_run(p) for p in _require(args.runs, "--runs RUN.nc ...", "gust_response")),
                  key=lambda ds: float(ds["gust_amplitude"].values))
    front = float(runs[-1].attrs.get("gust.front_time", math.nan))
    return _histories(runs, ("gust",), f"{args.label or 'Gust'}: gust responses at U = {_speed_of(runs[0]):g} m/s "
                      f"(dotted: gust front at the leading edge, t = {front:g} s)",
                      front_time=front if math.isfinite(front) else None)


def figure_stiffness_histories(args) -> plt.Figure:
    """Fig. 17: time histories for several cubic pitch stiffnesses at one speed."""
    runs = sorted((read_run(p) for p in _require(args.runs, "--runs RUN.nc ...", "stiffness_histories")),
                  key=lambda ds: float(ds["k_alpha2"].values))
    return _histories(runs, ("k_alpha2",), f"{args.label or 'Fig. 17'}: time histories over "
                      rf"$k_{{\alpha 2}}$ at U = {_speed_of(runs[0]):g} m/s")


# ----------------------------------------------------------------------------- sweeps over U
def _stability_speeds(args, equilibria: xr.Dataset | None) -> dict:
    """Speeds from the stability machinery (equilibria.nc and the period-doubling JSONs)."""
    from .paper.reproduction import read_period_doublings, stability_speeds

    return stability_speeds(equilibria, read_period_doublings(getattr(args, "period_doubling", None)))


def figure_bifurcation(args) -> plt.Figure:
    """Fig. 7: mean pitch and plunge against U on both branches. Time marching: static
    equilibria (fixed points) solid with dots, means of oscillating responses as open
    circles. With ``--equilibria`` (issue 5): equilibrium branches, stable solid, unstable dashed."""
    summary = read_summary(_require(args.bifurcation, "--bifurcation BIFURCATION.nc", "bifurcation"))
    equilibria = read_equilibria(args.equilibria) if args.equilibria else None
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for branch in _branches(summary):
        rows = _branch(summary, branch)
        style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
        U = rows["U"].values
        known = _known(rows)
        fixed = known & (rows["period_number"].values == 0)
        moving = known & (rows["period_number"].values != 0)
        for ax, name in zip(axes, ("mean_alpha", "mean_h")):
            values = rows[name].values
            for k, part in enumerate(_segments(fixed)):
                ax.plot(U[part], values[part], "-o", ms=3, color=style["color"],
                        label=f"{style['label']}: static (time marching)" if k == 0 and ax is axes[0] else None)
            ax.plot(U[moving], values[moving], "o", mfc="none", ms=5, color=style["color"],
                    label=f"{style['label']}: mean of the oscillation" if ax is axes[0] and moving.any() else None)
    if equilibria is not None:
        # issue 5's equilibria.nc: branch labels trivial/upper/lower, stable 1/0 (-1 not computed)
        drawn: set[str] = set()
        for branch in [str(b) for b in equilibria["branch"].values]:
            rows = equilibria.sel(branch=branch)
            stable = np.asarray(rows["stable"].values).astype(int)
            U = rows["U"].values
            for ax, name in zip(axes, ("alpha", "h")):
                values = rows[name].values
                for flag, style, word in ((1, "-", "stable"), (0, "--", "unstable"), (-1, ":", "stability not computed")):
                    for part in _segments((stable == flag) & np.isfinite(values)):
                        # extend each piece to its neighbour so that the branch is drawn without gaps
                        piece = slice(part.start, min(part.stop + 1, U.size))
                        label = f"equilibria (steady loads), {word}" if word not in drawn and ax is axes[0] else None
                        drawn.add(word) if label else None
                        ax.plot(U[piece], values[piece], style, color="k", lw=1.1, label=label)
    _mark_speeds(axes, bifurcation_speeds(summary), _stability_speeds(args, equilibria))
    axes[0].set_ylabel(r"mean $\alpha$ (rad)")
    axes[1].set_ylabel(r"mean $h$ (m, positive down)")
    axes[1].set_xlabel(SPEED)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    note = "" if equilibria is not None else " (unstable branches need the stability machinery, issue 5)"
    axes[0].set_title(f"{args.label or 'Fig. 7'}: static bifurcation diagram{note}", fontsize=10)
    fig.tight_layout()
    return fig


def figure_lco_amplitudes(args) -> plt.Figure:
    """Fig. 8: largest maxima and smallest minima of pitch and plunge of the settled
    oscillations against U, over --U-range."""
    summary = read_summary(_require(args.bifurcation, "--bifurcation BIFURCATION.nc", "lco_amplitudes"))
    low, high = args.U_range if args.U_range else (-math.inf, math.inf)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for branch in _branches(summary):
        rows = _branch(summary, branch)
        style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
        U = rows["U"].values
        chosen = _known(rows) & (rows["period_number"].values != 0) & (U >= low) & (U <= high)
        for ax, name in zip(axes, ("alpha", "h")):
            ax.plot(U[chosen], rows[f"{name}_max"].values[chosen], "^", color=style["color"], ms=4,
                    label=f"{style['label']}: max" if ax is axes[0] else None)
            ax.plot(U[chosen], rows[f"{name}_min"].values[chosen], "v", color=style["color"], ms=4, mfc="none",
                    label=f"{style['label']}: min" if ax is axes[0] else None)
    _mark_speeds(axes, bifurcation_speeds(summary), _stability_speeds(args, None))
    axes[0].set_ylabel(r"$\alpha$ peaks (rad)")
    axes[1].set_ylabel(r"$h$ peaks (m, positive down)")
    axes[1].set_xlabel(SPEED)
    if math.isfinite(low):
        axes[1].set_xlim(low - 0.5, high + 0.5)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"{args.label or 'Fig. 8'}: LCO peak amplitudes over U", fontsize=10)
    fig.tight_layout()
    return fig


def _mark_verdicts(ax, summary: xr.Dataset) -> None:
    """Issue 17: along the top, each run whose motion was aperiodic: through the end of its
    record (a chaotic attractor as far as the record tells; triangle up, with the record's
    length) or only until it left for a regular regime (transient chaos; triangle down,
    with the time it left). Summaries written before the verdict existed carry nothing."""
    if "aperiodic_until" not in summary:
        return
    top = ax.get_xaxis_transform()  # x in data, y in axes fraction
    seen = set()
    for branch in _branches(summary):
        rows = _branch(summary, branch)
        until = np.asarray(rows["aperiodic_until"].values, dtype=float)
        regime = np.asarray(rows["regime"].values).astype(str)
        for U, t, r in zip(np.asarray(rows["U"].values, dtype=float), until, regime):
            if not math.isfinite(t):
                continue
            through = r == "aperiodic"
            kind = "aperiodic through the record" if through else "aperiodic, then left (transient chaos)"
            ax.plot(U, 0.97 if through else 0.93, "^" if through else "v", transform=top, ms=5, ls="none",
                    color="tab:olive" if through else "tab:red", label=None if kind in seen else kind, clip_on=False)
            seen.add(kind)
            ax.text(U, 0.90 if through else 0.86, f"{t:.0f} s", transform=top, fontsize=5, ha="center", va="top")


#: Marker, colour and row (axes fraction) of each kind of :data:`analysis.lifetimes.KINDS`.
_KIND_STYLE = {"chaotic attractor": ("^", "tab:olive", 0.97), "transient chaos": ("v", "tab:red", 0.93),
               "regular": ("o", "0.5", 0.97)}


def _mark_kinds(ax, table: xr.Dataset, speeds) -> None:
    """Issue 17, from the measured lifetimes (`lifetimes-table`): along the top, each speed of
    the table as a chaotic attractor (triangle up, with the horizon that no run escaped
    within), transient chaos (triangle down, with tau +- SE) or regular (every run settled
    within t0), and each other speed in ``speeds`` as regular (small grey dot: the sweep
    found no aperiodic motion there, so no lifetimes were measured)."""
    top = ax.get_xaxis_transform()  # x in data, y in axes fraction
    measured = {float(U): i for i, U in enumerate(table["U"].values)}
    seen = set()
    for U in sorted(set(float(u) for u in speeds) | set(measured)):
        if U not in measured:
            label = "regular (no aperiodic motion in the sweep)"
            ax.plot(U, 0.97, ".", ms=2, color="0.6", transform=top, ls="none", clip_on=False,
                    label=None if label in seen else label)
            seen.add(label)
            continue
        row = table.isel(U=measured[U])
        kind = str(row["kind"].values)
        marker, color, y = _KIND_STYLE[kind]
        if kind == "transient chaos":
            text = f"{float(row['lifetime']):.2g}±{float(row['lifetime_se']):.1g} s"
        elif kind == "chaotic attractor":
            text = f">{float(row['horizon']):.0f} s"
        else:
            text = ""
        label = {"chaotic attractor": "chaotic attractor: no escape within the horizon",
                 "transient chaos": r"transient chaos: mean lifetime $\tau$ $\pm$ s.e.",
                 "regular": "regular: every lifetime run settled within t0"}[kind]
        ax.plot(U, y, marker, ms=5, color=color, transform=top, ls="none", clip_on=False,
                label=None if label in seen else label)
        seen.add(label)
        if text:
            ax.text(U, y - 0.04, text, transform=top, fontsize=5, ha="center", va="top")


def _lifetimes_marks(ax, args, speeds) -> bool:
    """Draw :func:`_mark_kinds` when ``--lifetimes-table`` is given; whether it was."""
    path = getattr(args, "lifetimes_table", None)
    if not path:
        return False
    _mark_kinds(ax, read_lifetimes_table(path), speeds)
    return True


def figure_orbit_diagram(args) -> plt.Figure:
    """Beyond the paper: Poincare points (alpha at alpha_dot = 0, downward) against U, the
    settled points of every run of the bifurcation sweep (and the long dynamics runs)."""
    summary = read_summary(_require(args.bifurcation, "--bifurcation BIFURCATION.nc", "orbit_diagram"))
    fig, ax = plt.subplots(figsize=(8, 5))
    sources = [(summary, False)]
    if args.dynamics:
        sources.append((read_summary(args.dynamics), True))
    for ds, long_runs in sources:
        for b, branch in enumerate(_branches(ds)):
            rows = _branch(ds, branch)
            style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
            color = "k" if long_runs else style["color"]
            points = rows["poincare_alpha"].values
            U = np.broadcast_to(rows["U"].values[:, None], points.shape)
            ok = np.isfinite(points)
            label = ("long runs (dynamics sweep)" if b == 0 else None) if long_runs else style["label"]
            ax.plot(U[ok], points[ok], "_" if long_runs else ".", ms=4 if long_runs else 1.5, color=color,
                    ls="none", label=label)
            fixed = _known(rows) & (rows["period_number"].values == 0)
            ax.plot(rows["U"].values[fixed], rows["mean_alpha"].values[fixed], "s", ms=2.5, color=color, ls="none")
    _mark_speeds([ax], bifurcation_speeds(summary), _stability_speeds(args, None))
    # the measured lifetimes' kinds where given, else the single runs' verdicts
    if not _lifetimes_marks(ax, args, summary["U"].values):
        for ds, _ in sources:
            _mark_verdicts(ax, ds)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"$\alpha$ at the section $\dot\alpha = 0$, downward (rad)")
    ax.set_title(f"{args.label or 'Orbit diagram'}: Poincare points against U (squares: static equilibria)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, markerscale=4)
    fig.tight_layout()
    return fig


def figure_lyapunov(args) -> plt.Figure:
    """Beyond the paper: the largest Lyapunov exponent against U, by Benettin's method (the
    renormalised twin, where computed) and by the slope of the twin runs' separation."""
    table = read_lyapunov_table(_require(args.lyapunov, "--lyapunov LYAPUNOV.nc", "lyapunov"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    U = table["U"].values
    methods = []
    if "benettin_exponent" in table:
        lam, err = table["benettin_exponent"].values, table["benettin_standard_error"].values
        ok = np.isfinite(lam)
        ax.errorbar(U[ok], lam[ok], yerr=2 * err[ok], fmt="s", capsize=3, color="tab:red",
                    label=r"Benettin (renormalised every "
                          rf"{float(np.nanmax(table['benettin_interval'].values)):.2g} s), $\pm$ 2 s.e.")
        methods.append("Benettin")
        if "benettin_aperiodic_through_window" in table:  # issue 17: which exponents are of a transient
            left = ok & (table["benettin_aperiodic_through_window"].values == 0)
            if left.any():
                ax.plot(U[left], lam[left], "s", ms=11, mfc="none", color="k", ls="none",
                        label="Benettin: the trajectory settled inside its window (not an aperiodic set's exponent)")
    if "exponent" in table:
        lam, err = table["exponent"].values, table["uncertainty"].values
        ok = np.isfinite(lam)
        ax.errorbar(U[ok], lam[ok], yerr=np.where(np.isfinite(err[ok]), 2 * err[ok], 0), fmt="o", capsize=3,
                    mfc="none", color="tab:blue", label=r"twin runs: slope of $\ln d(t)$, $\pm$ 2 s.e.")
        if (~ok).any():
            ax.plot(U[~ok], np.zeros((~ok).sum()), "x", color="0.4", label="twin runs: no exponential growth (no fit)")
        methods.append(f"twin runs d0 = {float(np.nanmax(table['d0'].values)):.2g} in plunge")
    _lifetimes_marks(ax, args, U)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"$\lambda$ (1/s)")
    ax.set_title(f"{args.label or 'Largest Lyapunov exponent'}: {'; '.join(methods)}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure_gust_jump_map(args) -> plt.Figure:
    """Beyond the paper: for each (U, gust amplitude), did the gust move the wing to the other branch?"""
    gust = read_summary(_require(args.gust, "--gust GUST.nc", "gust_jump_map"), "gust_amplitude")
    outcomes = gust_outcomes(gust)["outcome"].transpose("gust_amplitude", "U")
    colors = {-1: "0.9", 0: "tab:blue", 1: "tab:red", 2: "tab:orange"}
    words = {-1: "no run / not settled", 0: "stays on its branch", 1: "jumps to the other branch",
             2: "settles elsewhere (other regime)"}
    U = gust["U"].values
    amplitudes = gust["gust_amplitude"].values
    fig, ax = plt.subplots(figsize=(7, 4.5))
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
    ax.set_title(f"{args.label or 'Gust jump map'}: upper branch, one-minus-cosine gust", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- dynamics
def figure_dynamics(args) -> plt.Figure:
    """Fig. 9: per speed, time history, phase portrait, power spectrum and Poincare section."""
    from .response.response import analyse_run

    settings = args.settings
    runs = sorted((read_run(p) for p in _require(args.runs, "--runs RUN.nc ...", "dynamics")), key=_speed_of)
    fig, axes = plt.subplots(len(runs), 4, figsize=(15, 2.9 * len(runs) + 0.6), squeeze=False)
    for row, ds in zip(axes, runs):
        result = analyse_run(ds, settings)
        c = result.classification
        t = ds["time"].values
        settled = t >= (c.settling.time if c.settling.settled else t[0])
        row[0].plot(t, ds["alpha"].values, lw=0.5)
        row[0].set_xlabel(TIME)
        row[0].set_ylabel(ALPHA)
        row[0].set_title(f"U = {_speed_of(ds):g} m/s: {c.regime}", fontsize=9, loc="left")
        row[1].plot(ds["alpha"].values[settled], ds["alpha_dot"].values[settled], lw=0.4)
        row[1].set_xlabel(ALPHA)
        row[1].set_ylabel(ALPHA_DOT)
        row[1].set_title("phase portrait (settled)", fontsize=9, loc="left")
        if result.spectrum is not None:
            spectrum = result.spectrum
            name = next(iter(spectrum.data_vars))
            power = spectrum[name].values
            f = spectrum[spectrum[name].dims[0]].values
            with np.errstate(divide="ignore"):
                level = 10 * np.log10(power / np.nanmax(power))
            row[2].plot(f, level, lw=0.7)
            row[2].set_xlim(0, min(4 * result.frequency if math.isfinite(result.frequency) else f[-1], f[-1]))
            row[2].set_ylim(-80, 5)
            row[2].set_title(f"spectrum of alpha, f0 = {result.frequency:.3g} Hz", fontsize=9, loc="left")
        else:
            row[2].text(0.5, 0.5, f"no spectrum\n({c.regime})", ha="center", va="center", transform=row[2].transAxes)
        row[2].set_xlabel("f (Hz)")
        row[2].set_ylabel("power (dB re peak)")
        section = c.settled_section
        if section is not None and section.sizes.get("crossing", 0):
            row[3].plot(section["alpha"].values, section["h"].values, ".", ms=2)
        elif c.period_number == 0:
            row[3].plot([result.mean_alpha], [result.mean_h], "s")
        row[3].set_xlabel(r"$\alpha$ at $\dot\alpha = 0$ (rad)")
        row[3].set_ylabel(PLUNGE)
        row[3].set_title(f"Poincare section ({0 if section is None else section.sizes['crossing']} points)",
                         fontsize=9, loc="left")
        for ax in row:
            ax.grid(alpha=0.3)
    fig.suptitle(f"{args.label or 'Fig. 9'}: time history, phase portrait, power spectrum, Poincare section")
    fig.tight_layout()
    return fig


def figure_separation(args) -> plt.Figure:
    """Fig. 10: growth of the separation d(t) between twin runs (initial plunge offset d0)."""
    from .response.chaos import run_separation, separation_exponent

    paths = _require(args.pairs, "--pairs REFERENCE TWIN [...]", "separation")
    if len(paths) % 2:
        raise ValueError(f"--pairs needs REFERENCE TWIN pairs; got {len(paths)} files")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for reference_path, twin_path in zip(paths[0::2], paths[1::2]):
        reference = read_run(reference_path)
        twin = read_run(twin_path, aero=reference.attrs.get("aero_model"))
        d = run_separation(reference, twin)
        t = d["time"].values
        positive = d.values > 0
        line, = ax.semilogy(t[positive], d.values[positive], lw=0.8, label=f"U = {_speed_of(reference):g} m/s")
        if positive.all():
            fit = separation_exponent(d)
            if math.isfinite(fit.exponent):
                inside = (t >= fit.t_start) & (t <= fit.t_end)
                anchor = np.exp(np.mean(np.log(d.values[inside]) - fit.exponent * t[inside]))
                ax.semilogy(t[inside], anchor * np.exp(fit.exponent * t[inside]), "--", color=line.get_color(),
                            label=rf"fit: $\lambda$ = {fit.exponent:.3g} $\pm$ {fit.uncertainty:.2g} 1/s "
                                  f"({fit.t_start:.3g}-{fit.t_end:.3g} s)")
    ax.set_xlabel(TIME)
    ax.set_ylabel(r"$d(t) = |x_{twin} - x_{ref}|$ (SI units of h, $\dot h$, $\alpha$, $\dot\alpha$)")
    ax.set_title(f"{args.label or 'Fig. 10'}: separation of twin runs", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- stiffness
def _stiffness_panels(args, kind: str, quantities, title: str) -> plt.Figure:
    summary = read_summary(_require(args.stiffness, "--stiffness STIFFNESS.nc", kind), "k_alpha2")
    fig, axes = plt.subplots(len(quantities), 1, figsize=(7, 3.2 * len(quantities)), sharex=True, squeeze=False)
    for U in summary["U"].values:
        rows = summary.sel(U=U)
        k = rows["k_alpha2"].values
        ok = _known(rows)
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


def figure_stiffness_means(args) -> plt.Figure:
    """Fig. 18: settled mean pitch and plunge against k_alpha2 at each speed."""
    return _stiffness_panels(args, "stiffness_means", [
        (r"mean $\alpha$ (rad)", [(lambda r: r["mean_alpha"].values, "o")]),
        (r"mean $h$ (m, positive down)", [(lambda r: r["mean_h"].values, "o")]),
    ], f"{args.label or 'Fig. 18'}: mean values over " + r"$k_{\alpha 2}$")


def figure_stiffness_amplitudes(args) -> plt.Figure:
    """Fig. 19: largest maxima and smallest minima of pitch and plunge against k_alpha2."""
    return _stiffness_panels(args, "stiffness_amplitudes", [
        (r"$\alpha$ peaks (rad)", [(lambda r: r["alpha_max"].values, "^"), (lambda r: r["alpha_min"].values, "v")]),
        (r"$h$ peaks (m, positive down)", [(lambda r: r["h_max"].values, "^"), (lambda r: r["h_min"].values, "v")]),
    ], f"{args.label or 'Fig. 19'}: LCO amplitudes over " + r"$k_{\alpha 2}$")



# ----------------------------------------------------------------------------- basins
#: Colour of each attractor label (issue 8); period-k and others fall back to a cycle.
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


def figure_basins(args) -> plt.Figure:
    """Beyond the paper (issue 8): the attractor reached from each initial state at one speed."""
    basins = read_basin_map(_require(args.basins, "--basins BASINS.nc", "basins"))
    if args.U is None:
        raise ValueError("figure 'basins' needs --U (m/s), one of " + ", ".join(f"{u:g}" for u in basins["U"].values))
    if not np.isclose(basins["U"].values, args.U).any():
        raise ValueError(f"--U {args.U:g} m/s is not a speed of {args.basins}; valid: "
                         + ", ".join(f"{u:g}" for u in basins["U"].values))
    row = basins.sel(U=args.U, method="nearest")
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
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    from matplotlib.patches import Patch, Rectangle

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
    ax.set_title(f"{args.label or 'Basins of attraction'}: U = {float(row['U']):g} m/s, "
                 f"{x.size} x {y.size} initial states"
                 + ("" if {"alpha_dot0", "h_dot0"} & {xdim, ydim} else ", rates zero"), fontsize=10)
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    fig.tight_layout()
    return fig


def _cell_edges(values: np.ndarray) -> np.ndarray:
    """Edges of the cells centred on sorted grid values: midpoints, half a spacing beyond the ends."""
    values = np.asarray(values, dtype=float)
    if values.size == 1:
        return np.array([values[0] - 0.5, values[0] + 0.5]) if values[0] == 0 else values[0] * np.array([0.5, 1.5])
    mid = 0.5 * (values[1:] + values[:-1])
    return np.concatenate([[values[0] - (mid[0] - values[0])], mid, [values[-1] + (values[-1] - mid[-1])]])


def figure_basin_fractions(args) -> plt.Figure:
    """Beyond the paper (issue 8): per speed, the share of the initial-state grid each attractor takes."""
    from .wing.basins import attractor_fractions

    basins = read_basin_map(_require(args.basins, "--basins BASINS.nc", "basin_fractions"))
    shares = attractor_fractions(basins)
    speeds = list(shares)
    labels = sorted({lab for s in shares.values() for lab in s}, key=lambda lab: list(BASIN_COLORS).index(lab)
                    if lab in BASIN_COLORS else len(BASIN_COLORS))
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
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
    ax.set_title(f"{args.label or 'Attractor shares'}: fraction of initial states reaching each attractor", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.tight_layout()
    return fig

def figure_lifetimes(args) -> plt.Figure:
    """Beyond the paper (issue 17): the fraction of runs still aperiodic against time, log axis,
    with the fitted exponential tail beyond t0."""
    ds = read_dataset(_require(args.lifetimes, "--lifetimes LIFETIMES.nc", "lifetimes"),
                      "a lifetimes dataset (python -m analysis lifetimes)", variables=("survival_time", "survival"))
    t, S = ds["survival_time"].values, ds["survival"].values
    horizon = float(ds.attrs["fit_horizon"])
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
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
    ax.set_title(f"{args.label or 'Chaotic transients'}: U = {U:g} m/s ({ds.attrs.get('aero_model', '')}), "
                 f"{ds.sizes['run']} runs", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- dispatch
FIGURE_KINDS: dict[str, Callable] = {
    "wake": figure_wake,
    "polar": figure_polar,
    "heave": figure_heave,
    "time_histories": figure_time_histories,
    "bifurcation": figure_bifurcation,
    "lco_amplitudes": figure_lco_amplitudes,
    "dynamics": figure_dynamics,
    "separation": figure_separation,
    "decay": figure_decay,
    "gust_response": figure_gust_response,
    "stiffness_histories": figure_stiffness_histories,
    "stiffness_means": figure_stiffness_means,
    "stiffness_amplitudes": figure_stiffness_amplitudes,
    "orbit_diagram": figure_orbit_diagram,
    "lyapunov": figure_lyapunov,
    "gust_jump_map": figure_gust_jump_map,
    "basins": figure_basins,
    "basin_fractions": figure_basin_fractions,
    "lifetimes": figure_lifetimes,
}


def draw(kind: str, args) -> list[Path]:
    """Draw figure ``kind`` from the parsed options ``args``; returns the PNG and PDF paths."""
    if kind not in FIGURE_KINDS:
        raise ValueError(f"unknown figure kind {kind!r}; valid: {', '.join(FIGURE_KINDS)}")
    _pyplot().rcParams.update({"font.size": 9, "axes.titlesize": 10, "svg.hashsalt": "wingflutter"})
    return _save(FIGURE_KINDS[kind](args), args.out, args.dpi)


def cmd_figure(args) -> int:
    """``python -m analysis figure KIND ...``."""
    args.settings = AnalysisSettings.from_overrides(args.set)
    if args.dpi < 50 or args.dpi > 600:
        raise ValueError(f"--dpi must be in [50, 600], got {args.dpi}")
    if args.U_range is not None and not args.U_range[0] < args.U_range[1]:
        raise ValueError(f"--U-range needs LOW < HIGH (m/s), got {args.U_range}")
    written = draw(args.kind, args)
    print("wrote " + ", ".join(str(p) for p in written), file=__import__("sys").stderr)
    return 0


def _figure_options(p, set_help: str) -> None:
    """The options of one figure (shared by ``figure`` and each ``figures --job``)."""
    p.add_argument("kind", choices=sorted(FIGURE_KINDS), help="which figure")
    p.add_argument("--out", type=output_path, required=True, metavar="FIG.png", help="PNG to write; the PDF goes beside it")
    p.add_argument("--runs", nargs="+", metavar="RUN.nc", help="run files (time histories, Fig. 9, gusts, ...)")
    p.add_argument("--pairs", nargs="+", metavar="RUN.nc", help="REFERENCE TWIN pairs of run files (Fig. 10)")
    p.add_argument("--states", nargs="+", metavar="STATE.npz", help="solver state files of UVLM runs (Fig. 3)")
    p.add_argument("--polar", metavar="POLAR.nc", help="python -m solver polar output (Fig. 4)")
    p.add_argument("--bifurcation", metavar="BIFURCATION.nc", help="summary over U and branch")
    p.add_argument("--dynamics", metavar="DYNAMICS.nc", help="summary of the long runs (orbit diagram)")
    p.add_argument("--equilibria", metavar="EQUILIBRIA.nc", help="equilibrium branches with stability (issue 5)")
    p.add_argument("--gust", metavar="GUST.nc", help="summary over U and gust amplitude")
    p.add_argument("--stiffness", metavar="STIFFNESS.nc", help="summary over U and k_alpha2")
    p.add_argument("--lyapunov", metavar="LYAPUNOV.nc", help="python -m analysis lyapunov-table output")
    p.add_argument("--basins", metavar="BASINS.nc", help="python -m analysis basins output (basin figures)")
    p.add_argument("--lifetimes", metavar="LIFETIMES.nc", help="python -m analysis lifetimes output")
    p.add_argument("--lifetimes-table", metavar="LIFETIMES.nc",
                   help="python -m analysis lifetimes-table output: each speed's kind (orbit diagram, lyapunov)")
    p.add_argument("--period-doubling", nargs="+", metavar="PD.json",
                   help="period-doubling speeds (python -m analysis floquet --system wing --pd) to mark")
    p.add_argument("--U", type=float, default=None, help="the speed in m/s (basins)")
    p.add_argument("--U-range", nargs=2, type=float, metavar=("LOW", "HIGH"), help="speed range in m/s (Fig. 8)")
    p.add_argument("--label", default=None, help="title prefix (default the paper's figure number)")
    p.add_argument("--dpi", type=int, default=150, help="PNG resolution (default 150)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)


def cmd_figures(args) -> int:
    """``python -m analysis figures --job "KIND --out FIG.png ..." ...``: several figures in one
    process (the workflow draws each group of figures this way: one import of the stack)."""
    import argparse
    import shlex

    parser = argparse.ArgumentParser(prog="python -m analysis figures --job", add_help=False)
    _figure_options(parser, "analysis setting")
    for job in args.job:
        try:
            options = parser.parse_args(shlex.split(job))
        except SystemExit:
            raise ValueError(f"--job {job!r}: not valid figure options (see python -m analysis figure --help)") from None
        cmd_figure(options)
    return 0


def register(sub, set_help: str) -> None:
    """Add ``figure`` and ``figures`` to ``python -m analysis``."""
    p = sub.add_parser("figure", help="draw one figure (PNG and PDF) from run files or aggregates",
                       description="Draw one figure of the workflow. " + __doc__.split("\n\n")[2].replace("\n", " "))
    _figure_options(p, set_help)
    p.set_defaults(func=cmd_figure)
    p = sub.add_parser("figures", help="draw several figures in one process (each --job: the options of `figure`)")
    p.add_argument("--job", action="append", required=True, metavar="OPTIONS",
                   help="one figure's options, shell-quoted, e.g. \"bifurcation --bifurcation B.nc --out F.png\"")
    p.set_defaults(func=cmd_figures)
