"""The UVLM behind the aerodynamic-model interface: calibration, strong coupling, failures."""

import json
import subprocess
import sys

import numpy as np
import pytest

from solver import Parameters, simulate
from solver.aero_uvlm import UVLMAero
from solver.calibration import calibrate_elastic_axis, divergence_speed, static_branch


def test_default_elastic_axis_is_the_calibrated_one():
    # The stored default reproduces U_s = 19.0 m/s to 1e-4 c.
    params = Parameters()
    calibrated = calibrate_elastic_axis(params, 19.0)
    assert abs(params.x_ea - calibrated) < 1e-4 * params.chord
    assert divergence_speed(params) == pytest.approx(19.0, rel=1e-4)


def test_divergence_speed_moves_the_right_way_with_the_elastic_axis():
    # Moving the axis aft adds aerodynamic pitch stiffness: divergence comes earlier.
    params = Parameters()
    aft = params.replace(x_ea=params.x_ea + 0.01 * params.chord)
    assert divergence_speed(aft) < divergence_speed(params)
    ahead = params.replace(x_ea=0.158 * params.chord)  # the NATA rig's axis: ahead of the a.c.
    assert divergence_speed(ahead) == float("inf")


def test_linear_static_branch_matches_the_papers_consistency_check():
    # docs/model.md, the paper's results: with U_s = 19 m/s, linear aerodynamics give alpha_s(32) ~ 0.157 rad
    # (q/q_s - 1 = (32/19)^2 - 1, alpha_s^2 = k_alpha0 (q/q_s - 1)/k_alpha2).
    alpha, h = static_branch(Parameters(), 32.0)
    expected = np.sqrt(6.833 * ((32 / 19) ** 2 - 1) / 500)
    assert alpha == pytest.approx(expected, rel=1e-3)
    assert h < 0  # lift up pulls the wing up; h is positive down


def test_calibrate_cli_prints_the_value():
    out = subprocess.run([sys.executable, "-m", "solver", "calibrate", "--divergence-speed", "19.0"],
                         capture_output=True, text=True, check=True)
    result = json.loads(out.stdout)
    assert result["divergence_speed_check"] == pytest.approx(19.0, rel=1e-9)
    assert result["x_ea"] == pytest.approx(Parameters().x_ea, abs=1e-4 * 0.27)


def test_reusing_the_older_wake_rows_within_a_step_is_below_the_corrector_tolerance():
    # The shortcut (older rows' induced velocity held within a step) against
    # recomputing it at every trial state. From the same accepted states along a 0.3 s
    # run at 24 m/s, one step each way: the converged states differ by less than the
    # corrector tolerance (each is only defined to within it), the loads to 1e-6.
    from solver import CoupledDynamics

    params = Parameters()
    tol = params.numerics.corrector_tol
    fast, exact = (CoupledDynamics(params, U=24.0, aero=UVLMAero(params, U=24.0, reuse_wake_velocity=reuse))
                   for reuse in (True, False))
    state = fast.initial_state([0.0, 0.0, 0.01, 0.0])
    for _ in range(6):
        state = fast.advance(state, 35 * fast.dt)
        a, _ = fast.step(state)
        b, _ = exact.step(state)
        assert np.max(np.abs(a.structural - b.structural)) < tol
        lift_a, lift_b = fast.accepted_loads[0], exact.accepted_loads[0]
        assert abs(lift_a - lift_b) < 1e-6 * abs(lift_b) + 1e-9


def test_non_finite_gust_marks_the_run_failed_with_its_time():
    class BadGust:
        def velocity(self, points, t):
            v = np.zeros_like(points)
            if t > 0.05:
                v[:, 0] = np.nan
            return v

    params = Parameters()
    ds = simulate(params, U=24.0, t_end=0.2, aero=UVLMAero(params, U=24.0, gust=BadGust()))
    assert ds.attrs["status"].startswith("failed")
    assert "non-finite" in ds.attrs["status"]
    assert float(ds.time[-1]) <= 0.06


def test_divergence_speed_converges_under_lattice_refinement():
    # One refinement level (twice the panels each way) moves U_s by < 2 %.
    # Measured (docs/studies/first-look.md): 19.000, 19.048, 19.106, 19.145 m/s for 4x14 ... 32x112.
    params = Parameters()
    coarse = divergence_speed(params)
    fine = divergence_speed(params.updated({"lattice.n_chord": 8, "lattice.n_span": 28}))
    assert abs(fine - coarse) / coarse < 0.02


def test_uvlm_at_rest_has_no_continuous_states_and_settles_in_its_full_wake():
    """The UVLM's state at rest is its wake alone (z empty, zero rate); held still for
    settle_steps steps its wake reaches the full max_rows length."""
    params = Parameters().updated({"wake.max_rows": 12, "wake.free_rows": 4})
    model = UVLMAero(params, U=20.0)
    x = np.array([0.0, 0.0, 0.05, 0.0])
    z = model.states_at_rest(0.0, x)
    assert z.shape == (0,)
    assert model.settle_steps == 12 + 40
    for step in range(model.settle_steps):
        t = step * model.dt
        model.begin_step(t)
        assert model.loads(t, x, z)[2].shape == (0,)  # no continuous state rates at all
        model.accept(t, x, z)
    assert model.get_state()["wake_gamma"].shape[0] == 12
    assert UVLMAero.mirror_lower_spectra and UVLMAero.config_sections == ("lattice", "wake")


def test_a_reversed_moment_is_the_uvlm_s_moment_with_its_sign_reversed_and_the_same_lift():
    """load_method.pitching_moment = reversed: at the same trial states the coupled model
    returns the same lift and exactly minus the moment (the UVLM's loads do not depend on
    the accelerations, so the reversal is exact); the steady loads likewise."""
    params = Parameters()
    reversed_params = params.updated({"load_method.pitching_moment": "reversed"})
    models = [UVLMAero(p, U=20.0) for p in (params, reversed_params)]
    for step in range(5):
        t = step * models[0].dt
        x = np.array([0.001 * step, 0.01, 0.02 + 0.005 * step, 0.1])
        (lift, moment, _), (lift_r, moment_r, _) = (model.loads(t, x, np.zeros(0)) for model in models)
        assert lift_r == lift and moment_r == -moment and moment != 0
        for model in models:
            model.accept(t, x, np.zeros(0))
    derived = UVLMAero.steady_loads(params)(0.0, 0.05, 20.0)
    assert UVLMAero.steady_loads(reversed_params)(0.0, 0.05, 20.0) == (derived[0], -derived[1])


@pytest.mark.parametrize("term", ["omitted", "reversed"])
def test_the_dgamma_dt_slip_leaves_the_steady_loads(term):
    """The dG/dt term vanishes in steady flow: the steady loads (and so the calibrated
    axis and the static branches) are the same whatever load_method.circulation_rate_term says."""
    params = Parameters()
    slipped = params.updated({"load_method.circulation_rate_term": term})
    assert UVLMAero.steady_loads(slipped)(0.0, 0.05, 20.0) == UVLMAero.steady_loads(params)(0.0, 0.05, 20.0)
    assert UVLMAero(slipped, U=20.0).vlm.circulation_rate_factor == {"omitted": 0.0, "reversed": -1.0}[term]
