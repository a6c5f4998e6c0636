"""Small flows with known bifurcations, behind :class:`analysis.dynamics.protocols.Dynamics`.

They verify :mod:`analysis.stability.equilibria`, :mod:`analysis.stability` and
:mod:`analysis.stability.periodic` through the very calls the wing uses (``advance``,
``vector``, ``with_vector`` on :class:`analysis.dynamics.models.VectorState`).

Every flow integrates with the classical fourth-order Runge--Kutta method. ``advance``
accepts any duration ``T >= 0``: it takes ``n = ceil(T / max_step)`` equal steps of
``T / n``, so the map ``Phi_T`` is defined for every ``T`` (the shooting methods need the
period as a continuous unknown) and its error is ``O(max_step^4)`` (``max_step = 1e-3``
gives ~1e-12 on the orbits used here). ``dt`` is ``max_step``: the step of the one-step
map that :func:`analysis.stability.linear.linear_stability` linearises. ``rhs(x)`` is the vector
field and ``residual(x, p)`` the static residual of the family (for continuation).

- :class:`PitchforkFlow`: ``x' = (p - p0) x - x^3``.
- :class:`CubicOscillator`: ``x'' + delta x' - (p - p0) x + x^3 = 0``, equilibria
  ``x = 0`` and ``x = +-sqrt(p - p0)`` (a Duffing oscillator whose linear stiffness
  changes sign).
- :class:`VanDerPolType`: ``x'' - (p - x^2) x' + x = 0``.
- :class:`RosslerFlow`: ``x' = -y - z, y' = x + a y, z' = b + z (x - c)``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .models import VectorState

__all__ = ["PitchforkFlow", "CubicOscillator", "VanDerPolType", "RosslerFlow"]


@numba.njit(cache=True)
def _rk4_van_der_pol(x: float, v: float, p: float, h: float, n: int) -> tuple[float, float]:
    for _ in range(n):
        k1x = v
        k1v = (p - x * x) * v - x
        x2 = x + 0.5 * h * k1x
        v2 = v + 0.5 * h * k1v
        k2x = v2
        k2v = (p - x2 * x2) * v2 - x2
        x3 = x + 0.5 * h * k2x
        v3 = v + 0.5 * h * k2v
        k3x = v3
        k3v = (p - x3 * x3) * v3 - x3
        x4 = x + h * k3x
        v4 = v + h * k3v
        k4x = v4
        k4v = (p - x4 * x4) * v4 - x4
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return x, v


@numba.njit(cache=True)
def _rk4_rossler(x: float, y: float, z: float, a: float, b: float, c: float, h: float,
                 n: int) -> tuple[float, float, float]:
    for _ in range(n):
        k1x = -y - z
        k1y = x + a * y
        k1z = b + z * (x - c)
        x2 = x + 0.5 * h * k1x
        y2 = y + 0.5 * h * k1y
        z2 = z + 0.5 * h * k1z
        k2x = -y2 - z2
        k2y = x2 + a * y2
        k2z = b + z2 * (x2 - c)
        x3 = x + 0.5 * h * k2x
        y3 = y + 0.5 * h * k2y
        z3 = z + 0.5 * h * k2z
        k3x = -y3 - z3
        k3y = x3 + a * y3
        k3z = b + z3 * (x3 - c)
        x4 = x + h * k3x
        y4 = y + h * k3y
        z4 = z + h * k3z
        k4x = -y4 - z4
        k4y = x4 + a * y4
        k4z = b + z4 * (x4 - c)
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        y += h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y)
        z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z)
    return x, y, z


class _RK4Flow:
    """Base: equal RK4 steps of at most ``max_step`` over any duration."""

    def __init__(self, max_step: float):
        if not (math.isfinite(max_step) and max_step > 0):
            raise ValueError(f"max_step must be a finite step > 0; got {max_step!r}")
        self.max_step = float(max_step)

    @property
    def dt(self) -> float:
        """Step of the one-step map (the RK4 step), in the flow's time unit."""
        return self.max_step

    def _steps(self, duration: float) -> tuple[int, float]:
        if not (math.isfinite(duration) and duration >= 0):
            raise ValueError(f"duration must be a finite time >= 0; got {duration!r}")
        n = max(1, math.ceil(duration / self.max_step - 1e-9)) if duration > 0 else 0
        return n, (duration / n if n else 0.0)

    def rhs(self, x: np.ndarray) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError

    def _integrate(self, x: np.ndarray, h: float, n: int) -> np.ndarray:
        """Plain-numpy RK4 (for the cheap 1-2 component flows)."""
        x = np.array(x, dtype=np.float64)
        for _ in range(n):
            k1 = self.rhs(x)
            k2 = self.rhs(x + 0.5 * h * k1)
            k3 = self.rhs(x + 0.5 * h * k2)
            k4 = self.rhs(x + h * k3)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        return x

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """The state ``duration`` later (a new state; ``state`` is unchanged)."""
        n, h = self._steps(duration)
        return VectorState(state.time + duration, self._integrate(state.values, h, n))


