"""The one-minus-cosine gust of the paper's §4.1 (docs/model.md, the gust; Eq. 14).

Reading of the garbled Eq. 14
-----------------------------
The printed equation is ``U_G = (U_gust/2)(1 - cos(2 pi x0 / xG))`` with ``x0 = x - U t``
and conditions that the PDF text mangles ("t < xG/U", "x0 < 0 / x0 > 0"). We read it as
a *frozen* gust profile convected downstream with the free stream:

* the gust front is at ``x_f(t) = U (t - front_time)`` (inertial frame: origin at the
  root leading edge at zero deflection, ``x`` downstream), so it reaches the leading
  edge at ``t = front_time``;
* a point at ``x`` is inside the gust while ``0 <= xi <= wavelength`` with
  ``xi = x_f(t) - x`` (how far the front has travelled past the point);
* inside, ``U_G = amplitude U / 2 (1 - cos(2 pi xi / wavelength))``, else 0.

``xi`` is the paper's ``-x0`` shifted by the front time; the profile is symmetric, so the
sign convention does not change the shape. The gust is a *streamwise* speed increase,
as printed (``U_fst = U + U_G``): :meth:`OneMinusCosineGust.velocity` returns only an x
component. ``U_G`` and its first derivatives are continuous; it peaks at
``amplitude U`` when ``xi = wavelength/2``. Every point (control point, wake node)
sees the gust at its own ``x``, which is why the field takes points.

For numba kernels the scalar :func:`gust_speed` takes the parameters as plain floats;
:meth:`OneMinusCosineGust.kernel_parameters` gives them in that order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

#: The paper's gust wavelength, 0.4 c with the Table 1 chord (m).
DEFAULT_WAVELENGTH = 0.4 * 0.27


@numba.njit(cache=True)
def gust_speed(x: float, t: float, peak_speed: float, wavelength: float, front_time: float, U: float) -> float:
    """Streamwise gust speed U_G (m/s) at position ``x`` (m) and time ``t`` (s).

    ``peak_speed`` = amplitude * U (m/s), ``wavelength`` (m), ``front_time`` (s),
    ``U`` the convection speed (m/s).
    """
    xi = U * (t - front_time) - x
    if xi < 0.0 or xi > wavelength:
        return 0.0
    return 0.5 * peak_speed * (1.0 - math.cos(2.0 * math.pi * xi / wavelength))


@numba.njit(cache=True)
def gust_speed_rate(x: float, t: float, peak_speed: float, wavelength: float, front_time: float, U: float) -> float:
    """``dU_G/dt`` at a fixed point ``x`` (m/s^2)."""
    xi = U * (t - front_time) - x
    if xi < 0.0 or xi > wavelength:
        return 0.0
    return 0.5 * peak_speed * math.sin(2.0 * math.pi * xi / wavelength) * 2.0 * math.pi * U / wavelength


@dataclass(frozen=True, kw_only=True)
class OneMinusCosineGust:
    """Convected one-minus-cosine streamwise gust (see the module docstring).

    Parameters
    ----------
    amplitude:
        Peak gust speed as a fraction of ``U``, in [0, 1).
    wavelength:
        Spatial wavelength xG (m), > 0; the paper uses 0.4 c.
    front_time:
        Time (s) at which the front reaches the leading edge ``x = 0``.
    U:
        Free-stream speed (m/s) that convects the gust, > 0.
    """

    amplitude: float
    wavelength: float = DEFAULT_WAVELENGTH
    front_time: float = 0.0
    U: float

    def __post_init__(self) -> None:
        checks = (
            ("amplitude", lambda v: 0.0 <= v < 1.0, "[0, 1) (fraction of U)"),
            ("wavelength", lambda v: v > 0.0, "> 0 m"),
            ("front_time", lambda v: True, "a finite time in s"),
            ("U", lambda v: v > 0.0, "> 0 m/s"),
        )
        for name, in_range, valid in checks:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise ValueError(f"gust {name}: {value!r} is not a number; valid: {valid}")
            if not (math.isfinite(value) and in_range(value)):
                raise ValueError(f"gust {name}: {value!r} is out of range; valid: {valid}")
            object.__setattr__(self, name, float(value))

    @property
    def peak_speed(self) -> float:
        """``amplitude * U`` (m/s)."""
        return self.amplitude * self.U

    def kernel_parameters(self) -> tuple[float, float, float, float]:
        """``(peak_speed, wavelength, front_time, U)``: the trailing arguments of :func:`gust_speed`."""
        return (self.peak_speed, self.wavelength, self.front_time, self.U)

    def speed(self, x: float | np.ndarray, t: float) -> float | np.ndarray:
        """Streamwise gust speed U_G (m/s) at ``x`` (m, scalar or array) and time ``t`` (s)."""
        xi = self.U * (t - self.front_time) - np.asarray(x, dtype=np.float64)
        inside = (xi >= 0.0) & (xi <= self.wavelength)
        value = np.where(inside, 0.5 * self.peak_speed * (1.0 - np.cos(2.0 * np.pi * xi / self.wavelength)), 0.0)
        return float(value) if value.ndim == 0 else value

    def speed_rate(self, x: float | np.ndarray, t: float) -> float | np.ndarray:
        """``dU_G/dt`` (m/s^2) at fixed ``x`` (m) and time ``t`` (s)."""
        xi = self.U * (t - self.front_time) - np.asarray(x, dtype=np.float64)
        inside = (xi >= 0.0) & (xi <= self.wavelength)
        k = 2.0 * np.pi / self.wavelength
        value = np.where(inside, 0.5 * self.peak_speed * np.sin(k * xi) * k * self.U, 0.0)
        return float(value) if value.ndim == 0 else value

    def velocity(self, points: np.ndarray, t: float) -> np.ndarray:
        """Gust velocity (m/s) at ``points`` (n, 3) in m and time ``t`` (s): ``(n, 3)``,
        streamwise (x) component only."""
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"points must have shape (n, 3); got {points.shape}")
        out = np.zeros_like(points)
        out[:, 0] = self.speed(points[:, 0], t)
        return out

    def passage_time(self, x: float = 0.0) -> tuple[float, float]:
        """Time interval (s) during which the point at ``x`` (m) is inside the gust."""
        start = self.front_time + x / self.U
        return start, start + self.wavelength / self.U
