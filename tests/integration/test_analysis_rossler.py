"""Classification and the 0-1 test on the Rossler system (a = b = 0.2), known regimes in c.

The Rossler flow turns about the z axis in the x-y plane, once per loop, so every loop
has exactly one maximum of x: the section ``x_dot = 0, x_ddot < 0`` (x maxima) is
crossed once per loop, transversally, and is the same kind of section as the wing's
``alpha_dot = 0, alpha_ddot < 0``, through the same code. The classic ``y = 0, x < 0``
section is checked to give the same answer. Period doublings: c = 2.83 and 3.84, the
next near 4.12, chaos beyond ~4.20 (c = 5.7 is the classic chaotic attractor); so
c = 2.5 -> period-1, 3.5 -> period-2, 4.0 -> period-4, 5.7 -> aperiodic.

The runs start at (1, 1, 0) with no transient cut: the automatic settling detection
must find where each response settles. DOP853 at rtol 1e-10 sampled every 0.05 (about
120 samples per loop) makes interpolation and integration errors ~1e-9, far below the
1e-3 recurrence tolerance.
"""

from __future__ import annotations

import functools

import pytest

from analysis.dynamics.models import rossler_run
from analysis.response.chaos import zero_one_test
from analysis.response.classify import classify_response
from analysis.settings import AnalysisSettings

X_MAXIMA = AnalysisSettings(section_variable="x_dot", section_direction=-1, section_state=("x", "y", "z"))

# Run lengths (dimensionless time, ~5.8 per loop): 100+ loops, and for the 0-1 test at
# least ~250 settled points (|K| on period-2 data shrinks with length: -0.05 at 260
# points, -0.01 at 1000; at c = 5.7, K > 0.98 from 256 points on).
LENGTH = {2.5: 700.0, 3.5: 1600.0, 4.0: 800.0, 5.7: 1800.0}


@functools.lru_cache(maxsize=None)
def _run(c: float):
    return rossler_run(c, t_end=LENGTH[c], dt=0.05)


@pytest.mark.parametrize("c, regime, clusters", [(2.5, "period-1", 1), (3.5, "period-2", 2), (4.0, "period-4", 4)])
def test_periodic_regimes(c, regime, clusters):
    result = classify_response(_run(c), X_MAXIMA)
    assert result.regime == regime
    assert result.n_clusters == clusters
    assert result.settling.criterion == "Poincare recurrence"
    # the start-up transient is detected (not at t = 0) and enough of the run remains
    assert 0.0 < result.settling.time < 0.5 * LENGTH[c]
    # successive loops take ~5.8 time units: the orbit period is k of them
    assert result.period / result.period_number == pytest.approx(5.8, rel=0.03)


def test_chaotic_regime_and_zero_one_test():
    result = classify_response(_run(5.7), X_MAXIMA)
    assert result.regime == "aperiodic"
    assert result.settling.criterion == "running mean"
    assert result.max_period_tested == 64
    assert result.zero_one_K > 0.9


def test_zero_one_test_reads_regular_on_period_two():
    # Only for verification: the classifier never applies the test to periodic data.
    section = classify_response(_run(3.5), X_MAXIMA).settled_section
    assert section.sizes["crossing"] >= 250
    assert zero_one_test(section["x"].values).K < 0.1


def test_classic_section_gives_the_same_regimes():
    # y = 0 crossed downwards (y_dot = x < 0): the x < 0 half-plane section
    y_section = AnalysisSettings(section_variable="y", section_direction=-1, section_state=("x", "z"))
    for c, regime in ((2.5, "period-1"), (4.0, "period-4"), (5.7, "aperiodic")):
        assert classify_response(_run(c), y_section).regime == regime