class PitchforkFlow(_RK4Flow):
    """``x' = (p - p0) x - x^3``: a supercritical pitchfork at ``p = p0``."""

    def __init__(self, p: float, p0: float = 1.0, max_step: float = 1e-2):
        super().__init__(max_step)
        self.p, self.p0 = float(p), float(p0)

    def rhs(self, x: np.ndarray) -> np.ndarray:
        return np.array([(self.p - self.p0) * x[0] - x[0] ** 3])

    @staticmethod
    def residual(x: np.ndarray, p: float, p0: float = 1.0) -> np.ndarray:
        return PitchforkFlow(p, p0).rhs(x)


class CubicOscillator(_RK4Flow):
    """``x'' + delta x' - (p - p0) x + x^3 = 0`` in ``(x, x')``: equilibria ``(0, 0)`` and
    ``(+-sqrt(p - p0), 0)``; the trivial one is a stable focus below ``p0``, a saddle above."""

    def __init__(self, p: float, p0: float = 1.0, delta: float = 0.3, max_step: float = 1e-2):
        super().__init__(max_step)
        self.p, self.p0, self.delta = float(p), float(p0), float(delta)

    def rhs(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[1], -self.delta * x[1] + (self.p - self.p0) * x[0] - x[0] ** 3])

    @staticmethod
    def residual(x: np.ndarray, p: float, p0: float = 1.0, delta: float = 0.3) -> np.ndarray:
        return CubicOscillator(p, p0, delta).rhs(x)


class VanDerPolType(_RK4Flow):
    """``x'' - (p - x^2) x' + x = 0`` in ``(x, x')``; for ``p > 0`` a stable limit cycle
    of amplitude ~``2 sqrt(p)``."""

    def __init__(self, p: float = 0.2, max_step: float = 1e-3):
        super().__init__(max_step)
        self.p = float(p)

    def rhs(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[1], (self.p - x[0] ** 2) * x[1] - x[0]])

    def _integrate(self, x: np.ndarray, h: float, n: int) -> np.ndarray:
        return np.array(_rk4_van_der_pol(float(x[0]), float(x[1]), self.p, h, n))


class RosslerFlow(_RK4Flow):
    """Rossler flow; defaults ``a = b = 0.2`` (period doublings at c = 2.832445, 3.837358)."""

    def __init__(self, c: float, a: float = 0.2, b: float = 0.2, max_step: float = 2e-3):
        super().__init__(max_step)
        self.a, self.b, self.c = float(a), float(b), float(c)

    def rhs(self, x: np.ndarray) -> np.ndarray:
        return np.array([-x[1] - x[2], x[0] + self.a * x[1], self.b + x[2] * (x[0] - self.c)])

    def _integrate(self, x: np.ndarray, h: float, n: int) -> np.ndarray:
        return np.array(_rk4_rossler(float(x[0]), float(x[1]), float(x[2]), self.a, self.b, self.c, h, n))


