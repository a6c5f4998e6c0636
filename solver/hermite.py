"""Cubic Hermite interpolation between samples, and section crossings located with it.

Between two samples ``t_0``, ``t_1 = t_0 + h`` of a quantity ``f`` whose rate ``d = df/dt``
is known at both, the cubic Hermite interpolant in the fraction ``s = (t - t_0) / h`` is::

    f(s) = (2 s^3 - 3 s^2 + 1) f_0 + (s^3 - 2 s^2 + s) h d_0 + (-2 s^3 + 3 s^2) f_1 + (s^3 - s^2) h d_1

exact for cubics, so what is located with it has O(h^4) error. The two ways the project
takes a Poincare section both use this one interpolant:

- :func:`hermite_crossings` finds where ``g(t) = level`` (vectorised bisection on the
  interpolant of ``g`` with slopes ``g_dot``) and :func:`hermite_interpolate` the state
  there: the response analysis' sections (:mod:`analysis.response.poincare`);
- :func:`hermite_stationary` finds where the interpolant of ``y`` has zero slope (the
  section ``dy/dt = 0`` when only ``y`` and ``dy/dt`` are sampled, as in a running solver):
  the early stop's pitch maxima (:mod:`solver.settling`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hermite", "hermite_crossings", "hermite_interpolate", "hermite_stationary"]

_BISECTION_STEPS = 60  # halves [0, 1] to below 1e-18: the root is exact to round-off


def hermite(s, h, f0, d0, f1, d1):
    """The cubic Hermite interpolant at the fraction ``s`` in [0, 1] of an interval of
    length ``h`` with values ``f0``, ``f1`` and rates ``d0``, ``d1`` at its ends (floats or
    numpy arrays, broadcast). One expression, evaluated in one order, for every caller."""
    s2 = s * s
    s3 = s2 * s
    return ((2 * s3 - 3 * s2 + 1) * f0 + (s3 - 2 * s2 + s) * h * d0
            + (-2 * s3 + 3 * s2) * f1 + (s3 - s2) * h * d1)


def _check_series(name: str, values: np.ndarray, size: int) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.shape != (size,):
        raise ValueError(f"{name} must be 1-D with {size} samples like time, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains non-finite values")
    return array


def hermite_crossings(
    time: np.ndarray,
    g: np.ndarray,
    g_dot: np.ndarray,
    *,
    level: float = 0.0,
    direction: int = -1,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times where ``g(t)`` crosses ``level``, located by cubic Hermite interpolation.

    Parameters
    ----------
    time
        Sample times (s), strictly increasing.
    g, g_dot
        Section variable and its time derivative at the samples (units of g, and per s).
    level
        Section value (units of g). Default 0.
    direction
        -1: downward crossings (g decreasing, e.g. ``alpha_dot = 0`` with ``alpha_ddot < 0``:
        pitch maxima); +1: upward; 0: both.

    Returns
    -------
    times, index, fraction
        Crossing times (s), the index ``i`` of the interval ``[t_i, t_i+1]`` holding each,
        and the position ``(t - t_i)/(t_i+1 - t_i)`` in it. A sample exactly on the level
        counts once, in the interval that ends there.
    """
    t = np.asarray(time, dtype=np.float64)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"time must be 1-D with at least 2 samples, got shape {t.shape}")
    if not np.all(np.diff(t) > 0):
        raise ValueError("time must be strictly increasing")
    if direction not in (-1, 0, 1):
        raise ValueError(f"direction must be -1, 0 or +1, got {direction!r}")
    f = _check_series("g", g, t.size) - float(level)
    d = _check_series("g_dot", g_dot, t.size)
    down = (f[:-1] > 0) & (f[1:] <= 0)
    up = (f[:-1] < 0) & (f[1:] >= 0)
    mask = down if direction == -1 else up if direction == 1 else (down | up)
    index = np.nonzero(mask)[0]
    h = t[index + 1] - t[index]
    f0, f1, d0, d1 = f[index], f[index + 1], d[index], d[index + 1]
    lo = np.zeros(index.size)
    hi = np.ones(index.size)
    sign0 = np.sign(f0)
    # Vectorised bisection: the bracket [0, 1] holds a sign change of the cubic by construction.
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        same = np.sign(hermite(mid, h, f0, d0, f1, d1)) == sign0
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    fraction = 0.5 * (lo + hi)
    return t[index] + fraction * h, index, fraction


def hermite_interpolate(
    time: np.ndarray, x: np.ndarray, x_dot: np.ndarray, index: np.ndarray, fraction: np.ndarray
) -> np.ndarray:
    """Cubic Hermite value of ``x`` (slopes ``x_dot``, per s) at ``t_i + fraction (t_i+1 - t_i)``."""
    t = np.asarray(time, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    x_dot = np.asarray(x_dot, dtype=np.float64)
    index = np.asarray(index, dtype=np.intp)
    h = t[index + 1] - t[index]
    return hermite(np.asarray(fraction, dtype=np.float64), h, x[index], x_dot[index], x[index + 1], x_dot[index + 1])


def hermite_stationary(y0: float, d0: float, y1: float, d1: float, dt: float) -> float:
    """Where in [0, 1] the slope of the cubic Hermite interpolant through (y0, d0) and
    (y1, d1) vanishes (the section ``d = dy/dt = 0`` from ``y`` and ``d`` alone).

    The slope of the cubic of ``y`` is a quadratic in the fraction ``s`` of the step; its
    root nearest the linear estimate ``d0 / (d0 - d1)`` is returned.
    """
    # y(s) = h00 y0 + h10 dt d0 + h01 y1 + h11 dt d1; dy/ds = dt * (a s^2 + b s + c)
    slope = (y1 - y0) / dt
    a = 3.0 * (d0 + d1) - 6.0 * slope
    b = 6.0 * slope - 4.0 * d0 - 2.0 * d1
    c = d0
    linear = d0 / (d0 - d1)
    if abs(a) < 1e-14 * (abs(b) + abs(c)):
        return linear if b == 0.0 else min(max(-c / b, 0.0), 1.0)
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return linear
    sq = math.sqrt(disc)
    roots = [r for r in ((-b + sq) / (2.0 * a), (-b - sq) / (2.0 * a)) if -1e-12 <= r <= 1.0 + 1e-12]
    if not roots:
        return linear
    return min(max(min(roots, key=lambda r: abs(r - linear)), 0.0), 1.0)
