"""The command line, ``python -m analysis <command> ...``: a thin layer that parses options
and calls the analysis (``python -m analysis --help`` lists the commands).

- :mod:`analysis.cli.main`       the parser, the response, chaos, basin and lifetime commands;
  :func:`main` is the entry point
- :mod:`analysis.cli.stability`  ``equilibria``, ``stability``, ``floquet``
- :mod:`analysis.cli.continuation`  ``continue`` (periodic orbits by pseudo-arclength continuation)
- :mod:`analysis.cli.curves`     ``curve``, ``curve-points`` (two-parameter bifurcation curves)
- :mod:`analysis.cli.figures`    ``figure KIND``, ``figures --jobs JOBS.json`` (the figures
  of :mod:`analysis.figures`)
- :mod:`analysis.cli.paper`      ``plan-refinement``, ``plan-lifetimes``, ``lifetimes-table``,
  ``lyapunov-table``, ``reproduce`` (the comparison with the paper, :mod:`analysis.paper`)
- :mod:`analysis.cli.sensitivity`  ``sensitivity-reading``, ``sensitivity`` (the readings
  study, :mod:`analysis.paper.sensitivity`)
"""

from .main import build_parser, main

__all__ = ["build_parser", "main"]
