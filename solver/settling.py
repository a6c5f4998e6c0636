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

3. **Exponential approach** (``numerics.settle_approach``, on by default). Near a
   bifurcation the approach to a fixed point is slow: at U = 19 m/s, next to U_s, pitch
   decays as exp(-0.0211 t), so the fixed-point test (1) passes only at 489 s, when what is
   left of the motion is 1e-4 of its excursion. That end point is predictable long before
   (this test stops that run at 88 s, with its limit within 4e-7 rad of rest).
   The last quarter of the run (test 1's window) is split into two successive halves A
   and B; where the motion decays (each of ``h``, ``h_dot``, ``alpha`` spans less over B
   than over A; a cheap screen that skips growing, steady and most irregular motion),
   :func:`solver.damping.fit_modes` fits each half with a constant plus exponential modes
   (the three variables, shared modes). The test runs every ``settle_window`` seconds of
   samples during the first 16 such intervals, then every 2, 4, 8, ... of them (the
   interval is 1/16 to 1/8 of the run so far; a function of the sample index alone): a
   stop comes at most that late, and a 600-s run is tested about 60 times, not 600. The
   rate counts as *measured with confidence*, and the run stops, when

   - both windows are measured and in both every mode decays by more than three standard
     errors (no growing or neutral mode, such as a limit cycle's, is left);
   - their slowest modes are of one kind (both real, or both oscillatory) with rates that
     agree within ``RATE_AGREEMENT`` (2 %) plus three combined standard errors;
   - the predicted limits agree: for each of ``alpha``, ``h`` and ``h_dot``,
     ``|L_A - L_B| + 2 SE(L_B)`` is at most ``settle_tolerance`` times its excursion (test
     1's measure). The remaining change ``L - x`` is then *known* to that tolerance,
     although it may still be far larger: the nonlinear part of the approach shows as a
     rate and a limit that differ between the windows, so this also waits for the linear
     regime. (The stricter reading, a remaining change below the tolerance itself, needs
     that much decay: 370 s at 19 m/s against 489 s.)
   - the predicted remaining change (window B's modes' amplitudes at its end, summed) is
     at most ``REMAINING_FRACTION`` (10 %) of each variable's excursion: what is
     extrapolated is a small remainder of a motion the run has mostly made, not the bulk
     of a large-amplitude transient whose later course a linear fit cannot vouch for.

   The run then records, as attributes, the reason (starting with :data:`APPROACH`), the
   slowest mode's rate (``settle_rate``, 1/s, with ``settle_rate_standard_error``) and
   frequency (``settle_frequency``, Hz, 0 for a real mode) and the predicted limit of each
   fitted variable (``settle_limit_<name>`` with ``settle_limit_<name>_standard_error``),
   the window B values. :mod:`analysis.response.classify` reads such a run as the fixed
   point at the predicted limit, as it reads the full record of the approach.

Anything else (aperiodic motion, long periods, slow drifts) runs to ``t_end``. The first two
tests mirror the response analysis' own (:mod:`analysis.response.classify`: a fixed point moves
less than 1e-3 of its excursion over the final fifth of the record; section points recur
within 1e-3 of the range), with a tolerance ten times tighter (default 1e-4) and a
longer window, so the shortened record classifies as the full one would. The detector
reads only the accepted samples, and its schedule depends on the sample index only, so
a run resumed from a checkpoint stops where the uninterrupted run would.
"""

from __future__ import annotations

import math

import numpy as np

from .damping import ModeFit, fit_modes
from .hermite import hermite, hermite_stationary

__all__ = ["AMPLITUDE_STEADINESS", "APPROACH", "APPROACH_VARIABLES", "MAX_PERIOD", "RATE_AGREEMENT",
           "REMAINING_FRACTION", "SettleDetector", "limit_attribute"]

#: Start of the ``settle_stop`` reason of a run stopped by the exponential-approach test.
APPROACH = "exponential approach"

#: The variables the approach test fits, as named in a run dataset (columns 0, 1, 2 of the
#: solver's records), and whose predicted limits it records.
APPROACH_VARIABLES = ("h", "h_dot", "alpha")

#: Relative agreement of the two windows' slowest rates (beyond three combined standard
#: errors): a rate known to 2 % gives the remaining change to 2 %, and the limit test bounds
#: what that error does to the predicted end state.
RATE_AGREEMENT = 0.02

#: Largest remaining change, as a fraction of each variable's excursion, at an approach stop.
REMAINING_FRACTION = 0.1

#: Block means per window fit (solver.damping.fit_modes' max_samples): at the default
#: windows up to 600 s runs, blocks of under 0.1 s, a Nyquist frequency above 5 Hz.
_APPROACH_SAMPLES = 1000


def limit_attribute(name: str) -> str:
    """The run attribute holding the predicted limit of variable ``name`` (its unit)."""
    return f"settle_limit_{name}"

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

    def __init__(self, tolerance: float, cycles: int, window: float, min_time: float, dt: float,
                 approach: bool = False):
        self.tolerance = float(tolerance)
        self.approach = bool(approach)
        #: the window-B fit of a stop by the approach test (else None)
        self.fit: ModeFit | None = None
        self.cycles = int(cycles)
        self.window = float(window)
        self.min_time = float(min_time)
        self.dt = float(dt)
        self.points: list[tuple[float, float, float]] = []  # (time, alpha, h) at each crossing
        self.reason = ""
        self._next = 1  # first sample index not yet scanned
        self._stride = max(1, int(self.window / (20.0 * self.dt)))
        self._approach_stride = max(1, int(round(self.window / self.dt)))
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

    def _approach_due(self, n: int) -> bool:
        """Whether test 3 runs at sample n: every stride s samples while n < 16 s, then
        every 2 s, 4 s, ... (the stride doubles each time n doubles), by n alone."""
        stride = self._approach_stride
        while n >= 16 * stride:
            stride *= 2
        return n % stride == 0

    def _approach(self, time: np.ndarray, x: np.ndarray, n: int) -> str:
        """Test 3 (module docstring) at sample n: the stop reason, or ""."""
        t, t0 = float(time[n - 1]), float(time[0])
        half = max(self.window, 0.125 * (t - t0))
        if t - t0 < 2.0 * half:
            return ""
        start, middle = np.searchsorted(time[:n], [t - 2.0 * half, t - half], side="left")
        if not np.all(np.ptp(x[middle:n, :3], axis=0) < np.ptp(x[start:middle, :3], axis=0)):
            return ""  # not decaying over the last two windows
        a = fit_modes(time[start:middle], x[start:middle, :3], max_samples=_APPROACH_SAMPLES)
        if not a.decaying:
            return ""
        b = fit_modes(time[middle:n], x[middle:n, :3], max_samples=_APPROACH_SAMPLES)
        if not b.decaying:
            return ""
        slow_a, slow_b = a.dominant, b.dominant
        if slow_a.oscillatory != slow_b.oscillatory:
            return ""
        allowed = RATE_AGREEMENT * abs(slow_b.rate) + 3.0 * math.hypot(slow_a.rate_error, slow_b.rate_error)
        if abs(slow_a.rate - slow_b.rate) > allowed:
            return ""
        now = x[n - 1, :3]
        excursion = np.maximum(self._high[:3] - now, now - self._low[:3])
        spread = np.abs(np.subtract(a.limit, b.limit)) + 2.0 * np.asarray(b.limit_error)
        if not np.all(spread <= self.tolerance * excursion):
            return ""
        if not np.all(b.remaining() <= REMAINING_FRACTION * excursion):
            return ""
        self.fit = b
        kind = f"{slow_b.frequency:.4g} Hz" if slow_b.oscillatory else "real"
        limits = ", ".join(f"{name}={value:.4g}" for name, value in zip(APPROACH_VARIABLES, b.limit))
        return (f"{APPROACH}: every mode decays, the slowest ({kind}) at {slow_b.rate:.5g} +/- "
                f"{slow_b.rate_error:.2g} 1/s; two successive {half:.4g}-s windows agree on its rate within "
                f"{100 * RATE_AGREEMENT:g} % and on the limit within {self.tolerance:g} of the excursion, "
                f"{100 * float(np.max(b.remaining() / np.where(excursion > 0, excursion, np.inf))):.2g} % of which "
                f"remains; "
                f"predicted limit {limits}; stopped at t={t:.6g} s")

    def attributes(self) -> dict:
        """Run attributes of a stop by the approach test (module docstring), else {}."""
        if self.fit is None:
            return {}
        slow = self.fit.dominant
        out = {"settle_rate": slow.rate, "settle_rate_standard_error": slow.rate_error,
               "settle_frequency": slow.frequency}
        for name, value, error in zip(APPROACH_VARIABLES, self.fit.limit, self.fit.limit_error):
            out[limit_attribute(name)] = value
            out[f"{limit_attribute(name)}_standard_error"] = error
        return out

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
        if self.approach and self._approach_due(n):
            reason = self._approach(time, x, n)
            if reason:
                self.reason = reason
                return True
        return False
