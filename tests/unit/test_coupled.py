"""The coupled run (solver.coupled): run datasets, State, checkpoint/restore, failure, cross-model check."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from solver import (
    CoupledDynamics,
    OneMinusCosineGust,
    Parameters,
    State,
    simulate,
    strip_eigenvalues,
    strip_stability_boundary,
)
from solver.aero import AerodynamicModel

U = 16.0
PARAMS = Parameters()
VARIABLES = ("h", "h_dot", "alpha", "alpha_dot", "lift", "moment", "CL", "CM", "corrector_iterations")


@pytest.fixture(scope="module")
def run():
    return simulate(PARAMS, U=U, t_end=1.0, aero="strip", initial_state=[0.001, 0.0, 0.02, 0.0], command="test")


def test_dataset_layout(run):
    ds = run
    assert set(ds.data_vars) == set(VARIABLES)
    assert list(ds.dims) == ["time"]
    for name in ("U", "gust_amplitude", "k_alpha2"):
        assert ds[name].ndim == 0
    assert float(ds.U) == U and float(ds.gust_amplitude) == 0.0 and float(ds.k_alpha2) == 500.0
    for name in ds.variables:
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"], name
    assert ds.h.attrs["units"] == "m" and ds.moment.attrs["units"] == "N m" and ds.time.attrs["units"] == "s"
    attrs = ds.attrs
    assert attrs["status"] == "ok" and attrs["Conventions"] == "CF-1.10"
    assert attrs["command"] == "test" and "git_commit" in attrs and "solver_version" in attrs
    # every parameter, setting and the initial condition, flat and as JSON
    for key in ("rho", "chord", "span", "x_ea", "x_alpha", "m_wing", "m_total", "I_alpha", "c_h", "c_alpha",
                "k_h0", "k_alpha0", "k_alpha2", "numerics.dt_factor", "numerics.corrector_tol",
                "numerics.corrector_max_iter", "strip.lift_slope", "lattice.n_chord", "wake.free_rows",
                "initial_state.alpha", "gust.amplitude", "t_end", "aero"):
        assert key in attrs, key
    assert attrs["initial_state.alpha"] == 0.02 and attrs["aero_model"] == "strip"
    assert json.loads(attrs["parameters"])["initial_state"]["h"] == 0.001
    dt = PARAMS.time_step(U)
    assert attrs["dt"] == dt
    np.testing.assert_array_equal(ds.time.values, np.arange(ds.sizes["time"]) * dt)
    assert ds.time.values[-1] <= 1.0 < ds.time.values[-1] + dt
    # 0 at the start and in the three RK4 start-up steps (no corrector), >= 1 after
    assert np.all(ds.corrector_iterations.values[:4] == 0) and ds.corrector_iterations.values[4:].min() >= 1
    # coefficients
    q_area = 0.5 * PARAMS.rho * U**2 * PARAMS.area
    np.testing.assert_allclose(ds.CL.values, ds.lift.values / q_area, rtol=1e-15)
    np.testing.assert_allclose(ds.CM.values, ds.moment.values / (q_area * PARAMS.chord), rtol=1e-15)


def test_run_file_round_trip(run, tmp_path):
    import xarray as xr

    from solver.coupled import write_run

    path = write_run(run, tmp_path / "r.nc")
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back.alpha.values, run.alpha.values)
        np.testing.assert_array_equal(back.time.values, run.time.values)
        assert back.attrs["status"] == "ok" and back.alpha.attrs["units"] == "rad"


def test_restored_run_continues_bit_identically(tmp_path):
    """Checkpoint half-way, resume: every sample equals the uninterrupted run's exactly."""
    common = dict(U=U, aero="strip", initial_state=[0.0, 0.0, 0.03, 0.0])
    full = simulate(PARAMS, t_end=0.8, **common)
    simulate(PARAMS, t_end=0.37, checkpoint=tmp_path / "c.npz", **common)
    resumed = simulate(PARAMS, U=U, aero="strip", t_end=0.8, resume=tmp_path / "c.npz")
    assert resumed.sizes == full.sizes
    for name in VARIABLES:
        np.testing.assert_array_equal(resumed[name].values, full[name].values, err_msg=name)
    assert resumed.attrs["status"] == "ok"
    with pytest.raises(ValueError, match="k_alpha2"):
        simulate(PARAMS.replace(k_alpha2=300.0), U=U, aero="strip", t_end=0.8, resume=tmp_path / "c.npz")


