"""Analysis of the wing's runs and of its dynamics, in subpackages by concern.

- :mod:`analysis.settings`   :class:`AnalysisSettings`, built from ``settings.schema.yaml``
  (every threshold with type, default, unit, range and reason)
- :mod:`analysis.dynamics`   the :class:`~analysis.dynamics.State` / :class:`~analysis.dynamics.Dynamics`
  protocols and reference systems with known answers
- :mod:`analysis.response`   one run in, numbers out: transients, Poincare sections,
  classification, spectra, chaos diagnostics, lifetimes; summaries of sweeps
- :mod:`analysis.stability`  equilibria and continuation, linear stability, periodic orbits
- :mod:`analysis.wing`       the one home of the wing adapters (the coupled solver through
  the generic methods above)
- :mod:`analysis.paper`      the comparison with the paper, its values as data (``paper.yaml``)
- :mod:`analysis.figures`    the workflow's figures
- :mod:`analysis.cli`        the command line, ``python -m analysis --help``

Layers run one way: ``dynamics`` <- ``response``, ``stability`` (generic: they import
only the protocols) <- ``wing`` <- ``paper``, ``figures`` <- ``cli``. ``analysis`` may use
``solver``'s public API; ``solver`` never imports ``analysis`` (tests/unit/test_layout.py).
"""

from .response.response import RunAnalysis, analyse_run
from .settings import AnalysisSettings

__all__ = ["AnalysisSettings", "RunAnalysis", "analyse_run"]
