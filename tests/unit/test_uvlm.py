"""UVLM API: shapes, units, input checks, failure handling, determinism, symmetry."""

import math

import numpy as np
import pytest

from solver.kernels import ring_influence
from solver.uvlm import Kinematics, RectangularWing, SolutionDiverged, UnsteadyVLM, WakeSettings, prescribed, steady


def pitching(t):
    """5 deg +- 2 deg at 5 Hz (the benchmark case), radians."""
    w = 2 * math.pi * 5
    return 0.0, 0.0, math.radians(5) + math.radians(2) * math.sin(w * t), math.radians(2) * w * math.cos(w * t)


def test_steady_dataset_over_alpha_scalar_and_array():
    wing = RectangularWing(1.0, 4.0, 4, 8)
    one = steady(wing, 0.05)
    assert one.CL.dims == ("alpha",) and one.alpha.size == 1
    many = steady(wing, np.radians([0.0, 2.0, 4.0]))
    assert many.alpha.attrs["units"] == "rad" and many.CL.attrs["units"] == "1"
    # A flat plate: zero lift at zero incidence, lift nearly linear in alpha: the
    # cos(alpha) projection and the wake leaving along the free stream, not the chord,
    # bend it by O(alpha^2) ~ 0.5 % at 4 deg.
    assert abs(many.CL[0]) < 1e-12
    assert many.CL[2] / many.CL[1] == pytest.approx(2.0, rel=1e-2)
    assert float(one.CL[0]) == pytest.approx(float(steady(wing, [0.05]).CL[0]), rel=0, abs=0)


def test_camber_gives_lift_at_zero_incidence():
    # Thin-aerofoil theory: the NACA 23012 mean line has alpha_L0 = -1.2 deg; with
    # CL_alpha ~ 2.3 /rad at AR 1.7 that is CL(0) ~ 0.048.
    ds = steady(RectangularWing(0.27, 0.46, 6, 12, camber="NACA23012"), 0.0)
    assert 0.035 < float(ds.CL[0]) < 0.06


@pytest.mark.parametrize("call, word", [
    (lambda w: steady(w, float("nan")), "alpha"),
    (lambda w: steady(w, 2.0), "alpha"),
    (lambda w: steady(w, 0.1, U=0.0), "U"),
    (lambda w: prescribed(w, pitching, 20.0, 0.0, 1.0), "dt"),
    (lambda w: prescribed(w, pitching, 20.0, 0.01, -1.0), "t_end"),
    (lambda w: prescribed(w, pitching, float("inf"), 0.01, 1.0), "U"),
    (lambda w: prescribed(w, pitching, 20.0, 0.01, 1.0, free_rows=-1), "free_rows"),
    (lambda w: prescribed(w, pitching, 20.0, 0.01, 1.0, core_radius=0.0), "core_radius"),
    (lambda w: Kinematics(alpha=float("nan")), "alpha"),
])
def test_bad_input_names_the_argument(call, word):
    with pytest.raises(ValueError, match=word):
        call(RectangularWing(0.27, 1.3, 4, 12))


def test_non_finite_loads_stop_with_step_time_and_cause():
    def bad_gust(points, t):
        v = np.zeros_like(points)
        if t > 0.02:
            v[:, 2] = np.nan
        return v

    with pytest.raises(SolutionDiverged) as err:
        prescribed(RectangularWing(0.27, 1.3, 4, 12), pitching, 20.0, 0.005, 0.1, external_velocity=bad_gust)
    assert err.value.step == 5 and err.value.time == pytest.approx(0.025)
    assert "non-finite" in str(err.value) and "t = 0.025" in str(err.value)


def test_runs_are_bit_identical():
    wing = RectangularWing(0.27, 1.3, 4, 12)
    a = prescribed(wing, pitching, 20.0, 0.27 / 80, 0.1)
    b = prescribed(wing, pitching, 20.0, 0.27 / 80, 0.1)
    for name in ("CL", "CDi", "CM"):
        assert np.array_equal(a[name].values, b[name].values)


