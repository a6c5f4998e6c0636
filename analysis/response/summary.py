"""Summary datasets: many run files reduced to one dataset over the sweep dimensions.

:func:`summarise_runs` reduces each run file to its numbers with :func:`run_summary`
(one ``dask.delayed`` task per file when ``parallel``: dask's threads, or the workers of
an active ``dask.distributed`` client), concatenates them along a ``run`` dimension
(``xarray.combine_nested``, ``join="exact"`` on the padded ``crossing`` index, which
every reduced run shares) and
unstacks ``run`` into the sweep dimensions ``U``, ``branch``, ``gust_amplitude``,
``k_alpha2`` (``U`` always; the others where they vary). A sweep need not be a full grid
(the paper's gust amplitudes differ per speed): combinations without a run are filled
(regime "no run", NaN numbers, count 0).

Variables (units in their attributes): ``regime``, ``period_number``, ``period``,
``settling_time``, ``mean_alpha``, ``mean_h``, ``branch_sign``, ``alpha_max``,
``alpha_min``, ``h_max``, ``h_min``, ``frequency``, levels of ``2f``, ``3f``, ``f/2``,
``f/4``, the damping of the slowest mode (``growth_rate``, 1/s, growth > 0, with
``growth_rate_standard_error``, ``growth_frequency`` in Hz, 0 for a real mode, and
``growth_rate_note``, "" or why not measured) and of the slowest oscillatory mode
(``oscillation_rate``, ``oscillation_rate_standard_error``, ``oscillation_frequency``),
both fitted on the post-transient record's fixed-point window
(:func:`analysis.response.damping.growth_rate`),
``zero_one_K``, ``aperiodic_until`` and ``verdict`` (how long any aperiodic
motion held: :attr:`analysis.response.classify.Classification.verdict`), ``lyapunov_exponent``, the Poincare points
``poincare_<state variable>`` and ``poincare_time`` over ``crossing`` (NaN-padded) with
``poincare_count``, and the provenance of each run (``source_file``, ``status``,
``solver_version``, ``git_commit``, ``command``, ``history``, ``parameters``).
"""

from __future__ import annotations

import math
import os
import threading
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np
import xarray as xr

from solver.io import provenance, read_dataset, read_run

from ..settings import AnalysisSettings
from .damping import growth_rate, oscillatory_mode
from .response import analyse_run
from .runs import run_branch, run_status

__all__ = ["SWEEP_DIMS", "PROVENANCE_ATTRIBUTES", "run_summary", "summarise_runs", "read_summary"]

#: Candidate sweep dimensions, in the order they appear in a summary.
SWEEP_DIMS = ("U", "branch", "gust_amplitude", "k_alpha2")

#: Global attributes of a run file kept per run as string variables.
PROVENANCE_ATTRIBUTES = ("status", "solver_version", "git_commit", "command", "history", "parameters")

_SWEEP_ATTRS = {
    "U": {"units": "m s-1", "long_name": "free-stream speed"},
    "branch": {"units": "1", "long_name": "branch label of the run (sign of the initial pitch unless the run sets one)"},
    "gust_amplitude": {"units": "1", "long_name": "gust amplitude as a fraction of U"},
    "k_alpha2": {"units": "N m rad-3", "long_name": "cubic pitch stiffness coefficient"},
}

_LEVELS = {"2f": "level_2f", "3f": "level_3f", "f/2": "level_f2", "f/4": "level_f4"}

# Fill values where a sweep combination has no run (float variables get NaN).
_FILL = {"regime": "no run", "settling_criterion": "", "reason": "", "verdict": "", "growth_rate_note": "",
         "period_number": -1, "branch_sign": 0,
         "poincare_count": 0, "n_clusters": -1, "spectrum_resolved": -1,
         **{name: "" for name in ("source_file",) + PROVENANCE_ATTRIBUTES}}


def _scalar(ds: xr.Dataset, name: str, default: float = math.nan) -> float:
    if name in ds.coords or name in ds.data_vars:
        return float(np.asarray(ds[name].values).reshape(-1)[0])
    if name in ds.attrs:
        return float(ds.attrs[name])
    return default