def test_state_protocol_advance_copy_vector_perturb(tmp_path):
    dyn = CoupledDynamics(PARAMS, U=U, aero="strip")
    s0 = dyn.initial_state([0.0, 0.0, 0.02, 0.0])
    assert s0.time == 0.0 and s0.step == 0
    n1, n2 = 40, 25
    a = dyn.advance(dyn.advance(s0, n1 * dyn.dt), n2 * dyn.dt)
    b = dyn.advance(s0, (n1 + n2) * dyn.dt)
    np.testing.assert_array_equal(a.vector(), b.vector())
    assert a.time == b.time == s0.time + (n1 + n2) * dyn.dt
    assert s0.step == 0  # advance does not change its input
    # save / load is exact
    path = a.save(tmp_path / "s.npz")
    c = State.load(path)
    np.testing.assert_array_equal(c.vector(), a.vector())
    np.testing.assert_array_equal(dyn.advance(c, 10 * dyn.dt).vector(), dyn.advance(a, 10 * dyn.dt).vector())
    # copy is deep
    d = a.copy()
    d.history.y[0, 0] += 1.0
    assert a.history.y[0, 0] != d.history.y[0, 0]
    # vector / with_vector round trip, and perturb moves one component by its size
    v = a.vector()
    np.testing.assert_array_equal(a.with_vector(v).vector(), v)
    p = a.perturb("h", 1e-6)
    diff = p.vector() - v
    assert np.count_nonzero(diff) == 1 and diff[0] == pytest.approx(1e-6, rel=1e-9)
    np.testing.assert_array_equal(p.structural[1:], a.structural[1:])
    assert np.linalg.norm(dyn.advance(p, 50 * dyn.dt).vector()[:4] - dyn.advance(a, 50 * dyn.dt).vector()[:4]) > 0
    with pytest.raises(ValueError, match="component"):
        a.perturb("theta", 1e-6)
    with pytest.raises(ValueError, match="length"):
        a.with_vector(v[:-1])
    with pytest.raises(ValueError, match="whole number"):
        dyn.advance(a, 0.5 * dyn.dt)


def test_continuing_from_a_state_gives_the_rest_of_the_run():
    common = dict(U=U, aero="strip")
    full = simulate(PARAMS, t_end=0.5, initial_state=[0.0, 0.0, 0.02, 0.0], **common)
    dyn = CoupledDynamics(PARAMS, **common)
    mid = dyn.advance(dyn.initial_state([0.0, 0.0, 0.02, 0.0]), 50 * dyn.dt)
    rest = simulate(PARAMS, t_end=0.5, initial_state=mid, **common)
    np.testing.assert_array_equal(rest.alpha.values, full.alpha.values[51:])
    np.testing.assert_array_equal(rest.time.values, full.time.values[51:])


def test_corrector_failure_marks_the_run_failed_with_its_time():
    """One corrector iteration can never meet a 1e-15 tolerance on a moving wing: the
    first corrected step fails (step 4 after the RK4 start-up, which has no corrector),
    and the dataset says so (and holds only the samples before it)."""
    params = PARAMS.updated({"numerics.corrector_max_iter": 1, "numerics.corrector_tol": 1e-15})
    ds = simulate(params, U=U, t_end=0.5, aero="strip", initial_state=[0.0, 0.0, 0.02, 0.0])
    dt = params.time_step(U)
    assert ds.attrs["status"] == f"failed: corrector did not converge at t={4 * dt:.6g} s"
    assert ds.sizes["time"] == 4


def test_gust_acts_only_after_its_front_reaches_the_wing():
    front = 0.3
    gust = OneMinusCosineGust(amplitude=0.1, front_time=front, U=U)
    common = dict(U=U, t_end=0.6, aero="strip", initial_state=[0.0, 0.0, 0.01, 0.0])
    calm = simulate(PARAMS, **common)
    gusty = simulate(PARAMS, gust=gust, **common)
    t = calm.time.values
    before = t <= front + 0.25 * PARAMS.chord / U  # the strip model sees the gust at c/4
    np.testing.assert_array_equal(gusty.lift.values[before], calm.lift.values[before])
    # the gust lasts wavelength/U = 6.8 ms, 1.6 steps, so at least one step samples the
    # gust between 20 % and 80 % of its length, where 1 - cos >= 0.35: V^2 rises by >= 7 %
    # there. Expect a kick of more than 5 % of the lift, then a lasting change of the motion.
    after = np.abs(gusty.lift.values[~before] - calm.lift.values[~before])
    assert after.max() > 0.05 * np.abs(calm.lift.values[~before][:3]).max() and np.all(after > 0)
    assert float(gusty.gust_amplitude) == 0.1 and gusty.attrs["gust.front_time"] == front


