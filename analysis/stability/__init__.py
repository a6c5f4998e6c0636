"""Stability and continuation, generic (through the :mod:`analysis.dynamics` protocols):

- :mod:`analysis.stability.equilibria`  static problems, pseudo-arclength continuation,
  branch points, branch switching
- :mod:`analysis.stability.linear`      linear stability of a fixed point of a one-step map
  (dense or Arnoldi), bifurcation speeds (:func:`~analysis.stability.linear.locate_crossing`),
  Hopf criticality
- :mod:`analysis.stability.periodic`    periodic orbits by shooting (Newton, Newton--Picard),
  Floquet multipliers, period doublings

The wing's use of them is :mod:`analysis.wing`.
"""
