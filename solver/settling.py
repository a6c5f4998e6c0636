"""Stopping a run early once it has settled onto an attractor (``numerics.settle_stop``).

Basin maps need many runs whose only purpose is to say where each start ends up. Most of
them reach a static equilibrium or a periodic orbit long before ``t_end``; running on adds
nothing. :class:`SettleDetector` watches the samples as they are accepted and says when a
run may stop. The rule, applied only after ``numerics.settle_min_time`` seconds:

1. **Fixed point.** Over the last quarter of the run so far (at least
   ``numerics.settle_window`` seconds), each of ``alpha``, ``h`` and ``h_dot`` moved by at
   most ``numerics.settle_tolerance`` times its largest excursion from its current value
   since the start.
2. **Periodic orbit.** Section points are taken where ``alpha_dot`` crosses zero
   downwards (pitch maxima, the response analysis' default Poincare section), located by
   cubic Hermite interpolation between samples (``alpha`` with ``alpha_dot``, ``h`` with
   ``h_dot``; :mod:`solver.hermite`, error O(dt^4), far below the tolerance). The run
   stops when, for the smallest ``k <= MAX_PERIOD``, each of the last
   ``numerics.settle_cycles * k`` points
   equals the point ``k`` crossings before it, and the last point equals the one
   ``settle_cycles`` orbits before it (so a slowly decaying or growing oscillation,
   whose successive maxima differ little, does not pass), within ``settle_tolerance``
   times the range of ``alpha`` and of ``h`` since the start. And the orbit's own pitch
   range (max - min over its last k crossings) is within ``AMPLITUDE_STEADINESS`` (1 %) of
   that range ``settle_cycles`` orbits before: a decaying oscillation whose amplitude has
   fallen far below the range since the start passes the tests above while it still decays
   by a large fraction of itself per orbit. Near a Hopf speed such a record, stopped as
   period-1 at an amplitude of 1e-6 rad, would be classified as period-1 where the full
   record decays to a fixed point (the default wing at 20.4 and 20.5 m/s). It runs on
   instead, until the fixed-point test passes.

Anything else (aperiodic motion, long periods, slow drifts) runs to ``t_end``. Both
tests mirror the response analysis' own (:mod:`analysis.response.classify`: a fixed point moves
less than 1e-3 of its excursion over the final fifth of the record; section points recur
within 1e-3 of the range), with a tolerance ten times tighter (default 1e-4) and a
longer window, so the shortened record classifies as the full one would. The detector
reads only the accepted samples, and its schedule depends on the sample index only, so
a run resumed from a checkpoint stops where the uninterrupted run would.
"""

from __future__ import annotations

import numpy as np

from .hermite import hermite, hermite_stationary

__all__ = ["AMPLITUDE_STEADINESS", "MAX_PERIOD", "SettleDetector"]

#: Largest relative change of an orbit's pitch range over ``settle_cycles`` orbits for the
#: periodic test to pass: a mode decaying or growing by more than about 0.1 % per orbit (over
#: the default 10 orbits) is a transient, whatever its absolute size. A settled limit cycle's
#: range is steady to round-off, far inside it.
AMPLITUDE_STEADINESS = 0.01

#: Largest orbit period (in section crossings) the periodic test looks for.
MAX_PERIOD = 8