def test_bad_arguments_are_refused_before_any_work():
    with pytest.raises(ValueError, match="'U'"):
        simulate(PARAMS, U=-1.0, t_end=1.0, aero="strip")
    with pytest.raises(ValueError, match="'t_end'"):
        simulate(PARAMS, U=U, t_end=float("nan"), aero="strip")
    with pytest.raises(ValueError, match="aero"):
        simulate(PARAMS, U=U, t_end=1.0, aero="panel")
    with pytest.raises(ValueError, match="gust.U"):
        simulate(PARAMS, U=U, t_end=1.0, aero="strip", gust=OneMinusCosineGust(amplitude=0.1, U=2 * U))
    with pytest.raises(ValueError, match="4 components"):
        simulate(PARAMS, U=U, t_end=1.0, aero="strip", initial_state=[0.0, 0.1])
    with pytest.raises(ValueError, match="dt"):
        other = CoupledDynamics(PARAMS, U=U + 1, aero="strip").initial_state()
        simulate(PARAMS, U=U, t_end=1.0, aero="strip", initial_state=other)


def test_custom_model_gets_the_documented_call_sequence():
    """begin_step once per level, loads at trial states, accept once with the final state."""

    class Spy(AerodynamicModel):
        name = "spy"

        def __init__(self):
            self.log = []

        def begin_step(self, t_new):
            self.log.append(("begin", t_new))

        def loads(self, t, x, z):
            self.log.append(("loads", t))
            return -10.0 * x[2], 0.0, np.zeros(0)

        def accept(self, t, x, z):
            self.log.append(("accept", t))

    spy = Spy()
    ds = simulate(PARAMS, U=U, t_end=5 * PARAMS.time_step(U), aero=spy, initial_state=[0, 0, 0.01, 0])
    kinds = [e[0] for e in spy.log]
    assert kinds.count("begin") == kinds.count("accept") == ds.sizes["time"] == 6
    assert ds.attrs["aero_model"] == "spy"
    # iterations + 1 per level, and RK4's three stages in each of the three start-up steps
    assert kinds.count("loads") == int(ds.corrector_iterations.sum()) + 6 + 3 * 3


def _growth_rate(ds) -> float:
    """Growth rate (1/s) of the pitch oscillation: slope of log(peak) after the
    transient (t > 4 s), peaks refined by a parabola through 3 samples."""
    t, s = ds.time.values, ds.alpha.values
    i = np.nonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]))[0] + 1
    y0, y1, y2 = s[i - 1], s[i], s[i + 1]
    shift = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    t_peak, peak = t[i] + shift * (t[1] - t[0]), y1 - 0.25 * (y0 - y2) * shift
    late = t_peak > 4.0
    return float(np.polyfit(t_peak[late], np.log(peak[late]), 1)[0])


def test_coupled_code_reproduces_the_strip_model_flutter_speed():
    """Cross-model check: the strip model's flutter speed from its own
    eigenvalues vs the speed at which the coupled time marching's pitch oscillation stops
    decaying (growth rates at 0.99 and 1.01 U_F, interpolated linearly). Small initial
    pitch (1e-4 rad) keeps the cubic spring's effect ~1e-6. Requirement: 0.5 %; the
    interpolation error of a smooth growth rate over +-1 % is ~1e-4 of U_F."""
    # x_ea = c/4: the strip model then flutters (with the calibrated axis it diverges first).
    params = PARAMS.replace(x_ea=0.25 * PARAMS.chord)
    boundary = strip_stability_boundary(params)
    assert boundary.kind == "flutter"
    speeds = np.array([0.99, 1.01]) * boundary.speed
    rates = []
    for speed in speeds:
        ds = simulate(params, U=speed, t_end=10.0, aero="strip", initial_state=[0.0, 0.0, 1e-4, 0.0])
        rates.append(_growth_rate(ds))
        # and the rate itself is the eigenvalue's real part (decay of the other modes is fast)
        assert rates[-1] == pytest.approx(strip_eigenvalues(params, speed).real.max(), abs=2e-3)
    assert rates[0] < 0 < rates[1]
    coupled_speed = speeds[0] - rates[0] * (speeds[1] - speeds[0]) / (rates[1] - rates[0])
    print(f"flutter speed: model {boundary.speed:.5f} m/s, coupled {coupled_speed:.5f} m/s, "
          f"difference {coupled_speed / boundary.speed - 1:.2e}")
    assert coupled_speed == pytest.approx(boundary.speed, rel=5e-3)


