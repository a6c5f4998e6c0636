"""Basins of attraction: which attractor the wing settles into, from which initial state.

A basin sweep runs the wing from a grid of initial conditions at each speed (the
workflow's ``basins`` target; typically pitch ``alpha0`` x plunge ``h0`` with the rates at
zero). :func:`basin_map` reduces the run files to ``results/analysis/basins.nc``:

1. Each run is analysed as every other run (:func:`analysis.response.response.analyse_run`) and
   given an **attractor label** (:func:`attractor_label`):

   ================  ==============================================================
   ``rest``          fixed point on the trivial branch (mean pitch ~ 0)
   ``static +/-``    fixed point with positive / negative mean pitch
   ``small LCO +/-`` period-1 orbit about a positive / negative mean pitch
   ``large symmetric LCO``  period-1 orbit about zero mean pitch (|mean| < a quarter
                     of the half peak-to-peak pitch)
   ``period-k``      k >= 2, with the side (``+``/``-``) when its mean is off zero
   ``period≥k``      regular but no period up to k_max (an accumulation point)
   ``aperiodic``     the 0-1 test reads chaos
   ``not settled``   unsettled or too short for a verdict
   ``failed``        the run failed
   ================  ==============================================================

2. **Attractors.** At each speed, runs with the same label whose settled Poincare points
   (``alpha``, ``h`` at the section crossings; the mean state for a fixed point) lie
   within ``match_tol`` of each other (symmetric Hausdorff distance, each variable scaled
   by its largest peak-to-peak range over that speed's runs, transients included) are the
   same attractor. Aperiodic runs are
   matched by label only: their section points differ run to run by construction. The
   ``attractor`` index (-1 for not settled, failed or missing runs) numbers them per
   speed in order of first appearance on the grid.

Units: pitch rad, plunge m (positive down), time s, frequency Hz.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import xarray as xr

from solver.io import provenance, read_dataset, read_run

from ..response.response import RunAnalysis, analyse_run
from ..response.runs import run_status
from ..response.summary import run_paths
from ..settings import AnalysisSettings

__all__ = ["IC_AXES", "UNLABELLED", "attractor_label", "basin_map", "attractor_fractions", "read_basin_map"]

#: Initial-condition axes a basin map can use: run attribute -> dimension name and units.
IC_AXES = {
    "initial_state.alpha": ("alpha0", "rad", "initial pitch"),
    "initial_state.h": ("h0", "m", "initial plunge (positive down)"),
    "initial_state.alpha_dot": ("alpha_dot0", "rad s-1", "initial pitch rate"),
    "initial_state.h_dot": ("h_dot0", "m s-1", "initial plunge rate"),
}

#: Labels that name no attractor (attractor index -1).
UNLABELLED = ("not settled", "failed", "no run")

#: A period-1 orbit is symmetric when |mean pitch| is below this fraction of its half
#: peak-to-peak pitch (the small LCOs of this wing sit about |mean| > 2 x half amplitude;
#: the large symmetric one has |mean| ~ 1e-6 of it).
SYMMETRIC_FRACTION = 0.25


def _side(mean_alpha: float, half_amplitude: float) -> str:
    if not math.isfinite(mean_alpha) or abs(mean_alpha) <= SYMMETRIC_FRACTION * half_amplitude:
        return ""
    return "+" if mean_alpha > 0 else "-"


def attractor_label(result: RunAnalysis) -> str:
    """The attractor label of one analysed run (module docstring, table)."""
    regime = result.classification.regime
    if regime == "failed":
        return "failed"
    if regime in ("unsettled", "too short"):
        return "not settled"
    if regime == "fixed point":
        return {0: "rest", 1: "static +", -1: "static -"}[int(result.branch_sign)]
    if regime == "aperiodic" or regime.startswith("period≥"):
        return regime
    half = 0.5 * (result.amplitudes.get("alpha_max", math.nan) - result.amplitudes.get("alpha_min", math.nan))
    side = _side(result.mean_alpha, half)
    if result.classification.period_number == 1:
        return f"small LCO {side}" if side else "large symmetric LCO"
    return f"{regime} {side}".strip()


@dataclass
class _Point:
    """One run of a basin sweep, reduced."""

    key: tuple[float, ...]  # U, then the IC coordinates
    label: str
    numbers: dict
    section: np.ndarray  # settled (alpha, h) section points, or the mean state; (n, 2)
    ranges: np.ndarray  # peak-to-peak alpha (rad) and h (m) over the whole run
    source: str
    status: str


def _ic(ds: xr.Dataset, attribute: str) -> float:
    if attribute in ds.attrs:
        return float(ds.attrs[attribute])
    name = attribute.split(".", 1)[1]
    if name in ds:
        return float(ds[name].values[0])
    raise ValueError(f"run has neither the attribute {attribute!r} nor a variable {name!r}")


def _reduce(path: str, settings: AnalysisSettings, axes: Sequence[str]) -> _Point:
    run = read_run(path)
    try:
        result = analyse_run(run, settings)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from err
    label = attractor_label(result)
    amplitudes = result.amplitudes
    classification = result.classification
    section = np.empty((0, 2))
    if label not in UNLABELLED:
        if classification.period_number == 0 or classification.section is None:
            section = np.array([[result.mean_alpha, result.mean_h]])
        else:
            settled = classification.section.isel(crossing=slice(classification.settling.index, None))
            k = max(classification.period_number, 1)
            section = np.column_stack([settled["alpha"].values, settled["h"].values])[-64 * k:]
    end = float(run["time"].values[-1])
    numbers = {
        "mean_alpha": result.mean_alpha, "mean_h": result.mean_h,
        "alpha_amplitude": 0.5 * (amplitudes.get("alpha_max", math.nan) - amplitudes.get("alpha_min", math.nan)),
        "h_amplitude": 0.5 * (amplitudes.get("h_max", math.nan) - amplitudes.get("h_min", math.nan)),
        "frequency": result.frequency,
        "period_number": int(classification.period_number),
        "settling_time": float(classification.settling.time) if classification.settling.settled else math.nan,
        "aperiodic_until": classification.aperiodic_until,
        "end_time": end,
        "stopped_early": int("stopped at" in str(run.attrs.get("settle_stop", ""))),
    }
    key = (float(run["U"].values),) + tuple(_ic(run, a) for a in axes)
    ranges = np.array([np.ptp(run["alpha"].values), np.ptp(run["h"].values)]) if run.sizes["time"] else np.zeros(2)
    return _Point(key, label, numbers, section, ranges, str(path), run_status(run))


def _hausdorff(a: np.ndarray, b: np.ndarray, scale: np.ndarray) -> float:
    d = np.abs(a[:, None, :] - b[None, :, :]) / scale
    d = d.max(axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def _assign_attractors(points: list[_Point], match_tol: float) -> tuple[list[int], list[_Point]]:
    """Attractor index of each point (one speed), and the first point of each attractor."""
    # The scale of each variable: its largest peak-to-peak range over this speed's runs
    # (transients included), so that match_tol is a fraction of the motion on the map.
    labelled = [p for p in points if p.label not in UNLABELLED]
    scale = np.ones(2)
    if labelled:
        scale = np.max([p.ranges for p in labelled], axis=0)
        scale = np.where(scale > 0, scale, 1.0)
    index, members = [], []
    for p in points:
        if p.label in UNLABELLED:
            index.append(-1)
            continue
        found = -1
        for i, q in enumerate(members):
            if q.label != p.label:
                continue
            if p.label == "aperiodic" or _hausdorff(p.section, q.section, scale) <= match_tol:
                found = i
                break
        if found < 0:
            members.append(p)
            found = len(members) - 1
        index.append(found)
    return index, members


_VARIABLES = {
    "mean_alpha": ("rad", "settled mean pitch"),
    "mean_h": ("m", "settled mean plunge (positive down)"),
    "alpha_amplitude": ("rad", "half peak-to-peak pitch after settling"),
    "h_amplitude": ("m", "half peak-to-peak plunge after settling"),
    "frequency": ("Hz", "dominant frequency of the pitch"),
    "period_number": ("1", "period k in section crossings (0 fixed point, -1 none)"),
    "settling_time": ("s", "time at which the response was judged settled"),
    "aperiodic_until": ("s", "time until which the motion was aperiodic (analysis.response.classify; NaN none)"),
    "end_time": ("s", "last time of the run (earlier than t_end when it stopped early)"),
    "stopped_early": ("1", "1 when the run stopped early on numerics.settle_stop"),
}


def basin_map(
    paths: Sequence[str | os.PathLike],
    settings: AnalysisSettings | None = None,
    *,
    axes: Sequence[str] = ("initial_state.alpha", "initial_state.h"),
    match_tol: float = 0.02,
) -> xr.Dataset:
    """Reduce basin-sweep run files to one dataset over ``U`` and the initial-condition axes.

    Parameters
    ----------
    paths
        Run files (``python -m solver simulate`` output), one per (U, initial condition).
    settings
        Analysis settings (default :class:`AnalysisSettings`).
    axes
        Two (or more) run attributes from :data:`IC_AXES` that span the grid; the default
        gives dims ``alpha0`` (rad) and ``h0`` (m).
    match_tol
        Runs with the same label are one attractor when their section points lie within
        this fraction of the speed's range of each variable (1; default 0.02).

    Returns
    -------
    xarray.Dataset
        Dims ``U`` and the axes' dims: ``label``, ``attractor``, ``mean_alpha``, ``mean_h``,
        ``alpha_amplitude``, ``h_amplitude``, ``frequency``, ``period_number``,
        ``settling_time``, ``end_time``, ``stopped_early``, ``source_file``, ``status``;
        over ``U`` and ``attractor``: ``attractor_label``, ``attractor_fraction`` (of the
        grid points with a run) and ``attractor_mean_alpha``, ``attractor_alpha_amplitude``
        of its first run. Missing grid points read ``"no run"``.
    """
    s = settings if settings is not None else AnalysisSettings()
    files = run_paths(paths)
    unknown = [a for a in axes if a not in IC_AXES]
    if unknown or len(set(axes)) != len(axes) or not axes:
        raise ValueError(f"axes must be distinct names from {list(IC_AXES)}, got {list(axes)}")
    if not (0 < match_tol < 1):
        raise ValueError(f"match_tol must lie in (0, 1), got {match_tol}")
    points = [_reduce(p, s, axes) for p in files]
    seen: dict[tuple, str] = {}
    for p in points:
        if p.key in seen:
            raise ValueError(f"two runs at U, {', '.join(IC_AXES[a][0] for a in axes)} = {p.key}: "
                             f"{seen[p.key]} and {p.source}")
        seen[p.key] = p.source

    dims = ["U"] + [IC_AXES[a][0] for a in axes]
    coords = [sorted({p.key[i] for p in points}) for i in range(len(dims))]
    shape = tuple(len(c) for c in coords)
    position = {d: {v: i for i, v in enumerate(c)} for d, c in zip(dims, coords)}
    label = np.full(shape, "no run", dtype=object)
    attractor = np.full(shape, -1, dtype=np.int32)
    source = np.full(shape, "", dtype=object)
    status = np.full(shape, "", dtype=object)
    numbers = {name: np.full(shape, -1 if name in ("period_number", "stopped_early") else math.nan,
                             dtype=np.int32 if name in ("period_number", "stopped_early") else np.float64)
               for name in _VARIABLES}
    tables = []
    for U in coords[0]:
        at_speed = sorted((p for p in points if p.key[0] == U), key=lambda p: p.key)
        index, members = _assign_attractors(at_speed, match_tol)
        counts = np.bincount([i for i in index if i >= 0], minlength=len(members))
        tables.append((members, counts / max(len(at_speed), 1)))
        for p, i in zip(at_speed, index):
            where = tuple(position[d][v] for d, v in zip(dims, p.key))
            label[where], attractor[where], source[where], status[where] = p.label, i, p.source, p.status
            for name, value in p.numbers.items():
                numbers[name][where] = value

    width = max(1, max(len(m) for m, _ in tables))
    table_label = np.full((len(coords[0]), width), "", dtype=object)
    fraction = np.zeros((len(coords[0]), width))
    first_mean = np.full((len(coords[0]), width), math.nan)
    first_amplitude = np.full((len(coords[0]), width), math.nan)
    for j, (members, fractions) in enumerate(tables):
        for i, q in enumerate(members):
            table_label[j, i], fraction[j, i] = q.label, fractions[i]
            first_mean[j, i] = q.numbers["mean_alpha"]
            first_amplitude[j, i] = q.numbers["alpha_amplitude"]

    data = {
        "label": (dims, label.astype(str), {"long_name": "attractor label (analysis.wing.basins)", "units": "1"}),
        "attractor": (dims, attractor, {"long_name": "attractor index at this speed (-1: none)", "units": "1"}),
        **{name: (dims, numbers[name], {"units": u, "long_name": ln}) for name, (u, ln) in _VARIABLES.items()},
        "source_file": (dims, source.astype(str), {"long_name": "run file", "units": "1"}),
        "status": (dims, status.astype(str), {"long_name": "run status", "units": "1"}),
        "attractor_label": (("U", "attractor_index"), table_label.astype(str),
                            {"long_name": "label of each attractor found at this speed", "units": "1"}),
        "attractor_fraction": (("U", "attractor_index"), fraction,
                               {"long_name": "fraction of the speed's runs that reach the attractor", "units": "1"}),
        "attractor_mean_alpha": (("U", "attractor_index"), first_mean,
                                 {"long_name": "settled mean pitch of the attractor's first run", "units": "rad"}),
        "attractor_alpha_amplitude": (("U", "attractor_index"), first_amplitude,
                                      {"long_name": "half peak-to-peak pitch of the attractor's first run",
                                       "units": "rad"}),
    }
    coordinates = {
        "U": ("U", np.asarray(coords[0]), {"units": "m s-1", "long_name": "free-stream speed"}),
        "attractor_index": ("attractor_index", np.arange(width, dtype=np.int32),
                            {"long_name": "attractor number at a speed", "units": "1"}),
    }
    for a, values in zip(axes, coords[1:]):
        name, units, long_name = IC_AXES[a]
        coordinates[name] = (name, np.asarray(values), {"units": units, "long_name": long_name})
    out = xr.Dataset(data, coords=coordinates)
    out.attrs = provenance(parameters={"analysis": s.as_dict(), "match_tol": match_tol, "axes": list(axes),
                                       "n_runs": len(files)}, command=None)
    out.attrs["title"] = "Basins of attraction of the elastically mounted wing"
    return out


def attractor_fractions(basins: xr.Dataset) -> dict[float, dict[str, float]]:
    """Per speed, the fraction of the runs that reach each label (labels of several
    attractors added up), largest first."""
    out: dict[float, dict[str, float]] = {}
    for U in basins["U"].values:
        row = basins.sel(U=U)
        shares: dict[str, float] = {}
        for lab, frac in zip(row["attractor_label"].values, row["attractor_fraction"].values):
            if str(lab):
                shares[str(lab)] = shares.get(str(lab), 0.0) + float(frac)
        labels = np.asarray(row["label"].values).astype(str).ravel()
        unlabelled = np.isin(labels, ("not settled", "failed")).sum()
        with_run = (labels != "no run").sum()
        if unlabelled:
            shares["not settled / failed"] = float(unlabelled / max(with_run, 1))
        out[float(U)] = dict(sorted(shares.items(), key=lambda kv: -kv[1]))
    return out


def read_basin_map(path: str | os.PathLike) -> xr.Dataset:
    """A basin map file (:func:`basin_map`'s output), read whole; another file is refused
    naming it (:func:`solver.io.read_dataset`)."""
    return read_dataset(path, "a basin map (python -m analysis basins)",
                        variables=("attractor_label", "attractor_fraction"), dims=("U",))