def test_half_span_with_image_equals_full_span():
    # To 1e-10, with a free wake, over 40 steps (the roll-up is a smooth map
    # over this horizon, so round-off differences stay near 1e-14).
    dt = 0.27 / 80
    kwargs = dict(free_rows=None, max_rows=None)
    half = prescribed(RectangularWing(0.27, 1.3, 4, 12, spacing="cosine"), pitching, 20.0, dt, 40 * dt, **kwargs)
    full = prescribed(RectangularWing(0.27, 1.3, 4, 12, spacing="cosine", symmetric=False), pitching, 20.0, dt,
                      40 * dt, **kwargs)
    for name in ("CL", "CDi", "CM", "CN"):
        scale = np.max(np.abs(full[name].values))
        assert np.max(np.abs(half[name].values - full[name].values)) <= 1e-10 * scale, name
    steady_half = steady(RectangularWing(1.0, 4.0, 4, 8), 0.1)
    steady_full = steady(RectangularWing(1.0, 4.0, 4, 8, symmetric=False), 0.1)
    for name in ("CL", "CDi", "CM"):
        assert float(steady_half[name][0]) == pytest.approx(float(steady_full[name][0]), rel=1e-10)


@pytest.mark.parametrize("shed_weight", [0.0, 0.5])
def test_kelvin_circulation_conserved_every_step(shed_weight):
    # Bound plus wake circulation (the newest row at its in-solve circulation)
    # is zero strip by strip (to round-off), also through truncation of the far wake, and
    # each row keeps the circulation it had in the accepted solution that shed it. With the
    # explicit shedding (wake.shed_weight 0) that is the trailing-edge circulation of the
    # step that shed it, so each wake spanwise vortex is exactly the change of the bound
    # circulation in that step; with 0.5 the newest row solves with the wing.
    wing = RectangularWing(0.27, 1.3, 4, 12)
    dt = 0.27 / 80
    vlm = UnsteadyVLM(wing, U=20.0, dt=dt, wake=WakeSettings(free_rows=5, max_rows=12, shed_weight=shed_weight))
    history = []
    for step in range(30):
        t = step * dt
        sol = vlm.solve(t, Kinematics(*pitching(t)))
        bound, wake = vlm.circulation_budget(sol)
        scale = np.max(np.abs(sol.gamma))
        assert np.max(np.abs(bound + wake)) <= 1e-13 * scale
        assert np.max(np.abs(bound)) > 0.1 * scale  # not trivially zero
        history.append(sol.gamma[-1].copy())
        if shed_weight == 0.0:  # rows carry the trailing-edge circulation of the step that shed them
            for k in range(vlm.wake.n_rows):
                assert np.array_equal(vlm.wake.gamma[k], history[-2 - k])
        newest = vlm.newest_row_circulation(sol) if vlm.wake.n_rows else None
        vlm.advance(sol)
        if newest is not None:
            assert np.array_equal(vlm.wake.gamma[1], newest)
        assert np.array_equal(vlm.wake.gamma[0], sol.gamma[-1])  # the new row starts at G_TE


def test_state_round_trip_is_bit_identical():
    wing = RectangularWing(0.27, 1.3, 4, 12)
    dt = 0.27 / 80
    a = UnsteadyVLM(wing, U=20.0, dt=dt)
    for step in range(10):
        a.advance(a.solve(step * dt, Kinematics(*pitching(step * dt))))
    b = UnsteadyVLM(wing, U=20.0, dt=dt)
    b.set_state(a.get_state())
    for step in range(10, 15):
        sa = a.solve(step * dt, Kinematics(*pitching(step * dt)))
        sb = b.solve(step * dt, Kinematics(*pitching(step * dt)))
        assert sa.lift == sb.lift and sa.moment == sb.moment
        a.advance(sa)
        b.advance(sb)


