"""Hamming's fourth-order predictor--corrector, exactly as docs/model.md states it (paper Eq. 5--13).

A reusable integrator for ``y' = f(t, y)`` with a fixed step ``dt``. It knows nothing
about wings: the coupled run (:mod:`solver.coupled`) passes a right-hand side that asks
the aerodynamic model for loads at the trial state, plus two hooks (``begin_step`` and
``accept``) that let the aerodynamic model hold and then advance its wake.

Scheme, with ``i`` the index of the newest accepted value ``y(i)`` at ``t(i)``:

==========  =========================================  ==================================================
step        predictor ``p``                            corrector ``y^k(i+1)`` (``fn = f(t(i+1), y^{k-1})``)
==========  =========================================  ==================================================
i = 0       Euler ``y(i) + dt f(i)``                   modified Euler ``y(i) + dt/2 (fn + f(i))``
i = 1       AB2 ``y(i) + dt/2 (3f(i) - f(i-1))``       AM2 ``y(i) + dt/12 (5fn + 8f(i) - f(i-1))``
i = 2       AB3 ``y(i) + dt/12 (23f(i) - 16f(i-1)      AM3 ``y(i) + dt/24 (9fn + 19f(i) - 5f(i-1)
            + 5f(i-2))``                               + f(i-2))``
i >= 3      Hamming (Eq. 7) ``y(i-3) + 4dt/3           Hamming (Eq. 10) ``(9y(i) - y(i-2)
            (2f(i) - f(i-1) + 2f(i-2))``,              + 3dt (fn + 2f(i) - f(i-1)))/8``
            modifier (Eq. 8) ``m = p + 112/9 te(i)``
==========  =========================================  ==================================================

That table's start-up rows are the paper's (``startup="paper"``). The default start-up
(``startup="rk4"``) fills the same three steps with classical Runge--Kutta 4 instead:
``k1 = f(i)``, ``k2 = f(t(i) + dt/2, y(i) + dt/2 k1)``, ``k3 = f(t(i) + dt/2, y(i) + dt/2 k2)``,
``k4 = f(t(i+1), y(i) + dt k3)``, ``y(i+1) = y(i) + dt/6 (k1 + 2k2 + 2k3 + k4)``, with no
corrector (its iteration count is 0) and ``te = 0``. Its local error is O(dt^5), so it no
longer limits the global order (below). Its two midpoint stages are the only evaluations
at a time that is not a step's ``t(i+1)``; they fall between ``begin_step(t(i+1))`` and
``accept``, so a model that holds per-step state (the UVLM's wake) sees them inside the
step they belong to.

"Two-step" and "three-step" Adams--Moulton are read as the k-step formulas that use the
k past values available at that point (orders 3 and 4); the Euler/modified-Euler pair is
the one-step member of the same family. The corrector is iterated from ``y^0 = p`` (``m``
in the Hamming phase, Eq. 9) until ``|y^k - y^{k-1}| < tol`` in every component (Eq. 11,
an absolute test, as in the paper); past ``max_iter`` iterations the step fails with
:class:`CorrectorDidNotConverge`.

First guess (``first_guess``). The iteration converges to the corrector's fixed point
``c = p + 121/9 te(i+1)`` from any nearby start, and where it starts changes the
converged value only below ``tol`` (by the contraction factor per iteration), so the
start decides the iteration count, not the answer. ``"modifier"`` is the paper's Eq. 9,
``m = p + 112/9 te(i)``, which estimates the true value (the corrector's own error,
``te``, removed). ``"extrapolated"`` (the default) starts at the estimate of ``c`` itself,
``p + 121/9 te*``, with ``te*`` the cubic extrapolation of the last four truncation
errors, ``4 te(i) - 6 te(i-1) + 4 te(i-2) - te(i-3)``: ``te`` varies smoothly from step to
step, so this guess is far closer to ``c`` than ``m`` (at the large LCO at 27 m/s the
wing's corrector takes about 1.5 iterations a step on average against 2.5, measured in
``docs/studies/step-split.md``). In a component whose ``te`` is not smooth, its third
difference at least as large as its first (the wake's impulsive start and its
truncation at ``max_rows``, where the extrapolation would take more iterations than the
modifier), and until four Hamming steps have made their ``te``, the modifier is used.

In the Hamming phase the truncation error
``te(i+1) = 9/121 (y^k - p)`` (Eq. 12) is removed from the converged value (Eq. 13); in
the start-up steps there is no such estimate and ``te`` stays zero, so the first
Hamming step uses ``te = 0`` as the paper says.

``f(i)`` in the formulas is ``f(t(i), y(i))`` at the *final* value ``y(i)`` (the paper's
definition under Eq. 7), so every accepted step ends with one more evaluation at the
final value; it is the one the coupled run records as the step's loads. A step
therefore costs ``iterations + 1`` evaluations.

Accuracy (measured in ``tests/unit/test_integrator.py``): the Hamming phase with the
truncation-error correction and a converged corrector has local error O(dt^6), so from
exact starting values the global error is O(dt^5). With the paper's start-up the first
step (modified Euler, local error ``dt^3 y'''/12``) is a one-time O(dt^3) error that no
later step removes, so the scheme as a whole converges at order 3 on a fixed interval.
With the RK4 start-up the one-time errors are O(dt^5), and the whole scheme converges at
the Hamming phase's order 5 (5.25, 5.06, 5.01 measured on the linear oscillator). For the aeroelastic runs the
paper's start-up error is a perturbation of the initial condition of order 1e-7 rad at
the default step; attractors (LCO amplitudes, static branches) do not depend on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numba
import numpy as np

RHS = Callable[[float, np.ndarray], np.ndarray]

#: Hamming's modifier and truncation-error coefficients (Eq. 8, Eq. 12).
MODIFIER_COEFFICIENT = 112.0 / 9.0
TRUNCATION_COEFFICIENT = 9.0 / 121.0
#: Number of start-up steps before Hamming's formulas take over.
STARTUP_STEPS = 3
#: The corrector's first guess (``first_guess``): the extrapolated fixed point (the
#: default) or the paper's modifier (Eq. 9); module docstring.
FIRST_GUESSES = ("extrapolated", "modifier")
#: Coefficients of te(i), te(i-1), te(i-2), te(i-3) in the cubic extrapolation of te(i+1).
TE_EXTRAPOLATION = (4.0, -6.0, 4.0, -1.0)
#: Start-up methods (``numerics.startup``): classical Runge--Kutta 4 (the default) or the
#: paper's Euler / Adams pairs (the table above).
STARTUP_METHODS = ("rk4", "paper")


def _startup_pair(i: int, dt: float, y_i, f_i, f_im1, f_im2):
    """The paper's start-up predictor and corrector of step ``i`` (0, 1, 2; the module's
    table): ``(predicted, correct)`` with ``correct(f_new)`` the corrected value."""
    if i == 0:  # Euler / modified Euler
        return y_i + dt * f_i, lambda f_new: y_i + dt / 2.0 * (f_new + f_i)
    if i == 1:  # Adams-Bashforth 2 / Adams-Moulton 2
        return (y_i + dt / 2.0 * (3.0 * f_i - f_im1),
                lambda f_new: y_i + dt / 12.0 * (5.0 * f_new + 8.0 * f_i - f_im1))
    # Adams-Bashforth 3 / Adams-Moulton 3
    return (y_i + dt / 12.0 * (23.0 * f_i - 16.0 * f_im1 + 5.0 * f_im2),
            lambda f_new: y_i + dt / 24.0 * (9.0 * f_new + 19.0 * f_i - 5.0 * f_im1 + f_im2))


# The Hamming phase's arithmetic on the short state vector, compiled: as NumPy operations
# (a few dozen a step, each about a microsecond on four components) it cost more than the
# formulas. Each loop does the NumPy form's operations in its order, component by
# component, so the results are the same bits.
@numba.njit(cache=True, error_model="numpy")
def _hamming_first_guess(y, f, te, te_past, dt, extrapolate):
    """Hamming's predictor (Eq. 7) ``p`` from the history ``y`` (4, n) and ``f`` (3, n), and
    the corrector's first guess: the modifier (Eq. 8-9) or, with ``extrapolate``,
    :func:`_extrapolated_guess`. Returns ``(p, guess)``."""
    n = te.size
    predicted = np.empty(n)
    scale = 4.0 * dt / 3.0
    for k in range(n):
        predicted[k] = y[3, k] + scale * (2.0 * f[0, k] - f[1, k] + 2.0 * f[2, k])
    if extrapolate:
        return predicted, _extrapolated_guess(predicted, te, te_past)
    trial = np.empty(n)
    for k in range(n):
        trial[k] = predicted[k] + MODIFIER_COEFFICIENT * te[k]
    return predicted, trial


@numba.njit(cache=True, error_model="numpy")
def _hamming_corrector(y, f, f_new, trial, dt, tol):
    """Hamming's corrector (Eq. 10) with ``f_new = f(t(i+1), trial)`` and the test of Eq. 11
    against ``trial``: ``(corrected, max |corrected - trial|, converged)``."""
    n = f_new.size
    corrected = np.empty(n)
    residual = 0.0
    converged = True
    scale = 3.0 * dt
    for k in range(n):
        corrected[k] = (9.0 * y[0, k] - y[2, k] + scale * (f_new[k] + 2.0 * f[0, k] - f[1, k])) / 8.0
        change = abs(corrected[k] - trial[k])
        residual = max(residual, change)
        converged = converged and change < tol
    return corrected, residual, converged


@numba.njit(cache=True, error_model="numpy")
def _truncation_corrected(corrected, predicted):
    """Eq. 12-13: ``te(i+1) = 9/121 (c - p)`` and the value ``c - te(i+1)``."""
    te_new = np.empty(corrected.size)
    y_new = np.empty(corrected.size)
    for k in range(corrected.size):
        te_new[k] = TRUNCATION_COEFFICIENT * (corrected[k] - predicted[k])
        y_new[k] = corrected[k] - te_new[k]
    return te_new, y_new


@numba.njit(cache=True, error_model="numpy")
def _extrapolated_guess(predicted, te, te_past):
    """The corrector's extrapolated first guess (module docstring), component by component:
    the fixed point ``p + 121/9 te(i+1)`` with ``te(i+1)`` extrapolated from ``te`` and
    ``te_past``, or the modifier's ``p + 112/9 te(i)`` where ``te`` is not smooth (its
    third difference as large as its first: the impulsive start, the wake's truncation,
    where the extrapolation is worse). One compiled call: as a dozen NumPy operations on
    these short vectors it cost about 2 % of a coupled step."""
    trial = np.empty_like(predicted)
    c0, c1, c2, c3 = TE_EXTRAPOLATION
    for k in range(predicted.size):
        third = te[k] - 3.0 * te_past[0, k] + 3.0 * te_past[1, k] - te_past[2, k]
        if abs(third) < abs(te[k] - te_past[0, k]):
            te_next = c0 * te[k] + c1 * te_past[0, k] + c2 * te_past[1, k] + c3 * te_past[2, k]
            trial[k] = predicted[k] + te_next / TRUNCATION_COEFFICIENT
        else:
            trial[k] = predicted[k] + MODIFIER_COEFFICIENT * te[k]
    return trial


class IntegrationFailure(RuntimeError):
    """A time step could not be completed. ``time`` (s) is the time of the failed step."""

    reason = "integration failed"

    def __init__(self, time: float, detail: str = ""):
        self.time = float(time)
        self.detail = detail
        message = f"{self.reason} at t={self.time:.6g} s"
        super().__init__(message + (f" ({detail})" if detail else ""))

    @property
    def status(self) -> str:
        """The run-file status word for this failure, e.g. ``failed: ... at t=1.2 s``."""
        return f"failed: {self.reason} at t={self.time:.6g} s"


class CorrectorDidNotConverge(IntegrationFailure):
    """The corrector iteration reached ``max_iter`` without meeting ``tol`` (Eq. 11)."""

    reason = "corrector did not converge"

    def __init__(self, time: float, iterations: int, residual: float):
        self.iterations = int(iterations)
        self.residual = float(residual)
        super().__init__(time, f"{iterations} iterations, last max |y^k - y^(k-1)| = {residual:.3g}")


class NonFiniteState(IntegrationFailure):
    """The right-hand side or the state became NaN or infinite."""

    reason = "non-finite state"


@dataclass
class HammingHistory:
    """Everything the scheme carries from one step to the next.

    Rows are newest first: ``y[0] = y(i)``, ``y[1] = y(i-1)``, ``y[2] = y(i-2)``,
    ``y[3] = y(i-3)``; ``f[0] = f(i)``, ``f[1] = f(i-1)``, ``f[2] = f(i-2)``. Rows older
    than the start are zero until filled. ``te`` is the newest truncation-error estimate
    (zero during start-up); ``te_past`` the three before it, newest first (zero where
    there was none; only the corrector's first guess reads them, so they are not part of
    the state that the dynamics evolve). The time is ``t0 + step * dt``, recomputed from
    integers so that it never accumulates round-off and a restored run sees the same floats.
    """

    t0: float
    dt: float
    step: int
    y: np.ndarray
    f: np.ndarray
    te: np.ndarray
    te_past: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.te_past is None:
            self.te_past = np.zeros((3, np.size(self.te)))

    @property
    def time(self) -> float:
        """Time of the newest value ``y(i)`` (s)."""
        return self.t0 + self.step * self.dt

    @property
    def current(self) -> np.ndarray:
        """The newest value ``y(i)`` (a view; copy before changing it)."""
        return self.y[0]

    def copy(self) -> "HammingHistory":
        return HammingHistory(self.t0, self.dt, self.step, self.y.copy(), self.f.copy(), self.te.copy(),
                              self.te_past.copy())


def _no_begin(t_new: float) -> None:
    return None


def _no_accept(t: float, y: np.ndarray, f: np.ndarray) -> None:
    return None


class HammingIntegrator:
    """Fixed-step Hamming predictor--corrector for ``y' = rhs(t, y)``.

    Parameters
    ----------
    rhs:
        ``rhs(t, y) -> dy/dt`` (float64 array of the same length as ``y``). It may be
        called several times at the same ``t`` with different trial ``y`` and must not
        keep state between those calls.
    dt:
        Time step (s), > 0.
    tol:
        Absolute corrector tolerance on every component (Eq. 11), > 0.
    max_iter:
        Maximum corrector iterations per step, >= 1.
    begin_step:
        ``begin_step(t_new)``, called once per time level before its first evaluation
        (including ``t0`` in :meth:`start`). A place for per-step work that does not
        depend on the trial state.
    accept:
        ``accept(t, y, f)``, called once per time level with the final value and its
        right-hand side, after the last evaluation at exactly that ``(t, y)``.
    startup:
        ``"rk4"`` (default: classical Runge--Kutta 4 for the first three steps) or
        ``"paper"`` (Euler / modified Euler, then the Adams pairs; global order 3).
    first_guess:
        ``"extrapolated"`` (default) or ``"modifier"`` (Eq. 9): where the corrector starts
        in the Hamming phase (module docstring); the converged values differ below ``tol``.
    """

    def __init__(
        self,
        rhs: RHS,
        dt: float,
        *,
        tol: float = 1e-9,
        max_iter: int = 50,
        begin_step: Callable[[float], None] | None = None,
        accept: Callable[[float, np.ndarray, np.ndarray], None] | None = None,
        startup: str = "rk4",
        first_guess: str = "extrapolated",
    ):
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0 (s); got {dt!r}")
        if not (np.isfinite(tol) and tol > 0):
            raise ValueError(f"tol must be a finite number > 0; got {tol!r}")
        if int(max_iter) != max_iter or max_iter < 1:
            raise ValueError(f"max_iter must be an integer >= 1; got {max_iter!r}")
        if startup not in STARTUP_METHODS:
            raise ValueError(f"startup must be one of {', '.join(STARTUP_METHODS)}; got {startup!r}")
        if first_guess not in FIRST_GUESSES:
            raise ValueError(f"first_guess must be one of {', '.join(FIRST_GUESSES)}; got {first_guess!r}")
        self.startup = startup
        self.first_guess = first_guess
        self.rhs = rhs
        self.dt = float(dt)
        self.tol = float(tol)
        self.max_iter = int(max_iter)
        self.begin_step = begin_step or _no_begin
        self.accept = accept or _no_accept

    # -- evaluation with a finiteness guard -------------------------------------------
    def _evaluate(self, t: float, y: np.ndarray) -> np.ndarray:
        f = np.asarray(self.rhs(t, y), dtype=np.float64)
        if f.shape != y.shape:
            raise ValueError(f"rhs returned shape {f.shape}, expected {y.shape}")
        if not np.all(np.isfinite(f)):
            raise NonFiniteState(t, "right-hand side is not finite")
        return f

    def start(self, t0: float, y0: np.ndarray) -> HammingHistory:
        """History at ``t0`` holding ``y0`` and ``f(t0, y0)``."""
        y0 = np.array(y0, dtype=np.float64).ravel()
        if not np.all(np.isfinite(y0)):
            raise ValueError(f"initial state must be finite; got {y0}")
        t0 = float(t0)
        self.begin_step(t0)
        f0 = self._evaluate(t0, y0)
        self.accept(t0, y0, f0)
        n = y0.size
        y = np.zeros((4, n))
        f = np.zeros((3, n))
        y[0] = y0
        f[0] = f0
        return HammingHistory(t0, self.dt, 0, y, f, np.zeros(n))

    def step(self, history: HammingHistory) -> tuple[HammingHistory, int]:
        """Advance one step. Returns the new history (the input is not changed) and the
        number of corrector iterations used."""
        dt = self.dt
        i = history.step
        t_new = history.t0 + (i + 1) * dt
        y_i, y_im1, y_im2, y_im3 = history.y
        f_i, f_im1, f_im2 = history.f
        if i < STARTUP_STEPS and self.startup == "rk4":
            return self._runge_kutta_step(history), 0

        if i >= STARTUP_STEPS:  # Hamming: predictor (7), modifier (8) or extrapolated guess, corrector (10)
            extrapolate = self.first_guess == "extrapolated" and i >= STARTUP_STEPS + 4
            predicted, trial = _hamming_first_guess(history.y, history.f, history.te, history.te_past, dt,
                                                    extrapolate)

            def iterate(f_new: np.ndarray, trial: np.ndarray) -> tuple[np.ndarray, float, bool]:
                return _hamming_corrector(history.y, history.f, f_new, trial, dt, self.tol)
        else:
            predicted, correct = _startup_pair(i, dt, y_i, f_i, f_im1, f_im2)
            trial = predicted

            def iterate(f_new: np.ndarray, trial: np.ndarray) -> tuple[np.ndarray, float, bool]:
                corrected = correct(f_new)
                change = np.abs(corrected - trial)
                return corrected, float(change.max()), bool(np.all(change < self.tol))  # Eq. 11, every component

        self.begin_step(t_new)
        residual = np.inf
        for iteration in range(1, self.max_iter + 1):  # noqa: B007 (returned: the step's iteration count)
            corrected, residual, converged = iterate(self._evaluate(t_new, trial), trial)
            if converged:
                break
            trial = corrected
        else:
            raise CorrectorDidNotConverge(t_new, self.max_iter, residual)

        if i >= STARTUP_STEPS:
            te_new, y_new = _truncation_corrected(corrected, predicted)  # Eq. 12-13
        else:
            te_new = np.zeros_like(corrected)
            y_new = corrected
        return self._finish(history, y_new, te_new), iteration

    def _runge_kutta_step(self, history: HammingHistory) -> HammingHistory:
        """One classical RK4 step (the default start-up); ``k1`` is the stored ``f(i)``."""
        dt = self.dt
        t_half = history.time + 0.5 * dt
        t_new = history.t0 + (history.step + 1) * dt
        y_i = history.y[0]
        k1 = history.f[0]
        self.begin_step(t_new)
        k2 = self._evaluate(t_half, y_i + 0.5 * dt * k1)
        k3 = self._evaluate(t_half, y_i + 0.5 * dt * k2)
        k4 = self._evaluate(t_new, y_i + dt * k3)
        y_new = y_i + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return self._finish(history, y_new, np.zeros_like(y_new))

    def _finish(self, history: HammingHistory, y_new: np.ndarray, te_new: np.ndarray) -> HammingHistory:
        """Evaluate ``f(i+1)`` at the final value, accept it and shift the history."""
        t_new = history.t0 + (history.step + 1) * self.dt
        if not np.all(np.isfinite(y_new)):
            raise NonFiniteState(t_new, "state is not finite")
        f_new = self._evaluate(t_new, y_new)  # f(i+1) at the final value
        self.accept(t_new, y_new, f_new)

        y = np.empty_like(history.y)
        y[0] = y_new
        y[1:] = history.y[:-1]
        f = np.empty_like(history.f)
        f[0] = f_new
        f[1:] = history.f[:-1]
        te_past = np.empty_like(history.te_past)
        te_past[0] = history.te
        te_past[1:] = history.te_past[:-1]
        return HammingHistory(history.t0, self.dt, history.step + 1, y, f, te_new, te_past)

    def integrate(self, t0: float, y0: np.ndarray, n_steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Convenience driver: ``n_steps`` steps from ``(t0, y0)``.

        Returns ``t`` (n_steps+1,), ``y`` (n_steps+1, n) and the corrector iterations per
        step (n_steps+1,; 0 for the initial value).
        """
        if int(n_steps) != n_steps or n_steps < 0:
            raise ValueError(f"n_steps must be an integer >= 0; got {n_steps!r}")
        history = self.start(t0, y0)
        ys = np.empty((int(n_steps) + 1, history.y.shape[1]))
        iterations = np.zeros(int(n_steps) + 1, dtype=np.int64)
        ys[0] = history.current
        for n in range(1, int(n_steps) + 1):
            history, iterations[n] = self.step(history)
            ys[n] = history.current
        t = history.t0 + np.arange(int(n_steps) + 1) * self.dt
        return t, ys, iterations
