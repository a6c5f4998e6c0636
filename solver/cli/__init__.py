"""The command line, ``python -m solver <command> ...``: a thin layer that parses options
and calls the solver (``python -m solver --help`` lists the commands).

- :mod:`solver.cli.main`       the parser and :func:`main`, the entry point; the runner
  :func:`run`, ``--threads`` and :func:`output_path`, shared with ``python -m analysis``
- :mod:`solver.cli.uvlm`       ``polar``, ``prescribed``: the UVLM on its own
- :mod:`solver.cli.simulate`   ``simulate``: one run of the coupled wing
- :mod:`solver.cli.batch`      ``simulate-batch``: every run of a run manifest in one process
- :mod:`solver.cli.mirror`     ``mirror``: a run file's mirror image
- :mod:`solver.cli.calibrate`  ``calibrate``: x_ea and the density on the paper's static results
"""

from .main import build_parser, main, output_path, run

__all__ = ["build_parser", "main", "output_path", "run"]