def _growth_variables(ds: xr.Dataset, s: AnalysisSettings, time_units: str) -> dict[str, tuple]:
    """The run's growth/decay rates (:func:`analysis.response.damping.growth_rate`) as summary variables."""
    fit = growth_rate(ds, s)
    slowest, oscillation = fit.dominant, oscillatory_mode(fit)
    window = "fitted on the post-transient record's final fixed_point_window fraction"

    def mode_value(mode, field: str) -> float:
        return math.nan if mode is None else float(getattr(mode, field))

    return {
        "growth_rate": ((), mode_value(slowest, "rate"), {
            "long_name": f"growth rate of the slowest mode (> 0 growth, < 0 decay), {window}",
            "units": f"{time_units}-1"}),
        "growth_rate_standard_error": ((), mode_value(slowest, "rate_error"), {
            "long_name": "standard error of growth_rate", "units": f"{time_units}-1"}),
        "growth_frequency": ((), mode_value(slowest, "frequency"), {
            "long_name": "frequency of the slowest mode (0 for a real, non-oscillatory mode)", "units": "Hz"}),
        "growth_rate_note": ((), "" if fit.measured else fit.note, {
            "long_name": "why growth_rate is not measured (empty when it is)", "units": "1"}),
        "oscillation_rate": ((), mode_value(oscillation, "rate"), {
            "long_name": f"growth rate of the slowest oscillatory mode, {window} (NaN: none)",
            "units": f"{time_units}-1"}),
        "oscillation_rate_standard_error": ((), mode_value(oscillation, "rate_error"), {
            "long_name": "standard error of oscillation_rate", "units": f"{time_units}-1"}),
        "oscillation_frequency": ((), mode_value(oscillation, "frequency"), {
            "long_name": "frequency of the slowest oscillatory mode", "units": "Hz"}),
    }


def run_summary(ds: xr.Dataset, settings: AnalysisSettings | None = None, *, source: str = "") -> xr.Dataset:
    """Reduce one run dataset to its numbers: scalars plus Poincare points padded to ``max_points``.

    The result has scalar coordinates ``U`` (m/s), ``branch``, ``gust_amplitude``,
    ``k_alpha2`` and the dimension ``crossing`` of length ``settings.max_points`` holding
    the last settled section points (NaN-padded; ``poincare_count`` says how many are
    real). ``lyapunov_exponent`` (1/s) and ``lyapunov_exponent_std`` are taken from the
    run's variables or attributes of those names when present (a Benettin run on the
    solver state writes them), else NaN. ``source`` is recorded as ``source_file``.
    """
    s = settings if settings is not None else AnalysisSettings()
    result = analyse_run(ds, s)
    c = result.classification
    width = int(s.max_points)
    section = c.settled_section
    count = 0 if section is None else min(section.sizes["crossing"], width)

    def padded(values: np.ndarray | None) -> np.ndarray:
        out = np.full(width, np.nan)
        if values is not None and count:
            out[:count] = np.asarray(values, dtype=np.float64)[-count:]
        return out

    def attrs_of(name: str, suffix: str) -> dict:
        source_attrs = ds[name].attrs if name in ds else {}
        out = {"long_name": f"{source_attrs.get('long_name', name)}{suffix}"}
        if "units" in source_attrs:
            out["units"] = source_attrs["units"]
        return out

    lines = result.spectral
    time_units = ds["time"].attrs.get("units", "s")
    data: dict[str, tuple] = {
        "regime": ((), c.regime, {"long_name": "response regime", "units": "1"}),
        "reason": ((), c.reason, {"long_name": "explanation of the classification", "units": "1"}),
        "period_number": ((), np.int32(c.period_number),
                          {"long_name": "period k of the Poincare map (0 fixed point, -1 not periodic)", "units": "1"}),
        "period": ((), c.period, {"long_name": "orbit period", "units": time_units}),
        "settling_time": ((), c.settling.time, {"long_name": "time from which the response is settled", "units": time_units}),
        "settling_criterion": ((), c.settling.criterion,
            {"long_name": "criterion that judged the response settled", "units": "1"}),
        "n_clusters": ((), np.int32(c.n_clusters), {"long_name": "clusters among the settled Poincare points", "units": "1"}),
        "zero_one_K": ((), c.zero_one_K, {"long_name": "Gottwald-Melbourne 0-1 test K (NaN if not applied)", "units": "1"}),
        "aperiodic_until": ((), c.aperiodic_until, {
            "long_name": "time until which the motion was aperiodic (record end for an aperiodic regime; "
                         "the escape time for a regime reached after an aperiodic transient; NaN none)",
            "units": time_units}),
        "verdict": ((), c.verdict, {"long_name": "regime with how long any aperiodic motion held", "units": "1"}),
        "mean_alpha": ((), result.mean_alpha, {"long_name": "mean pitch angle after settling", "units": "rad"}),
        "mean_h": ((), result.mean_h, {"long_name": "mean plunge displacement after settling (positive down)", "units": "m"}),
        "branch_sign": ((), np.int32(result.branch_sign),
            {"long_name": "sign of the mean pitch (0 trivial branch)", "units": "1"}),
        "frequency": ((), result.frequency, {"long_name": f"dominant frequency of {s.spectrum_variable}", "units": "Hz"}),
        "spectrum_resolved": ((), np.int8(-1 if lines is None else int(lines.resolved)),
                              {"long_name": "spectral resolution df <= f0/40 (1 yes, 0 run too short, -1 no spectrum)",
                               "units": "1"}),
        "lyapunov_exponent": ((), _scalar(ds, "lyapunov_exponent"),
                              {"long_name": "largest Lyapunov exponent (Benettin, solver state)", "units": f"{time_units}-1"}),
        "lyapunov_exponent_std": ((), _scalar(ds, "lyapunov_exponent_std"),
                                  {"long_name": "standard deviation of the Lyapunov exponent over segments",
                                   "units": f"{time_units}-1"}),
        "source_file": ((), source, {"long_name": "run file", "units": "1"}),
    }
    data.update(_growth_variables(ds, s, time_units))
    for name in s.amplitude_variables:
        for extreme, word in (("max", "largest maximum"), ("min", "smallest minimum")):
            key = f"{name}_{extreme}"
            data[key] = ((), result.amplitudes.get(key, math.nan), attrs_of(name, f": {word} after settling"))
    for label, key in _LEVELS.items():
        level = math.nan if lines is None else lines.levels.get(label, math.nan)
        data[key] = ((), level, {"long_name": f"level of the {label} line relative to the fundamental", "units": "dB"})
    data["poincare_count"] = ((), np.int32(count), {"long_name": "number of valid Poincare points", "units": "1"})
    data["poincare_time"] = ("crossing", padded(None if section is None else section["time"].values),
                             {"long_name": "time of the Poincare crossing (NaN padding)", "units": time_units})
    for name in s.section_state:
        data[f"poincare_{name}"] = ("crossing", padded(None if section is None else section[name].values),
                                    attrs_of(name, " at the Poincare section (NaN padding)"))
    for name in PROVENANCE_ATTRIBUTES:
        value = run_status(ds) if name == "status" else str(ds.attrs.get(name, ""))
        data[name] = ((), value, {"long_name": f"run file attribute {name!r}", "units": "1"})

    coords = {
        "U": ((), _scalar(ds, "U"), _SWEEP_ATTRS["U"]),
        "branch": ((), run_branch(ds), _SWEEP_ATTRS["branch"]),
        "gust_amplitude": ((), _scalar(ds, "gust_amplitude", 0.0), _SWEEP_ATTRS["gust_amplitude"]),
        "k_alpha2": ((), _scalar(ds, "k_alpha2"), _SWEEP_ATTRS["k_alpha2"]),
        "crossing": ("crossing", np.arange(width, dtype=np.int32), {"long_name": "Poincare point index", "units": "1"}),
    }
    return xr.Dataset(data, coords=coords)


