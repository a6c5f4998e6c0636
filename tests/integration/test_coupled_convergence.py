"""Issue 3 §5: coupled time-step convergence of the LCO at 24 m/s (lattice fixed).

The large symmetric LCO (reached from alpha0 = 0.3 rad) is periodic, so its amplitude
is a well-defined number to converge. docs/first-look.md gives the longer study
(dt_factor 1, 1/2, 1/4 over 10 s, second-order shedding: alpha amplitude 0.29156,
0.29094, 0.29079; plunge 0.05517, 0.05607, 0.05632 m).
"""

import numba
import pytest

from analysis import analyse_run
from solver import Parameters, simulate


@pytest.mark.slow
def test_halving_dt_changes_the_lco_pitch_amplitude_by_less_than_one_percent():
    """The default step (dt_factor 1) against half of it, the wake's lengths kept (rows
    doubled). Issue 3's bound: pitch amplitude within 1 %. The plunge amplitude converges
    more slowly; measured with the second-order shedding (wake.shed_weight 0.5): 1.6 %
    from dt_factor 1 to 0.5, then 0.45 % (docs/first-look.md), where the explicit
    shedding (first order) changes it by 5.2 %. The bound 2.5 % lies between the two, so
    a return to first-order shedding fails it."""
    numba.set_num_threads(1)
    amplitudes = []
    default = Parameters()
    for factor in (1.0, 0.5):  # the default and half of it
        rows = default.numerics.dt_factor / factor
        params = default.updated({"numerics.dt_factor": factor, "wake.free_rows": round(default.wake.free_rows * rows),
                                  "wake.max_rows": round(default.wake.max_rows * rows)})
        ds = simulate(params, U=24.0, t_end=10.0, initial_state=[0.0, 0.0, 0.3, 0.0])
        result = analyse_run(ds)
        assert result.classification.regime == "period-1"
        amplitudes.append([0.5 * (result.amplitudes[f"{v}_max"] - result.amplitudes[f"{v}_min"]) for v in ("alpha", "h")])
    (alpha_default, h_default), (alpha_half, h_half) = amplitudes
    assert abs(alpha_half - alpha_default) < 0.01 * alpha_half, amplitudes
    assert abs(h_half - h_default) < 0.025 * h_half, amplitudes
