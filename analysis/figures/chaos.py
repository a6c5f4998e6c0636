"""The response's character: per speed, time history, phase portrait, spectrum and Poincare
section (Fig. 9); the separation of twin runs (Fig. 10); the largest Lyapunov exponent
against U and the wing's leading exponents with their Kaplan-Yorke dimension (beyond the
paper)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..response.chaos import run_separation, separation_exponent
from ..response.response import analyse_run
from ..settings import AnalysisSettings
from .bifurcation import mark_kinds
from .histories import speed_of
from .style import (
    ALPHA,
    ALPHA_DOT,
    DEFAULT_OPTIONS,
    PLUNGE,
    SPEED,
    TIME,
    FigureOptions,
    subplots,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class DynamicsOptions(FigureOptions):
    """Options of Fig. 9. ``settings``: the response analysis that classifies each run and
    gives its spectrum and section (:class:`analysis.settings.AnalysisSettings`)."""

    settings: AnalysisSettings = field(default_factory=AnalysisSettings)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not isinstance(self.settings, AnalysisSettings):
            raise TypeError(f"settings must be an AnalysisSettings, got {type(self.settings).__name__}")


def dynamics(runs: Sequence[xr.Dataset], options: DynamicsOptions = DynamicsOptions()) -> Figure:
    """Fig. 9: per run (sorted by U), time history, phase portrait, power spectrum and
    Poincare section, each from :func:`analysis.response.analyse_run`."""
    if not runs:
        raise ValueError("figure 'dynamics' needs at least one run")
    runs = sorted(runs, key=speed_of)
    fig, axes = subplots(len(runs), 4, figsize=(15, 2.9 * len(runs) + 0.6), squeeze=False)
    for row, ds in zip(axes, runs):
        result = analyse_run(ds, options.settings)
        c = result.classification
        t = ds["time"].values
        settled = t >= (c.settling.time if c.settling.settled else t[0])
        row[0].plot(t, ds["alpha"].values, lw=0.5)
        row[0].set_xlabel(TIME)
        row[0].set_ylabel(ALPHA)
        row[0].set_title(f"U = {speed_of(ds):g} m/s: {c.regime}", fontsize=9, loc="left")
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
    fig.suptitle(f"{options.title('Fig. 9')}: time history, phase portrait, power spectrum, Poincare section")
    fig.tight_layout()
    return fig


def separation(pairs: Sequence[tuple[xr.Dataset, xr.Dataset]], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Fig. 10: growth of the separation d(t) between twin runs (initial plunge offset d0);
    ``pairs``: ``(reference, twin)`` run datasets, with the fitted exponent where d grows."""
    if not pairs:
        raise ValueError("figure 'separation' needs at least one REFERENCE TWIN pair")
    fig, ax = subplots(figsize=(7, 4.5))
    for reference, twin in pairs:
        d = run_separation(reference, twin)
        t = d["time"].values
        positive = d.values > 0
        line, = ax.semilogy(t[positive], d.values[positive], lw=0.8, label=f"U = {speed_of(reference):g} m/s")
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
    ax.set_title(f"{options.title('Fig. 10')}: separation of twin runs", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def lyapunov(table: xr.Dataset, options: FigureOptions = DEFAULT_OPTIONS, *,
             lifetimes: xr.Dataset | None = None) -> Figure:
    """Beyond the paper: the largest Lyapunov exponent against U (``table``:
    :func:`analysis.paper.evidence.read_lyapunov_table`), by Benettin's method (the
    renormalised twin, where computed) and by the slope of the twin runs' separation; with a
    ``lifetimes`` table, each speed's kind along the top and, where measured, the exponent on
    the lifetime runs that stayed aperiodic through the Benettin window."""
    fig, ax = subplots(figsize=(7.5, 7.2))
    U = table["U"].values
    methods = []
    if "benettin_exponent" in table:
        lam, err = table["benettin_exponent"].values, table["benettin_standard_error"].values
        ok = np.isfinite(lam)
        ax.errorbar(U[ok], lam[ok], yerr=2 * err[ok], fmt="s", capsize=3, color="tab:red",
                    label=r"Benettin (renormalised every "
                          rf"{float(np.nanmax(table['benettin_interval'].values)):.2g} s), $\pm$ 2 s.e.")
        methods.append("Benettin")
        if "benettin_aperiodic_through_window" in table:  # which exponents are of a transient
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
    if lifetimes is not None and "survivor_exponent" in lifetimes:  # the saddle's own exponent
        lam = lifetimes["survivor_exponent"].values
        ok = np.isfinite(lam)
        if ok.any():
            err = np.nan_to_num(lifetimes["survivor_exponent_se"].values[ok], nan=0.0)
            ax.errorbar(lifetimes["U"].values[ok], lam[ok], yerr=2 * err, fmt="D", capsize=3, color="tab:green",
                        mfc="none", label=r"Benettin on the lifetime runs still aperiodic through its window, "
                                          r"$\pm$ 2 s.e.")
            methods.append("survivors")
    if lifetimes is not None:
        mark_kinds(ax, lifetimes, U)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"$\lambda$ (1/s)")
    ax.set_title(f"{options.title('Largest Lyapunov exponent')}: {'; '.join(methods)}", fontsize=10)
    ax.grid(alpha=0.3)
    # below the axes: every speed from 22 m/s on carries a marker, so no corner is free
    ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=1, frameon=False)
    fig.tight_layout()
    return fig


