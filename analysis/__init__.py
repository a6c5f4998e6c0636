"""Response analysis of run datasets: regimes, LCO peaks, spectra, Poincare sections, chaos.

Modules, one concern each:

- :mod:`analysis.runs`        run validation, status, branch label, time derivatives
- :mod:`analysis.settings`    :class:`AnalysisSettings`, every threshold with unit and default
- :mod:`analysis.transients`  transient cut and settling detection
- :mod:`analysis.poincare`    Hermite-located Poincare sections and peaks
- :mod:`analysis.classify`    fixed point / period-k / period>=k / aperiodic
- :mod:`analysis.spectra`     Hann periodogram / Welch, dominant frequency, line levels in dB
- :mod:`analysis.chaos`       the :class:`~analysis.chaos.State`/:class:`~analysis.chaos.Dynamics`
  protocols, Benettin's Lyapunov exponent, twin-trajectory separation, the 0-1 test
- :mod:`analysis.models`      reference systems (Lorenz, Henon, logistic, tent, Rossler) behind the protocols
- :mod:`analysis.lifetimes`   escape times, survival, escape rate of chaotic transients (generic)
- :mod:`analysis.wing_lifetimes`  the wing adapter of the lifetimes (``python -m analysis lifetimes``)
- :mod:`analysis.response`    one run -> its numbers (:func:`analyse_run`)
- :mod:`analysis.summary`     many run files -> one summary dataset (:func:`summarise_runs`)

Command line: ``python -m analysis --help``. ``analysis`` may use ``solver``'s public
API; ``solver`` never imports ``analysis``.
"""

from .chaos import Dynamics, State, benettin_lyapunov, separation_exponent, twin_separation, zero_one_test
from .classify import Classification, classify_response
from .poincare import lco_amplitudes, poincare_section
from .response import RunAnalysis, analyse_run
from .settings import AnalysisSettings
from .spectra import power_spectrum, spectral_lines
from .summary import run_summary, summarise_runs

__all__ = [
    "AnalysisSettings",
    "Classification",
    "Dynamics",
    "RunAnalysis",
    "State",
    "analyse_run",
    "benettin_lyapunov",
    "classify_response",
    "lco_amplitudes",
    "poincare_section",
    "power_spectrum",
    "run_summary",
    "separation_exponent",
    "spectral_lines",
    "summarise_runs",
    "twin_separation",
    "zero_one_test",
]
