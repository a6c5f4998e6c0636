"""The wing's chaos diagnostics: Benettin's exponent of the coupled wing and its distance.

The generic methods (:func:`analysis.response.chaos.benettin_lyapunov` and the weighted
norm) see the wing only through the :class:`analysis.dynamics.State` /
:class:`analysis.dynamics.Dynamics` protocols, which ``solver.State`` and
``solver.CoupledDynamics`` implement; this module chooses the wing's state, offset and
distance.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from solver import CoupledDynamics

from ..response.chaos import LyapunovEstimate, LyapunovSpectrum, benettin_lyapunov, lyapunov_spectrum
from ..response.lifetimes import SurvivorLyapunov, survivor_lyapunov

__all__ = ["structural_weights", "renormalisation_interval", "plunge_perturbation", "wing_lyapunov",
           "wing_survivor_lyapunov", "wing_lyapunov_spectrum", "ALIGNMENT", "STRUCTURAL_DIMENSIONS",
           "SPECTRUM_PERTURBATION", "CORRECTOR_MARGIN"]

#: Renormalisations of a wing Benettin run before averaging starts (part of its window): the
#: separation turns onto the most expanding direction within a few e-folding times.
ALIGNMENT = 10


def structural_weights(state) -> np.ndarray:
    """Weights of the solver ``State`` that count only its current structural value ``y(i)``
    (h, h_dot, alpha, alpha_dot with weight 1, SI units). The Hamming history and the wake
    are perturbed and renormalised with the rest but do not enter the distance, so the
    distance means the same thing whatever the length of the wake."""
    weights = np.zeros(state.vector().size)
    for name, block, _ in state.vector_layout():
        if name == "history.y":
            weights[block.start:block.start + 4] = 1.0
    return weights


def renormalisation_interval(dynamics: CoupledDynamics, interval: float, plunge_offset: float) -> float:
    """``interval`` (s) rounded to whole time steps of ``dynamics`` (at least one), after
    checking it and the twin's ``plunge_offset`` (m) are finite and > 0."""
    for name, value in (("interval", interval), ("plunge_offset", plunge_offset)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0; got {value!r}")
    return max(1, round(interval / dynamics.dt)) * dynamics.dt


def plunge_perturbation(state, plunge_offset: float) -> np.ndarray:
    """The twin's offset from ``state`` as a state vector: the plunge larger by ``plunge_offset``
    (m), as the paper's Fig. 10, and nothing else. States with the same layout (the same
    wake length) get the same vector."""
    return state.perturb("h", plunge_offset).vector() - state.vector()


def wing_lyapunov(params, U: float, *, aero: str = "uvlm", initial_state: Sequence[float] | None = None,
                  transient: float = 5.0, interval: float = 0.1,
                  n_renormalisations: int = 150, plunge_offset: float = 1e-6, alignment: int = ALIGNMENT,
                  n_segments: int = 10) -> LyapunovEstimate:
    """Largest Lyapunov exponent (1/s) of the coupled wing at ``U`` (m/s) by Benettin's method.

    The reference starts from ``initial_state`` ([h, h_dot, alpha, alpha_dot] in SI units;
    default the config's default initial condition) and is marched ``transient`` seconds
    (onto its attractor); the twin is the reference with its plunge larger by
    ``plunge_offset`` (m, as the paper's Fig. 10), every renormalisation pulls the whole twin
    state (wing, Hamming history and wake) back along the separation to that size, every
    ``interval`` seconds; distance by :func:`structural_weights`. The run's own numerics
    (time step, corrector) are used, so the exponent is that of the runs of the sweep.
    ``transient`` and ``interval`` are rounded to whole time steps (``interval`` to at least
    one); the estimate records the interval used.
    """
    if not (math.isfinite(transient) and transient >= 0):
        raise ValueError(f"transient must be a finite number >= 0; got {transient!r}")
    for name, value in (("interval", interval), ("plunge_offset", plunge_offset)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0; got {value!r}")
    dynamics = CoupledDynamics(params, U=U, aero=aero)
    transient = round(transient / dynamics.dt) * dynamics.dt
    interval = renormalisation_interval(dynamics, interval, plunge_offset)
    start = dynamics.initial_state(None if initial_state is None else list(initial_state))
    reference = dynamics.advance(start, transient) if transient > 0 else start
    return benettin_lyapunov(dynamics, reference, renormalisation_interval=interval,
                             n_renormalisations=n_renormalisations,
                             perturbation=plunge_perturbation(reference, plunge_offset),
                             weights=structural_weights, alignment=alignment, n_segments=n_segments)


def wing_survivor_lyapunov(dynamics: CoupledDynamics, starts: Sequence, *, interval: float = 0.1,
                           n_renormalisations: int = 100, plunge_offset: float = 1e-6,
                           alignment: int = ALIGNMENT, n_segments: int = 10) -> SurvivorLyapunov:
    """Benettin's exponent (1/s) on wing trajectories known to stay aperiodic through the window.

    ``starts`` are states of ``dynamics`` (the same time and wake length, so one plunge
    offset vector serves all) whose own runs were still aperiodic ``(alignment +
    n_renormalisations) * interval`` seconds after the start: the caller selected them
    (:func:`analysis.wing.lifetimes.wing_lifetimes` does, on the lifetime runs, which are
    these very trajectories: the same start, the same dynamics). Each is the reference of
    one renormalised twin as in :func:`wing_lyapunov`, with no transient (the starts are on
    the aperiodic set already); the result is the survivors' mean and its standard error
    (:func:`analysis.response.lifetimes.survivor_lyapunov`). ``interval`` is rounded to whole
    time steps (at least one).
    """
    if not starts:
        raise ValueError("wing_survivor_lyapunov needs at least one start")
    return survivor_lyapunov(dynamics, list(starts), None,
                             renormalisation_interval=renormalisation_interval(dynamics, interval, plunge_offset),
                             n_renormalisations=n_renormalisations, alignment=alignment, n_segments=n_segments,
                             perturbation=plunge_perturbation(starts[0], plunge_offset), weights=structural_weights)




#: Components of the wing's state the structural norm sees (h, h_dot, alpha, alpha_dot): the
#: most exponents :func:`wing_lyapunov_spectrum` can separate.
STRUCTURAL_DIMENSIONS = 4

#: The spectrum's finite-difference size d0 in the structural norm (m, m/s, rad, rad/s with
#: weight 1): three decades above the corrector tolerance (1e-9, absolute, every component),
#: so a corrector that stops one iteration earlier or later on a twin than on the reference
#: moves a tangent column by at most 1e-3 of its size; five decades below the attractor's
#: size (~0.1-1), so the columns stay linear over an interval.
SPECTRUM_PERTURBATION = 1e-6

#: The smallest ratio of d0 to the corrector tolerance accepted: below it a tangent column is
#: the corrector's stopping error as much as it is the twin's separation.
CORRECTOR_MARGIN = 100.0


def wing_lyapunov_spectrum(params, U: float, n_exponents: int, *, aero: str = "uvlm",
                           initial_state: Sequence[float] | None = None, transient: float = 5.0,
                           interval: float = 0.1, n_renormalisations: int = 150,
                           perturbation: float = SPECTRUM_PERTURBATION, alignment: int = ALIGNMENT,
                           n_segments: int = 10, seed: int = 0) -> LyapunovSpectrum:
    """The ``n_exponents`` leading Lyapunov exponents (1/s) of the coupled wing at ``U`` (m/s).

    :func:`analysis.response.chaos.lyapunov_spectrum` on ``solver.CoupledDynamics``: the
    reference starts as in :func:`wing_lyapunov` (``initial_state`` [h, h_dot, alpha,
    alpha_dot] in SI units, marched ``transient`` seconds onto its attractor); one twin per
    exponent, ``perturbation`` (d0) apart along its tangent vector; every ``interval``
    seconds the twins' differences (the whole state: wing, Hamming history and wake) are
    re-orthonormalised by QR in the norm of :func:`structural_weights`. That norm sees the
    four structural components only (the wake's length changes and its circulations carry
    no unit common to the wing's), so at most :data:`STRUCTURAL_DIMENSIONS` exponents: the
    wake is perturbed and carried with every twin and shapes the exponents, it just does
    not enter the volumes measured. The starting tangent vectors are random (``seed``) in
    the structural components; the run's own numerics (time step, corrector) are used.

    ``transient`` and ``interval`` are rounded to whole time steps, as in
    :func:`wing_lyapunov`; the result records the interval used. ``perturbation`` must stand
    :data:`CORRECTOR_MARGIN` times above the corrector tolerance (``numerics.corrector_tol``)
    and at most 1e-3 of the state's structural size (checked by ``lyapunov_spectrum``).

    Raises
    ------
    ValueError
        Before any integration: ``n_exponents`` outside [1, 4]; ``interval`` not finite,
        <= 0 or shorter than half a time step; ``perturbation`` too close to the corrector
        tolerance; and (from ``lyapunov_spectrum``, after the alignment renormalisations) an
        interval too long for the finite differences to stay accurate.
    """
    if isinstance(n_exponents, bool) or int(n_exponents) != n_exponents or \
            not 1 <= n_exponents <= STRUCTURAL_DIMENSIONS:
        raise ValueError(f"n_exponents must be an integer in [1, {STRUCTURAL_DIMENSIONS}] (h, h_dot, alpha, "
                         f"alpha_dot: the components the structural norm sees), got {n_exponents!r}")
    if not (math.isfinite(transient) and transient >= 0):
        raise ValueError(f"transient must be a finite number >= 0; got {transient!r}")
    if not (math.isfinite(interval) and interval > 0):
        raise ValueError(f"interval must be a finite number > 0 s; got {interval!r}")
    if not (isinstance(perturbation, (int, float)) and math.isfinite(perturbation) and perturbation > 0):
        raise ValueError(f"perturbation must be a finite number > 0; got {perturbation!r}")
    dynamics = CoupledDynamics(params, U=U, aero=aero)
    steps = round(interval / dynamics.dt)
    if steps < 1:
        raise ValueError(f"interval = {interval!r} s is too short: it must be at least one time step "
                         f"dt = {dynamics.dt:.6g} s at U = {U:g} m/s")
    tolerance = params.numerics.corrector_tol
    if perturbation < CORRECTOR_MARGIN * tolerance * (1 - 1e-12):  # 1e-7 is 100 x 1e-9 up to round-off
        raise ValueError(f"perturbation = {perturbation!r} must be >= {CORRECTOR_MARGIN:g} x the corrector tolerance "
                         f"numerics.corrector_tol = {tolerance:g}, so the tangent columns are not its stopping error")
    start = dynamics.initial_state(None if initial_state is None else list(initial_state))
    try:
        return lyapunov_spectrum(dynamics, start, int(n_exponents), renormalisation_interval=steps * dynamics.dt,
                                 n_renormalisations=n_renormalisations, perturbation=float(perturbation),
                                 weights=structural_weights, transient=round(transient / dynamics.dt) * dynamics.dt,
                                 alignment=alignment, n_segments=n_segments, seed=seed)
    except ValueError as err:  # name this function's arguments, not lyapunov_spectrum's
        message = str(err).replace("a renormalisation_interval", "an interval")
        raise ValueError(message.replace("renormalisation_interval", "interval")) from err
