"""The slowest modes of a record: growth/decay rate, frequency and the limit it tends to.

:func:`fit_modes` takes a uniformly sampled record (one or several channels of one
system: ``alpha``, ``h``, ``h_dot``, ...) and models it as a constant plus a few
exponential modes shared by every channel,

    x_c(t) = L_c + sum_k Re(a_kc exp(s_k (t - t_end))),   s_k = rate_k + 2 pi i frequency_k,

which is what a linear(ised) system does near an equilibrium. It returns each mode's
rate (1/s; growth > 0, decay < 0) and frequency (Hz; 0 for a real mode), each with a
standard error, its amplitude at the record's end, and the predicted limit ``L`` (the
value the record tends to when every mode decays) with its standard error.

**Method: matrix pencil, refined by variable projection.** Why not the Poincare-peak
envelope (a straight line through the logarithm of successive peak heights)? Because
the records this is for hold more than one kind of mode, often at once: at U_s = 19 m/s
the slow approach to rest is a *real* mode (pitch decays monotonically at about
0.021 1/s; there are no peaks to follow), near U_H it is the 2.15 Hz oscillatory mode,
and both may sit in one record, the oscillation riding on a slow drift of its mean. An
envelope sees only the oscillation, and a drifting mean biases it. A sum-of-exponentials
fit sees both, and its constant term is the limit.

1. The record is reduced to at most ``max_samples`` block means (each of ``m``
   consecutive samples). A block mean is a linear time-invariant filter: it keeps every
   mode's rate and frequency exactly, multiplies its amplitude by the known gain
   ``G(s) = sinh(s m dt / 2) / (m sinh(s dt / 2))`` (undone below), keeps the constant
   (``G(0) = 1``), and damps what lies above the block rate (anti-aliasing).
2. Poles come from the matrix pencil (Hua & Sarkar 1990) of the *first differences* of
   the block means (which removes the constant exactly), the channels' Hankel matrices
   stacked so that the poles are shared; the model order is the number of singular values
   above ``rank_tol`` of the largest, at most ``max_modes`` (the singular vectors from the
   small Gram matrix of the Hankel matrix: see ``_gram``).
3. The poles are refined by variable projection (Golub & Pereyra; Kaufman's Jacobian)
   with Levenberg-Marquardt steps: a least-squares fit of the block means by the constant
   and the modes, every channel scaled by its range over the window. The pencil alone
   resolves a slow mode only over its L-sample lag window; the refined fit uses the whole
   window, so a constant and a slow real mode are told apart as well as the record allows.
4. Standard errors are those of the nonlinear least-squares fit (residual variance times
   the inverse Gauss-Newton matrix, constant and amplitudes included, so the limit's
   error carries its correlation with the rate), inflated by ``(1 + rho) / (1 - rho)``
   for the lag-1 autocorrelation ``rho`` of the residual (at most 0.99): a simulation's
   residual is not white noise but unmodelled, smooth content, and this counts its
   effective number of independent samples (Bartlett's correction for an AR(1) residual).
5. A mode whose rms contribution over the window is below ``SIGNIFICANCE`` (3) times the
   fit's rms residual fits noise: it is dropped and the rest refitted. What is reported
   is sorted slowest first (the largest rate), so ``modes[0]`` is the mode that governs
   the record's future. Nonlinear terms show as modes too: the quadratic terms of a
   decaying oscillation add a mode at twice its rate (and frequency), a cubic spring's
   amplitude-dependent real decay one at three times its rate; they leave the slowest
   mode, the linear one, where it is.

Bad input returns a :class:`ModeFit` with ``measured = False`` and the reason in
``note``, never a number and never an exception: a record too short, a flat signal,
non-finite values, times not uniformly spaced, an oscillation with fewer than
``min_cycles`` cycles in the window, or a record that no sum of ``max_modes`` modes fits
to ``max_residual`` of its range (aperiodic motion).

Pure numpy: the solver's early stop (:mod:`solver.settling`) and the response analysis
(:mod:`analysis.response.summary`, :mod:`analysis.response.damping`) both use this one
implementation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Mode", "ModeFit", "fit_modes", "MIN_SAMPLES"]

#: Fewest block means a fit is attempted on.
MIN_SAMPLES = 24

#: A mode is kept when its rms contribution over the window exceeds this multiple of the
#: fit's rms residual (both relative to each channel's range): below it, it fits noise.
SIGNIFICANCE = 3.0

_MAX_RHO = 0.99  # cap of the residual's lag-1 autocorrelation in the error inflation
_MAX_DECAY = 60.0  # modes decaying by more than e^60 across the window are dropped (overflow, no information)
_MAX_LAG = 40  # the pencil's lag window (samples): enough for max_modes poles; the refinement uses the whole window


@dataclass(frozen=True)
class Mode:
    """One exponential mode: ``rate`` (1/s), ``frequency`` (Hz, >= 0; 0 for a real mode),
    their standard errors, and ``amplitude``: its amplitude at the window's end per channel
    (units of each channel; for an oscillatory mode the modulus)."""

    rate: float
    rate_error: float
    frequency: float
    frequency_error: float
    amplitude: tuple[float, ...]

    @property
    def oscillatory(self) -> bool:
        return self.frequency > 0.0


@dataclass(frozen=True)
class ModeFit:
    """What :func:`fit_modes` found.

    ``measured`` False: ``note`` says why and every number is NaN. Otherwise ``modes``
    (slowest first, at least one), ``limit`` and ``limit_error`` per channel (units of each
    channel), ``residual`` (rms misfit relative to each channel's range over the window,
    the largest over channels), the window ``t_start``, ``t_end`` (s), the block size
    ``block`` (samples per block mean) and ``n_blocks``.
    """

    measured: bool
    note: str = ""
    modes: tuple[Mode, ...] = ()
    limit: tuple[float, ...] = ()
    limit_error: tuple[float, ...] = ()
    residual: float = math.nan
    t_start: float = math.nan
    t_end: float = math.nan
    block: int = 0
    n_blocks: int = 0
    details: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def dominant(self) -> Mode | None:
        """The slowest mode (largest rate), or None."""
        return self.modes[0] if self.modes else None

    @property
    def rate(self) -> float:
        """The dominant mode's rate (1/s), NaN when not measured."""
        return self.modes[0].rate if self.modes else math.nan

    @property
    def rate_error(self) -> float:
        return self.modes[0].rate_error if self.modes else math.nan

    @property
    def frequency(self) -> float:
        """The dominant mode's frequency (Hz), NaN when not measured."""
        return self.modes[0].frequency if self.modes else math.nan

    @property
    def frequency_error(self) -> float:
        return self.modes[0].frequency_error if self.modes else math.nan

    @property
    def decaying(self) -> bool:
        """Every mode decays by more than three standard errors."""
        return self.measured and all(m.rate + 3.0 * m.rate_error < 0.0 for m in self.modes)

    def remaining(self) -> np.ndarray:
        """Per channel, a bound on how far the record may still move from its limit after
        the window's end: the sum of the modes' amplitudes there (units of each channel)."""
        if not self.measured:
            return np.full(len(self.limit), np.nan)
        return np.sum(np.abs(np.array([m.amplitude for m in self.modes])), axis=0)


