"""Generic dynamics: the protocols every analysis method talks through, and systems with
known answers that verify the methods.

- :mod:`analysis.dynamics.protocols`           :class:`State` (complete, restartable) and
  :class:`Dynamics` (advances a state); the wing's ``solver.State`` and
  ``solver.CoupledDynamics`` implement them
- :mod:`analysis.dynamics.models`              reference maps and flows (Lorenz, Henon,
  logistic, tent, Rossler) with published exponents, :class:`~analysis.dynamics.models.VectorState`
- :mod:`analysis.dynamics.bifurcation_models`  small flows with known bifurcations
  (pitchfork, cubic oscillator, Van der Pol type, Rossler's period doublings)

Nothing here imports the wing or the solver.
"""

from .protocols import Dynamics, State

__all__ = ["Dynamics", "State"]
