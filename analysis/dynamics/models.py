"""Small reference systems with known answers, behind the same state API as the wing.

- :class:`VectorState`: a state that is just a vector and a time; satisfies
  :class:`analysis.dynamics.protocols.State`.
- :class:`LorenzFlow` (fixed-step classical RK4), :class:`HenonMap`,
  :class:`LogisticMap`: satisfy :class:`analysis.dynamics.protocols.Dynamics`, so
  :func:`analysis.response.chaos.benettin_lyapunov` is verified on them through the very code
  path the coupled wing uses.
- :class:`TentMap`: the open tent map ``x -> s min(x, 1-x)``, s > 2, whose chaotic saddle
  in [0, 1] loses points at the escape rate ln(s/2) and has the exponent ln s; with a
  vectorised :meth:`TentMap.iterate` for :func:`analysis.response.lifetimes.map_escape_times`.
- :func:`rossler_run`: the Rossler flow integrated with scipy's DOP853 and sampled
  densely into a run-shaped dataset (variables ``x, y, z`` and their rates), for the
  Poincare and classification code.
- :func:`synthetic_run`: wrap given histories of h, h_dot, alpha, alpha_dot into a dataset
  with the coupled-wing solver's layout (for tests and solver-free checks).
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import xarray as xr
from scipy.integrate import solve_ivp

__all__ = [
    "VectorState",
    "LorenzFlow",
    "HenonMap",
    "LogisticMap",
    "TentMap",
    "rossler_rhs",
    "rossler_run",
    "duffing_run",
    "synthetic_run",
]


class VectorState:
    """A state that is a flat float64 vector plus a time (s, or iteration count for maps)."""

    __slots__ = ("time", "values")

    def __init__(self, time: float, values: np.ndarray | list[float] | tuple[float, ...]):
        self.time = float(time)
        self.values = np.array(values, dtype=np.float64).ravel()

    def copy(self) -> "VectorState":
        """An independent copy."""
        return VectorState(self.time, self.values.copy())

    def vector(self) -> np.ndarray:
        """The full state as a flat float64 array (a copy; states are not mutated)."""
        return self.values.copy()

    def with_vector(self, v: np.ndarray) -> "VectorState":
        """A new state at the same time whose full state is ``v`` (same shape)."""
        v = np.asarray(v, dtype=np.float64).ravel()
        if v.shape != self.values.shape:
            raise ValueError(f"v must have shape {self.values.shape}, got {v.shape}")
        return VectorState(self.time, v)

    def __repr__(self) -> str:
        return f"VectorState(time={self.time!r}, values={self.values!r})"


def _whole_number(duration: float, unit: float, name: str) -> int:
    """``duration / unit`` as an int, refusing durations that are not whole multiples."""
    ratio = float(duration) / unit
    n = int(round(ratio))
    if not math.isfinite(ratio) or n < 0 or abs(ratio - n) > 1e-9 * max(1.0, abs(ratio)):
        raise ValueError(f"{name} must be a non-negative whole multiple of {unit!r}, got {duration!r}")
    return n


class LorenzFlow:
    """Lorenz flow ``x' = s(y-x), y' = x(r-z) - y, z' = xy - b z`` with fixed-step RK4.

    Defaults are the classic ``sigma=10, rho=28, beta=8/3`` (largest Lyapunov exponent
    0.9056 per time unit). ``step`` is the RK4 step (time units); ``advance`` accepts
    only durations that are whole multiples of it, so every trajectory uses the same map.
    """

    def __init__(self, sigma: float = 10.0, rho: float = 28.0, beta: float = 8.0 / 3.0, step: float = 0.01):
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"step must be > 0, got {step!r}")
        self.sigma, self.rho, self.beta, self.step = float(sigma), float(rho), float(beta), float(step)

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """Integrate ``state`` over ``duration`` (a whole number of RK4 steps); returns a new state."""
        n = _whole_number(duration, self.step, "duration")
        s, r, b, h = self.sigma, self.rho, self.beta, self.step
        x, y, z = (float(v) for v in state.values)
        # Plain floats: a 3-component RK4 step is far cheaper without array temporaries.
        for _ in range(n):
            k1x = s * (y - x); k1y = x * (r - z) - y; k1z = x * y - b * z
            x2 = x + 0.5 * h * k1x; y2 = y + 0.5 * h * k1y; z2 = z + 0.5 * h * k1z
            k2x = s * (y2 - x2); k2y = x2 * (r - z2) - y2; k2z = x2 * y2 - b * z2
            x3 = x + 0.5 * h * k2x; y3 = y + 0.5 * h * k2y; z3 = z + 0.5 * h * k2z
            k3x = s * (y3 - x3); k3y = x3 * (r - z3) - y3; k3z = x3 * y3 - b * z3
            x4 = x + h * k3x; y4 = y + h * k3y; z4 = z + h * k3z
            k4x = s * (y4 - x4); k4y = x4 * (r - z4) - y4; k4z = x4 * y4 - b * z4
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
            y += h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y)
            z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z)
        return VectorState(state.time + n * h, (x, y, z))


class HenonMap:
    """Henon map ``(x, y) -> (1 - a x^2 + y, b x)``; default ``a=1.4, b=0.3`` (exponent 0.4192).

    ``advance(state, n)`` applies the map ``n`` times (``n`` a whole number of iterations).
    """

    def __init__(self, a: float = 1.4, b: float = 0.3):
        self.a, self.b = float(a), float(b)

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """Iterate ``duration`` times; returns a new state."""
        n = _whole_number(duration, 1.0, "duration (iterations)")
        a, b = self.a, self.b
        x, y = (float(v) for v in state.values)
        for _ in range(n):
            x, y = 1.0 - a * x * x + y, b * x
        return VectorState(state.time + n, (x, y))


class LogisticMap:
    """Logistic map ``x -> r x (1 - x)``; at the default ``r=4`` the exponent is ln 2.

    ``advance(state, n)`` applies the map ``n`` times.
    """

    def __init__(self, r: float = 4.0):
        if not (0 < r <= 4):
            raise ValueError(f"r must be in (0, 4], got {r!r}")
        self.r = float(r)

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """Iterate ``duration`` times; returns a new state."""
        n = _whole_number(duration, 1.0, "duration (iterations)")
        r = self.r
        (x,) = (float(v) for v in state.values)
        for _ in range(n):
            x = r * x * (1.0 - x)
        return VectorState(state.time + n, (x,))


class TentMap:
    """Open tent map ``x -> s min(x, 1 - x)`` with ``s > 2``.

    Points of [0, 1] whose image leaves it never return (outside, ``|f'| = s`` drives them
    to -infinity). The points that stay form a Cantor set, a chaotic saddle; the measure of
    [0, 1] that survives ``n`` iterations is exactly ``(2/s)^n`` (each surviving interval
    maps onto [0, 1] with slope ``s``, and only the fraction ``2/s`` of it maps back
    inside), so the escape rate is ``ln(s/2)`` per iteration and, since ``|f'| = s``
    everywhere, the Lyapunov exponent on the saddle is ``ln s``.
    """

    def __init__(self, s: float = 3.0):
        if not (math.isfinite(s) and s > 2):
            raise ValueError(f"s must be a finite slope > 2 (an open map), got {s!r}")
        self.s = float(s)

    def iterate(self, x: np.ndarray) -> np.ndarray:
        """One iteration of an array of points."""
        return self.s * np.minimum(x, 1.0 - x)

    @staticmethod
    def escaped(x: np.ndarray) -> np.ndarray:
        """Whether each point has left [0, 1]."""
        return (x < 0.0) | (x > 1.0)

    def advance(self, state: VectorState, duration: float) -> VectorState:
        """Iterate ``duration`` times; returns a new state."""
        n = _whole_number(duration, 1.0, "duration (iterations)")
        (x,) = (float(v) for v in state.values)
        for _ in range(n):
            x = self.s * min(x, 1.0 - x)
        return VectorState(state.time + n, (x,))


def rossler_rhs(t: float, u: np.ndarray, a: float, b: float, c: float) -> tuple[float, float, float]:
    """Rossler vector field ``(-y - z, x + a y, b + z (x - c))`` (dimensionless time)."""
    x, y, z = u
    return (-y - z, x + a * y, b + z * (x - c))


def rossler_run(
    c: float,
    *,
    a: float = 0.2,
    b: float = 0.2,
    t_end: float = 1000.0,
    dt: float = 0.05,
    initial: tuple[float, float, float] = (1.0, 1.0, 0.0),
    rtol: float = 1e-10,
    atol: float = 1e-11,
) -> xr.Dataset:
    """Rossler trajectory from ``initial``, DOP853 with dense output sampled every ``dt``.

    Returns a run-shaped dataset over ``time`` (dimensionless, 0..t_end) with ``x, y, z``,
    their exact rates ``x_dot, y_dot, z_dot`` from the vector field and
    ``x_ddot = -y_dot - z_dot``, attribute ``status = "ok"``. The sampling error is that of
    the dense output (~rtol), far below the Poincare tolerances.
    """
    if not (t_end > 0 and dt > 0 and t_end / dt >= 10):
        raise ValueError(f"need t_end > 0, dt > 0 and t_end/dt >= 10; got t_end={t_end!r}, dt={dt!r}")
    sol = solve_ivp(rossler_rhs, (0.0, t_end), list(initial), method="DOP853", args=(a, b, c),
                    rtol=rtol, atol=atol, dense_output=True)
    if not sol.success:  # pragma: no cover - DOP853 on a smooth flow
        raise RuntimeError(f"Rossler integration failed: {sol.message}")
    time = np.arange(int(math.floor(t_end / dt + 1e-9)) + 1) * dt
    x, y, z = sol.sol(time)
    x_dot, y_dot, z_dot = -y - z, x + a * y, b + z * (x - c)
    attrs = {"units": "1"}
    ds = xr.Dataset(
        {
            "x": ("time", x, {**attrs, "long_name": "Rossler x"}),
            "y": ("time", y, {**attrs, "long_name": "Rossler y"}),
            "z": ("time", z, {**attrs, "long_name": "Rossler z"}),
            "x_dot": ("time", x_dot, {**attrs, "long_name": "rate of x"}),
            "y_dot": ("time", y_dot, {**attrs, "long_name": "rate of y"}),
            "z_dot": ("time", z_dot, {**attrs, "long_name": "rate of z"}),
            "x_ddot": ("time", -y_dot - z_dot, {**attrs, "long_name": "second derivative of x"}),
        },
        coords={"time": ("time", time, {"units": "1", "long_name": "dimensionless time"})},
        attrs={"status": "ok", "system": "Rossler", "a": a, "b": b, "c": c},
    )
    return ds



def duffing_run(
    x0: float,
    v0: float,
    *,
    delta: float = 0.5,
    t_end: float = 60.0,
    dt: float = 0.05,
    coupling: float = -0.1,
    U: float = 1.0,
) -> xr.Dataset:
    """The damped double-well Duffing oscillator ``x'' + delta x' - x + x^3 = 0`` from
    ``(x0, v0)``, laid out as a wing run: ``alpha = x``, ``alpha_dot = x'``, and a slaved
    plunge ``h = coupling x`` so that both wing variables move. DOP853 (rtol 1e-10) with
    dense output every ``dt``.

    Every start except the stable manifolds of the saddle at 0 settles on ``x = +1`` or
    ``x = -1``: a system with known basins (two interleaved spiral bands) for testing basin
    maps. The initial state is stored as the run attributes ``initial_state.alpha`` and
    ``initial_state.alpha_dot`` (and ``initial_state.h``), as the solver stores them.
    """
    if not (t_end > 0 and dt > 0 and t_end / dt >= 10 and delta > 0):
        raise ValueError(f"need t_end > 0, dt > 0, t_end/dt >= 10 and delta > 0; got {t_end!r}, {dt!r}, {delta!r}")

    def rhs(t, u):
        return (u[1], -delta * u[1] + u[0] - u[0] ** 3)

    sol = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    if not sol.success:  # pragma: no cover - DOP853 on a smooth flow
        raise RuntimeError(f"Duffing integration failed: {sol.message}")
    time = np.arange(int(math.floor(t_end / dt + 1e-9)) + 1) * dt
    x, v = sol.sol(time)
    attrs = {"initial_state.alpha": float(x0), "initial_state.alpha_dot": float(v0),
             "initial_state.h": coupling * float(x0), "initial_state.h_dot": coupling * float(v0),
             "system": "Duffing double well", "delta": delta}
    return synthetic_run(time, h=coupling * x, h_dot=coupling * v, alpha=x, alpha_dot=v, U=U, attrs=attrs)

_RUN_VARIABLES = {
    "h": ("m", "plunge displacement (positive down)"),
    "h_dot": ("m s-1", "plunge velocity"),
    "alpha": ("rad", "pitch angle (positive nose up)"),
    "alpha_dot": ("rad s-1", "pitch rate"),
    "lift": ("N", "aerodynamic lift"),
    "moment": ("N m", "aerodynamic moment about the elastic axis"),
    "CL": ("1", "lift coefficient"),
    "CM": ("1", "moment coefficient about the elastic axis"),
}


def synthetic_run(
    time: np.ndarray,
    *,
    h: np.ndarray,
    h_dot: np.ndarray,
    alpha: np.ndarray,
    alpha_dot: np.ndarray,
    U: float = 24.0,
    gust_amplitude: float = 0.0,
    k_alpha2: float = 500.0,
    status: str = "ok",
    extra: Mapping[str, np.ndarray] | None = None,
    attrs: Mapping[str, object] | None = None,
) -> xr.Dataset:
    """A dataset laid out like the coupled-wing solver's run output, from given histories.

    ``time`` (s), ``h`` (m, positive down), ``h_dot`` (m/s), ``alpha`` (rad),
    ``alpha_dot`` (rad/s). ``lift``, ``moment``, ``CL``, ``CM`` are zero and
    ``corrector_iterations`` one (no aerodynamics behind a synthetic history). Scalar
    coordinates ``U`` (m/s), ``gust_amplitude`` (fraction of U), ``k_alpha2`` (N m/rad^3);
    attribute ``status``. ``extra`` adds variables over time (e.g. ``alpha_ddot``);
    ``attrs`` adds global attributes.
    """
    time = np.asarray(time, dtype=np.float64)
    data = {"h": h, "h_dot": h_dot, "alpha": alpha, "alpha_dot": alpha_dot}
    zeros = np.zeros_like(time)
    data.update({"lift": zeros, "moment": zeros, "CL": zeros, "CM": zeros})
    variables = {
        name: ("time", np.asarray(values, dtype=np.float64),
               {"units": _RUN_VARIABLES[name][0], "long_name": _RUN_VARIABLES[name][1]})
        for name, values in data.items()
    }
    variables["corrector_iterations"] = ("time", np.ones(time.size, dtype=np.int32),
                                         {"units": "1", "long_name": "corrector iterations per step"})
    for name, values in (extra or {}).items():
        variables[name] = ("time", np.asarray(values, dtype=np.float64), {"long_name": name})
    coords = {
        "time": ("time", time, {"units": "s", "long_name": "time"}),
        "U": ((), float(U), {"units": "m s-1", "long_name": "free-stream speed"}),
        "gust_amplitude": ((), float(gust_amplitude), {"units": "1", "long_name": "gust amplitude as a fraction of U"}),
        "k_alpha2": ((), float(k_alpha2), {"units": "N m rad-3", "long_name": "cubic pitch stiffness"}),
    }
    return xr.Dataset(variables, coords=coords,
                      attrs={"Conventions": "CF-1.10", "status": status, **dict(attrs or {})})