def _not_measured(note: str, channels: int = 0) -> ModeFit:
    nan = (math.nan,) * channels
    return ModeFit(False, note, limit=nan, limit_error=nan)


# ----------------------------------------------------------------------------- the model
def _basis(tau: np.ndarray, rates: np.ndarray, omegas: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """Columns [1, modes...] at the times ``tau`` (s, relative to the window's end) and, per
    nonlinear parameter (each rate, then each pair's angular frequency), the derivative of
    the columns it moves (as a full-width matrix, zero elsewhere)."""
    n = tau.size
    columns = [np.ones(n)]
    derivative_of: list[list[tuple[int, np.ndarray]]] = []  # per rate: (column index, d column / d rate)
    pending: list[list[tuple[int, np.ndarray]]] = []  # per oscillatory mode: the same for its omega
    for rate, omega in zip(rates, omegas):
        e = np.exp(rate * tau)
        if omega == 0.0:
            columns.append(e)
            derivative_of.append([(len(columns) - 1, tau * e)])
        else:
            c, s = e * np.cos(omega * tau), e * np.sin(omega * tau)
            columns += [c, s]
            j = len(columns) - 2
            derivative_of.append([(j, tau * c), (j + 1, tau * s)])
            pending.append([(j, -tau * s), (j + 1, tau * c)])
    phi = np.column_stack(columns)
    derivatives = []
    for parts in derivative_of + pending:
        d = np.zeros_like(phi)
        for j, col in parts:
            d[:, j] = col
        derivatives.append(d)
    return phi, derivatives


def _unpack(theta: np.ndarray, kinds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """theta = [rates of every mode..., omegas of the oscillatory ones...] -> (rates, omegas)."""
    n = kinds.size
    rates = theta[:n].copy()
    omegas = np.zeros(n)
    omegas[kinds] = theta[n:]
    return rates, omegas


def _solve_linear(phi: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares coefficients of the columns of ``phi`` for ``y`` and the residual."""
    scale = np.max(np.abs(phi), axis=0)
    scale[scale == 0] = 1.0
    coef, *_ = np.linalg.lstsq(phi / scale, y, rcond=None)
    coef = coef / scale[:, None]
    return coef, y - phi @ coef


def _varpro(tau: np.ndarray, y: np.ndarray, theta: np.ndarray, kinds: np.ndarray, iterations: int = 60):
    """Levenberg-Marquardt on the nonlinear parameters with the linear ones projected out."""
    def evaluate(th):
        rates, omegas = _unpack(th, kinds)
        if np.any(np.abs(rates) * (tau[-1] - tau[0]) > _MAX_DECAY):
            return None
        phi, derivatives = _basis(tau, rates, omegas)
        coef, residual = _solve_linear(phi, y)
        return phi, derivatives, coef, residual

    state = evaluate(theta)
    if state is None:
        return None
    cost = float(np.sum(state[3] ** 2))
    lam = 1e-3
    for _ in range(iterations):
        phi, derivatives, coef, residual = state
        q, _ = np.linalg.qr(phi)
        columns = []
        for d in derivatives:
            a = d @ coef  # (n, channels)
            a = a - q @ (q.T @ a)
            columns.append(-a.reshape(-1))
        jac = np.column_stack(columns)
        r = residual.reshape(-1)
        jtj = _gram(jac)
        grad = np.einsum("ij,i->j", jac, r)
        improved = converged = False
        for _ in range(12):
            step_matrix = jtj + lam * np.diag(np.maximum(np.diag(jtj), 1e-300))
            try:
                step = np.linalg.solve(step_matrix, -grad)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            trial = evaluate(theta + step)
            if trial is not None:
                trial_cost = float(np.sum(trial[3] ** 2))
                if trial_cost < cost:
                    theta, state = theta + step, trial
                    converged = cost - trial_cost <= 1e-14 * cost
                    cost = trial_cost
                    lam = max(lam / 10.0, 1e-12)
                    improved = True
                    break
            lam *= 10.0
        if not improved or converged:
            break
    return theta, state


def _covariance(tau: np.ndarray, state, kinds: np.ndarray) -> tuple[np.ndarray, float]:
    """Covariance of [theta..., coef (row-major)...] (residual-scaled, AR(1)-inflated) and rho."""
    phi, derivatives, coef, residual = state
    n, channels = residual.shape
    p = phi.shape[1]
    columns = [-(d @ coef).reshape(-1) for d in derivatives]
    for i in range(p):
        for c in range(channels):
            col = np.zeros((n, channels))
            col[:, c] = -phi[:, i]
            columns.append(col.reshape(-1))
    jac = np.column_stack(columns)
    dof = max(residual.size - jac.shape[1], 1)
    variance = float(np.sum(residual ** 2)) / dof
    r0, r1 = residual[:-1], residual[1:]
    denominator = float(np.sum(residual ** 2))
    rho = float(np.sum(r0 * r1) / denominator) if denominator > 0 else 0.0
    rho = min(max(rho, 0.0), _MAX_RHO)
    inflation = (1.0 + rho) / (1.0 - rho)
    scale = np.sqrt(np.sum(jac ** 2, axis=0))
    scale[scale == 0] = 1.0
    normal = _gram(jac / scale)
    inverse = np.linalg.pinv(normal, rcond=1e-14, hermitian=True) / np.outer(scale, scale)
    return variance * inflation * inverse, rho


def _gram(a: np.ndarray) -> np.ndarray:
    """``a.T @ a`` by einsum's own loop. A BLAS product (or an SVD) of a tall matrix is
    threaded by OpenBLAS, and on a busy machine (a sweep runs one job per core) those
    threads spin against each other: the SVD of the pencil's 1766 x 101 Hankel matrix
    took 2.4 s so, 0.04 s on one thread; this loop and a small eigh take milliseconds."""
    return np.einsum("ij,ik->jk", a, a)


def _pencil(d: np.ndarray, max_modes: int, rank_tol: float) -> np.ndarray:
    """Discrete poles z of the differenced block means ``d`` (n, channels)."""
    n = d.shape[0]
    lag = int(min(max(n // 3, 2 * max_modes + 2), _MAX_LAG, n - 2 * max_modes - 1))
    if lag < 2:
        return np.zeros(0, complex)
    rows = n - lag
    hankel = np.vstack([np.lib.stride_tricks.sliding_window_view(d[:, c], lag + 1)[:rows] for c in range(d.shape[1])])
    # The right singular vectors from the small Gram matrix (its eigenvalues are the squared
    # singular values): no threaded BLAS call on the tall matrix (see _gram).
    eigenvalues, vectors = np.linalg.eigh(_gram(hankel))
    eigenvalues, vectors = eigenvalues[::-1], vectors[:, ::-1]
    if not eigenvalues[0] > 0:
        return np.zeros(0, complex)
    order = int(min(np.sum(eigenvalues > rank_tol ** 2 * eigenvalues[0]), max_modes, lag - 1))
    if order < 1:
        return np.zeros(0, complex)
    v = vectors[:, :order]  # (lag + 1, order)
    return np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])


def _block_gain(s: complex, m: int, dt: float) -> complex:
    """Gain of an m-sample block mean (timed at the block's centre) on the mode exp(s t)."""
    if m == 1:
        return 1.0
    x = s * dt / 2.0
    if abs(x) < 1e-12:
        return 1.0
    return complex(np.sinh(m * x) / (m * np.sinh(x)))


# ----------------------------------------------------------------------------- the estimator
def fit_modes(
    time,
    values,
    *,
    max_modes: int = 8,
    max_samples: int = 1000,
    rank_tol: float = 1e-6,
    max_residual: float = 1e-2,
    min_cycles: float = 2.0,
) -> ModeFit:
    """The slowest modes of a uniformly sampled record (module docstring: the method).

    Parameters
    ----------
    time
        Sample times (s), uniformly spaced (relative spread of the steps below 1e-6).
    values
        ``(n,)`` or ``(n, channels)``: the record, each channel in its own unit. Channels
        share the modes (one system); a channel that does not move is left out of the fit
        (its limit is its value, error 0).
    max_modes
        Largest number of poles (a real mode counts one, an oscillatory mode two).
    max_samples
        Block means the record is reduced to at most (cost: about ``max_samples`` x 100
        per channel for the pencil).
    rank_tol
        Singular values of the pencil's Hankel matrix below this fraction of the largest
        are noise.
    max_residual
        Largest rms misfit, relative to each channel's range, for the record to count as
        a sum of modes; above it the record is aperiodic (or nonlinear) for this purpose.
    min_cycles
        Fewest cycles of every oscillatory mode within the window.

    Returns
    -------
    ModeFit
        See :class:`ModeFit`; ``measured`` False with the reason in ``note`` on bad input.
    """
    try:
        with np.errstate(over="raise", invalid="ignore", divide="ignore"):
            return _fit(time, values, max_modes=max_modes, max_samples=max_samples, rank_tol=rank_tol,
                        max_residual=max_residual, min_cycles=min_cycles)
    except (np.linalg.LinAlgError, FloatingPointError, OverflowError) as err:
        channels = np.shape(values)[1] if np.ndim(values) == 2 else 1
        return _not_measured(f"the fit failed numerically ({type(err).__name__}: {err})", channels)


def _refined(s, tau, yb, span, m, dt, max_modes):
    """Steps 3-5: the poles ``s`` refined by variable projection over the block means ``yb``
    (times ``tau`` before the record's end), the modes that fit noise dropped and the rest
    refitted; ``(theta, state, kinds, rates, omegas, amplitude)``, or None when a fit diverges."""
    result = None
    for _ in range(max_modes + 1):
        kinds = np.abs(s.imag) > 1e-9 * np.maximum(np.abs(s.real), 1.0 / span)
        theta = np.concatenate([s.real, s.imag[kinds]])
        fitted = _varpro(tau, yb, theta, kinds)
        if fitted is None:
            return None
        theta, state = fitted
        rates, omegas = _unpack(theta, kinds)
        coef = state[2]
        amplitude = []
        j = 1
        for rate, omega in zip(rates, omegas):
            gain = abs(_block_gain(complex(rate, omega), m, dt))
            if omega == 0.0:
                amplitude.append(np.abs(coef[j]) / gain)
                j += 1
            else:
                amplitude.append(np.hypot(coef[j], coef[j + 1]) / gain)
                j += 2
        amplitude = np.array(amplitude)  # (modes, channels), relative to range
        # a mode counts when it carries more than the residual does (rms over the window, in
        # every channel's range); fewer modes are then refitted
        phi = state[0]
        contribution = []
        j = 1
        for omega in omegas:
            width = 1 if omega == 0.0 else 2
            contribution.append(np.max(np.sqrt(np.mean((phi[:, j:j + width] @ coef[j:j + width]) ** 2, axis=0))))
            j += width
        noise = float(np.max(np.sqrt(np.mean(state[3] ** 2, axis=0))))
        weak = np.array(contribution) <= SIGNIFICANCE * noise
        result = (theta, state, kinds, rates, omegas, amplitude)
        if not weak.any() or weak.all():
            break
        s = (rates + 1j * omegas)[~weak]
    return result


def _checked(time, values) -> ModeFit | tuple[np.ndarray, np.ndarray, int, float]:
    """The record as float arrays ``(t, x[time, channel], channels, dt)``, or the
    not-measured :class:`ModeFit` that says what is wrong with it."""
    try:
        t = np.asarray(time, dtype=np.float64)
        x = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as err:
        return _not_measured(f"time and values must be numeric arrays ({err})")
    if x.ndim == 1:
        x = x[:, None]
    channels = x.shape[1] if x.ndim == 2 else 0
    if t.ndim != 1 or x.ndim != 2 or x.shape[0] != t.size:
        return _not_measured(f"values must hold one row per time (time {t.shape}, values {np.shape(values)})", channels)
    n = t.size
    if n < MIN_SAMPLES:
        return _not_measured(f"record too short: {n} samples, need at least {MIN_SAMPLES}", channels)
    if not np.all(np.isfinite(t)) or not np.all(np.isfinite(x)):
        bad = int(np.sum(~np.isfinite(x).all(axis=1) | ~np.isfinite(t)))
        return _not_measured(f"the record holds NaN or infinite values ({bad} of {n} samples)", channels)
    steps = np.diff(t)
    dt = float(np.mean(steps))
    if not dt > 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        return _not_measured("times are not uniformly spaced and increasing", channels)
    return t, x, channels, dt


def _fit(time, values, *, max_modes, max_samples, rank_tol, max_residual, min_cycles) -> ModeFit:
    checked = _checked(time, values)
    if isinstance(checked, ModeFit):
        return checked
    t, x, channels, dt = checked
    n = t.size
    span = float(t[-1] - t[0])
    magnitude = np.max(np.abs(x), axis=0)
    ranges = np.ptp(x, axis=0)
    moving = ranges > 1e-12 * np.maximum(magnitude, 1e-300)
    if not moving.any():
        return _not_measured("flat signal: no channel moves over the window", channels)

    # 1. block means, aligned to the record's end
    m = max(1, int(math.ceil(n / max_samples)))
    blocks = n // m
    if blocks < MIN_SAMPLES:
        return _not_measured(f"record too short: {blocks} block means, need at least {MIN_SAMPLES}", channels)
    first = n - blocks * m
    tb = t[first:].reshape(blocks, m).mean(axis=1)
    mean = x[:, moving].mean(axis=0)
    scale = ranges[moving]
    yb = ((x[first:, moving] - mean) / scale).reshape(blocks, m, -1).mean(axis=1)
    dtb = m * dt
    tau = tb - float(t[-1])

    # 2. poles from the pencil of the differences
    z = _pencil(np.diff(yb, axis=0), max_modes, rank_tol)
    keep = (np.abs(z) > 0) & ~((np.abs(z.imag) < 1e-9) & (z.real < 0))  # a negative real pole is aliasing
    z = z[keep]
    s = np.log(z.astype(complex)) / dtb
    s = s[s.imag >= -1e-12 * np.abs(s)]  # one of each conjugate pair
    s = s[np.abs(s.real) * span <= _MAX_DECAY]
    if s.size == 0:
        return _not_measured("no mode found: the record's differences are below the noise", channels)

    # 3.-5. refine, drop insignificant modes, refine again
    result = _refined(s, tau, yb, span, m, dt, max_modes)
    if result is None:
        return _not_measured("the fit diverged (modes not separable in this record)", channels)
    theta, state, kinds, rates, omegas, amplitude = result

    residual = state[3]
    misfit = float(np.max(np.sqrt(np.mean(residual ** 2, axis=0))))
    if misfit > max_residual:
        return _not_measured(f"aperiodic or nonlinear: no sum of {max_modes} modes fits the record "
                             f"(rms misfit {misfit:.3g} of the range, allowed {max_residual:g})", channels)
    frequencies = np.abs(omegas) / (2 * math.pi)
    short = [f for f in frequencies if 0 < f * span < min_cycles]
    order = np.argsort(-rates, kind="stable")
    if frequencies[order[0]] > 0 and frequencies[order[0]] * span < min_cycles or short:
        f = short[0] if short else frequencies[order[0]]
        return _not_measured(f"too few cycles: a {f:.3g} Hz mode completes {f * span:.2g} cycles in the "
                             f"{span:.3g} s window, need at least {min_cycles:g}", channels)
    try:
        cov, rho = _covariance(tau, state, kinds)
    except np.linalg.LinAlgError:
        return _not_measured("the fit's normal matrix is singular (modes not separable)", channels)
    errors = np.sqrt(np.maximum(np.diag(cov), 0.0))
    n_modes = rates.size
    rate_errors = errors[:n_modes]
    omega_errors = np.zeros(n_modes)
    omega_errors[kinds] = errors[n_modes:theta.size]
    moving_channels = int(moving.sum())
    limit_error_moving = errors[theta.size:theta.size + moving_channels] * scale  # the constant's row
    limit = x[-1].copy()
    limit_error = np.zeros(channels)
    limit[moving] = state[2][0] * scale + mean
    limit_error[moving] = limit_error_moving

    modes = []
    for k in order:
        full = np.zeros(channels)
        full[moving] = amplitude[k] * scale
        modes.append(Mode(float(rates[k]), float(rate_errors[k]), float(frequencies[k]),
                          float(omega_errors[k] / (2 * math.pi)), tuple(float(a) for a in full)))
    return ModeFit(True, "", tuple(modes), tuple(float(v) for v in limit), tuple(float(v) for v in limit_error),
                   misfit, float(t[0]), float(t[-1]), m, blocks, {"rho": rho})
