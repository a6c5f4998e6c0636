"""Equilibria, stability and periodic orbits on the coupled wing itself (the wing checks).

- UVLM (the default lattice; the default wake in the slow variant): the pitchfork speed of the steady continuation lies
  inside the time-marching onset bracket, and the trivial branch past it is flagged
  unstable by the linearised coupled one-step map (Arnoldi on the full state, ~5000
  entries), with the growth rate the time marching shows.
- Strip model: Newton--Picard shooting on the stepped period map finds the LCO as a fixed
  point of the discrete map of the whole solver state.
- The command-line entry points.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import solver
from analysis.cli import main
from analysis.stability.continuation import continue_orbits
from analysis.stability.equilibria import continue_branch
from analysis.stability.linear import linear_stability
from analysis.stability.periodic import attach_multipliers, orbit_bifurcation, shoot
from analysis.wing.equilibria import wing_static_problem
from analysis.wing.orbits import ALPHA_DOT_INDEX, continue_wing_orbit, secant_start, wing_orbit, wing_orbit_problem
from analysis.wing.stability import structural_steps, wing_dynamics, wing_equilibrium_state

PARAMS = solver.Parameters()


@pytest.mark.parametrize("wake_rows", [40, pytest.param(None, marks=pytest.mark.slow)])
def test_uvlm_pitchfork_matches_time_marching_and_the_trivial_branch_is_unstable_past_it(wake_rows):
    # wake_rows = 40: the wake kept for 5 chords instead of 20 (a third of the cost). It moves
    # the discrete system's own divergence from 19.008 to ~19.08 m/s (measured), well inside
    # the 1 m/s sweep bracket; None: the default settings (slow, ~1 min on a quiet machine).
    params = PARAMS if wake_rows is None else PARAMS.updated({"wake.max_rows": wake_rows})
    problem = wing_static_problem(params, "uvlm")
    trivial = continue_branch(problem, [0.0, 0.0], 17.0, p_min=17.0, p_max=21.0)
    (point,) = [b for b in trivial.bifurcations if b.kind == "branch point"]
    U_s = point.p
    # Time marching from alpha0 = 1e-3 rad at the two speeds of a 1 m/s sweep around it:
    # below, the motion decays; above, it grows (onto a static branch).
    below, above = 18.5, 19.5
    assert below < U_s < above
    alpha0 = 1e-3
    decay = solver.simulate(params, U=below, t_end=1.2, initial_state=[0, 0, alpha0, 0], aero="uvlm")
    growth = solver.simulate(params, U=above, t_end=1.6, initial_state=[0, 0, alpha0, 0], aero="uvlm")
    assert abs(float(decay.alpha[-1])) < 0.1 * alpha0
    assert float(growth.alpha[-1]) > 2 * alpha0
    t, a = growth.time.values, growth.alpha.values
    late = t > 1.0
    marching_rate = np.polyfit(t[late], np.log(np.abs(a[late])), 1)[0]
    # The trivial branch at 19.5 m/s from the one-step map: a real multiplier outside the unit circle.
    dynamics = wing_dynamics(params, above, "uvlm")
    state, info = wing_equilibrium_state(dynamics, (0.0, 0.0))
    assert info.steps >= params.wake.max_rows  # the wake has its full, fixed length
    spectrum = linear_stability(dynamics, state, steps=structural_steps(dynamics), n_eigs=2, ncv=8, tol=1e-6)
    assert not spectrum.stable
    rate, lam = spectrum.growth("real")
    assert rate > 0 and lam.imag == 0
    # The slope of ln|alpha| over 1.0-1.6 s carries the slowly decaying plunge pair
    # (-0.9 +- 13.8i 1/s, small in alpha); measured 3 % apart, 10 % allowed.
    assert marching_rate == pytest.approx(rate, rel=0.1)


def test_strip_wing_lco_by_newton_picard_on_the_stepped_map():
    # At 24 m/s the strip wing settles on a large symmetric LCO (time marching). Shooting
    # on the discrete map with the step tuned to T / N must find it as an exact fixed point
    # of Phi^N, with the trivial multiplier 1 (the phase direction; ARPACK tol 1e-8 and
    # forward differences: ~1e-5) and the others inside the unit circle (it attracts).
    # (dt_factor 1: the strip model's Hamming error is ~1e-7 either way, and half the steps)
    params = PARAMS.updated({"numerics.dt_factor": 1.0})
    orbit, period_map = wing_orbit(params, 24.0, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=4.0,
                                   method="newton-picard", n_multipliers=5)
    assert orbit.method == "newton-picard" and orbit.residual < 1e-9
    dt_default = params.time_step(24.0)
    assert abs(orbit.period - period_map.steps * dt_default) < 0.5 * dt_default   # dt changed by < half a step per period
    assert abs(orbit.trivial_multiplier - 1.0) < 1e-4
    assert orbit.stable and orbit_bifurcation(orbit) == "stable"
    state = period_map.state_at(orbit.x, orbit.period)
    alpha, alpha_dot = state.vector()[2], state.vector()[3]
    assert abs(alpha_dot) < 1e-9 * 1.0 / period_map.active_scales[3] and alpha > 0.25   # on the section, at a pitch maximum


def test_a_start_already_on_the_orbit_gets_its_newton_picard_subspace_and_continues():
    # A branch resumed from its last converged orbit starts below the tolerance: shooting makes no
    # Newton step, so the subspace must come from ARPACK all the same, or the continuation's first
    # Newton--Picard correction has no basis. The Ritz multipliers on that subspace are the orbit's
    # own (the same ARPACK tolerance, 1e-4, as the multipliers of the first shot).
    params = PARAMS.updated({"numerics.dt_factor": 1.0})
    orbit, period_map = wing_orbit(params, 24.0, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=4.0,
                                   method="newton-picard", n_multipliers=5)
    again = shoot(period_map, orbit.x, orbit.period, section=ALPHA_DOT_INDEX, tol=1e-8, method="newton-picard",
                  floquet=False)
    assert again.iterations == 0 and again.subspace is not None and again.subspace.shape[0] == orbit.x.size
    attach_multipliers(period_map, again, 5, method="ritz")
    assert abs(abs(again.nontrivial()[0]) - abs(orbit.nontrivial()[0])) < 1e-4
    template = period_map.state_at(orbit.x, orbit.period)
    problem = wing_orbit_problem(params, template, period_map.steps, "strip", scales=period_map.scales)
    branch = continue_orbits(problem, orbit.x, orbit.period, 24.0, p_min=23.0, p_max=25.0, direction=1,
                             method="newton-picard", tol=1e-8, max_points=2)
    assert len(branch.points) == 2 and branch.points[1].parameter > 24.0


def test_multiple_shooting_on_the_stepped_map_gives_the_single_shooting_orbit():
    # The strip wing's large LCO at 24 m/s continued two points by dense Newton on the whole
    # stepped map and on 3 segments of it (runs of whole steps of the same dt): the same fixed
    # point of the same discrete map, so the first point's period and pitch amplitude agree to
    # the corrector's tolerance (1e-9 scaled) and the monodromy matrix, the segments' product,
    # has the same leading multiplier to the central differences' error: the map's own noise
    # (the Hamming corrector's 1e-12) over the difference step 1e-6 is 1e-6 an entry.
    params = PARAMS.updated({"numerics.dt_factor": 1.0})
    orbit, period_map = wing_orbit(params, 24.0, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=4.0,
                                   method="newton-picard", n_multipliers=5)
    template = period_map.state_at(orbit.x, orbit.period)
    problem = wing_orbit_problem(params, template, period_map.steps, "strip", scales=period_map.scales)
    single, multiple = (continue_orbits(problem, orbit.x, orbit.period, 24.0, p_min=23.0, p_max=25.0, direction=1,
                                        method="dense", tol=1e-9, max_points=2, segments=m) for m in (1, 3))
    a, b = single.points[0], multiple.points[0]
    assert multiple.segments == 3 and b.unknowns.size == 3 * a.unknowns.size - 4
    assert b.period == pytest.approx(a.period, abs=1e-8 * a.period)
    assert b.amplitude["alpha"] == pytest.approx(a.amplitude["alpha"], abs=1e-8)
    assert abs(b.nontrivial[0] - a.nontrivial[0]) < 1e-5
    assert multiple.points[1].parameter > 24.0


def test_secant_start_and_ritz_multipliers_give_the_same_orbit_in_fewer_maps():
    # The strip wing's small LCO near its first doubling (19.661 m/s), shot on the stepped map
    # by Newton--Picard: the orbits at 19.6 and 19.7 m/s, then the one at 19.65 m/s twice from
    # 19.7: from that orbit (the previous default) and from the secant through both (linear
    # in U: a start error of second order in the 0.05 m/s step, not first). Same orbit to the
    # shooting tolerance, 1e-10 scaled (x and T move by less than ~10 x the residual: the
    # contraction of the Newton--Picard step), from a start whose residual is smaller (measured
    # 7.0 against 0.043 scaled, 160x; 10x asked), in fewer period maps (residuals to 1e-10 in 3
    # iterations instead of 4).
    options = {"aero": "strip", "method": "newton-picard", "n_multipliers": 5}
    first, first_map = wing_orbit(PARAMS, 19.6, transient=8.0, returns=1, **options)
    high, high_map = continue_wing_orbit(first, first_map, PARAMS, 19.7, tol=1e-10, **options)
    residuals: dict[str, list[float]] = {"nearest": [], "secant": []}

    def log_to(name):
        return lambda line: residuals[name].append(float(line.rsplit(" ", 1)[1]))

    plain, _ = continue_wing_orbit(high, high_map, PARAMS, 19.65, tol=1e-10, log=log_to("nearest"), **options)
    secant, secant_map = continue_wing_orbit(high, high_map, PARAMS, 19.65, tol=1e-10, previous=(first, first_map),
                                             multipliers="ritz", log=log_to("secant"), **options)
    assert secant.period == pytest.approx(plain.period, abs=1e-9 * plain.period)
    np.testing.assert_allclose(secant.x, plain.x, atol=1e-9)
    assert residuals["secant"][0] < 0.1 * residuals["nearest"][0]
    assert secant.iterations <= plain.iterations
    shooting = {name: sum(v for k, v in orbit.counts.items() if k != "multipliers")
                for name, orbit in (("nearest", plain), ("secant", secant))}
    assert shooting["secant"] < shooting["nearest"]
    # Rayleigh--Ritz on the subspace the shooting kept: one sweep of p maps instead of ARPACK's
    # restarts, with the multipliers ARPACK gives. Their difference: ARPACK's own noise on
    # these forward differences, ~3e-7 (benchmarks/floquet_cost.py --tol-scan), and the Ritz
    # values' error, estimated as condition number x eigen-residual (<= 1e-4 asked; measured
    # differences 8e-7 and 3e-6). 1e-4 moves a located doubling by 1e-4 / |d mu / dU| = 1e-4 m/s.
    assert secant.counts["multipliers"] < plain.counts["multipliers"]
    assert secant.ritz_error is not None and secant.ritz_error <= 1e-4
    np.testing.assert_allclose(secant.nontrivial()[:2].real, plain.nontrivial()[:2].real, atol=1e-4)
    # the secant needs two orbits of the same steps per period: otherwise the nearest one
    state, period = secant_start((high, high_map), (high, high_map), 19.65)
    assert period == high.period and np.array_equal(state.vector(), high_map.state_at(high.x, high.period).vector())


def test_cli_equilibria_writes_the_dataset(tmp_path):
    out = tmp_path / "equilibria.nc"
    assert main(["equilibria", "--aero", "strip", "--speeds", "14", "18", "22", "--out", str(out)]) == 0
    with xr.open_dataset(out) as ds:
        assert dict(ds.sizes) == {"U": 3, "branch": 3, "mode": 3}
        assert list(ds.branch.values) == ["trivial", "upper", "lower"]
        for name in ("alpha", "h", "stable", "eigenvalue_real", "eigenvalue_imag", "frequency"):
            assert "units" in ds[name].attrs and "long_name" in ds[name].attrs
        assert ds.attrs["pitchfork_speed"] == pytest.approx(solver.strip_stability_boundary(PARAMS).speed, rel=1e-8)
        assert ds.attrs["git_commit"] and ds.attrs["aero_model"] == "strip"
        stable = ds.stable.sel(branch="trivial").values
        assert list(stable) == [1, 0, 0]              # the zero solution loses stability at U_s = 16.7 m/s
        assert np.isnan(ds.alpha.sel(U=14.0, branch="upper"))
        assert ds.alpha.sel(U=18.0, branch="upper") > 0 > ds.alpha.sel(U=18.0, branch="lower")
        # the static branch is stable just past U_s and has lost stability (Hopf near 18.2 m/s) by 22 m/s
        assert int(ds.stable.sel(U=18.0, branch="upper")) == 1 and int(ds.stable.sel(U=22.0, branch="upper")) == 0


def test_cli_equilibria_names_an_equilibrium_it_cannot_find(tmp_path, monkeypatch, capsys):
    # A clamped march too short to converge (the strip model's first position correction is
    # at step 40) stands in for a speed whose one-step map has no fixed point near the
    # steady branch (the UVLM just past its pitchfork, test below): --strict stops with a
    # message naming the speed, the branch and what failed, the default leaves it not
    # computed and says so.
    import functools

    import analysis.wing.stability as wing_stability

    monkeypatch.setattr(wing_stability, "wing_equilibrium_state",
                        functools.partial(wing_stability.wing_equilibrium_state, max_steps=30))
    out = tmp_path / "equilibria.nc"
    capsys.readouterr()
    assert main(["equilibria", "--aero", "strip", "--speeds", "14", "18", "--strict", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "U = 18 m/s, upper branch: the fixed point of the one-step map not found" in err
    assert "Traceback" not in err and not out.exists()
    assert main(["equilibria", "--aero", "strip", "--speeds", "14", "18", "--out", str(out)]) == 0
    with xr.open_dataset(out) as ds:
        assert int(ds.stable.sel(U=18.0, branch="upper")) == -1 and np.isnan(ds.alpha_map.sel(U=18.0, branch="upper"))
        assert list(ds.stable.sel(branch="trivial").values) == [1, 0]
        assert ds.alpha.sel(U=18.0, branch="upper") > 0          # the steady equilibrium is still there
        assert "U = 18 m/s, upper branch" in ds.attrs["missing_equilibria"]


def test_an_unreachable_fixed_point_is_refused_not_marched_to_infinity():
    # Newton--Picard with the wrong-sign Jacobian moves away from the fixed point: the
    # corrections grow, and the march stops with EquilibriumNotFound naming the speed
    # (before: the bounded-less corrections overflowed the cubic springs).
    from analysis.stability.equilibria import static_jacobian
    from analysis.wing.stability import EquilibriumNotFound

    U = 22.0
    problem = wing_static_problem(PARAMS, "strip")
    x = np.array([-0.01, 0.1])
    jacobian = static_jacobian(problem, problem.to_scaled(x, U))[:, :2]
    with pytest.raises(EquilibriumNotFound, match="at U = 22 m/s"):
        wing_equilibrium_state(wing_dynamics(PARAMS, U, "strip"), x, jacobian=-jacobian)


@pytest.mark.slow
def test_uvlm_equilibria_across_the_pitchfork_complete(tmp_path, capsys):
    # With the steady pitchfork at 19 m/s (rho, x_ea below) the grid point 19 m/s
    # is 2e-7 m/s past it; the one-step map (unsteady wake) is still before its own
    # pitchfork there, so it has no fixed point near the upper steady branch. The command
    # leaves 19 m/s upper not computed and names it (a bounded correction, no NonFiniteState
    # from overflowing springs), and finds 21 m/s (~1 min).
    out = tmp_path / "equilibria.nc"
    argv = ["equilibria", "--aero", "uvlm", "--speeds", "19", "21", "--param", "rho=0.826875",
            "--param", "x_ea=0.096118378", "--out", str(out)]
    assert main(argv) == 0
    with xr.open_dataset(out) as ds:
        assert ds.attrs["pitchfork_speed"] < 19.0
        assert int(ds.stable.sel(U=19.0, branch="upper")) == -1 and "U = 19 m/s, upper" in ds.attrs["missing_equilibria"]
        assert list(ds.stable.sel(branch="trivial").values) == [1, 0]
        assert ds.alpha_map.sel(U=21.0, branch="upper") > 0


def test_cli_stability_and_floquet_json(tmp_path, capsys):
    path = tmp_path / "s.json"
    assert main(["stability", "--aero", "strip", "--U", "22", "--branch", "upper", "--json", str(path)]) == 0
    result = json.loads(path.read_text())
    assert result["stable"] is False and result["leading_eigenvalues_real_per_s"][0] > 0
    assert result["leading_frequencies_Hz"][0] > 1.0
    capsys.readouterr()
    assert main(["floquet", "--system", "vdp", "--p", "0.2", "--transient", "60"]) == 0
    orbit = json.loads(capsys.readouterr().out)
    # the value and its tolerance: tests/unit/test_stability_periodic.py (machine-independent flow)
    assert orbit["period"] == pytest.approx(6.298877, abs=1e-5) and orbit["stable"] is True
    assert main(["stability", "--locate", "pitchfork"]) == 2   # no bracket: a one-line error


def test_a_two_return_orbit_that_is_the_period_one_orbit_twice_is_refused():
    # The large symmetric LCO of the strip wing at 24 m/s is period-1. Asked for 2 returns,
    # shooting converges onto it traversed twice (a fixed point of the 2-return map too, whose
    # multipliers are the squares of its own, so its -1 direction would read as +1). That
    # must be refused, not reported as a period-2 orbit.
    from analysis.stability.periodic import ShootingFailure

    params = PARAMS.updated({"numerics.dt_factor": 1.0})
    with pytest.raises(ShootingFailure, match="converged onto the period-1 orbit traversed 2 times"):
        wing_orbit(params, 24.0, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=4.0, returns=2,
                   method="newton-picard", n_multipliers=5)


def test_a_genuine_period_two_orbit_branch_switching_onto_it_and_its_own_doubling(tmp_path, capsys):
    # Strip model: first doubling 19.661 m/s, second 20.216 m/s (docs/stability.md, bracket
    # 20.2162-20.2174, from the time-marched period-2 orbit); at 20 m/s time marching from
    # alpha0 = 0.01 settles on a period-2 response. Its two section points differ, and it is
    # stable (no multiplier has reached -1 yet).
    from analysis.wing.orbits import distinct_returns, locate_wing_period_doubling

    options = {"method": "newton-picard", "n_multipliers": 5}
    orbit, period_map = wing_orbit(PARAMS, 20.0, aero="strip", transient=20.0, returns=2, **options)
    assert orbit.returns == 2 and distinct_returns(period_map, orbit, 2) == 2
    assert orbit.residual < 1e-9 and orbit.stable
    # Branch switching reaches the same orbit from the other side: the period-1 orbit found at
    # 19.5 m/s, continued to 20 m/s (a multiplier below -1 there), displaced along that
    # multiplier's eigenvector and marched. Same period to the shooting tolerance (1e-9
    # scaled; the two orbits' steps per period agree, 2 x 0.47 s / dt).
    # Multipliers: not to the shooting tolerance. Each comes from ARPACK (tol 1e-8) on
    # forward-difference products M d = (Phi(x + eps d) - Phi(x)) / eps, eps = 1e-6, of a
    # period map whose corrector stops at 1e-12: the stop point depends on the last bits
    # of the arithmetic, so each product carries noise delta ~ 1e-12-ish / eps ~ 1e-6
    # that differs between CPUs (the orbit's own error, residual 1e-9, moves them ~1e-9,
    # and the truncation eps |Phi''| is of the same 1e-6 order). Measured on the marched
    # orbit: the trivial multiplier, exactly 1, comes out 1 + 6e-7, and eps = 5e-7 / 2e-6
    # move mu_2 by -2e-6 / +3e-6. The multipliers (1, -0.30, 0.26, -0.02) are well
    # separated (gaps >= 0.24 >> delta), so first-order perturbation theory holds (no
    # sqrt(delta) of a near-defective pair) with condition numbers of order one: each
    # orbit's multipliers are within ~5 delta, two independent orbits within 2 x 5 delta
    # = 1e-5 (the fresh machine's difference was 2.4e-6; 1e-6 was delta itself). The
    # trivial multipliers check the premise delta <~ 1e-6 on the machine running this.
    # (Hence ARPACK here too: the command's default Rayleigh-Ritz multipliers are accurate to
    # their error estimate, <= 1e-4, test_secant_start_and_ritz_multipliers_give_the_same_orbit_in_fewer_maps.)
    capsys.readouterr()
    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.5", "--switch-at", "20.0",
                 "--multipliers", "arnoldi"]) == 0
    switched = json.loads(capsys.readouterr().out)
    assert switched["returns"] == 2 and switched["U"] == 20.0
    assert switched["switched_from"]["period_one"]["multipliers_real"][0] < -1.0
    assert switched["period"] == pytest.approx(orbit.period, rel=1e-8)
    delta = 1e-6
    assert abs(orbit.trivial_multiplier - 1.0) < 5 * delta
    assert abs(complex(*switched["trivial_multiplier"]) - 1.0) < 5 * delta
    np.testing.assert_allclose(switched["multipliers_real"][:2], orbit.nontrivial().real[:2], atol=2 * 5 * delta)
    # Following the period-2 branch: its own doubling, the second, within the tolerance asked.
    crossing, _ = locate_wing_period_doubling(orbit, period_map, PARAMS, 20.1, 20.3, aero="strip", tol=0.02,
                                              **options)
    assert abs(crossing.speed - 20.216) < 0.02
    # switching starts from the period-1 orbit: another returns is refused before any work
    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.5", "--switch-at", "20.0",
                 "--returns", "2"]) == 2


def test_continue_to_follows_the_period_one_orbit_past_its_doubling(capsys):
    """R5 (`floquet --pd --continue-to`): the strip wing's LCO found at 19.5 m/s, continued past its
    period doubling (19.661 m/s, quick.yaml) to 20.2 m/s in steps of at most 0.5 m/s, is the
    same orbit as two plain continuation steps from the orbit at 19.5 give (to the shooting
    tolerance: 1e-9 scaled residual, far below the 1e-6 compared), and is unstable: its
    leading multiplier has passed -1. Its extremes bracket its section point (the pitch
    maximum, the section alpha_dot = 0 downwards)."""
    # with --pd first, as the workflow's job runs it (quick.yaml's bracket and tolerance)
    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.5", "--pd", "19.55", "19.75",
                 "--tol", "0.05", "--continue-to", "20.2"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert abs(result["period_doubling"]["speed"] - 19.661) < 0.05
    far = result["continued"]
    assert far["U"] == 20.2 and far["returns"] == 1 and not far["stable"]
    assert far["multipliers_real"][0] < -1.0 and result["stable"]
    assert far["alpha_min"] < far["alpha_max"] and far["h_min"] < far["h_max"]
    orbit, period_map = wing_orbit(PARAMS, 19.5, aero="strip")
    middle = continue_wing_orbit(orbit, period_map, PARAMS, 19.85, aero="strip", multipliers="ritz")
    direct, _ = continue_wing_orbit(*middle, PARAMS, 20.2, aero="strip", multipliers="ritz")
    assert far["period"] == pytest.approx(direct.period, rel=1e-6)
    assert far["multipliers_real"][0] == pytest.approx(direct.nontrivial().real[0], abs=1e-4)
    # the period-1 branch only: another number of returns is refused before any work
    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.5", "--continue-to", "20.2",
                 "--returns", "2"]) == 2


def test_a_failed_continuation_is_reported_not_raised(monkeypatch, capsys):
    """`--continue-to` whose continuation fails (ShootingFailure after its halvings) still
    writes the orbit found at --U (and any doubling located) with the failure under
    'continued', so that the workflow's period-doubling job and R6 stand."""
    import analysis.cli.stability as stability
    from analysis.stability.periodic import ShootingFailure

    def fail(*args, **kwargs):
        raise ShootingFailure("continuation from 19.5 to 20.2 failed after 3 step halvings")

    monkeypatch.setattr(stability, "continue_wing_orbit_to", fail)
    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.5", "--continue-to", "20.2"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["stable"] and result["continued"]["U"] == 20.2
    assert result["continued"]["error"].startswith("ShootingFailure: continuation from 19.5")