# ----------------------------------------------------------------------------- the model registry
def test_registry_refuses_an_unknown_model_naming_the_valid_ones():
    from solver.coupled import AERO_MODELS, aero_model_type, make_aero_model

    for call in (lambda: make_aero_model("panel", PARAMS, U=U), lambda: aero_model_type("panel"),
                 lambda: CoupledDynamics(PARAMS, U=U, aero="panel")):
        with pytest.raises(ValueError, match="aero must be one of uvlm, strip, none .*'panel'"):
            call()
    # the registry and the config schema's `aero` values are the same names
    from solver.parameters import config_schema
    assert list(AERO_MODELS) == config_schema()["properties"]["aero"]["enum"]
    assert all(AERO_MODELS[name].name == name for name in AERO_MODELS)


@pytest.mark.parametrize("name", ["uvlm", "strip", "none"])
def test_every_registered_model_implements_the_interface(name):
    """Steady loads finite and odd in alpha (the flat wing), states at rest with zero rate,
    settle steps positive, its config sections in the schema."""
    from solver.coupled import AERO_MODELS, make_aero_model
    from solver.parameters import config_schema

    model = make_aero_model(name, PARAMS, U=U)
    assert type(model) is AERO_MODELS[name] and isinstance(model, AerodynamicModel)
    loads = type(model).steady_loads(PARAMS)
    lift, moment = loads(0.0, 0.05, U)
    mirrored = loads(0.0, -0.05, U)
    assert np.all(np.isfinite([lift, moment]))
    # a flat wing's steady loads are odd in alpha; the strip's exactly, the UVLM's to its solve's round-off
    assert mirrored == pytest.approx((-lift, -moment), rel=1e-12, abs=1e-12)
    if name != "none":
        assert lift > 0  # nose up lifts
    x = np.array([0.002, 0.0, 0.05, 0.0])
    model.begin_step(0.0)
    z = model.states_at_rest(0.0, x)
    assert z.shape == (model.n_states,)
    rate = model.loads(0.0, x, z)[2]
    # Newton stops at |dz/dt| < 1e-14 max(1, |z|); |z| ~ U alpha / beta ~ 10 m/s here
    assert np.all(np.abs(rate) <= 1e-13 * max(1.0, float(np.max(np.abs(z), initial=0.0))))
    assert isinstance(model.settle_steps, int) and model.settle_steps >= 4
    assert set(model.config_sections) <= set(config_schema()["properties"])


def test_state_at_rest_is_the_clamped_wing_with_a_full_hamming_history():
    """CoupledDynamics.state_at_rest: four equal rows, f the right-hand side at rest; the strip
    wing put at rest on its nose-up static equilibrium past divergence (16.66 m/s) stays there."""
    U_past = 18.0
    dynamics = CoupledDynamics(PARAMS, U=U_past, aero="strip")
    assert PARAMS.k_h[1:] == (0.0,) * 4 and PARAMS.k_alpha[1] == PARAMS.k_alpha[3] == PARAMS.k_alpha[4] == 0.0
    lift_slope, moment_slope = type(dynamics.aero).steady_loads(PARAMS)(0.0, 1.0, U_past)  # linear in alpha
    alpha = math.sqrt((moment_slope - PARAMS.k_alpha0) / PARAMS.k_alpha2)  # k_alpha(a) a = M(a)
    x = np.array([-lift_slope * alpha / PARAMS.k_h0, 0.0, alpha, 0.0])  # k_h0 h = -L
    dynamics.initial_state(x)
    z = dynamics.aero.states_at_rest(0.0, x)
    loads = dynamics.aero.loads(0.0, x, z)
    state = dynamics.state_at_rest(x, z, step=10, loads=loads)
    assert state.step == 10 and state.time == pytest.approx(10 * dynamics.dt, rel=1e-15)
    assert np.array_equal(state.history.y, np.tile(np.concatenate([x, z]), (4, 1)))
    assert np.array_equal(state.history.f[2], np.concatenate([dynamics.structure.rhs(x, *loads[:2]), loads[2]]))
    assert np.all(state.history.te == 0.0)
    # at the equilibrium the accelerations vanish to round-off of the ~1 N m loads
    assert np.max(np.abs(state.history.f[0, :4])) < 1e-12
    moved = dynamics.advance(state, 50 * dynamics.dt)
    # it stays to the corrector tolerance (1e-9 per component; 50 steps, a stable branch)
    assert np.max(np.abs(moved.structural - x)) < 1e-8
    with pytest.raises(ValueError, match="4 \\+ 2 components"):
        dynamics.state_at_rest(x, z[:1], step=10, loads=loads)