def run_paths(paths: Iterable[str | os.PathLike]) -> list[str]:
    """Run files as strings; ValueError when none, one is missing, or one is named twice."""
    out = [str(p) for p in paths]
    if not out:
        raise ValueError("paths must name at least one run file")
    missing = [p for p in out if not Path(p).is_file()]
    if missing:
        raise ValueError(f"run file(s) not found: {missing}")
    if len(set(out)) != len(out):
        raise ValueError("paths lists a run file more than once")
    return out


# The HDF5 library under netCDF4 is not thread-safe, and xarray's own locks do not cover
# opening and closing a file (pydata/xarray#9779: segfaults with dask threads). Each
# process therefore opens, reads and closes one file at a time; only the reduction, which
# is numpy and scipy, runs side by side. Worker processes each have their own lock.
_READ_LOCK = threading.Lock()


def _reduce_file(path: str, settings: AnalysisSettings) -> xr.Dataset:
    """Read one run file whole and reduce it with :func:`run_summary` (a dask task)."""
    with _READ_LOCK:
        run = read_run(path)
    try:
        return run_summary(run, settings, source=path)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from err


def read_summary(path: str | os.PathLike, *dims: str) -> xr.Dataset:
    """A sweep summary file (:func:`summarise_runs`'s output) over ``U`` and ``dims``, read
    whole; another file is refused naming it (:func:`solver.io.read_dataset`)."""
    return read_dataset(path, "a sweep summary (python -m analysis summarise)", variables=("regime",),
                        dims=("U", *dims))


