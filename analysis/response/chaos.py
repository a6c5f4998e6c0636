"""Chaos diagnostics: Benettin's largest Lyapunov exponent, the Lyapunov spectrum (QR of
finite-difference tangent vectors) with its Kaplan-Yorke dimension, twin-trajectory
separation, 0-1 test.

The Lyapunov and twin-trajectory functions talk to a system only through two small
protocols, :class:`Dynamics` and :class:`State`. The reference systems of
:mod:`analysis.dynamics.models` (Lorenz flow, Henon and logistic maps) implement them, and so will
the coupled-wing solver's state (wing, wake and integrator history), so the code path
verified on the reference systems is the one the wing uses.

Distances between states are measured in a weighted Euclidean norm
``||v||_w = sqrt(sum((w_i v_i)**2))``: the wing's state mixes metres, radians and wake
coordinates, so ``w_i`` is the reciprocal of a characteristic scale of component ``i``
(zero excludes a component from the distance; it is still perturbed and renormalised).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence, Union

import numpy as np
import xarray as xr

from ..dynamics.protocols import Dynamics, State

__all__ = [
    "weighted_norm",
    "LyapunovEstimate",
    "benettin_lyapunov",
    "TANGENT_TOLERANCE",
    "LyapunovSpectrum",
    "kaplan_yorke_dimension",
    "lyapunov_spectrum",
    "lyapunov_dataset",
    "twin_separation",
    "run_separation",
    "SeparationFit",
    "separation_exponent",
    "ZeroOneResult",
    "zero_one_test",
]


# --------------------------------------------------------------------------- norms

#: Weights of the norm: fixed per-component weights, or a function of the reference state
#: giving them (for states whose vector changes length, like a growing wake).
Weights = Union[np.ndarray, Sequence[float], Callable[[State], np.ndarray], None]


def _check_weights(weights: Weights, size: int, state: State | None = None) -> np.ndarray | None:
    if weights is None:
        return None
    if callable(weights):
        if state is None:  # pragma: no cover - internal misuse
            raise ValueError("callable weights need a state")
        weights = weights(state)
    w = np.asarray(weights, dtype=np.float64)
    if w.shape != (size,):
        raise ValueError(f"weights must have shape ({size},) like the state vector, got {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ValueError("weights must be finite, >= 0, and not all zero")
    return w


def _current_weights(weights: Weights, fixed: np.ndarray | None, size: int, state: State) -> np.ndarray | None:
    """The weights for a state vector of ``size``: re-evaluated if callable, else ``fixed``."""
    if callable(weights):
        return _check_weights(weights, size, state)
    if fixed is not None and fixed.size != size:
        raise ValueError(
            f"weights must have shape ({size},): the state vector changed length from {fixed.size} to {size} "
            f"at time {state.time!r}; pass weights as a function of the state")
    return fixed


def weighted_norm(v: np.ndarray, weights: np.ndarray | None = None) -> float:
    """Weighted Euclidean norm ``sqrt(sum((w_i v_i)**2))`` of a state difference.

    ``weights`` (1 / unit of each component, e.g. 1/m for plunge, 1/rad for pitch) default
    to all ones, the plain Euclidean norm.
    """
    v = np.asarray(v, dtype=np.float64).ravel()
    if weights is None:
        return float(np.sqrt(np.dot(v, v)))
    wv = np.asarray(weights, dtype=np.float64) * v
    return float(np.sqrt(np.dot(wv, wv)))


def _initial_offset(
    perturbation: float | np.ndarray, size: int, weights: np.ndarray | None, seed: int
) -> np.ndarray:
    """Offset vector of weighted size ``perturbation`` (random direction), or the given vector."""
    if np.ndim(perturbation) == 0:
        d0 = float(perturbation)  # type: ignore[arg-type]
        if not (math.isfinite(d0) and d0 > 0):
            raise ValueError(f"perturbation must be a positive finite size, got {perturbation!r}")
        rng = np.random.default_rng(seed)
        direction = rng.standard_normal(size)
        if weights is not None:
            direction[weights == 0] = 0.0
        return direction * (d0 / weighted_norm(direction, weights))
    offset = np.asarray(perturbation, dtype=np.float64).ravel()
    if offset.shape != (size,):
        raise ValueError(f"perturbation vector must have shape ({size},) like the state vector, got {offset.shape}")
    if not np.all(np.isfinite(offset)) or weighted_norm(offset, weights) == 0:
        raise ValueError("perturbation vector must be finite with a non-zero (weighted) norm")
    return offset


# --------------------------------------------------------------------------- Benettin

def _check_renormalisation_settings(renormalisation_interval: float, n_renormalisations: int, alignment: int,
                                    transient: float, n_segments: int) -> float:
    """The settings Benettin's method and the spectrum share, checked before any work; returns
    the interval as a float."""
    interval = float(renormalisation_interval)
    if not (math.isfinite(interval) and interval > 0):
        raise ValueError(f"renormalisation_interval must be > 0, got {renormalisation_interval!r}")
    if int(n_segments) != n_segments or n_segments < 2:
        raise ValueError(f"n_segments must be an integer >= 2, got {n_segments!r}")
    if int(n_renormalisations) != n_renormalisations or n_renormalisations < n_segments:
        raise ValueError(
            f"n_renormalisations must be an integer >= n_segments ({n_segments}), got {n_renormalisations!r}"
        )
    if int(alignment) != alignment or alignment < 0:
        raise ValueError(f"alignment must be an integer >= 0, got {alignment!r}")
    if not (math.isfinite(transient) and transient >= 0):
        raise ValueError(f"transient must be >= 0, got {transient!r}")
    return interval


def _segment_exponents(log_growth: np.ndarray, n_segments: int, interval: float) -> np.ndarray:
    """Exponents of consecutive segments of the per-interval log growths (along the first axis):
    shape ``(n_segments,)`` for one exponent, ``(n_segments, n)`` for ``n`` columns."""
    segments = np.array_split(log_growth, int(n_segments))
    return np.array([s.sum(axis=0) / (s.shape[0] * interval) for s in segments])

@dataclass(frozen=True)
class LyapunovEstimate:
    """Largest Lyapunov exponent by Benettin's method.

    ``exponent`` is the overall estimate (total log growth / total time), in 1/s for flows
    whose time unit is s (1/iteration for maps); with equal segments it equals the mean of
    ``segment_exponents``. ``std`` is the standard deviation over segments and
    ``standard_error`` = ``std / sqrt(n_segments)``.
    """

    exponent: float
    std: float
    standard_error: float
    segment_exponents: np.ndarray = field(repr=False)
    n_renormalisations: int
    renormalisation_interval: float
    perturbation_size: float

    def as_dict(self) -> dict:
        """Plain-number summary (JSON-serialisable)."""
        return {
            "exponent": self.exponent,
            "std": self.std,
            "standard_error": self.standard_error,
            "segment_exponents": self.segment_exponents.tolist(),
            "n_renormalisations": self.n_renormalisations,
            "renormalisation_interval": self.renormalisation_interval,
            "perturbation_size": self.perturbation_size,
        }


def benettin_lyapunov(
    dynamics: Dynamics,
    state: State,
    *,
    renormalisation_interval: float,
    n_renormalisations: int,
    perturbation: float | np.ndarray = 1e-8,
    weights: Weights = None,
    transient: float = 0.0,
    alignment: int = 10,
    n_segments: int = 10,
    seed: int = 0,
) -> LyapunovEstimate:
    """Largest Lyapunov exponent by Benettin's two-trajectory method.

    A twin state is started at ``state + offset`` (weighted size ``d0``). Both are
    advanced by ``renormalisation_interval`` (s for flows, iterations for maps); the
    separation ``d`` (weighted norm) is recorded as ``ln(d / d0)`` and the twin is pulled
    back along the separation to size ``d0`` (periodic renormalisation). The exponent is
    ``sum ln(d/d0) / (n * interval)``.

    Parameters
    ----------
    dynamics, state
        Any system satisfying :class:`Dynamics` / :class:`State` (wing or reference model).
    renormalisation_interval
        Time between renormalisations (> 0; s, or iterations for maps). Choose it so that
        ``d0 * exp(lambda * interval)`` stays well inside the linear regime.
    n_renormalisations
        Number of renormalisations that are averaged (after ``alignment``), >= n_segments.
    perturbation
        Either the size ``d0`` (> 0, in the weighted norm) of an offset in a random
        direction (reproducible from ``seed``), or the offset vector itself (same shape as
        ``state.vector()``; e.g. ``1e-6`` in the plunge component only).
    weights
        Per-component weights of the norm (1/unit of each component); default all ones.
        Or a function ``weights(state) -> array`` evaluated on the reference state at
        every renormalisation, for states whose vector changes length (a wake that grows
        row by row until the far-wake policy caps it); it may use the solver's
        ``vector_layout()``.
    transient
        Time (s or iterations) the reference is advanced before the twin is created, to
        land on the attractor. Default 0.
    alignment
        Renormalisations performed but not averaged, so the offset turns into the most
        unstable direction first. Default 10.
    n_segments
        The averaged renormalisations are split into this many consecutive segments; the
        spread of the segment exponents gives ``std``. Default 10.
    seed
        Seed of the random perturbation direction (deterministic output).

    Raises
    ------
    ValueError
        For invalid settings, before any integration.
    FloatingPointError
        If the separation becomes zero or non-finite (perturbation below round-off, or a
        diverging system).
    """
    interval = _check_renormalisation_settings(renormalisation_interval, n_renormalisations, alignment,
                                               transient, n_segments)
    # Fixed weights and an offset vector are checked against the state before any work.
    size = state.vector().size
    if not callable(weights):
        _check_weights(weights, size)
    if np.ndim(perturbation) != 0:
        _initial_offset(perturbation, size, None, seed)
    reference = state.copy()
    if transient > 0:
        reference = dynamics.advance(reference, transient)
    size = reference.vector().size
    w = _check_weights(weights, size, reference)
    offset = _initial_offset(perturbation, size, w, seed)
    d0 = weighted_norm(offset, w)
    twin = reference.with_vector(reference.vector() + offset)

    log_growth = np.empty(int(n_renormalisations))
    for step in range(int(alignment) + int(n_renormalisations)):
        reference = dynamics.advance(reference, interval)
        twin = dynamics.advance(twin, interval)
        difference = twin.vector() - reference.vector()
        w = _current_weights(weights, w, difference.size, reference)
        distance = weighted_norm(difference, w)
        if not (math.isfinite(distance) and distance > 0):
            raise FloatingPointError(
                f"twin separation became {distance!r} at time {reference.time!r}: "
                "the perturbation is below round-off or the system diverged"
            )
        if step >= alignment:
            log_growth[step - alignment] = math.log(distance / d0)
        # Pull the twin back along the separation: the direction is kept, the size reset.
        twin = reference.with_vector(reference.vector() + difference * (d0 / distance))

    segment_exponents = _segment_exponents(log_growth, n_segments, interval)
    std = float(np.std(segment_exponents, ddof=1))
    return LyapunovEstimate(
        exponent=float(log_growth.sum() / (log_growth.size * interval)),
        std=std,
        standard_error=std / math.sqrt(n_segments),
        segment_exponents=segment_exponents,
        n_renormalisations=int(n_renormalisations),
        renormalisation_interval=interval,
        perturbation_size=d0,
    )


# --------------------------------------------------------------------------- spectrum

#: Relative error allowed in one interval's finite-difference tangent column: round-off
#: (``eps * scale / (d0 * stretch)``) plus nonlinearity (``(d0 / scale) * stretch_max^2 / stretch_min``).
TANGENT_TOLERANCE = 1e-3


@dataclass(frozen=True)
class LyapunovSpectrum:
    """The leading Lyapunov exponents by QR re-orthonormalisation of tangent vectors.

    ``exponents`` (largest first; 1/s for flows whose time unit is s, 1/iteration for maps)
    are the overall estimates (total log stretch / total time), ``std`` their standard
    deviations over segments and ``standard_errors`` = ``std / sqrt(n_segments)``.
    ``kaplan_yorke_dimension`` is :func:`kaplan_yorke_dimension` of ``exponents``, with the
    standard error of its segment values. ``tangent`` names how tangent vectors were
    advanced.
    """

    exponents: np.ndarray
    std: np.ndarray
    standard_errors: np.ndarray
    kaplan_yorke_dimension: float
    kaplan_yorke_standard_error: float
    segment_exponents: np.ndarray = field(repr=False)
    n_renormalisations: int
    renormalisation_interval: float
    perturbation_size: float
    tangent: str = "finite differences through State.vector()/with_vector()"

    @property
    def total(self) -> float:
        """The sum of the exponents: the mean rate of contraction of n-volumes (of phase space
        when n is the state's dimension)."""
        return float(self.exponents.sum())

    def as_dict(self) -> dict:
        """Plain-number summary (JSON-serialisable)."""
        return {
            "exponents": self.exponents.tolist(),
            "std": self.std.tolist(),
            "standard_errors": self.standard_errors.tolist(),
            "sum": self.total,
            "kaplan_yorke_dimension": self.kaplan_yorke_dimension,
            "kaplan_yorke_standard_error": self.kaplan_yorke_standard_error,
            "segment_exponents": self.segment_exponents.tolist(),
            "n_renormalisations": self.n_renormalisations,
            "renormalisation_interval": self.renormalisation_interval,
            "perturbation_size": self.perturbation_size,
            "tangent": self.tangent,
        }


def kaplan_yorke_dimension(exponents: np.ndarray | Sequence[float]) -> float:
    """Kaplan-Yorke (Lyapunov) dimension ``k + (l_1 + ... + l_k) / |l_(k+1)|`` of exponents.

    ``k`` is the largest number of leading exponents (sorted, largest first) whose sum is
    >= 0. It is 0 when the largest exponent is negative, and NaN when the given exponents
    all sum to >= 0 (the dimension is then at least their number: more are needed).
    """
    ordered = np.sort(np.asarray(exponents, dtype=np.float64).ravel())[::-1]
    if ordered.size == 0 or not np.all(np.isfinite(ordered)):
        return math.nan
    partial = np.cumsum(ordered)
    k = int(np.count_nonzero(partial >= 0))  # the partial sums of sorted exponents are concave: a prefix
    if k == 0:
        return 0.0
    if k == ordered.size:
        return math.nan
    return float(k + partial[k - 1] / abs(ordered[k]))


def _weighted_orthonormal(columns: np.ndarray, weights: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Gram-Schmidt of the state-coordinate ``columns`` in the weighted inner product.

    Returns ``(basis, stretch)``: ``basis = columns R^-1`` with ``R`` the upper-triangular
    factor (positive diagonal ``stretch``) of the QR of ``diag(w) columns``, so the weighted
    Gram matrix of ``basis`` is the identity. Components of zero weight are carried along
    linearly (as Benettin's twin carries them) without entering the inner product.
    """
    scaled = columns if weights is None else weights[:, None] * columns
    r = np.linalg.qr(scaled, mode="r")
    signs = np.where(np.diag(r) < 0, -1.0, 1.0)
    r = signs[:, None] * r
    stretch = np.diag(r).copy()
    if not (np.all(np.isfinite(stretch)) and np.all(stretch > 0)):
        raise FloatingPointError(
            f"tangent vectors became degenerate (stretches {stretch.tolist()}): the perturbation is below "
            "round-off, n_exponents exceeds the dimensions the system explores, or the system diverged")
    basis = np.linalg.solve(r.T, columns.T).T  # n x n: numpy's LU is cheaper here than a triangular call
    return basis, stretch


def _spectrum_start(dynamics: Dynamics, state: State, n_exponents: int, interval: float, transient: float,
                    weights: Weights, perturbation: float | None, seed: int):
    """The checks that need the state, the transient, and the starting tangent basis.

    Returns ``(reference, w, d0, scale, basis)``: ``scale`` is the weighted norm of the
    reference (1 where it is zero), against which round-off and nonlinearity are judged.
    """
    size = state.vector().size
    if not callable(weights):
        _check_weights(weights, size)
    # The dimensions the norm sees: n orthonormal vectors need n of them.
    seen = size if weights is None or callable(weights) else int(np.count_nonzero(np.asarray(weights) > 0))
    if int(n_exponents) != n_exponents or not (1 <= n_exponents <= seen):
        raise ValueError(f"n_exponents must be an integer in [1, {seen}] (the dimensions of the state the norm "
                         f"sees), got {n_exponents!r}")
    try:  # one interval of a copy: the dynamics refuses an interval it cannot step (not whole steps)
        dynamics.advance(state.copy(), interval)
    except ValueError as err:
        raise ValueError(f"renormalisation_interval {interval!r} is not accepted by the dynamics: {err}") from err
    reference = dynamics.advance(state.copy(), transient) if transient > 0 else state.copy()
    x = reference.vector()
    w = _check_weights(weights, x.size, reference)
    if w is not None and np.count_nonzero(w) < n_exponents:
        raise ValueError(f"n_exponents must be in [1, {np.count_nonzero(w)}] (the weighted dimensions of the "
                         f"state), got {n_exponents!r}")
    scale = weighted_norm(x, w) or 1.0
    # Forward differences: round-off ~ eps scale / d0, nonlinearity ~ d0 / scale; their sum
    # is smallest at d0 = sqrt(eps) scale.
    d0 = math.sqrt(np.finfo(float).eps) * scale if perturbation is None else float(perturbation)
    low, high = np.finfo(float).eps / TANGENT_TOLERANCE * scale, TANGENT_TOLERANCE * scale
    if not (math.isfinite(d0) and low <= d0 <= high):
        raise ValueError(f"perturbation must lie in [{low:.3g}, {high:.3g}] (round-off and nonlinearity below "
                         f"{TANGENT_TOLERANCE:g} of the state's weighted size {scale:.3g}), got {perturbation!r}")
    directions = np.random.default_rng(seed).standard_normal((x.size, int(n_exponents)))
    if w is not None:
        directions[w == 0] = 0.0
    basis, _ = _weighted_orthonormal(directions, w)
    return reference, w, d0, scale, basis


def _check_interval_length(mean_log_stretch: np.ndarray, interval: float, d0: float, scale: float) -> None:
    """Refuse an interval over which the finite-difference columns lose their accuracy.

    Over one interval the weakest column shrinks by ``e^min`` and the strongest grows by
    ``e^max`` (``mean_log_stretch``: the mean log stretches so far). Round-off in a
    difference is ``eps * scale``, so the weakest column's relative error is
    ``eps scale / (d0 e^min)``; the second-order (nonlinear) part of the strongest
    displacement, ``(d0 e^max)^2 / scale``, read against the weakest column gives
    ``(d0 / scale) e^(2 max - min)``. Either above :data:`TANGENT_TOLERANCE` refuses the
    interval, naming the longest one both conditions allow at the measured rates.
    """
    lo, hi = float(mean_log_stretch.min()), float(mean_log_stretch.max())
    roundoff = math.log(np.finfo(float).eps * scale / d0)
    nonlinear = math.log(d0 / scale)
    error = math.exp(roundoff - lo) + math.exp(nonlinear + 2 * hi - lo)
    if error <= TANGENT_TOLERANCE:
        return
    limit = math.log(TANGENT_TOLERANCE)
    bounds = [(limit - c) / (rate / interval) for c, rate in ((roundoff, -lo), (nonlinear, 2 * hi - lo)) if rate > 0]
    raise ValueError(
        f"renormalisation_interval {interval!r} is too long for this system: over it the tangent columns stretch "
        f"between e^{lo:.3g} and e^{hi:.3g}, a finite-difference error of {error:.2g} > {TANGENT_TOLERANCE:g}; "
        f"use a renormalisation_interval <= {min(bounds):.3g} (at the rates measured so far)")


def lyapunov_spectrum(
    dynamics: Dynamics,
    state: State,
    n_exponents: int,
    *,
    renormalisation_interval: float,
    n_renormalisations: int,
    perturbation: float | None = None,
    weights: Weights = None,
    transient: float = 0.0,
    alignment: int = 10,
    n_segments: int = 10,
    seed: int = 0,
) -> LyapunovSpectrum:
    """The ``n_exponents`` leading Lyapunov exponents by QR re-orthonormalisation.

    ``n`` tangent vectors, orthonormal in the weighted norm of :func:`weighted_norm`, are
    advanced as finite differences: a twin ``reference + d0 q_j`` per vector, advanced
    with the reference through the :class:`Dynamics` (so any system of the protocols works,
    the wing included; none of the reference systems supplies a tangent map), the columns
    ``(twin_j - reference) / d0`` re-orthonormalised every ``renormalisation_interval`` by
    a QR factorisation in the weighted inner product (:func:`_weighted_orthonormal`); the
    logs of the diagonal of ``R`` accumulate into the exponents. With ``n_exponents=1``
    this is Benettin's method step for step (:func:`benettin_lyapunov`).

    Parameters
    ----------
    n_exponents
        How many exponents, in [1, dimensions the norm sees] (the state's size, or the
        number of non-zero weights).
    renormalisation_interval, n_renormalisations, transient, alignment, n_segments, seed
        As in :func:`benettin_lyapunov`. The interval must be one the dynamics can advance
        (a whole number of steps or iterations: tried on a copy of the start first) and
        short enough that the weakest and strongest tangent columns stay accurate
        (:func:`_check_interval_length`: checked on the alignment renormalisations, and
        on all of them at the end).
    perturbation
        The finite-difference size ``d0`` in the weighted norm. Default
        ``sqrt(eps) * ||reference||_w`` (about 1.5e-8 of the state's size), where the
        round-off error ``eps ||x|| / d0`` of a forward difference equals its
        nonlinearity error ``d0 / ||x||``; it must lie in ``[eps/tol, tol]`` times
        ``||reference||_w`` (tol = :data:`TANGENT_TOLERANCE`).
    weights
        Per-component weights of the norm, as in :func:`benettin_lyapunov` (an array, or a
        function of the reference state).

    Raises
    ------
    ValueError
        For invalid settings, before the tangent integration (an interval too long for
        the system: after the alignment renormalisations).
    FloatingPointError
        If the tangent vectors degenerate (zero or non-finite stretches).
    """
    interval = _check_renormalisation_settings(renormalisation_interval, n_renormalisations, alignment,
                                               transient, n_segments)
    if perturbation is not None and not (np.ndim(perturbation) == 0 and math.isfinite(perturbation)
                                         and perturbation > 0):
        raise ValueError(f"perturbation must be a positive finite size or None, got {perturbation!r}")
    reference, w, d0, scale, basis = _spectrum_start(dynamics, state, n_exponents, interval, transient,
                                                     weights, perturbation, seed)
    total_steps = int(alignment) + int(n_renormalisations)
    log_stretch = np.empty((total_steps, int(n_exponents)))
    for step in range(total_steps):
        x = reference.vector()
        twins = [dynamics.advance(reference.with_vector(x + d0 * basis[:, j]), interval)
                 for j in range(basis.shape[1])]
        reference = dynamics.advance(reference, interval)
        x = reference.vector()
        w = _current_weights(weights, w, x.size, reference)
        columns = np.column_stack([twin.vector() - x for twin in twins]) / d0
        basis, stretch = _weighted_orthonormal(columns, w)
        log_stretch[step] = np.log(stretch)
        if step + 1 == alignment or step + 1 == total_steps:
            _check_interval_length(log_stretch[: step + 1].mean(axis=0), interval, d0, scale)
    averaged = log_stretch[int(alignment):]
    segment_exponents = _segment_exponents(averaged, n_segments, interval)
    std = np.std(segment_exponents, axis=0, ddof=1)
    exponents = averaged.sum(axis=0) / (averaged.shape[0] * interval)
    segment_dimensions = np.array([kaplan_yorke_dimension(e) for e in segment_exponents])
    return LyapunovSpectrum(
        exponents=exponents,
        std=std,
        standard_errors=std / math.sqrt(n_segments),
        kaplan_yorke_dimension=kaplan_yorke_dimension(exponents),
        kaplan_yorke_standard_error=float(np.std(segment_dimensions, ddof=1) / math.sqrt(n_segments)),
        segment_exponents=segment_exponents,
        n_renormalisations=int(n_renormalisations),
        renormalisation_interval=interval,
        perturbation_size=d0,
    )


def lyapunov_dataset(estimates: Sequence[tuple[float, LyapunovEstimate]], *, transient: float,
                     plunge_offset: float) -> xr.Dataset:
    """``(U, estimate)`` pairs as a dataset over ``U`` (m s-1): ``benettin_exponent`` and its
    segment ``benettin_std`` and ``benettin_standard_error`` (1/s), with the settings."""
    if not estimates:
        raise ValueError("estimates must hold at least one (U, estimate) pair")
    pairs = sorted(estimates, key=lambda pair: pair[0])
    U = np.array([float(u) for u, _ in pairs])
    if np.unique(U).size != U.size:
        raise ValueError(f"estimates repeat a speed: {U.tolist()}")

    def column(attribute: str) -> np.ndarray:
        return np.array([float(getattr(e, attribute)) for _, e in pairs])

    ds = xr.Dataset(
        {
            "benettin_exponent": ("U", column("exponent"),
                                  {"units": "s-1", "long_name": "largest Lyapunov exponent (Benettin, renormalised twin)"}),
            "benettin_std": ("U", column("std"),
                             {"units": "s-1", "long_name": "standard deviation of the exponent over the segments"}),
            "benettin_standard_error": ("U", column("standard_error"),
                                        {"units": "s-1", "long_name": "standard error of the exponent (std / sqrt(segments))"}),
            "benettin_interval": ("U", column("renormalisation_interval"),
                                  {"units": "s", "long_name": "time between renormalisations"}),
            "benettin_renormalisations": ("U", column("n_renormalisations"),
                                          {"units": "1", "long_name": "renormalisations averaged"}),
        },
        coords={"U": ("U", U, {"units": "m s-1", "long_name": "free-stream speed"})},
    )
    ds.attrs.update(benettin_transient=float(transient), benettin_transient_units="s",
                    benettin_plunge_offset=float(plunge_offset), benettin_plunge_offset_units="m")
    return ds


# --------------------------------------------------------------------------- twin trajectories

def _separation_dataarray(time: np.ndarray, distance: np.ndarray, time_units: str) -> xr.DataArray:
    return xr.DataArray(
        distance,
        dims="time",
        coords={"time": ("time", time, {"units": time_units, "long_name": "time"})},
        name="separation",
        attrs={"units": "1", "long_name": "weighted distance between twin trajectories"},
    )


def twin_separation(
    dynamics: Dynamics,
    state: State,
    perturbation: float | np.ndarray,
    *,
    duration: float,
    sample_interval: float,
    weights: Weights = None,
    seed: int = 0,
    time_units: str = "s",
) -> xr.DataArray:
    """Separation ``d(t)`` of two trajectories started ``perturbation`` apart, never renormalised.

    This is the paper's Fig. 10 (there ``d0 = 1e-6`` in plunge: pass the offset vector).
    ``perturbation`` is an offset vector (shape of ``state.vector()``) or a size in the
    weighted norm (random direction from ``seed``); ``weights`` as in
    :func:`benettin_lyapunov` (an array, or a function of the reference state). Both trajectories are advanced by
    ``sample_interval`` (s, or iterations) up to ``duration``; the result is a DataArray
    over ``time`` (time since the start, same unit as ``state.time``) in the weighted
    norm (units of the weighted state: 1 when weights are reciprocal scales). Fit the
    exponent with :func:`separation_exponent`. ``time_units`` labels the time
    coordinate (CF ``units``): "s" for the wing, "1" for dimensionless models.
    """
    if not (math.isfinite(sample_interval) and sample_interval > 0):
        raise ValueError(f"sample_interval must be > 0, got {sample_interval!r}")
    if not (math.isfinite(duration) and duration >= sample_interval):
        raise ValueError(f"duration must be >= sample_interval ({sample_interval}), got {duration!r}")
    reference = state.copy()
    size = reference.vector().size
    w = _check_weights(weights, size, reference)
    offset = _initial_offset(perturbation, size, w, seed)
    twin = reference.with_vector(reference.vector() + offset)
    n = int(math.floor(duration / sample_interval + 1e-9))
    time = np.arange(n + 1) * float(sample_interval)
    distance = np.empty(n + 1)
    distance[0] = weighted_norm(offset, w)
    for i in range(1, n + 1):
        reference = dynamics.advance(reference, sample_interval)
        twin = dynamics.advance(twin, sample_interval)
        difference = twin.vector() - reference.vector()
        w = _current_weights(weights, w, difference.size, reference)
        distance[i] = weighted_norm(difference, w)
    return _separation_dataarray(time, distance, time_units)


def run_separation(
    reference: xr.Dataset,
    twin: xr.Dataset,
    variables: Sequence[str] = ("h", "h_dot", "alpha", "alpha_dot"),
    weights: Sequence[float] | None = None,
) -> xr.DataArray:
    """Separation ``d(t)`` between two run datasets on the same time grid (Fig. 10 from two runs).

    ``d(t) = sqrt(sum_i (w_i (x_i^twin - x_i^ref))**2)`` over ``variables`` (default the
    structural state h [m], h_dot [m/s], alpha [rad], alpha_dot [rad/s]; weights 1/unit,
    default 1). The runs must share the time coordinate exactly; only the common span
    before either run failed is used.
    """
    for name in variables:
        for label, ds in (("reference", reference), ("twin", twin)):
            if name not in ds:
                raise ValueError(f"{label} run has no variable {name!r}; it has {sorted(ds.data_vars)}")
    n = min(reference.sizes["time"], twin.sizes["time"])
    t_ref = reference["time"].values[:n]
    t_twin = twin["time"].values[:n]
    if not np.array_equal(t_ref, t_twin):
        raise ValueError("reference and twin must share the same time samples (same dt and start)")
    w = np.ones(len(variables)) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != (len(variables),):
        raise ValueError(f"weights must have one entry per variable ({len(variables)}), got {w.shape}")
    total = np.zeros(n)
    for name, weight in zip(variables, w):
        diff = np.asarray(twin[name].values[:n], dtype=float) - np.asarray(reference[name].values[:n], dtype=float)
        total += (weight * diff) ** 2
    units = reference["time"].attrs.get("units", "s")
    return _separation_dataarray(t_ref - t_ref[0], np.sqrt(total), units)


@dataclass(frozen=True)
class SeparationFit:
    """Exponential growth rate of a separation ``d(t)`` over an automatically found region.

    ``exponent`` (1/s, or 1/iteration) is the least-squares slope of ``ln d`` over
    ``[t_start, t_end]``; ``uncertainty`` its standard error, with the number of
    independent residuals reduced by their integrated autocorrelation time. ``growth`` is
    the fitted rise of ``ln d`` across the region (nepers), ``r_squared`` the fit quality.
    ``exponent`` is NaN, with ``reason`` saying why, when no growth region exists.
    """

    exponent: float
    uncertainty: float
    t_start: float
    t_end: float
    n_points: int
    growth: float
    r_squared: float
    reason: str = ""


def _autocorrelation_time(residual: np.ndarray) -> float:
    """Integrated autocorrelation time (samples) by Geyer's initial positive sequence.

    ``1 + 2 sum rho_k`` over lags up to the first non-positive autocorrelation: white
    residuals give 1, a smooth wiggle about its own width, so the slope's standard error
    is not understated for correlated residuals nor overstated for oscillating ones.
    """
    r = residual - residual.mean()
    variance = float(np.dot(r, r))
    if variance == 0:
        return 1.0
    n = r.size
    spectrum = np.fft.rfft(r, 2 * n)
    rho = np.fft.irfft(spectrum * np.conj(spectrum))[:n] / variance
    positive = np.nonzero(rho[1:] <= 0)[0]
    last = int(positive[0]) if positive.size else n - 1
    return float(max(1.0, 1.0 + 2.0 * rho[1 : last + 1].sum()))


def separation_exponent(
    separation: xr.DataArray,
    *,
    floor_margin: float = 10.0,
    saturation_margin: float = 10.0,
    min_growth: float = 10.0,
) -> SeparationFit:
    """Fit ``ln d(t) = a + lambda t`` over the linear region of ``ln d``, found automatically.

    The region is bounded by levels of ``d``: it ends where ``d`` first reaches
    ``max(d) / saturation_margin`` (saturation at the attractor's size) and starts at the
    last time before that at which ``d`` is still within ``floor_margin`` of its lowest
    value (the initial plateau while the offset aligns with the unstable direction).
    Defaults, one decade from each end, keep both bends out of the fit. If the region
    spans less than ``min_growth`` (factor in d) or fewer than 5 samples, the exponent is
    NaN and ``reason`` says so (e.g. a periodic response, whose separation does not grow
    exponentially).

    ``separation`` is a DataArray over ``time`` (s), e.g. from :func:`twin_separation`
    or :func:`run_separation`.
    """
    for name, value in (("floor_margin", floor_margin), ("saturation_margin", saturation_margin),
                        ("min_growth", min_growth)):
        if not (math.isfinite(value) and value >= 1.0):
            raise ValueError(f"{name} must be a factor >= 1, got {value!r}")
    if separation.ndim != 1 or "time" not in separation.dims:
        raise ValueError("separation must be a 1-D DataArray over 'time'")
    t = np.asarray(separation["time"].values, dtype=float)
    d = np.asarray(separation.values, dtype=float)
    if not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError("separation must be finite and > 0 at every sample")
    nan_fit = dict(exponent=math.nan, uncertainty=math.nan, t_start=math.nan, t_end=math.nan,
                   n_points=0, growth=math.nan, r_squared=math.nan)
    y = np.log(d)
    i_end = int(np.argmax(y >= y.max() - math.log(saturation_margin)))
    if i_end < 4:
        return SeparationFit(**nan_fit, reason="separation saturates at once: no growth region")
    floor = y[: i_end + 1].min()
    low = np.nonzero(y[:i_end] <= floor + math.log(floor_margin))[0]
    i_start = int(low[-1]) if low.size else 0
    ts, ys = t[i_start : i_end + 1], y[i_start : i_end + 1]
    if ys.size < 5 or ys[-1] - ys[0] < math.log(min_growth):
        return SeparationFit(**nan_fit, reason=(
            f"separation grows by less than a factor {min_growth:g} between its floor and "
            "saturation: no exponential-growth region"))
    slope, intercept = np.polyfit(ts, ys, 1)
    residual = ys - (intercept + slope * ts)
    n = ys.size
    n_eff = n / _autocorrelation_time(residual)
    sxx = np.sum((ts - ts.mean()) ** 2)
    sigma2 = np.sum(residual**2) / (n - 2)
    stderr = math.sqrt(sigma2 / sxx * n / max(n_eff, 3.0))
    r_squared = 1.0 - np.sum(residual**2) / np.sum((ys - ys.mean()) ** 2)
    return SeparationFit(
        exponent=float(slope), uncertainty=stderr, t_start=float(ts[0]), t_end=float(ts[-1]),
        n_points=int(n), growth=float(slope * (ts[-1] - ts[0])), r_squared=float(r_squared),
    )


# --------------------------------------------------------------------------- 0-1 test

@dataclass(frozen=True)
class ZeroOneResult:
    """Gottwald-Melbourne 0-1 test: ``K`` near 0 for regular, near 1 for chaotic dynamics.

    ``K`` is the median of the per-frequency correlations ``K_c`` (dimensionless) over the
    frequencies ``c`` (rad per sample).
    """

    K: float
    K_c: np.ndarray = field(repr=False)
    c: np.ndarray = field(repr=False)
    n_points: int = 0


def zero_one_test(
    values: np.ndarray | Sequence[float],
    *,
    n_frequencies: int = 100,
    c_range: tuple[float, float] = (math.pi / 5, 4 * math.pi / 5),
    n_cut_fraction: float = 0.1,
    seed: int = 0,
) -> ZeroOneResult:
    """Gottwald-Melbourne 0-1 test for chaos (correlation method, Gottwald & Melbourne 2009).

    ``values`` is an observable sampled once per Poincare crossing (any unit; not an
    oversampled time series, which reads as regular). For each of ``n_frequencies``
    frequencies ``c`` drawn (reproducibly, from ``seed``) in ``c_range`` (rad/sample; the
    default (pi/5, 4pi/5) keeps away from the resonances at c = 0 and pi that period-1
    and period-2 data would hit), the translation variables
    ``p(n) = sum phi(j) cos(jc)``, ``q(n) = sum phi(j) sin(jc)`` give the mean square
    displacement ``M_c(n)``, for n up to ``n_cut_fraction * N``; the bounded oscillatory
    term ``E[phi]^2 (1 - cos nc) / (1 - cos c)`` is subtracted and ``K_c`` is the
    correlation of the result with ``n``.

    Apply it only after a periodicity check has failed: on exactly periodic data the
    subtracted displacement is round-off and ``K_c`` is meaningless (it can read 1).
    """
    phi = np.asarray(values, dtype=np.float64).ravel()
    if phi.size < 50:
        raise ValueError(f"values must hold at least 50 points for the 0-1 test, got {phi.size}")
    if not np.all(np.isfinite(phi)):
        raise ValueError("values must be finite")
    if int(n_frequencies) != n_frequencies or n_frequencies < 1:
        raise ValueError(f"n_frequencies must be an integer >= 1, got {n_frequencies!r}")
    lo, hi = c_range
    if not (0 < lo < hi < math.pi):
        raise ValueError(f"c_range must satisfy 0 < low < high < pi, got {c_range!r}")
    if not (0 < n_cut_fraction <= 0.5):
        raise ValueError(f"n_cut_fraction must be in (0, 0.5], got {n_cut_fraction!r}")
    n_total = phi.size
    n_cut = max(int(n_total * n_cut_fraction), 3)
    rng = np.random.default_rng(seed)
    cs = np.sort(rng.uniform(lo, hi, int(n_frequencies)))
    j = np.arange(1, n_total + 1)
    lags = np.arange(1, n_cut + 1)
    mean_phi = phi.mean()
    # Only the first n_total - n_cut points start a displacement, so every lag averages
    # over the same number of terms.
    n_avg = n_total - n_cut
    K_c = np.empty(cs.size)
    for i, c in enumerate(cs):
        p = np.cumsum(phi * np.cos(j * c))
        q = np.cumsum(phi * np.sin(j * c))
        msd = np.array([np.mean((p[m : m + n_avg] - p[:n_avg]) ** 2 + (q[m : m + n_avg] - q[:n_avg]) ** 2)
                        for m in lags])
        modified = msd - mean_phi**2 * (1 - np.cos(lags * c)) / (1 - np.cos(c))
        if np.std(modified) == 0:
            K_c[i] = 0.0
        else:
            K_c[i] = np.corrcoef(lags, modified)[0, 1]
    return ZeroOneResult(K=float(np.median(K_c)), K_c=K_c, c=cs, n_points=n_total)
