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

from ..response.chaos import LyapunovEstimate, benettin_lyapunov
from ..response.lifetimes import SurvivorLyapunov, survivor_lyapunov

__all__ = ["structural_weights", "renormalisation_interval", "plunge_perturbation", "wing_lyapunov",
           "wing_survivor_lyapunov", "ALIGNMENT"]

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


