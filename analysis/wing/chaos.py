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

__all__ = ["structural_weights", "wing_lyapunov"]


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


def wing_lyapunov(params, U: float, *, aero: str = "uvlm", initial_state: Sequence[float] | None = None,
                  transient: float = 5.0, interval: float = 0.1,
                  n_renormalisations: int = 150, plunge_offset: float = 1e-6, alignment: int = 10,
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
    interval = max(1, round(interval / dynamics.dt)) * dynamics.dt
    start = dynamics.initial_state(None if initial_state is None else list(initial_state))
    reference = dynamics.advance(start, transient) if transient > 0 else start
    offset = reference.perturb("h", plunge_offset).vector() - reference.vector()
    return benettin_lyapunov(dynamics, reference, renormalisation_interval=interval,
                             n_renormalisations=n_renormalisations, perturbation=offset,
                             weights=structural_weights, alignment=alignment, n_segments=n_segments)


