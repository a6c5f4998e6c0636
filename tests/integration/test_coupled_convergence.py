"""Coupled time-step convergence of the LCO at 24 m/s (lattice fixed).

The large symmetric LCO (reached from alpha0 = 0.3 rad) is periodic, so its amplitude
is a well-defined number to converge. docs/studies/first-look.md gives the longer study
(dt_factor 1, 1/2, 1/4 over 10 s: alpha amplitude 0.29435, 0.29220, 0.29158).
"""

import numba
import pytest

from analysis import analyse_run
from solver import Parameters, simulate


@pytest.mark.slow
def test_halving_dt_changes_the_lco_pitch_amplitude_by_less_than_one_percent():
    numba.set_num_threads(1)
    amplitudes = []
    for factor in (0.5, 0.25):  # the default and half of it
        params = Parameters().updated({"numerics.dt_factor": factor})
        ds = simulate(params, U=24.0, t_end=10.0, initial_state=[0.0, 0.0, 0.3, 0.0])
        result = analyse_run(ds)
        assert result.classification.regime == "period-1"
        amplitudes.append(0.5 * (result.amplitudes["alpha_max"] - result.amplitudes["alpha_min"]))
    assert abs(amplitudes[1] - amplitudes[0]) < 0.01 * amplitudes[1], amplitudes
