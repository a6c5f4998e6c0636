"""Pseudo-arclength continuation of periodic orbits (analysis.stability.continuation) on
systems whose folds, Hopf points, period doublings and Neimark--Sacker points are known in
closed form or published, through the same Dynamics/State calls the wing uses.

Tolerances. The flows are integrated by RK4 with steps of at most 5e-3 (Bautin) and 2e-3
(Rossler): the global error over one period T ~ 6 is ~T h^4 ~ 1e-8 or less, so a located
parameter or a period is exact to ~1e-8 plus the location's own tolerance: Brent stops within
``locate_tol`` in the scaled arclength, which moves a parameter by at most ``locate_tol``
times its scale (|dp/ds| <= 1); at a fold dp/ds = 0 and the error is of second order. The
maps are exact, so there only the location's tolerance and Newton's (1e-12) count.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.bifurcation_models import RosslerFlow
from analysis.dynamics.models import LogisticMap, VectorState
from analysis.dynamics.normal_forms import BautinFlow, DelayedLogisticMap, bautin_cycle_radius
from analysis.stability.continuation import (
    Observable,
    OrbitProblem,
    continue_orbits,
    switch_at_doubling,
    symmetric_problem,
)
from analysis.stability.periodic import FlowPeriodMap, ShootingFailure, approach_orbit


def _bautin_branch(**options):
    template = VectorState(0.0, [1.3, 0.0])
    problem = OrbitProblem(lambda mu, returns: FlowPeriodMap(BautinFlow(mu), template), section=1, parameter="mu",
                           observables={"x": Observable(0, "1", "x")})
    r = bautin_cycle_radius(-0.5, +1)
    return continue_orbits(problem, np.array([r, 0.0]), 2 * math.pi, -0.5, p_min=-1.5, p_max=0.5, direction=-1,
                           step=0.05, max_step=0.2, tol=1e-10, **options)


@pytest.fixture(scope="module")
def bautin_branch():
    return _bautin_branch()


def test_bautin_fold_of_cycles_is_located_at_mu_minus_one(bautin_branch):
    """Bautin normal form r' = r (mu + 2 r^2 - r^4) (Kuznetsov, Elements of Applied Bifurcation
    Theory, Sec. 8.3): the stable and the unstable cycle meet in a fold at mu = -1, r = 1,
    period 2 pi. The branch from the stable cycle at mu = -0.5 goes through it."""
    folds = [sp for sp in bautin_branch.special_points if sp.kind == "fold"]
    assert len(folds) == 1 and folds[0].located
    assert folds[0].parameter == pytest.approx(-1.0, abs=1e-7)
    assert folds[0].period == pytest.approx(2 * math.pi, abs=1e-7)
    # the marking multiplier is the one through +1 (the fold's double multiplier, split ~sqrt(eps))
    assert abs(folds[0].multiplier - 1.0) < 1e-3


def test_bautin_branch_follows_the_closed_form_cycles_and_their_stability(bautin_branch):
    """Every point's amplitude is the closed-form radius r^2 = 1 +- sqrt(1 + mu) of its side of
    the fold (the section point y = 0, x > 0 is the maximum of x, and the minimum falls on a
    sample), its multiplier exp(2 pi 4 r^2 (1 - r^2)) (central differences: ~1e-8 relative,
    times the multiplier's growth over a period), stable before the fold, unstable after."""
    ds = bautin_branch.dataset()
    fold = next(sp for sp in bautin_branch.special_points if sp.kind == "fold").after_point
    for i, (mu, amplitude) in enumerate(zip(ds["mu"].values, ds["x_amplitude"].values)):
        side = +1 if i <= fold else -1
        r = bautin_cycle_radius(float(mu), side)
        assert amplitude == pytest.approx(r, abs=1e-6)
        expected = math.exp(2 * math.pi * 4 * r * r * (1 - r * r))
        assert ds["multiplier_real"].values[i, 0] == pytest.approx(expected, rel=1e-5, abs=1e-9)
        assert ds["stable"].values[i] == (1 if side > 0 else 0)
    assert np.allclose(ds["period"].values, 2 * math.pi, atol=1e-7)


def test_bautin_unstable_cycle_ends_at_the_subcritical_hopf_point(bautin_branch):
    """The unstable cycle shrinks onto the origin at mu = 0 (the subcritical Hopf point). The
    end is extrapolated in the squared size from the last two points (mu = -2 r^2 + r^4
    exactly, so the fit leaves the r^4 term, < 1e-4 for the last points' r < 0.1)."""
    assert bautin_branch.status == "collapsed"
    hopf = bautin_branch.special_points[-1]
    assert hopf.kind == "Hopf"
    assert abs(hopf.parameter) < 1e-4
    assert hopf.period == pytest.approx(2 * math.pi, abs=1e-6)
    assert "Hopf" in bautin_branch.reason


def _logistic_problem():
    template = VectorState(0.0, [0.5])
    return OrbitProblem(lambda r, returns: FlowPeriodMap(LogisticMap(r), template), section=None, discrete=True,
                        parameter="r", observables={"x": Observable(0)})


def test_logistic_map_doublings_at_three_and_one_plus_root_six():
    """Logistic map x -> r x (1 - x): the fixed point 1 - 1/r has the multiplier 2 - r, so it
    doubles at r = 3; the period-two orbit's multiplier 4 + 2 r - r^2 passes -1 at
    r = 1 + sqrt 6. Switching at the first doubling follows the period-two orbit, whose
    half-range is sqrt((r + 1)(r - 3)) / (2 r) (exact map: Newton's 1e-12 and the location's
    1e-9 count)."""
    problem = _logistic_problem()
    branch = continue_orbits(problem, np.array([0.6]), 1.0, 2.5, p_min=2.5, p_max=3.3, tol=1e-12, locate_tol=1e-9)
    ds = branch.dataset()
    assert np.allclose(ds["x_mean"].values, 1 - 1 / ds["r"].values, atol=1e-12)
    assert np.allclose(ds["multiplier_real"].values[:, 0], 2 - ds["r"].values, atol=1e-8)
    first = [sp for sp in branch.special_points if sp.kind == "period doubling"]
    assert len(first) == 1 and first[0].parameter == pytest.approx(3.0, abs=1e-8)
    doubled = switch_at_doubling(branch, first[0], displacement=0.01, p_min=2.9, p_max=3.5, step=0.05, tol=1e-12,
                                 locate_tol=1e-9)
    assert doubled.returns == 2
    r = doubled.dataset()["r"].values
    half_range = np.sqrt((r + 1) * (r - 3)) / (2 * r)
    assert np.allclose(doubled.dataset()["x_amplitude"].values, half_range, atol=1e-10)
    second = [sp for sp in doubled.special_points if sp.kind == "period doubling"]
    assert len(second) == 1 and second[0].parameter == pytest.approx(1 + math.sqrt(6), abs=1e-8)


def test_delayed_logistic_map_neimark_sacker_at_two():
    """Delayed logistic map (x, y) -> (r x (1 - y), x): the fixed point's complex pair has the
    modulus sqrt(r - 1) and the argument pi / 3 at r = 2, its Neimark--Sacker point."""
    template = VectorState(0.0, [0.3, 0.3])
    problem = OrbitProblem(lambda r, returns: FlowPeriodMap(DelayedLogisticMap(r), template), section=None,
                           discrete=True, parameter="r")
    branch = continue_orbits(problem, np.full(2, 1 - 1 / 1.5), 1.0, 1.5, p_min=1.5, p_max=2.3, tol=1e-12,
                             locate_tol=1e-9)
    ns = [sp for sp in branch.special_points if sp.kind == "Neimark-Sacker"]
    assert len(ns) == 1 and ns[0].parameter == pytest.approx(2.0, abs=1e-8)
    assert np.angle(ns[0].multiplier) == pytest.approx(math.pi / 3, abs=1e-6)
    assert not [sp for sp in branch.special_points if sp.kind != "Neimark-Sacker"]


def test_rossler_first_period_doubling():
    """Rossler flow, a = b = 0.2: the period-one orbit's first doubling at c = 2.832445
    (the value the floquet tests require), to 1e-4, the tolerance they use."""
    flow = RosslerFlow(2.5)
    near, period, _ = approach_orbit(flow, VectorState(0.0, [1.0, 1.0, 0.0]), section=1, direction=1, sample=0.01,
                                     transient=300.0, returns=1)
    problem = OrbitProblem(lambda c, returns: FlowPeriodMap(RosslerFlow(c), near), section=1, parameter="c")
    x0 = FlowPeriodMap(flow, near).scaled(near)
    branch = continue_orbits(problem, x0, period, 2.5, p_min=2.5, p_max=3.0, step=0.1, tol=1e-10, locate_tol=1e-7)
    doublings = [sp for sp in branch.special_points if sp.kind == "period doubling"]
    assert len(doublings) == 1
    assert doublings[0].parameter == pytest.approx(2.832445, abs=1e-4)
    assert doublings[0].multiplier.real == pytest.approx(-1.0, abs=1e-3)


def test_a_start_on_an_equilibrium_is_refused_with_the_residual():
    """Inside the Bautin flow's unstable cycle every start decays to the origin, which solves
    the shooting equations for any period: refused, naming the start's residual."""
    template = VectorState(0.0, [0.05, 0.0])
    problem = OrbitProblem(lambda mu, returns: FlowPeriodMap(BautinFlow(mu), template), section=1, parameter="mu")
    with pytest.raises(ShootingFailure, match="scaled shooting residual"):
        continue_orbits(problem, np.array([0.05, 0.0]), 2 * math.pi, -0.5, p_min=-1.0, p_max=0.0)


def test_bad_arguments_are_refused_before_any_work():
    problem = _logistic_problem()
    with pytest.raises(ValueError, match="p_min < p_max"):
        continue_orbits(problem, np.array([0.6]), 1.0, 2.5, p_min=3.0, p_max=2.0)
    with pytest.raises(ValueError, match="min_step <= step <= max_step"):
        continue_orbits(problem, np.array([0.6]), 1.0, 2.5, p_min=2.0, p_max=3.0, step=2.0)
    with pytest.raises(ValueError, match="direction"):
        continue_orbits(problem, np.array([0.6]), 1.0, 2.5, p_min=2.0, p_max=3.0, direction=0)
    with pytest.raises(ValueError, match="Newton-Picard needs a phase condition"):
        continue_orbits(problem, np.array([0.6]), 1.0, 2.5, p_min=2.0, p_max=3.0, method="newton-picard")


def test_the_dataset_has_cf_attributes_and_the_stop():
    branch = continue_orbits(_logistic_problem(), np.array([0.6]), 1.0, 2.5, p_min=2.5, p_max=3.3, max_points=3)
    ds = branch.dataset()
    assert ds.attrs["status"] == "max_points" and ds.attrs["last_point"] == 2
    assert ds.sizes["point"] == 3
    for name in ("r", "period", "multiplier_real", "stable", "x_amplitude", "x_mean", "special_r"):
        assert "units" in ds[name].attrs and ds[name].attrs.get("long_name"), name


def test_logistic_map_transcritical_at_one_is_a_branch_point_not_a_fold():
    """The logistic map's fixed point x = 0 has the multiplier r: it passes +1 at r = 1, where
    the branch x = 1 - 1/r crosses it (transcritical); no fold (dp/ds keeps its sign)."""
    branch = continue_orbits(_logistic_problem(), np.array([0.0]), 1.0, 0.5, p_min=0.5, p_max=1.5, tol=1e-12,
                             locate_tol=1e-9)
    kinds = [sp.kind for sp in branch.special_points]
    assert kinds == ["branch point"]
    assert branch.special_points[0].parameter == pytest.approx(1.0, abs=1e-8)
    assert branch.special_points[0].multiplier.real == pytest.approx(1.0, abs=1e-8)


def test_newton_picard_goes_through_the_bautin_fold_as_dense_newton_does():
    """The wing's solver path (Newton--Picard, Rayleigh--Ritz multipliers) on the Bautin form,
    its subspace the whole plane (the Picard complement empty): the same fold at mu = -1 and
    end at mu = 0 as dense Newton, to the tolerances of the dense tests."""
    template = VectorState(0.0, [1.3, 0.0])
    problem = OrbitProblem(lambda mu, returns: FlowPeriodMap(BautinFlow(mu), template), section=1, parameter="mu")
    branch = continue_orbits(problem, np.array([bautin_cycle_radius(-0.5, +1), 0.0]), 2 * math.pi, -0.5,
                             p_min=-1.5, p_max=0.5, direction=-1, step=0.05, max_step=0.2, tol=1e-10,
                             method="newton-picard", basis=np.eye(2))
    assert branch.method == "newton-picard" and branch.status == "collapsed"
    fold, hopf = branch.special_points
    assert fold.kind == "fold" and fold.parameter == pytest.approx(-1.0, abs=1e-7)
    assert hopf.kind == "Hopf" and abs(hopf.parameter) < 1e-4


def test_the_symmetric_bautin_cycles_on_the_reflected_half_period_map():
    """The Bautin form is odd ((x, y) -> (-x, -y)) and its cycles are circles, so x(t + pi) =
    -x(t): each is a fixed point of H = -Phi_pi. On H the fold is at mu = -1 with half the period
    (pi), and the nontrivial multiplier is the square root of the whole orbit's closed-form one,
    exp(pi 4 r^2 (1 - r^2)), to the tolerances of the whole-period tests above. At two returns
    the map is the plain one (H^2 = Phi_2pi), the map a pitchfork's switched branch uses."""
    template = VectorState(0.0, [1.3, 0.0])
    whole = OrbitProblem(lambda mu, returns: FlowPeriodMap(BautinFlow(mu), template), section=1, parameter="mu",
                         observables={"x": Observable(0, "1", "x")})
    problem = symmetric_problem(whole)
    r = bautin_cycle_radius(-0.5, +1)
    branch = continue_orbits(problem, np.array([r, 0.0]), math.pi, -0.5, p_min=-1.5, p_max=-0.2, direction=-1,
                             step=0.05, max_step=0.2, tol=1e-10, max_points=40)
    fold = next(sp for sp in branch.special_points if sp.kind == "fold")
    assert fold.located and fold.parameter == pytest.approx(-1.0, abs=1e-7)
    assert fold.period == pytest.approx(math.pi, abs=1e-7)
    assert not [sp for sp in branch.special_points if sp.kind == "period doubling"]
    for i, pt in enumerate(branch.points):
        side = +1 if i <= fold.after_point else -1
        radius = bautin_cycle_radius(pt.parameter, side)
        assert pt.amplitude["x"] == pytest.approx(radius, abs=1e-6)
        assert pt.nontrivial[0].real == pytest.approx(math.exp(math.pi * 4 * radius**2 * (1 - radius**2)),
                                                      rel=1e-5, abs=1e-9)
    x = np.array([0.9, 0.1])
    assert np.array_equal(problem.period_map_at(-0.5, 1)(x, 1.0), -whole.period_map_at(-0.5, 1)(x, 1.0))
    assert np.array_equal(problem.period_map_at(-0.5, 2)(x, 1.0), whole.period_map_at(-0.5, 2)(x, 1.0))
    with pytest.raises(ValueError, match="signs"):
        symmetric_problem(whole, np.array([1.0, 0.5]))


#: A slow Bautin rotation (omega = 1/4, T = 8 pi): the small cycle's multiplier
#: exp(T 4 r^2 (1 - r^2)) is 1.3e4 at mu = -0.2 and 8.2e10 at mu = -0.75 (r^2 = 1/2).
_SLOW = 0.25


def _slow_bautin_unstable_branch(problem, period, **options):
    r = bautin_cycle_radius(-0.2, -1)
    return continue_orbits(problem, np.array([r, 0.0]), period, -0.2, p_min=-0.8, p_max=-0.1, direction=-1,
                           step=0.05, max_step=0.1, tol=1e-9, max_points=60, method="dense", **options)


def _slow_bautin(symmetric: bool = False) -> OrbitProblem:
    template = VectorState(0.0, [0.3, 0.0])
    problem = OrbitProblem(lambda mu, returns: FlowPeriodMap(BautinFlow(mu, _SLOW), template), section=1,
                           parameter="mu", observables={"x": Observable(0, "1", "x")})
    return symmetric_problem(problem) if symmetric else problem


def test_multiple_shooting_follows_a_cycle_too_unstable_for_single_shooting():
    """The slow Bautin flow's unstable cycle from mu = -0.2 to -0.8, through multipliers up to
    8e10. Single shooting's residual there is the map's rounding times the multiplier, and its
    finite-difference Jacobian is off by the perturbation's growth: in 60 points it does not get
    past mu = -0.3. On 8 segments each one's growth is the 8th root (<= 23): the branch reaches
    -0.8 with the closed-form radius (to the corrector's 1e-9), period 8 pi and multiplier
    (RK4's error over 8 pi with h = 5e-3, and the central differences', are below 1e-8; 1e-6)."""
    single = _slow_bautin_unstable_branch(_slow_bautin(), 2 * math.pi / _SLOW)
    assert single.status != "range" and min(pt.parameter for pt in single.points) > -0.3
    multiple = _slow_bautin_unstable_branch(_slow_bautin(), 2 * math.pi / _SLOW, segments=8)
    assert multiple.status == "range" and multiple.segments == 8 and len(multiple.points) < 30
    assert multiple.dataset().attrs["shooting_segments"] == 8
    for pt in multiple.points:
        r = bautin_cycle_radius(pt.parameter, -1)
        assert pt.amplitude["x"] == pytest.approx(r, abs=1e-9)
        assert pt.period == pytest.approx(2 * math.pi / _SLOW, abs=1e-9)
        exact = math.exp(2 * math.pi / _SLOW * 4 * r**2 * (1 - r**2))
        assert pt.nontrivial[0].real == pytest.approx(exact, rel=1e-6)
    assert max(pt.nontrivial[0].real for pt in multiple.points) > 1e10


def test_multiple_shooting_on_the_reflected_half_period_map():
    """The same cycles as fixed points of H = -Phi_{T/2} on 4 segments of the half period (only
    the last one reflected): lambda = sqrt(mu), the half period 4 pi; reported as whole orbits."""
    branch = _slow_bautin_unstable_branch(_slow_bautin(symmetric=True), math.pi / _SLOW, segments=4)
    assert branch.status == "range" and branch.half_period_map
    for pt in branch.points:
        r = bautin_cycle_radius(pt.parameter, -1)
        assert pt.amplitude["x"] == pytest.approx(r, abs=1e-9)
        assert pt.period == pytest.approx(math.pi / _SLOW, abs=1e-9)
        assert pt.nontrivial[0].real == pytest.approx(math.exp(math.pi / _SLOW * 4 * r**2 * (1 - r**2)), rel=1e-6)
    ds = branch.dataset()
    assert float(abs(ds["period"] - 2 * math.pi / _SLOW).max()) < 1e-8


def test_multiple_shooting_refuses_what_it_cannot_do():
    problem = _slow_bautin()
    with pytest.raises(ValueError, match="segments must be an integer >= 1"):
        continue_orbits(problem, np.array([0.3, 0.0]), 8 * math.pi, -0.2, p_min=-1, p_max=0, segments=0)
    with pytest.raises(ValueError, match="needs method='dense'"):
        continue_orbits(problem, np.array([0.3, 0.0]), 8 * math.pi, -0.2, p_min=-1, p_max=0, segments=4,
                        method="newton-picard")
    with pytest.raises(ValueError, match="tangent has 4 entries; the unknowns have 10"):
        continue_orbits(problem, np.array([0.3, 0.0]), 8 * math.pi, -0.2, p_min=-1, p_max=0, segments=4,
                        tangent=np.ones(4))


def test_the_branch_point_test_changes_sign_only_where_a_real_multiplier_passes_one():
    """A branch's multipliers come from Rayleigh--Ritz (6 here) or from ARPACK (8, the last cut
    after one member of a complex pair): the lists of the UVLM wing's large LCO at 8.8554 m/s. The
    extra small multipliers must not change the test's sign; a real multiplier from 0.98 to 1.02
    must."""
    from types import SimpleNamespace

    from analysis.stability.continuation import _test_value

    ritz = np.array([0.7775 + 0.1793j, 0.7775 - 0.1793j, 0.2338, 0.0090, -0.00104 + 0.0041j, -0.00104 - 0.0041j])
    cut_pair = np.append(ritz, -0.00244 + 0.00187j)
    extra_real = np.append(ritz, 0.0012)
    signs = {np.sign(_test_value("branch point", SimpleNamespace(nontrivial=mu))) for mu in (ritz, cut_pair, extra_real)}
    assert len(signs) == 1
    below, above = (_test_value("branch point", SimpleNamespace(nontrivial=np.array([m, 0.66, 0.2])))
                    for m in (0.98, 1.02))
    assert below * above < 0
    assert abs(below) == pytest.approx(0.02) and abs(above) == pytest.approx(0.02)


def test_the_doubling_test_sees_a_second_multiplier_pass_minus_one():
    """The UVLM wing's small LCO past its first doubling: its two leading multipliers at 39.443
    and 39.781 m/s (Ritz values). The first is far below -1 at both, the second passes -1
    between them; the most negative one's distance from -1 does not change sign, the test
    must. Two reals below -1 merging into a pair must leave the sign alone."""
    from types import SimpleNamespace

    from analysis.stability.continuation import _marking_multiplier, _test_value

    def test(mu):
        return _test_value("period doubling", SimpleNamespace(nontrivial=np.asarray(mu, dtype=complex)))

    before, after = test([-14.85, -0.688, 2.7e-4]), test([-9.05, -1.493, 1.8e-4])
    assert before * after < 0
    assert abs(before) == pytest.approx(0.312) and abs(after) == pytest.approx(0.493)
    assert test([-0.98, 0.5, -0.01]) * test([-1.02, 0.5, -0.01]) < 0
    assert test([-1.3, -1.2, -0.05]) * test([-1.25 + 0.1j, -1.25 - 0.1j, -0.05]) > 0
    mark = _marking_multiplier("period doubling", SimpleNamespace(nontrivial=np.array([-9.05, -1.02, 0.3])))
    assert mark == pytest.approx(-1.02)


class _LinearMap:
    """A linear map ``x -> A x`` (``self.A``) as a discrete ``Dynamics``: ``advance`` by a
    number of iterations."""

    def advance(self, state: VectorState, duration: float) -> VectorState:
        x = np.asarray(state.values, dtype=np.float64)
        for _ in range(int(round(duration))):
            x = self.A @ x
        return VectorState(state.time + round(duration), x)


class _SecondDoublingMap(_LinearMap):
    """A linear map with the multipliers -2 (fixed) and q: at q = -1 its second multiplier
    passes -1 while the first stays below it, a second period doubling in closed form."""

    def __init__(self, q: float):
        self.A = np.diag([-2.0, q, 0.1, 0.2])


def test_a_second_doubling_is_located_at_q_minus_one():
    template = VectorState(0.0, [0.5, 0.5, 0.5, 0.5])
    problem = OrbitProblem(lambda q, returns: FlowPeriodMap(_SecondDoublingMap(q), template), section=None,
                           discrete=True, parameter="q")
    branch = continue_orbits(problem, np.zeros(4), 1.0, -0.9, p_min=-1.1, p_max=-0.9, direction=-1, step=0.03,
                             max_step=0.03, tol=1e-12, locate_tol=1e-9)
    (doubling,) = [sp for sp in branch.special_points if sp.kind == "period doubling"]
    # a linear map: the multipliers are exact up to the finite differences' round-off
    assert doubling.located and doubling.parameter == pytest.approx(-1.0, abs=1e-6)
    assert doubling.multiplier.real == pytest.approx(-1.0, abs=1e-6)


class _MergingPairMap(_LinearMap):
    """A linear map whose fixed point 0 has the multipliers -1.2 +- sqrt(q) and 0.1 +- 0.05i:
    for q > 0 two real ones below -1, for q < 0 a pair of modulus sqrt(1.44 - q) > 1. At
    q = 0 the two reals merge off the unit circle, so the largest pair's modulus jumps from
    0.112 to 1.2 there and no multiplier crosses the unit circle."""

    def __init__(self, q: float):
        self.A = np.zeros((4, 4))
        self.A[:2, :2] = [[-1.2, 1.0], [q, -1.2]]
        self.A[2:, 2:] = [[0.1, 0.05], [-0.05, 0.1]]


def test_a_test_function_that_jumps_is_not_a_located_crossing():
    """Where two real multipliers merge into a pair off the unit circle, the Neimark--Sacker test
    function (the largest pair's modulus - 1) changes sign by a jump. Brent converges onto the
    jump, but the marking multiplier there is 0.2 off the unit circle, more than the 0.02 a
    crossing located to 1e-9 in the arclength can be: the point is kept as not located."""
    template = VectorState(0.0, [0.5, 0.5, 0.5, 0.5])
    problem = OrbitProblem(lambda q, returns: FlowPeriodMap(_MergingPairMap(q), template), section=None,
                           discrete=True, parameter="q")
    branch = continue_orbits(problem, np.zeros(4), 1.0, 0.01, p_min=-0.02, p_max=0.011, direction=-1, step=0.005,
                             max_step=0.005, tol=1e-12, locate_tol=1e-9)
    (flag,) = [sp for sp in branch.special_points if sp.kind == "Neimark-Sacker"]
    assert abs(flag.parameter) < 1e-6 and not flag.located and not flag.crossing
    assert abs(abs(flag.multiplier) - 1.2) < 1e-3
    assert int(branch.dataset()["special_located"][0]) == -1


def test_a_passage_through_a_hopf_vertex_that_turns_back_in_the_parameter_is_a_collapse():
    """The strip wing's asymmetric orbits near the static branches' Hopf point (U_H = 18.1496 m/s):
    sizes 170.8, 62.1, then 52.8 past the vertex and 170.1 back up. The size's fall from 62.1 to
    52.8, continued, reaches zero 3.6 arclength units on, beyond the last step of 0.63, so the
    size alone does not read it as the passage; the parameter's turn across the minimum does.
    The speed extrapolated from p = p_H + c size^2 through 62.1 and 52.8 is 18.154 m/s, within
    5e-3 of U_H (the size^4 error at a size a sixteenth of the branch's largest)."""
    from types import SimpleNamespace

    from analysis.stability.continuation import _collapse

    rows = [(20.785, 0.47535, 842.8, 0.0, -0.23), (19.4102, 0.47271, 170.8, 4.263, -0.2054),
            (18.3527, 0.47047, 62.1, 4.890, -0.1109), (18.2977, 0.47035, 52.8, 5.518, 0.1012)]
    points = [SimpleNamespace(parameter=U, period=T, size=size, arclength=s, tangent=np.array([0.0, dp]),
                              orbit=SimpleNamespace(x=np.zeros(1), returns=2)) for U, T, size, s, dp in rows]
    assert _collapse(points, 0.1) is None  # still falling: no minimum yet
    back_up = SimpleNamespace(parameter=19.4016, period=0.47269, size=170.1, arclength=6.145,
                              tangent=np.array([0.0, 0.2214]), orbit=SimpleNamespace(x=np.zeros(1), returns=2))
    hopf = _collapse(points + [back_up], 0.1)
    assert hopf is not None and hopf.kind == "Hopf"
    assert hopf.parameter == pytest.approx(18.1496, abs=5e-3)
    same_side = SimpleNamespace(**{**vars(back_up), "tangent": np.array([0.0, -0.2])})
    assert _collapse(points[:3] + [SimpleNamespace(**{**vars(points[3]), "tangent": np.array([0.0, -0.1])}),
                                   same_side], 0.1) is None
