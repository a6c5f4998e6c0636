"""The comparison with the paper (Ghommem et al. 2012), its values and rules as data.

- ``paper.yaml``                      the paper's numbers, and each result row's claim and verdict rule
- ``explanations.yaml``               what the readings study measured for each row that does not agree
- :mod:`analysis.paper.speeds`        bifurcation speeds read from a time-marched sweep; the sweep
  refinement and lifetimes plans
- :mod:`analysis.paper.evidence`      the twin-separation, Lyapunov and lifetimes tables, the gust
  outcomes, the stability speeds, and their readers
- :mod:`analysis.paper.reproduction`  the reproduction table R1-R14: one function per row, each
  row's verdict by its rule
- :mod:`analysis.paper.table`         the table's rows as CSV and Markdown
- :mod:`analysis.paper.basins`        rows R2 and R8 in the light of the basin maps
- :mod:`analysis.paper.sensitivity`   the readings study: how the paper's speeds move with
  the readings of its figures (``readings.schema.yaml``)
"""
