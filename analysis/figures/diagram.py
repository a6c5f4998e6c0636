"""The full bifurcation diagram of one aerodynamic model: pitch amplitude and mean pitch
against U, with the static branches (``python -m analysis equilibria``), the continued
periodic orbits (``python -m analysis continue`` branches: the large LCO through its fold,
the small LCO with its doublings), the period doublings located by ``floquet --pd``, and
the time-marched sweep's attractors (``bifurcation.nc``) as points over them.

Every piece is optional: the title names the ones the figure was drawn without, so that a
diagram without, say, the UVLM's continued branch says so instead of looking complete."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..paper.evidence import stability_speeds
from ..paper.speeds import bifurcation_speeds
from .bifurcation import branch_rows, branches, known, mark_speeds, segments
from .style import BRANCH_STYLE, DEFAULT_OPTIONS, SPEED, FigureOptions, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["AERO_MODELS", "bifurcation_diagram", "orbit_stability", "read_branch"]

#: The aerodynamic models a diagram is drawn for.
AERO_MODELS = ("uvlm", "strip")
#: Colours of the continued branches, in the order given.
BRANCH_COLOURS = ("tab:orange", "tab:purple", "tab:cyan", "tab:brown", "tab:olive", "tab:pink", "goldenrod")
#: Markers of the special points located along a continued branch.
SPECIAL_MARKERS = {"fold": ("D", "fold"), "period doubling": ("s", "period doubling"),
                   "Neimark-Sacker": ("P", "Neimark-Sacker"), "branch point": ("X", "branch point (+1)"),
                   "Hopf": ("*", "end on an equilibrium (Hopf)")}


def read_branch(path: str) -> xr.Dataset:
    """A branch of ``python -m analysis continue`` in U, read whole; another file is a
    ``ValueError`` naming it and what is missing."""
    ds = xr.load_dataset(path)
    missing = [name for name in ("U", "alpha_amplitude", "alpha_mean", "multiplier_modulus") if name not in ds.variables]
    if missing or ds.attrs.get("parameter") != "U":
        raise ValueError(f"{path} is not a wing branch continued in U (python -m analysis continue --system wing "
                         f"--continue U); it lacks {missing or ['the attribute parameter = U']}")
    return ds


def orbit_stability(branch: xr.Dataset) -> np.ndarray:
    """Per point of a continued branch: True where every nontrivial Floquet multiplier lies
    inside the unit circle (``|mu| < 1``; the NaN padding of points with fewer multipliers
    ignored)."""
    modulus = np.asarray(branch["multiplier_modulus"].values, dtype=float)
    return ~np.any(np.nan_to_num(modulus, nan=0.0) >= 1.0, axis=-1)


def _branch_label(branch: xr.Dataset, index: int) -> str:
    """Where the branch started: its first speed and initial pitch (the continuation's parameters)."""
    if branch.attrs.get("label"):  # a set of orbits shot one by one names itself
        return f"{branch.attrs['label']} ({index + 1})"
    try:
        parameters = json.loads(branch.attrs.get("parameters", "{}"))
    except json.JSONDecodeError:
        parameters = {}
    start = float(branch["U"].values[0])
    alpha0 = parameters.get("initial_state.alpha")
    where = f"from {start:.3g} m/s" + ("" if alpha0 is None else rf", $\alpha_0$ = {alpha0:g} rad")
    return f"continued LCO {index + 1} ({where})"


def _model_of(ds: xr.Dataset) -> str | None:
    return ds.attrs.get("aero_model") or ds.attrs.get("aero")


def _check_model(model: str, pieces: dict[str, xr.Dataset | None]) -> None:
    if model not in AERO_MODELS:
        raise ValueError(f"model must be one of {', '.join(AERO_MODELS)}; got {model!r}")
    for name, ds in pieces.items():
        other = None if ds is None else _model_of(ds)
        if other is not None and other != model:
            raise ValueError(f"{name} is of the {other} model, but the diagram is of the {model} model")


def _draw_equilibria(axes, equilibria: xr.Dataset) -> None:
    """Static branches: their pitch as the mean (bottom), stable solid, unstable dashed; and at
    amplitude 0 (top) one line, solid where some static branch is stable (three dashed lines
    over one another there would read as solid)."""
    U = np.asarray(equilibria["U"].values, dtype=float)
    any_stable = np.zeros(U.size, dtype=bool)
    any_branch = np.zeros(U.size, dtype=bool)
    for branch in [str(b) for b in equilibria["branch"].values]:
        rows = equilibria.sel(branch=branch)
        stable = np.asarray(rows["stable"].values).astype(int)
        alpha = np.asarray(rows["alpha"].values, dtype=float)
        any_stable |= (stable == 1) & np.isfinite(alpha)
        any_branch |= (stable >= 0) & np.isfinite(alpha)
        for flag, style in ((1, "-"), (0, "--")):
            for part in segments((stable == flag) & np.isfinite(alpha)):
                piece = slice(part.start, min(part.stop + 1, U.size))  # joined to the next piece
                axes[1].plot(U[piece], alpha[piece], style, color="k", lw=1.1)
    for flag, style, word in ((True, "-", "stable"), (False, "--", "unstable")):
        for k, part in enumerate(segments((any_stable == flag) & any_branch)):
            piece = slice(part.start, min(part.stop + 1, U.size))
            axes[0].plot(U[piece], np.zeros(U[piece].size), style, color="k", lw=1.1,
                         label=f"static branches, {word}" + (" (one at least)" if flag else " (all)") if k == 0 else None)


def _draw_branch(axes, branch: xr.Dataset, colour: str, label: str, seen: set) -> None:
    """A continued branch: stable solid, unstable dashed, each stretch joined to the next point."""
    U = np.asarray(branch["U"].values, dtype=float)
    stable = orbit_stability(branch)
    amplitude = np.asarray(branch["alpha_amplitude"].values, dtype=float)
    mean = np.asarray(branch["alpha_mean"].values, dtype=float)
    for flag, style, word in ((True, "-", "stable"), (False, "--", "unstable")):
        for k, part in enumerate(segments(stable == flag)):
            piece = slice(part.start, min(part.stop + 1, U.size))
            axes[0].plot(U[piece], amplitude[piece], style, color=colour, lw=1.6,
                         label=f"{label}, {word}" if k == 0 else None)
            axes[1].plot(U[piece], mean[piece], style, color=colour, lw=1.6)
    if "special_kind" not in branch or branch.sizes.get("special", 0) == 0:
        return
    located = (branch["special_located"].values if "special_located" in branch
               else np.ones(branch.sizes["special"], dtype=np.int8))
    for kind, speed, after, how in zip(branch["special_kind"].values, branch["special_U"].values,
                                       branch["special_after_point"].values, located):
        if how < 0:  # the test function jumped there: no bifurcation to mark
            continue
        marker, word = SPECIAL_MARKERS.get(str(kind), ("o", str(kind)))
        i = int(after)
        j = min(i + 1, U.size - 1)
        # the special point's amplitude, interpolated in U between the points that bracket it
        weight = 0.0 if U[j] == U[i] else float(np.clip((speed - U[i]) / (U[j] - U[i]), 0.0, 1.0))
        for ax, values in zip(axes, (amplitude, mean)):
            ax.plot(speed, values[i] + weight * (values[j] - values[i]), marker, color=colour, mec="k", ms=6,
                    ls="none", label=(word if word not in seen and ax is axes[0] else None))
        seen.add(word)


def _draw_sweep(axes, summary: xr.Dataset) -> None:
    """The sweep's settled responses: half their pitch range and their mean, per branch."""
    for branch in branches(summary):
        rows = branch_rows(summary, branch)
        style = BRANCH_STYLE.get(branch, {"color": "k", "label": f"branch {branch:g}"})
        chosen = known(rows)
        U = np.asarray(rows["U"].values, dtype=float)[chosen]
        half_range = 0.5 * (np.asarray(rows["alpha_max"].values, dtype=float)
                            - np.asarray(rows["alpha_min"].values, dtype=float))[chosen]
        static = np.asarray(rows["period_number"].values)[chosen] == 0
        amplitude = np.where(static, 0.0, half_range)
        axes[0].plot(U, amplitude, "o", mfc="none", ms=4, color=style["color"],
                     label=f"sweep (time marching), {style['label']}")
        axes[1].plot(U, np.asarray(rows["mean_alpha"].values, dtype=float)[chosen], "o", mfc="none", ms=4,
                     color=style["color"])


def bifurcation_diagram(model: str, options: FigureOptions = DEFAULT_OPTIONS, *,
                        continued: Sequence[xr.Dataset] = (), equilibria: xr.Dataset | None = None,
                        summary: xr.Dataset | None = None, period_doublings: Sequence[dict] = ()) -> Figure:
    """The ``model``'s (``uvlm`` or ``strip``) bifurcation diagram: pitch amplitude (half the
    range, rad; top) and mean pitch (rad; bottom) against U (m/s).

    ``continued``: branches of ``python -m analysis continue`` in U (:func:`read_branch`),
    stable where every nontrivial ``|mu| < 1`` (:func:`orbit_stability`), solid, else dashed,
    with their located folds, doublings and branch points marked; ``equilibria``: the static
    branches (:func:`analysis.paper.evidence.read_equilibria`), at amplitude 0; ``summary``:
    the time-marched sweep (``bifurcation.nc``), its settled responses as open circles;
    ``period_doublings``: ``floquet --pd`` results, their speeds marked with the equilibria's
    (:func:`analysis.figures.bifurcation.mark_speeds`). A piece of another model than
    ``model`` (its ``aero_model`` attribute) is a ``ValueError``; a missing piece is named in
    the title."""
    _check_model(model, {"equilibria": equilibria, "summary": summary,
                         **{f"continued branch {i + 1}": ds for i, ds in enumerate(continued)}})
    for i, result in enumerate(period_doublings):
        other = result.get("aero")
        if other is not None and other != model:
            raise ValueError(f"period doubling {i + 1} is of the {other} model, but the diagram is of the {model} model")
    fig, axes = subplots(2, 1, figsize=(8, 10), sharex=True)
    if equilibria is not None:
        _draw_equilibria(axes, equilibria)
    seen: set[str] = set()
    for i, branch in enumerate(continued):
        _draw_branch(axes, branch, BRANCH_COLOURS[i % len(BRANCH_COLOURS)], _branch_label(branch, i), seen)
    if summary is not None:
        _draw_sweep(axes, summary)
    speeds = stability_speeds(equilibria, period_doublings)
    mark_speeds(axes, bifurcation_speeds(summary) if summary is not None else {}, speeds)
    if "restabilisation" in speeds:  # mark_speeds draws the speeds up to chaos; the static branches' return too
        for i, ax in enumerate(axes):
            ax.axvline(speeds["restabilisation"], color="tab:blue", ls="-.", lw=1,
                       label=f"static stable again = {speeds['restabilisation']:.3g} m/s (stability)" if i == 0 else None)
    missing = [word for word, absent in (("static branches", equilibria is None),
                                         ("continued orbits", not continued),
                                         ("period doublings (floquet --pd)", not period_doublings),
                                         ("sweep", summary is None)) if absent]
    axes[0].set_ylabel(r"pitch amplitude, half the range of $\alpha$ (rad)")
    axes[1].set_ylabel(r"mean $\alpha$ (rad)")
    axes[1].set_xlabel(SPEED)
    for ax in axes:
        ax.grid(alpha=0.3)
    if axes[0].get_legend_handles_labels()[1]:  # below the axes: over them it would hide the orbits
        axes[1].legend(*axes[0].get_legend_handles_labels(), fontsize=6, ncol=2, loc="upper center",
                       bbox_to_anchor=(0.5, -0.13))
    title = f"{options.title('Bifurcation diagram')}, {model} model"
    if missing:
        title += f"\nwithout: {', '.join(missing)}"
    axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
