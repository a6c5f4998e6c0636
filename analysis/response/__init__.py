"""Response analysis: one run in, numbers out (regime, peaks, spectrum, chaos), and sweeps
of runs into summaries. Generic: it reads run datasets and talks to a system only through
the :mod:`analysis.dynamics` protocols.

- :mod:`analysis.response.runs`        run validation, status, branch label, time derivatives
- :mod:`analysis.response.transients`  transient cut and settling detection
- :mod:`analysis.response.poincare`    Hermite-located Poincare sections and peaks
- :mod:`analysis.response.classify`    fixed point / period-k / period>=k / aperiodic
- :mod:`analysis.response.spectra`     Hann periodogram / Welch, dominant frequency, line levels in dB
- :mod:`analysis.response.damping`     a run's growth/decay rate (:mod:`solver.damping`), the flutter onset from its trend
- :mod:`analysis.response.chaos`       Benettin's Lyapunov exponent, the Lyapunov spectrum and Kaplan-Yorke
  dimension, twin-trajectory separation, the 0-1 test
- :mod:`analysis.response.basin_geometry`  basin entropy, boundary basin entropy, uncertainty exponent
- :mod:`analysis.response.lifetimes`   escape times, survival, escape rate of chaotic transients
- :mod:`analysis.response.response`    one run -> its numbers (:func:`~analysis.response.response.analyse_run`)
- :mod:`analysis.response.summary`     many run files -> one summary dataset
  (:func:`~analysis.response.summary.summarise_runs`)
"""
