"""Poincare sections and LCO peaks, located between samples by cubic Hermite interpolation.

The default section is the paper's: ``alpha_dot = 0`` crossed downwards
(``alpha_ddot < 0``), i.e. the maxima of pitch, with the section state
``(alpha, h, h_dot)``. Within a sample interval the section variable ``g`` is the cubic
Hermite interpolant of ``g`` and ``dg/dt`` at both ends; its root gives the crossing
time, and each state variable ``x`` is the cubic Hermite interpolant of ``x`` and
``dx/dt`` there (:mod:`solver.hermite`, the project's one Hermite crossing). Both are
exact for cubics, so the crossing time and the section state
have O(dt^4) error (verified in the tests). Derivatives come from the dataset
(``alpha_dot`` for ``alpha``, ...) or, where absent (``alpha_ddot``, ``h_ddot``), from
4th-order finite differences (:func:`analysis.response.runs.time_derivative`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import xarray as xr

from solver.hermite import hermite_crossings, hermite_interpolate

from .runs import derivative_name, finite_difference, time_derivative

__all__ = ["poincare_section", "peak_values", "lco_amplitudes"]

def _attrs(ds: xr.Dataset, name: str, suffix: str) -> dict:
    source = ds[name].attrs
    attrs = {"long_name": f"{source.get('long_name', name)} {suffix}"}
    if "units" in source:
        attrs["units"] = source["units"]
    return attrs


def poincare_section(
    ds: xr.Dataset,
    *,
    variable: str = "alpha_dot",
    direction: int = -1,
    level: float = 0.0,
    state: Sequence[str] = ("alpha", "h", "h_dot"),
    t_start: float | None = None,
) -> xr.Dataset:
    """Poincare section of a run: the state at each crossing of ``variable = level``.

    Parameters
    ----------
    ds
        Run dataset over ``time`` (s).
    variable
        Section variable; its time derivative is taken from ``<name>_ddot``/``<name>_dot``
        or by finite differences. Default ``alpha_dot`` (rad/s).
    direction
        -1 downward (default: ``alpha_ddot < 0``, pitch maxima), +1 upward, 0 both.
    level
        Section value in the units of ``variable``. Default 0.
    state
        Variables interpolated at each crossing. Default ``(alpha, h, h_dot)`` (rad, m, m/s).
    t_start
        Keep only crossings at or after this time (s); default all.

    Returns
    -------
    xarray.Dataset
        Over dim ``crossing``, coordinate ``time`` (s) of each crossing, one variable per
        ``state`` entry (units copied from ``ds``). Attributes name the section.
    """
    if variable not in ds:
        raise ValueError(f"section variable {variable!r} not in dataset; it has {sorted(ds.data_vars)}")
    for name in state:
        if name not in ds:
            raise ValueError(f"state variable {name!r} not in dataset; it has {sorted(ds.data_vars)}")
    time = np.asarray(ds["time"].values, dtype=np.float64)
    times, index, fraction = hermite_crossings(
        time, ds[variable].values, time_derivative(ds, variable), level=level, direction=direction
    )
    if t_start is not None:
        keep = times >= t_start
        times, index, fraction = times[keep], index[keep], fraction[keep]
    data = {
        name: ("crossing", hermite_interpolate(time, ds[name].values, time_derivative(ds, name), index, fraction),
               _attrs(ds, name, "at the Poincare section"))
        for name in state
    }
    time_attrs = {"units": ds["time"].attrs.get("units", "s"), "long_name": "time of the section crossing"}
    word = {-1: "decreasing", 1: "increasing", 0: "either direction"}[direction]
    return xr.Dataset(
        data,
        coords={"time": ("crossing", times, time_attrs)},
        attrs={
            "section": f"{variable} = {level:g}, {word}",
            "section_variable": variable,
            "section_level": float(level),
            "section_direction": int(direction),
            "interpolation": "cubic Hermite (values and time derivatives at both ends of the interval)",
        },
    )


def peak_values(ds: xr.Dataset, variable: str, *, kind: str = "max", t_start: float | None = None) -> xr.DataArray:
    """Local maxima (``kind="max"``) or minima (``"min"``) of ``variable``, Hermite-located.

    A maximum of ``x`` is a downward crossing of ``dx/dt = 0``; the peak value is the
    Hermite interpolant of ``x``. Returns a DataArray over ``crossing`` with coordinate
    ``time`` (s), in the units of ``variable``; only peaks at or after ``t_start`` (s).
    """
    if kind not in ("max", "min"):
        raise ValueError(f"kind must be 'max' or 'min', got {kind!r}")
    if variable not in ds:
        raise ValueError(f"variable {variable!r} not in dataset; it has {sorted(ds.data_vars)}")
    rate = derivative_name(variable)
    time = np.asarray(ds["time"].values, dtype=np.float64)
    rate_values = time_derivative(ds, variable)
    times, index, fraction = hermite_crossings(
        time, rate_values, _rate_of(ds, rate, rate_values, time), direction=-1 if kind == "max" else 1
    )
    values = hermite_interpolate(time, ds[variable].values, rate_values, index, fraction)
    if t_start is not None:
        keep = times >= t_start
        times, values = times[keep], values[keep]
    return xr.DataArray(
        values, dims="crossing",
        coords={"time": ("crossing", times, {"units": ds["time"].attrs.get("units", "s"), "long_name": "time of the peak"})},
        name=f"{variable}_{kind}", attrs=_attrs(ds, variable, f"local {'maxima' if kind == 'max' else 'minima'}"),
    )


def _rate_of(ds: xr.Dataset, name: str, values: np.ndarray, time: np.ndarray) -> np.ndarray:
    """d(name)/dt, where ``name`` may be a derived series not stored in ``ds``."""
    if name in ds.variables:
        return time_derivative(ds, name)
    return finite_difference(values, float(np.mean(np.diff(time))))


def lco_amplitudes(
    ds: xr.Dataset, variables: Sequence[str] = ("alpha", "h"), *, t_start: float | None = None
) -> dict[str, float]:
    """Peak values of an oscillation, as in the paper's Fig. 8.

    For each variable ``v`` returns ``v_max`` (largest local maximum) and ``v_min``
    (smallest local minimum) after ``t_start`` (s), in the units of ``v`` (rad for
    ``alpha``, m for ``h``); NaN where no peak exists. For a period-k orbit these are the
    extreme peaks over the k loops.
    """
    out: dict[str, float] = {}
    for name in variables:
        maxima = peak_values(ds, name, kind="max", t_start=t_start).values
        minima = peak_values(ds, name, kind="min", t_start=t_start).values
        out[f"{name}_max"] = float(maxima.max()) if maxima.size else float("nan")
        out[f"{name}_min"] = float(minima.min()) if minima.size else float("nan")
    return out