def lyapunov_spectra(spectra: Sequence[dict], options: FigureOptions = DEFAULT_OPTIONS) -> Figure:
    """Beyond the paper: the wing's leading Lyapunov exponents against U, each with 2 s.e.,
    and their Kaplan-Yorke dimension. ``spectra``: the JSON objects of ``python -m analysis
    lyapunov --model wing --spectrum N`` (keys ``aero``, ``U``, ``exponents``,
    ``standard_errors``, ``kaplan_yorke_dimension``, ``kaplan_yorke_standard_error``)."""
    if not spectra:
        raise ValueError("figure 'lyapunov_spectra' needs at least one spectrum (python -m analysis lyapunov "
                         "--model wing --spectrum N)")
    for i, item in enumerate(spectra):
        missing = [k for k in ("aero", "U", "exponents", "standard_errors", "kaplan_yorke_dimension") if k not in item]
        if missing:
            raise ValueError(f"spectrum {i} lacks {missing}: pass the JSON of python -m analysis lyapunov --model wing "
                             "--spectrum N")
    fig, (ax, kd) = subplots(1, 2, figsize=(10.5, 4.4), gridspec_kw={"width_ratios": [3, 2]})
    markers = {"uvlm": "s", "strip": "o"}
    colours = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:brown")
    for aero in sorted({str(item["aero"]) for item in spectra}):
        group = sorted((item for item in spectra if item["aero"] == aero), key=lambda item: item["U"])
        U = np.array([float(item["U"]) for item in group])
        n = max(len(item["exponents"]) for item in group)
        for k in range(n):
            lam = np.array([item["exponents"][k] if k < len(item["exponents"]) else math.nan for item in group])
            err = np.array([item["standard_errors"][k] if k < len(item["exponents"]) else math.nan for item in group])
            ax.errorbar(U, lam, yerr=2 * err, fmt=markers.get(aero, "^"), capsize=3, color=colours[k % len(colours)],
                        mfc="none" if aero == "strip" else colours[k % len(colours)],
                        label=rf"{aero}: $\lambda_{k + 1}$")
        dimension = np.array([float(item["kaplan_yorke_dimension"]) for item in group])
        dimension_err = np.array([float(item.get("kaplan_yorke_standard_error", math.nan)) for item in group])
        kd.errorbar(U, dimension, yerr=2 * np.nan_to_num(dimension_err), fmt=markers.get(aero, "^"), capsize=3,
                    color="k", mfc="none" if aero == "strip" else "k", label=aero)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel(SPEED)
    ax.set_ylabel(r"$\lambda_k$ (1/s), $\pm$ 2 s.e.")
    ax.set_title(f"{options.title('Leading Lyapunov exponents')}: QR of tangent vectors, structural norm",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    kd.set_xlabel(SPEED)
    kd.set_ylabel(r"Kaplan-Yorke dimension $D_{KY}$, $\pm$ 2 s.e.")
    kd.set_title("Kaplan-Yorke dimension of the attractor", fontsize=10)
    kd.grid(alpha=0.3)
    kd.legend(fontsize=7)
    fig.tight_layout()
    return fig
