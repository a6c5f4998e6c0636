"""The two protocols through which the generic analysis talks to a dynamical system.

:class:`State` is a complete, restartable state; :class:`Dynamics` advances one in time.
The reference systems of :mod:`analysis.dynamics.models` implement them, and so does the
coupled-wing solver's ``solver.State`` / ``solver.CoupledDynamics`` (wing, wake and
integrator history), so a code path verified on a reference system is the one the wing
uses. Generic modules (:mod:`analysis.response`, :mod:`analysis.stability`) import these
and nothing of the wing or of the solver's internals.
"""

from __future__ import annotations

from typing import Protocol, TypeVar, runtime_checkable

import numpy as np

__all__ = ["State", "Dynamics"]

StateT = TypeVar("StateT", bound="State")


@runtime_checkable
class State(Protocol):
    """A complete, restartable state of a dynamical system.

    ``time`` is the system time (s for flows, iteration count for maps). ``vector()``
    returns a flat float64 view of the *full* state (for the wing: structure, wake and
    integrator history), used only to measure and to set distances. ``with_vector(v)``
    returns a new state, otherwise identical to this one, whose full state is ``v``
    (same shape as ``vector()``).
    """

    time: float

    def copy(self) -> "State": ...

    def vector(self) -> np.ndarray: ...  # flat float64 view of the full state (for distances)

    def with_vector(self, v: np.ndarray) -> "State": ...  # a new state whose full state is v


@runtime_checkable
class Dynamics(Protocol[StateT]):
    """Something that advances a :class:`State` in time.

    ``advance`` returns a new state and leaves its argument untouched. For flows
    ``duration`` is in seconds (or the system's time unit); for maps it is the number of
    iterations.
    """

    def advance(self, state: StateT, duration: float) -> StateT: ...  # returns a new state


