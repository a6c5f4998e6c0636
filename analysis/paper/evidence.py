"""The measured evidence the reproduction table reads, beside the sweep summaries.

- :func:`separation_table` - the twin-separation exponent over U, fitted after the reference
  run has left its initial state (``results/analysis/lyapunov.nc`` with Benettin's, :func:`lyapunov_table`);
- :func:`gust_outcomes` - per speed and gust amplitude: stayed, jumped branch, settled elsewhere;
- :func:`stability_speeds` - the speeds of the stability machinery (``equilibria.nc`` and the
  period-doubling JSON results of ``python -m analysis floquet --pd``);
- readers of each of these files, each refusing a file of another kind by name.

Units: speeds m/s, exponents 1/s, times s.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Sequence

import numpy as np
import xarray as xr

from solver.io import read_dataset, read_run

from ..response.chaos import run_separation, separation_exponent
from .speeds import UNKNOWN_REGIMES

__all__ = [
    "DEPARTURE_FRACTION",
    "departure_time",
    "gust_outcomes",
    "lyapunov_table",
    "read_equilibria",
    "read_lifetimes",
    "read_lifetimes_table",
    "read_lyapunov_table",
    "read_period_doublings",
    "separation_table",
    "stability_speeds",
]


def separation_table(pairs: Sequence[tuple[str, str]]) -> xr.Dataset:
    """Twin-separation exponents over U from ``(reference run, twin run)`` file pairs.

    For each pair, ``d(t)`` over the structural state (:func:`analysis.response.chaos.run_separation`)
    and the slope of ``ln d`` over its automatically found linear region
    (:func:`analysis.response.chaos.separation_exponent`), searched only after the reference run's
    departure from its initial state (:func:`departure_time`): before it, both runs leave an
    unstable equilibrium together and ``d`` grows at that equilibrium's linear growth rate,
    which says nothing about the attractor. Where ``d`` is not positive at every sample (both
    runs settled onto the same fixed point to the last bit) or does not grow after the
    departure, the exponent is NaN and ``note`` says why. Dims ``U``.
    """
    if not pairs:
        raise ValueError("pairs must hold at least one (reference, twin) pair")
    rows = []
    for reference_path, twin_path in pairs:
        reference = read_run(reference_path)
        twin = read_run(twin_path, aero=reference.attrs.get("aero_model"))
        U = float(reference["U"].values)
        if float(twin["U"].values) != U:
            raise ValueError(f"{reference_path} and {twin_path} are at different speeds")
        d = run_separation(reference, twin)
        departure = departure_time(reference)
        row = {"U": U, "exponent": math.nan, "uncertainty": math.nan, "t_start": math.nan, "t_end": math.nan,
               "r_squared": math.nan, "d0": float(d.values[0]), "d_max": float(np.max(d.values)),
               "departure_time": departure, "note": "", "reference": str(reference_path), "twin": str(twin_path)}
        positive = d.where(d > 0, drop=True)
        after = d.where(d["time"] >= departure, drop=True)
        if positive.size < d.size:
            row["note"] = "the separation reaches 0 (both runs on the same state to the last bit)"
        elif after.size < 5:
            row["note"] = f"fewer than 5 samples after the departure from the initial state at {departure:.3g} s"
        else:
            fit = separation_exponent(after)
            row.update(exponent=fit.exponent, uncertainty=fit.uncertainty, t_start=fit.t_start,
                       t_end=fit.t_end, r_squared=fit.r_squared, note=fit.reason or "exponential growth fitted")
        rows.append(row)
    rows.sort(key=lambda r: r["U"])
    units = {"exponent": ("s-1", "largest Lyapunov exponent estimate: slope of ln d(t) over its linear region"),
             "uncertainty": ("s-1", "standard error of the exponent"),
             "t_start": ("s", "start of the fitted region"), "t_end": ("s", "end of the fitted region"),
             "r_squared": ("1", "coefficient of determination of the fit"),
             "d0": ("1", "initial separation (SI units of the state, unweighted)"),
             "d_max": ("1", "largest separation"),
             "departure_time": ("s", "time at which the reference run has left its initial state: the fit starts "
                                     "no earlier"),
             "note": ("1", "how the exponent was obtained or why it is missing"),
             "reference": ("1", "reference run file"), "twin": ("1", "twin run file")}
    data = {}
    for name, (unit, long_name) in units.items():
        values = [r[name] for r in rows]
        data[name] = ("U", np.array(values, dtype=object if isinstance(values[0], str) else float),
                      {"units": unit, "long_name": long_name})
    ds = xr.Dataset(data, coords={"U": ("U", [r["U"] for r in rows], {"units": "m s-1", "long_name": "free-stream speed"})})
    for name in ("note", "reference", "twin"):
        ds[name] = ds[name].astype(str)
    ds.attrs["title"] = "Twin-run separation exponents against the free-stream speed"
    return ds


#: Fraction of a run's largest excursion from its initial state that marks its departure
#: from it (:func:`departure_time`): half way, the run is past the exponential escape from
#: an unstable start (which grows the excursion by decades) and on its way to the attractor.
DEPARTURE_FRACTION = 0.5


def departure_time(run: xr.Dataset, variables: Sequence[str] = ("h", "h_dot", "alpha", "alpha_dot")) -> float:
    """The first time (s from the run's start) at which the structural state's distance from
    its initial value reaches :data:`DEPARTURE_FRACTION` of its largest distance over the run,
    in the unweighted SI norm of :func:`analysis.response.chaos.run_separation`; 0 for a run
    that never moves."""
    state = np.stack([np.asarray(run[name].values, dtype=float) for name in variables])
    distance = np.sqrt(np.sum((state - state[:, :1]) ** 2, axis=0))
    largest = float(np.max(distance)) if distance.size else 0.0
    if not largest > 0:
        return 0.0
    time = np.asarray(run["time"].values, dtype=float)
    index = int(np.argmax(distance >= DEPARTURE_FRACTION * largest))
    return float(time[index] - time[0])


# ----------------------------------------------------------------------------- gusts
def gust_outcomes(gust: xr.Dataset) -> xr.Dataset:
    """Per (U, gust_amplitude): did the gust move the wing to the other static branch?

    ``outcome``: 1 jumped to the other branch (settled branch sign opposite to the no-gust
    run's at that speed), 0 stayed (the same branch sign; where the no-gust run settles on
    the trivial branch, as below U_s, the same regime too: the gust left no lasting effect),
    2 settled elsewhere (another regime, or a sign of 0 where the reference has one), -1
    unknown (no run, or it or the reference not settled). ``reference_sign`` is the no-gust
    run's settled branch sign.
    """
    if "gust_amplitude" not in gust.dims:
        raise ValueError("the gust summary needs a gust_amplitude dimension")
    if 0.0 not in gust["gust_amplitude"].values:
        raise ValueError("the gust summary needs the no-gust reference (gust_amplitude = 0)")
    sign = gust["branch_sign"].astype(int)
    regime = gust["regime"].astype(str)
    reference = gust.sel(gust_amplitude=0.0)
    ref_sign = reference["branch_sign"].astype(int)
    ref_regime = reference["regime"].astype(str)
    ref_known = ~ref_regime.isin(UNKNOWN_REGIMES + ("failed",))
    known = ~regime.isin(UNKNOWN_REGIMES + ("failed",))
    # From a branch the question is the side; from rest (sign 0) a symmetric LCO has sign 0
    # too, so there the regime must match as well.
    on_branch = xr.where(sign == ref_sign, 0, xr.where(sign == -ref_sign, 1, 2))
    from_rest = xr.where((sign == 0) & (regime == ref_regime), 0, 2)
    outcome = xr.where(ref_sign != 0, on_branch, from_rest)
    outcome = xr.where(known & ref_known, outcome, -1).astype(np.int8)
    outcome.attrs = {"units": "1", "long_name": "gust outcome: 1 jumped branch, 0 stayed, 2 settled elsewhere, -1 unknown"}
    ref_sign = ref_sign.astype(np.int8)
    ref_sign.attrs = {"units": "1", "long_name": "settled branch sign without gust"}
    return xr.Dataset({"outcome": outcome, "reference_sign": ref_sign})



def _equilibria_speeds(equilibria: xr.Dataset | None) -> dict[str, float]:
    """Bifurcation speeds from ``equilibria.nc`` (``python -m analysis equilibria``): the pitchfork speed of the steady
    continuation (attribute ``pitchfork_speed``), and the Hopf speed and frequency where the
    upper static branch turns unstable: located by bisection when the file was made with
    ``--locate`` (attributes ``hopf_speed``, ``hopf_frequency``, ``restabilisation_speed``,
    ``pitchfork_speed_map``, each to 0.01 m/s), else the middle of the grid's bracket."""
    if equilibria is None:
        return {}
    out: dict[str, float] = {}
    for name in ("pitchfork_speed", "U_s"):
        if name in equilibria.attrs and math.isfinite(float(equilibria.attrs[name])):
            out["pitchfork"] = float(equilibria.attrs[name])
            break
    if "branch" in equilibria.dims and "upper" in equilibria["branch"].values and "stable" in equilibria:
        upper = equilibria.sel(branch="upper")
        stable = np.asarray(upper["stable"].values).astype(int)
        U = np.asarray(upper["U"].values, dtype=float)
        exists = np.isfinite(np.asarray(upper["alpha"].values, dtype=float))
        for i in range(1, U.size):
            if exists[i - 1] and exists[i] and stable[i - 1] == 1 and stable[i] == 0:
                out["hopf"] = 0.5 * (U[i - 1] + U[i])
                out["hopf_bracket_low"], out["hopf_bracket_high"] = float(U[i - 1]), float(U[i])
                if "frequency" in upper:
                    out["hopf_frequency"] = float(np.asarray(upper["frequency"].values)[i, 0])
                break
    # speeds located by bisection (`equilibria --locate`) replace the grid's brackets
    for key, name in (("pitchfork_map", "pitchfork_speed_map"), ("hopf", "hopf_speed"),
                      ("restabilisation", "restabilisation_speed")):
        value = float(equilibria.attrs.get(name, math.nan))
        if math.isfinite(value):
            out[key] = value
            bracket = np.asarray(equilibria.attrs.get(f"{name}_bracket", [math.nan, math.nan]), dtype=float).ravel()
            if bracket.size == 2 and key == "hopf":
                out["hopf_bracket_low"], out["hopf_bracket_high"] = float(bracket[0]), float(bracket[1])
                out["hopf_located"] = 1.0
            frequency = float(equilibria.attrs.get(name.replace("_speed", "_frequency"), math.nan))
            if key == "hopf" and math.isfinite(frequency):
                out["hopf_frequency"] = frequency
    return out


def read_period_doublings(paths: Sequence[str] | None) -> list[dict]:
    """The JSON results of ``python -m analysis floquet --system wing --pd`` (ValueError
    naming a missing or wrong file)."""
    out = []
    for path in paths or ():
        try:
            result = json.loads(Path(path).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ValueError(f"file not found: {path}") from None
        if "period_doubling" not in result:
            raise ValueError(f"{path} holds no period_doubling result (python -m analysis floquet --pd)")
        out.append(result)
    return out


def stability_speeds(equilibria: xr.Dataset | None, period_doubling: Sequence[dict] = ()) -> dict[str, float]:
    """Every speed the stability machinery gives (m/s): from ``equilibria.nc`` (see
    :func:`_equilibria_speeds`) and the period doublings, in order of speed as
    ``period_2`` and ``period_4``."""
    out = _equilibria_speeds(equilibria)
    doublings = sorted(float(d["period_doubling"]["speed"]) for d in period_doubling)
    for key, value in zip(("period_2", "period_4"), doublings):
        out[key] = value
    return out



def read_equilibria(path: str | Path) -> xr.Dataset:
    """An equilibria file (``python -m analysis equilibria``), read whole; another file is
    refused naming it (:func:`solver.io.read_dataset`)."""
    return read_dataset(path, "equilibrium branches (python -m analysis equilibria)", variables=("stable",),
                        dims=("U", "branch"))


def read_lyapunov_table(path: str | Path) -> xr.Dataset:
    """A Lyapunov table (:func:`lyapunov_table`, ``python -m analysis lyapunov-table``), read whole."""
    return read_dataset(path, "a Lyapunov table (python -m analysis lyapunov-table)", dims=("U",))


def read_lifetimes(path: str | Path) -> xr.Dataset:
    """One speed's lifetimes (``python -m analysis lifetimes``), read whole."""
    return read_dataset(path, "the lifetimes at one speed (python -m analysis lifetimes)", variables=("U", "escaped"))


def read_lifetimes_table(path: str | Path) -> xr.Dataset:
    """The lifetimes over U (``python -m analysis lifetimes-table``), read whole."""
    return read_dataset(path, "a lifetimes table (python -m analysis lifetimes-table)", variables=("kind",), dims=("U",))




def lyapunov_table(pairs: Sequence[tuple[str, str]] = (), benettin: Sequence[str] = ()) -> xr.Dataset:
    """``results/analysis/lyapunov.nc``: over ``U``, the twin-separation exponent of the run
    pairs (:func:`separation_table`: ``exponent``, ``uncertainty``, ...) and Benettin's
    exponent from ``python -m analysis lyapunov --model wing --out`` files
    (``benettin_exponent``, ``benettin_std``, ...), outer-joined on ``U`` (NaN where one of
    the two was not computed)."""
    if not pairs and not benettin:
        raise ValueError("give run pairs (--pairs) or Benettin files (--benettin), or both")
    for path in [p for pair in pairs for p in pair] + list(benettin):
        if not Path(path).is_file():
            raise ValueError(f"file not found: {path}")
    parts = [separation_table(pairs)] if pairs else []
    if benettin:
        rows = [read_dataset(path, "a Benettin exponent (python -m analysis lyapunov --model wing --out)",
                             variables=("benettin_exponent",), dims=("U",)) for path in benettin]
        joined = xr.concat(rows, dim="U", combine_attrs="drop_conflicts").sortby("U")
        if np.unique(joined["U"].values).size != joined.sizes["U"]:
            raise ValueError(f"--benettin files repeat a speed: {joined['U'].values.tolist()}")
        keep = {k: v for k, v in joined.attrs.items() if k.startswith("benettin_")}
        joined.attrs = keep
        parts.append(joined)
    table = xr.merge(parts, join="outer", combine_attrs="override") if len(parts) > 1 else parts[0]
    for name in ("note", "reference", "twin"):
        if name in table:
            table[name] = table[name].fillna("").astype(str)
    table.attrs["title"] = "Largest Lyapunov exponent against the free-stream speed (twin separation, Benettin)"
    return table

