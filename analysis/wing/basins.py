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

3. **Attractors followed over U** (:func:`follow_attractors`): an attractor at one speed is
   the same as one at the neighbouring speed when their labels agree (so the period number),
   the sides of their branches (the sign of the mean pitch) agree, and their features (mean and half peak-to-peak of pitch and
   plunge, dominant frequency: medians over the attractor's runs) differ by at most
   :data:`FOLLOW_TOL` of the larger excursion of that variable (pitch, plunge) or of the
   larger frequency. An attractor without a partner at the lower speed *appears*, one
   without a partner at the higher speed *vanishes* there.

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

__all__ = ["IC_AXES", "UNLABELLED", "attractor_label", "basin_map", "attractor_fractions", "read_basin_map",
           "follow_attractors", "attractor_events", "FOLLOW_TOL"]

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


#: Features of an attractor followed over U (:func:`follow_attractors`): dataset name,
#: units, long name. Each is the median over the attractor's runs at that speed.
_FOLLOWED = {
    "mean_alpha": ("rad", "settled mean pitch (median over the attractor's runs)"),
    "alpha_amplitude": ("rad", "half peak-to-peak pitch after settling (median over the attractor's runs)"),
    "mean_h": ("m", "settled mean plunge, positive down (median over the attractor's runs)"),
    "h_amplitude": ("m", "half peak-to-peak plunge after settling (median over the attractor's runs)"),
    "frequency": ("Hz", "dominant frequency of the pitch (median over the attractor's runs)"),
}

#: Largest change of a feature between neighbouring speeds for one attractor, as a fraction of
#: the larger excursion of that variable (|mean| + half peak-to-peak) or of the larger
#: frequency at the two speeds: an LCO's amplitude grows with U, but not by half its size
#: between the neighbouring speeds of a sweep that resolves it.
FOLLOW_TOL = 0.5


def _match_key(attractor: dict) -> tuple[str, str]:
    """What two attractors must share to be one: their label (the period number and, in most
    labels, the side of the branch) with the bound of an unresolved period (``period≥k``)
    dropped, and the side of the branch from the mean pitch (:func:`_side`), which the labels
    ``period≥k`` and ``aperiodic`` do not carry."""
    label = str(attractor["label"])
    return ("period≥" if label.startswith("period≥") else label,
            _side(attractor["mean_alpha"], np.nan_to_num(attractor["alpha_amplitude"])))


def _branch_name(attractor: dict) -> str:
    """The attractor's label, with the side of its branch (the key's) where the label has none."""
    label, side = str(attractor["label"]), _match_key(attractor)[1]
    return f"{label} {side}" if side and not label.endswith(("+", "-")) else label


def _attractor_features(basins: xr.Dataset, j: int) -> list[dict]:
    """The attractors at the ``j``-th speed of a basin map: label, fraction, count, features."""
    row = basins.isel(U=j)
    index = np.asarray(row["attractor"].values).ravel()
    with_run = int((np.asarray(row["label"].values).astype(str).ravel() != "no run").sum())
    out = []
    for i, label in enumerate(np.asarray(row["attractor_label"].values).astype(str)):
        members = index == i
        if not label or not members.any():
            continue
        features = {name: float(np.nanmedian(np.asarray(row[name].values).ravel()[members]))
                    if np.isfinite(np.asarray(row[name].values).ravel()[members]).any() else math.nan
                    for name in _FOLLOWED}
        out.append({"label": label, "count": int(members.sum()), "n": with_run, **features})
    return out


def _feature_distance(a: dict, b: dict) -> float:
    """The largest change of a feature between two attractors, as a fraction of its scale
    (:data:`FOLLOW_TOL`); NaN features (a fixed point's frequency) count when only one has them."""
    ratios = []
    for mean, amplitude in (("mean_alpha", "alpha_amplitude"), ("mean_h", "h_amplitude")):
        scale = max(abs(a[mean]) + np.nan_to_num(a[amplitude]), abs(b[mean]) + np.nan_to_num(b[amplitude]))
        for name in (mean, amplitude):
            x, y = a[name], b[name]
            if math.isnan(x) and math.isnan(y):
                continue
            if math.isnan(x) or math.isnan(y):
                return math.inf
            ratios.append(abs(x - y) / scale if scale > 0 else 0.0)
    fa, fb = a["frequency"], b["frequency"]
    if math.isnan(fa) != math.isnan(fb):
        return math.inf
    if not math.isnan(fa):
        ratios.append(abs(fa - fb) / max(abs(fa), abs(fb)) if max(abs(fa), abs(fb)) > 0 else 0.0)
    return max(ratios, default=0.0)


def follow_attractors(basins: xr.Dataset, *, follow_tol: float = FOLLOW_TOL) -> xr.Dataset:
    """The attractors of a basin map (:func:`basin_map`) followed from speed to speed.

    Neighbouring speeds' attractors are matched as the module docstring says (item 3),
    closest pair first; each chain of matches is one *branch*, numbered in order of first
    appearance (lowest speed first, then the attractor index).

    Returns
    -------
    xarray.Dataset
        Dims ``U`` (m s-1) and ``branch``: ``branch_label`` (the label at its first speed),
        ``fraction`` of the speed's runs reaching it (NaN where absent), ``fraction_se``
        (binomial, ``sqrt(p (1 - p) / n)`` with ``n`` the speed's runs: the error of
        sampling the region of starts on ``n`` points), ``runs`` (of the branch), ``event``
        (``appears``, ``vanishes``: the first speed at which it is absent again, ``present``,
        or empty), the features (:data:`_FOLLOWED`); over ``U``: ``unsettled_fraction``
        (not settled or failed), ``n_runs`` and ``leading_branch`` (the branch most runs
        reach).

    Raises
    ------
    ValueError
        For a map of fewer than two speeds (no neighbours to match), a grid of one start per
        speed, or ``follow_tol`` outside (0, 1].
    """
    if not (0 < follow_tol <= 1):
        raise ValueError(f"follow_tol must lie in (0, 1], got {follow_tol!r}")
    speeds = np.asarray(basins["U"].values, dtype=float)
    if speeds.size < 2:
        raise ValueError(f"follow_attractors needs a basin map of at least two speeds (neighbours to match), got "
                         f"U = {speeds.tolist()} m/s")
    starts = int(np.prod([basins.sizes[d] for d in basins["label"].dims if d != "U"]))
    if starts < 2:
        raise ValueError(f"follow_attractors needs a grid of at least two starts per speed, got {starts}: one start "
                         "gives no fraction to follow")
    found = [_attractor_features(basins, j) for j in range(speeds.size)]
    branch_of: list[list[int]] = [[-1] * len(level) for level in found]
    first_seen: list[dict] = []
    for i, attractor in enumerate(found[0]):
        branch_of[0][i] = i
        first_seen.append(attractor)
    for j in range(1, speeds.size):
        pairs = sorted((_feature_distance(a, b), p, q) for p, a in enumerate(found[j - 1])
                       for q, b in enumerate(found[j]) if _match_key(a) == _match_key(b))
        taken_low, taken_high = set(), set()
        for distance, p, q in pairs:
            if distance <= follow_tol and p not in taken_low and q not in taken_high:
                branch_of[j][q] = branch_of[j - 1][p]
                taken_low.add(p)
                taken_high.add(q)
        for q, attractor in enumerate(found[j]):
            if branch_of[j][q] < 0:
                branch_of[j][q] = len(first_seen)
                first_seen.append(attractor)

    shape = (speeds.size, len(first_seen))
    fraction, se = np.full(shape, math.nan), np.full(shape, math.nan)
    runs = np.zeros(shape, dtype=np.int32)
    features = {name: np.full(shape, math.nan) for name in _FOLLOWED}
    n_runs = np.zeros(speeds.size, dtype=np.int32)
    for j, level in enumerate(found):
        labels = np.asarray(basins["label"].isel(U=j).values).astype(str).ravel()
        n_runs[j] = int((labels != "no run").sum())
        for attractor, b in zip(level, branch_of[j]):
            p = attractor["count"] / max(attractor["n"], 1)
            fraction[j, b], se[j, b] = p, math.sqrt(p * (1 - p) / max(attractor["n"], 1))
            runs[j, b] = attractor["count"]
            for name in _FOLLOWED:
                features[name][j, b] = attractor[name]
    present = np.isfinite(fraction)
    event = np.full(shape, "", dtype=object)
    event[present] = "present"
    event[1:][present[1:] & ~present[:-1]] = "appears"
    event[1:][~present[1:] & present[:-1]] = "vanishes"
    unsettled = np.array([np.isin(np.asarray(basins["label"].isel(U=j).values).astype(str),
                                  ("not settled", "failed")).sum() / max(n_runs[j], 1) for j in range(speeds.size)])
    leading = np.where(present.any(axis=1), np.nanargmax(np.where(present, fraction, -1.0), axis=1), -1)
    data = {
        "branch_label": ("branch", np.array([_branch_name(a) for a in first_seen], dtype=str),
                         {"long_name": "attractor label at the branch's first speed, with the side of its branch "
                                       "where the label has none", "units": "1"}),
        "fraction": (("U", "branch"), fraction,
                     {"long_name": "fraction of the speed's runs that reach the attractor", "units": "1"}),
        "fraction_se": (("U", "branch"), se, {"long_name": "binomial standard error of the fraction, "
                                                            "sqrt(p (1 - p) / n runs)", "units": "1"}),
        "runs": (("U", "branch"), runs, {"long_name": "runs that reach the attractor", "units": "1"}),
        "event": (("U", "branch"), event.astype(str), {
            "long_name": "appears: absent at the lower speed; vanishes: present at the lower speed, absent here",
            "units": "1"}),
        **{name: (("U", "branch"), features[name], {"units": u, "long_name": ln}) for name, (u, ln) in _FOLLOWED.items()},
        "unsettled_fraction": ("U", unsettled, {"long_name": "fraction of the speed's runs not settled or failed",
                                                "units": "1"}),
        "n_runs": ("U", n_runs, {"long_name": "runs at the speed", "units": "1"}),
        "leading_branch": ("U", leading.astype(np.int32),
                           {"long_name": "the branch most of the speed's runs reach (-1: none)", "units": "1"}),
    }
    coords = {"U": ("U", speeds, {"units": "m s-1", "long_name": "free-stream speed"}),
              "branch": ("branch", np.arange(len(first_seen), dtype=np.int32),
                         {"long_name": "attractor followed over U", "units": "1"})}
    out = xr.Dataset(data, coords=coords)
    out.attrs.update(title="Attractors of the basin map followed over the free-stream speed", follow_tol=follow_tol)
    return out


def attractor_events(followed: xr.Dataset) -> list[str]:
    """The appearances and disappearances of :func:`follow_attractors`, as sentences."""
    speeds = followed["U"].values
    out = []
    for b in followed["branch"].values:
        label = str(followed["branch_label"].values[b])
        for j, event in enumerate(followed["event"].isel(branch=b).values.astype(str)):
            if event == "appears":
                out.append(f"branch {b} ({label}) appears at {speeds[j]:g} m/s (absent at {speeds[j - 1]:g} m/s)")
            elif event == "vanishes":
                out.append(f"branch {b} ({label}) vanishes at {speeds[j]:g} m/s (present at {speeds[j - 1]:g} m/s)")
    return out
