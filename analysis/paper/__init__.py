"""The comparison with the paper (Ghommem et al. 2012), its values as data.

- ``paper.yaml``                      the paper's numbers (MODEL.md section 6)
- :mod:`analysis.paper.reproduction`  the reproduction table R1-R14, the sweep refinement
  and lifetimes plans, the Lyapunov and lifetimes tables
- :mod:`analysis.paper.basins`        rows R2 and R8 in the light of the basin maps
- :mod:`analysis.paper.sensitivity`   the readings study: how the paper's speeds move with
  the readings of its figures (``readings.schema.yaml``)
"""