class SettleDetector:
    """Decide, sample by sample, whether a run has settled (see the module docstring).

    Parameters
    ----------
    tolerance
        Relative tolerance (1): a fraction of each variable's excursion (fixed point) or
        range (section points).
    cycles
        Repetitions of the orbit (or of the period-k cycle) required.
    window
        Shortest fixed-point window (s).
    min_time
        No stop before this time (s): the impulsive start and the first wake rows pass.
    dt
        The run's time step (s); sets how often the fixed-point window is examined.

    After :meth:`update` returns True, :attr:`reason` says which test passed and when.
    """

    def __init__(self, tolerance: float, cycles: int, window: float, min_time: float, dt: float):
        self.tolerance = float(tolerance)
        self.cycles = int(cycles)
        self.window = float(window)
        self.min_time = float(min_time)
        self.dt = float(dt)
        self.points: list[tuple[float, float, float]] = []  # (time, alpha, h) at each crossing
        self.reason = ""
        self._next = 1  # first sample index not yet scanned
        self._stride = max(1, int(self.window / (20.0 * self.dt)))
        self._low = np.full(4, np.inf)  # running min and max of [h, h_dot, alpha, alpha_dot]
        self._high = np.full(4, -np.inf)

    def _scan(self, time: np.ndarray, x: np.ndarray, n: int) -> None:
        if n > self._next - 1:
            new = x[max(self._next - 1, 0):n]
            self._low = np.minimum(self._low, new.min(axis=0))
            self._high = np.maximum(self._high, new.max(axis=0))
        for i in range(self._next, n):
            d0, d1 = x[i - 1, 3], x[i, 3]
            if d0 > 0.0 >= d1:
                dt = time[i] - time[i - 1]
                s = hermite_stationary(x[i - 1, 2], d0, x[i, 2], d1, dt)
                alpha = hermite(s, dt, x[i - 1, 2], d0, x[i, 2], d1)
                h = hermite(s, dt, x[i - 1, 0], x[i - 1, 1], x[i, 0], x[i, 1])
                self.points.append((time[i - 1] + s * dt, alpha, h))
        self._next = max(self._next, n)

    def _fixed_point(self, time: np.ndarray, x: np.ndarray, n: int) -> bool:
        t = float(time[n - 1])
        length = max(self.window, 0.25 * (t - float(time[0])))
        if t - float(time[0]) < length:
            return False
        start = int(np.searchsorted(time[:n], t - length, side="left"))
        window = x[start:n, :3]  # h, h_dot, alpha
        spread = window.max(axis=0) - window.min(axis=0)
        now = x[n - 1, :3]
        excursion = np.maximum(self._high[:3] - now, now - self._low[:3])
        return bool(np.all(spread <= self.tolerance * excursion))

    def _periodic(self) -> int:
        """The smallest repeating period k (crossings), or 0."""
        pts = np.asarray(self.points)
        tol = self.tolerance * np.array([self._high[2] - self._low[2], self._high[0] - self._low[0]])
        for k in range(1, MAX_PERIOD + 1):
            m = self.cycles * k
            if pts.shape[0] < m + k:
                return 0
            last = pts[-m:, 1:]
            before = pts[-m - k:-k, 1:]
            drift = pts[-1, 1:] - pts[-1 - m, 1:]  # same phase of the cycle, `cycles` orbits apart
            if np.all(np.abs(last - before) <= tol) and np.all(np.abs(drift) <= tol):
                return k
        return 0

    def _steady_amplitude(self, time: np.ndarray, x: np.ndarray, n: int, k: int) -> bool:
        """Whether the pitch range of the last orbit (its last k crossings, to sample n) is
        within AMPLITUDE_STEADINESS of the range of the orbit ``settle_cycles`` orbits before."""
        m = self.cycles * k
        if len(self.points) < m + k + 1:
            return False
        def pitch_range(first: int, last: int) -> float:
            i, j = np.searchsorted(time[:n], [self.points[first][0], self.points[last][0]])
            return float(np.ptp(x[i:j + 1, 2])) if j > i else 0.0
        now = pitch_range(-1 - k, -1)
        then = pitch_range(-1 - m - k, -1 - m)
        return abs(now - then) <= AMPLITUDE_STEADINESS * now

    def update(self, time: np.ndarray, x: np.ndarray, n: int) -> bool:
        """Whether the run may stop after its first ``n`` samples.

        ``time`` (s) and ``x`` (rows ``[h, h_dot, alpha, alpha_dot]``, SI) hold at least
        ``n`` accepted samples; samples already seen are not read again except for the
        fixed-point window.
        """
        crossings_before = len(self.points)
        self._scan(time, x, n)
        t = float(time[n - 1])
        if t < self.min_time:
            return False
        # The fixed-point test reads the whole window, so it runs about 20 times per
        # settle_window rather than every step (a stop comes at most window/20 late).
        if n % self._stride == 0 and self._fixed_point(time, x, n):
            self.reason = (f"fixed point: alpha, h and h_dot moved by at most {self.tolerance:g} of their "
                           f"excursion over the last quarter of the run, stopped at t={t:.6g} s")
            return True
        if len(self.points) > crossings_before:
            k = self._periodic()
            if k and self._steady_amplitude(time, x, n, k):
                self.reason = (f"period-{k}: the last {self.cycles * k} section points repeat every {k} "
                               f"crossing(s) within {self.tolerance:g} of the range, stopped at t={t:.6g} s")
                return True
        return False