def summarise_runs(
    paths: Sequence[str | os.PathLike],
    settings: AnalysisSettings | None = None,
    *,
    dims: Sequence[str] | None = None,
    parallel: bool = False,
) -> xr.Dataset:
    """Reduce run files to one summary dataset over the sweep dimensions.

    Parameters
    ----------
    paths
        Run netCDF files (the solver's ``simulate`` output).
    settings
        Analysis settings (default :class:`AnalysisSettings`); stored in the attributes.
    dims
        Sweep dimensions, a subset of ``("U", "branch", "gust_amplitude", "k_alpha2")``.
        Default: ``U`` plus every other one that takes more than one value; the rest
        stay scalar coordinates (they must then be equal in all runs).
    parallel
        Reduce the files in parallel, one dask task per file (the active dask scheduler:
        threads, or a ``dask.distributed`` client's workers).

    Returns
    -------
    xarray.Dataset
        Dims ``dims`` (+ ``crossing``, trimmed to the longest Poincare record). Each
        sweep combination holds at most one run; two runs at the same combination raise
        ``ValueError`` naming both files. ``ds.sel(U=25)`` selects a speed.
    """
    s = settings if settings is not None else AnalysisSettings()
    files = run_paths(paths)
    if dims is not None:
        unknown = [d for d in dims if d not in SWEEP_DIMS]
        if unknown or len(set(dims)) != len(dims) or not dims:
            raise ValueError(f"dims must be distinct names from {SWEEP_DIMS}, got {list(dims)}")

    if parallel:
        # dask is an optional dependency (the `parallel` extra): installed, xarray imports
        # dask.array in every process (0.5 s), so only the summaries that ask for it need it
        try:
            import dask
        except ImportError:
            raise ValueError("parallel=True (--parallel) needs dask; install it with "
                             "`pip install -e \".[parallel]\"`, or summarise without --parallel") from None

        reduced = list(dask.compute(*(dask.delayed(_reduce_file)(f, s) for f in files)))
    else:
        reduced = [_reduce_file(f, s) for f in files]
    runs = xr.combine_nested(reduced, concat_dim="run", data_vars="all", coords="all", compat="equals",
                             join="exact", combine_attrs="override")

    sweep = {name: runs[name].values for name in SWEEP_DIMS}
    if dims is None:
        dims = ["U"] + [d for d in SWEEP_DIMS[1:] if np.unique(sweep[d]).size > 1]
    dims = list(dims)
    for name in SWEEP_DIMS:
        if name not in dims:
            values = np.unique(sweep[name])
            if values.size > 1:
                raise ValueError(f"{name} varies across runs ({values.tolist()}) but is not among dims {dims}")
    keys = list(zip(*(sweep[d].tolist() for d in dims)))
    seen: dict[tuple, str] = {}
    for key, source in zip(keys, runs["source_file"].values):
        if key in seen:
            raise ValueError(f"two runs at {dict(zip(dims, key))}: {seen[key]} and {source}")
        seen[key] = str(source)

    scalars = {name: runs[name].values[0] for name in SWEEP_DIMS if name not in dims}
    runs = runs.drop_vars(list(scalars))
    if len(dims) == 1:
        summary = runs.swap_dims({"run": dims[0]}).drop_vars("run", errors="ignore").sortby(dims[0])
    else:
        fill = {name: value for name, value in _FILL.items() if name in runs}
        summary = runs.set_index(run=dims).unstack("run", fill_value=fill).sortby(dims)
    for name, value in scalars.items():
        summary = summary.assign_coords({name: ((), value, _SWEEP_ATTRS[name])})
    for name in dims:
        summary[name].attrs.update(_SWEEP_ATTRS[name])
    longest = int(summary["poincare_count"].max()) if summary["poincare_count"].size else 0
    summary = summary.isel(crossing=slice(0, max(longest, 1)))
    summary = summary.transpose(*dims, "crossing")
    for name, value in _FILL.items():  # unstack may promote integer fills; restore the dtype
        if name in summary and np.issubdtype(np.asarray(value).dtype, np.integer):
            summary[name] = summary[name].astype(np.asarray(runs[name].values).dtype)
    summary.attrs = provenance(parameters={"analysis": s.as_dict(), "n_runs": len(files)},
                               command=None)
    summary.attrs["title"] = "Response-analysis summary of a sweep of coupled-wing runs"
    summary.attrs["sweep_dims"] = " ".join(dims)
    return summary
