"""Reading run datasets: validation, status, branch label, time derivatives.

A run dataset (the coupled-wing solver's ``simulate`` output) is an ``xarray.Dataset``
over ``time`` (s) with ``h`` (m, positive down), ``h_dot`` (m/s), ``alpha`` (rad),
``alpha_dot`` (rad/s), loads, scalar coordinates ``U``, ``gust_amplitude``, ``k_alpha2``
and the attribute ``status`` ("ok", or a failure word with its time). Everything in
:mod:`analysis` goes through :func:`check_run` first.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import xarray as xr

__all__ = [
    "run_status",
    "check_run",
    "run_branch",
    "derivative_name",
    "time_derivative",
    "finite_difference",
]


def run_status(ds: xr.Dataset) -> str:
    """The run's ``status`` attribute, stripped; a dataset without one (reference systems) is "ok"."""
    return str(ds.attrs.get("status", "ok")).strip()


def check_run(ds: xr.Dataset, variables: Sequence[str]) -> str | None:
    """Validate a run before analysis; return ``None`` if usable, else why not (a sentence).

    A failed run (``status`` other than "ok") is a legitimate outcome of a sweep, so it is
    returned as a reason, not raised. Malformed input raises ``ValueError`` naming the
    problem: no ``time`` dimension, a missing variable, a time axis that is not strictly
    increasing, or a NaN/inf in a needed variable of a run marked "ok" (the solver stops
    with a failure status instead of writing non-finite values, so this is corruption).
    """
    if "time" not in ds.dims:
        raise ValueError(f"dataset has no 'time' dimension; dims are {dict(ds.sizes)}")
    missing = [name for name in variables if name not in ds.variables]
    if missing:
        raise ValueError(f"dataset lacks variable(s) {missing}; it has {sorted(ds.data_vars)}")
    status = run_status(ds)
    if status.lower() != "ok":
        return f"run status is {status!r}"
    time = np.asarray(ds["time"].values, dtype=np.float64)
    if time.size >= 2 and not np.all(np.diff(time) > 0):
        raise ValueError("time must be strictly increasing")
    if not np.all(np.isfinite(time)):
        raise ValueError("time contains non-finite values")
    for name in variables:
        values = np.asarray(ds[name].values, dtype=np.float64)
        bad = ~np.isfinite(values)
        if bad.any():
            first = int(np.argmax(bad))
            raise ValueError(
                f"variable {name!r} is not finite at time {time[first]:.6g} (sample {first}) in a run "
                "whose status is 'ok'"
            )
    return None


def run_branch(ds: xr.Dataset) -> float:
    """Branch label of a run: its ``branch`` coordinate or attribute, else the sign of ``alpha(t=0)``.

    Upper and lower branches come from initial conditions of opposite pitch sign, so the
    label is the sign of the initial pitch: +1 (nose up), -1 (nose down), 0 when it is
    exactly zero. A gust can move the response to the other branch: the response's own
    sign is reported separately (``branch_sign``).
    """
    if "branch" in ds.coords:
        return float(ds["branch"].values)
    if "branch" in ds.attrs:
        return float(ds.attrs["branch"])
    if "alpha" not in ds:
        raise ValueError("dataset has neither a 'branch' coordinate/attribute nor 'alpha'")
    return float(np.sign(float(ds["alpha"].values[0])))


def derivative_name(name: str) -> str:
    """Name of the variable holding d(name)/dt: ``alpha -> alpha_dot``, ``alpha_dot -> alpha_ddot``."""
    if name.endswith("_dot"):
        return name[: -len("_dot")] + "_ddot"
    return name + "_dot"


def finite_difference(values: np.ndarray, step: float) -> np.ndarray:
    """Fourth-order first derivative of uniformly sampled ``values`` (step in s).

    Central 5-point stencil inside, 4th-order one-sided stencils on the two samples at
    each end, so the Hermite crossing error stays O(dt^4).
    """
    f = np.asarray(values, dtype=np.float64)
    if f.size < 5:
        raise ValueError(f"need at least 5 samples for a 4th-order derivative, got {f.size}")
    d = np.empty_like(f)
    d[2:-2] = (f[:-4] - 8.0 * f[1:-3] + 8.0 * f[3:-1] - f[4:]) / (12.0 * step)
    d[0] = (-25.0 * f[0] + 48.0 * f[1] - 36.0 * f[2] + 16.0 * f[3] - 3.0 * f[4]) / (12.0 * step)
    d[1] = (-3.0 * f[0] - 10.0 * f[1] + 18.0 * f[2] - 6.0 * f[3] + f[4]) / (12.0 * step)
    d[-1] = (25.0 * f[-1] - 48.0 * f[-2] + 36.0 * f[-3] - 16.0 * f[-4] + 3.0 * f[-5]) / (12.0 * step)
    d[-2] = (3.0 * f[-1] + 10.0 * f[-2] - 18.0 * f[-3] + 6.0 * f[-4] - f[-5]) / (12.0 * step)
    return d


def time_derivative(ds: xr.Dataset, name: str) -> np.ndarray:
    """d(name)/dt as a float64 array (units of ``name`` per s).

    Uses the variable named by :func:`derivative_name` when the dataset has it (the
    solver may store accelerations); otherwise a 4th-order finite difference of ``name``,
    which needs uniformly sampled time (the Hamming integrator's fixed step).
    """
    rate = derivative_name(name)
    if rate in ds.variables:
        return np.asarray(ds[rate].values, dtype=np.float64)
    time = np.asarray(ds["time"].values, dtype=np.float64)
    steps = np.diff(time)
    step = float(np.mean(steps))
    if not np.allclose(steps, step, rtol=1e-6, atol=0):
        raise ValueError(
            f"dataset has no {rate!r} and its time step is not uniform, so d({name})/dt cannot be "
            "formed to 4th order; provide the variable"
        )
    if not math.isfinite(step) or step <= 0:
        raise ValueError("time step must be positive")
    return finite_difference(np.asarray(ds[name].values, dtype=np.float64), step)
