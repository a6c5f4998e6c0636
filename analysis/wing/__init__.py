"""The wing adapters: the coupled wing (``solver``'s public API) put through the generic
analysis of :mod:`analysis.response` and :mod:`analysis.stability`.

- :mod:`analysis.wing.equilibria`  steady loads, the static residual, the continued branches
- :mod:`analysis.wing.stability`   the one-step map, equilibria as its fixed points, spectra,
  bifurcation speeds, the equilibria dataset
- :mod:`analysis.wing.orbits`      LCOs by shooting on the stepped period map, period doublings
- :mod:`analysis.wing.chaos`       Benettin's exponent of the wing, its structural distance
- :mod:`analysis.wing.lifetimes`   lifetimes of the wing's chaotic transients
- :mod:`analysis.wing.basins`      basin maps of the attractors over initial conditions
- :mod:`analysis.wing.reference`   reference wings with known answers (Lee, Price & Wong)
"""
