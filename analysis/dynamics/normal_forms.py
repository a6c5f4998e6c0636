"""Systems whose periodic orbits and their bifurcations are known in closed form, for
verifying :mod:`analysis.stability.continuation` through the :mod:`analysis.dynamics` protocols.

- :class:`BautinFlow`: the Bautin (generalised Hopf) normal form with a subcritical Hopf
  point and a fold of cycles, ``r' = r (mu + 2 r^2 - r^4)``, ``theta' = omega`` (Kuznetsov,
  *Elements of Applied Bifurcation Theory*, 3rd ed., Sec. 8.3, with ``l1 = 2 > 0``,
  ``l2 = -1``), integrated in Cartesian form. Its cycles are the positive roots
  ``r^2 = 1 +- sqrt(1 + mu)``: for ``-1 < mu < 0`` a stable large cycle and an unstable
  small one, which are born together at the fold ``mu = -1`` (``r = 1``); the small one
  shrinks onto the origin at the subcritical Hopf point ``mu = 0``. Every cycle has the
  period ``2 pi / omega`` and the nontrivial multiplier ``exp(2 pi / omega * 4 r^2 (1 - r^2))``
  (``d r'/d r`` on the cycle, ``mu + 6 r^2 - 5 r^4``, with ``mu = r^4 - 2 r^2``).
- :class:`DelayedLogisticMap`: ``(x, y) -> (r x (1 - y), x)``, whose fixed point
  ``x = y = 1 - 1/r`` has the Jacobian ``[[1, 1 - r], [1, 0]]``: a complex pair of modulus
  ``sqrt(r - 1)``, through the unit circle (Neimark--Sacker) at ``r = 2`` with argument
  ``pi / 3``.

The logistic map (:class:`analysis.dynamics.models.LogisticMap`) has its closed-form
period doublings at ``r = 3`` (the fixed point ``1 - 1/r``, multiplier ``2 - r``) and
``r = 1 + sqrt 6`` (the period-two orbit, multiplier ``4 + 2 r - r^2``).
"""

from __future__ import annotations

import numba
import numpy as np

from .bifurcation_models import _RK4Flow
from .models import VectorState, _whole_number

__all__ = ["BautinFlow", "DelayedLogisticMap", "bautin_cycle_radius"]


@numba.njit(cache=True)
def _rk4_bautin(x: float, y: float, mu: float, omega: float, h: float, n: int) -> tuple[float, float]:
    for _ in range(n):
        r2 = x * x + y * y
        f = mu + 2.0 * r2 - r2 * r2
        k1x, k1y = x * f - omega * y, y * f + omega * x
        x2, y2 = x + 0.5 * h * k1x, y + 0.5 * h * k1y
        r2 = x2 * x2 + y2 * y2
        f = mu + 2.0 * r2 - r2 * r2
        k2x, k2y = x2 * f - omega * y2, y2 * f + omega * x2
        x3, y3 = x + 0.5 * h * k2x, y + 0.5 * h * k2y
        r2 = x3 * x3 + y3 * y3
        f = mu + 2.0 * r2 - r2 * r2
        k3x, k3y = x3 * f - omega * y3, y3 * f + omega * x3
        x4, y4 = x + h * k3x, y + h * k3y
        r2 = x4 * x4 + y4 * y4
        f = mu + 2.0 * r2 - r2 * r2
        k4x, k4y = x4 * f - omega * y4, y4 * f + omega * x4
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        y += h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y)
    return x, y


class BautinFlow(_RK4Flow):
    """``r' = r (mu + 2 r^2 - r^4)``, ``theta' = omega`` in ``(x, y) = r (cos theta, sin theta)``
    (dimensionless time); RK4 with steps of at most ``max_step``."""

    def __init__(self, mu: float, omega: float = 1.0, max_step: float = 5e-3):
        super().__init__(max_step)
        self.mu, self.omega = float(mu), float(omega)

    def rhs(self, x: np.ndarray) -> np.ndarray:
        r2 = x[0] ** 2 + x[1] ** 2
        f = self.mu + 2.0 * r2 - r2 * r2
        return np.array([x[0] * f - self.omega * x[1], x[1] * f + self.omega * x[0]])

    def _integrate(self, x: np.ndarray, h: float, n: int) -> np.ndarray:
        return np.array(_rk4_bautin(float(x[0]), float(x[1]), self.mu, self.omega, h, n))


def bautin_cycle_radius(mu: float, branch: int) -> float:
    """Radius of the Bautin flow's cycle at ``mu``: ``branch = +1`` the large (stable) one,
    ``-1`` the small (unstable) one; ``nan`` where it does not exist."""
    disc = 1.0 + mu
    if disc < 0:
        return float("nan")
    r2 = 1.0 + branch * np.sqrt(disc)
    return float(np.sqrt(r2)) if r2 > 0 else float("nan")


class DelayedLogisticMap:
    """``(x, y) -> (r x (1 - y), x)``; ``advance(state, n)`` iterates ``n`` times."""

    def __init__(self, r: float = 1.5):
        self.r = float(r)

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """Iterate ``duration`` times; returns a new state."""
        n = _whole_number(duration, 1.0, "duration (iterations)")
        r = self.r
        x, y = (float(v) for v in state.values)
        for _ in range(n):
            x, y = r * x * (1.0 - y), x
        return VectorState(state.time + n, (x, y))