@pytest.mark.parametrize("shed_weight", [0.5, 1.0])
def test_newest_row_in_the_system_solves_the_dense_system(shed_weight):
    """wake.shed_weight > 0 (the newest row carries (1 - w) G_prev + w G_TE): the Woodbury
    solve equals a dense solve of (A + w B S) G = rhs + w B G_prev, assembled here from the
    same influence functions, to round-off of a 28 x 28 solve (condition ~1e2: 1e-12)."""
    wing = RectangularWing(0.27, 1.3, 4, 14)
    dt = 0.27 / 80
    vlm = UnsteadyVLM(wing, U=20.0, dt=dt, wake=WakeSettings(free_rows=5, max_rows=12, shed_weight=shed_weight))
    for step in range(6):
        vlm.advance(vlm.solve(step * dt, Kinematics(*pitching(step * dt))))
    kin = Kinematics(*pitching(6 * dt))
    sol = vlm.solve(6 * dt, kin)
    pl = vlm.placement(kin)
    nodes, gamma_w = vlm.wake.lattice(pl.trailing_edge)
    wake_velocity = vlm.wake_velocity(pl)  # the newest row at its stored G_prev
    rhs = -np.einsum("ijk,ijk->ij", vlm._free_stream(pl.control_points, 6 * dt) - pl.body_velocity + wake_velocity,
                     pl.normals).ravel()
    B = shed_weight * ring_influence(pl.control_points, pl.normals, nodes[:2], vlm.core_radius, vlm.symmetric)
    S = np.zeros((B.shape[1], vlm._influence.shape[0]))
    S[np.arange(B.shape[1]), np.arange(vlm._influence.shape[0] - B.shape[1], vlm._influence.shape[0])] = 1.0
    dense = np.linalg.solve(vlm._influence + B @ S, rhs + B @ gamma_w[0])
    np.testing.assert_allclose(sol.gamma.ravel(), dense, rtol=0, atol=1e-12 * np.abs(dense).max())
    # the newest row's circulation moves towards the new trailing-edge value by w
    newest = vlm.newest_row_circulation(sol)
    np.testing.assert_allclose(newest, gamma_w[0] + shed_weight * (sol.gamma[-1] - gamma_w[0]), rtol=0, atol=0)


def test_the_dgamma_dt_factor_changes_that_term_alone():
    """circulation_rate_factor 1, 0, -1 on the same prescribed pitching: the circulations
    (bound and shed) are the same bit for bit, since the factor enters the loads only; the
    pressures differ by exactly the factor times rho dG/dt (round-off, 1e-12 of the largest
    pressure), and the lift is linear in the factor. The term itself is a million times
    that tolerance here (a 5 Hz pitching), so the check could fail."""
    wing = RectangularWing(0.27, 1.3, 4, 12)
    dt, rho = 0.27 / 80, 1.225
    steppers = {f: UnsteadyVLM(wing, U=20.0, dt=dt, rho=rho, circulation_rate_factor=f) for f in (1.0, 0.0, -1.0)}
    for step in range(20):
        t = step * dt
        kin = Kinematics(*pitching(t))
        rate = rho * (steppers[0.0].solve(t, kin).gamma - steppers[0.0].gamma_previous) / dt
        sols = {f: vlm.solve(t, kin) for f, vlm in steppers.items()}
        for f, sol in sols.items():
            assert np.array_equal(sol.gamma, sols[0.0].gamma)
            scale = np.max(np.abs(sols[1.0].pressure))
            np.testing.assert_allclose(sol.pressure - sols[0.0].pressure, f * rate, rtol=0, atol=1e-12 * scale)
        assert abs(sols[1.0].lift + sols[-1.0].lift - 2 * sols[0.0].lift) <= 1e-12 * abs(sols[1.0].lift)
        if step > 0:
            assert np.max(np.abs(rate)) > 1e-6 * scale  # far above the round-off tolerance
        for vlm, sol in zip(steppers.values(), sols.values()):
            vlm.advance(sol)
    with pytest.raises(ValueError, match="circulation_rate_factor"):
        UnsteadyVLM(wing, U=20.0, dt=dt, circulation_rate_factor=0.5)


def test_the_dgamma_dt_term_vanishes_for_a_wing_held_still():
    """A wing held at a fixed pitch sheds less and less as its wake grows: dG/dt decays,
    and with it the difference the factor makes (the steady loads do not see the term).
    After 200 steps (50 chords of wake) the lifts with the term reversed and as derived
    agree to 1 % of the difference they had at the first step after the start."""
    wing = RectangularWing(0.27, 1.3, 4, 12)
    dt = 0.27 / 80
    steppers = [UnsteadyVLM(wing, U=20.0, dt=dt, circulation_rate_factor=f, wake=WakeSettings(max_rows=400))
                for f in (1.0, -1.0)]
    kin = Kinematics(alpha=0.05)
    differences = []
    for step in range(200):
        sols = [vlm.solve(step * dt, kin) for vlm in steppers]
        differences.append(abs(sols[0].lift - sols[1].lift))
        for vlm, sol in zip(steppers, sols):
            vlm.advance(sol)
    assert differences[1] > 0 and differences[-1] < 0.01 * differences[1]
