"""Benettin's method on the full UVLM solver state (wing, Hamming history and wake).

The state vector holds the wake nodes and circulations, so the twin trajectory's wake
is perturbed and renormalised with the rest: the code path the chaos diagnostics use at
27 m/s. Here it is checked where the answer is known: at 15 m/s (below the divergence
speed, 19 m/s) the rest state is stable, so the largest exponent must be negative.
"""


import solver
from analysis.response.chaos import benettin_lyapunov
from analysis.wing.chaos import structural_weights


def test_benettin_on_the_uvlm_state_below_divergence_is_negative():
    params = solver.Parameters()
    dynamics = solver.CoupledDynamics(params, U=15.0)
    dt = dynamics.dt
    # Let the wake reach its kept length (160 rows) so the state size is fixed.
    state = dynamics.advance(dynamics.initial_state([0.0, 0.0, 0.0, 0.0]), 170 * dt)
    assert state.vector_layout()[-1][2][0] == params.wake.max_rows
    offset = state.perturb("h", 1e-6).vector() - state.vector()
    estimate = benettin_lyapunov(dynamics, state, renormalisation_interval=20 * dt, n_renormalisations=12,
                                 alignment=2, n_segments=5, perturbation=offset, weights=structural_weights)
    # The first-look runs decay at 15 m/s; the decay rate of the slowest structural mode
    # with aerodynamic damping is O(1) 1/s, so the exponent is clearly negative.
    assert estimate.exponent < -0.1, estimate
