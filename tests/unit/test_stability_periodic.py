"""Periodic orbits by shooting, Floquet multipliers, period doublings (analysis.stability.periodic).

Reference values: the van der Pol-type oscillator x'' - (p - x^2) x' + x = 0 at p = 0.2 has
period 6.298877 and Floquet multipliers (1, 0.282827); the Rossler system (a = b = 0.2)
doubles its period at c = 2.832445 and 3.837358 (the required values). The flows are RK4
with steps of 1e-3 (van der Pol) and 2e-3 (Rossler): global errors ~1e-11 and ~1e-10 on
these orbits, far below the tolerances, so what is tested is the shooting itself.
"""

from __future__ import annotations

import numpy as np
import pytest

from analysis.dynamics.bifurcation_models import RosslerFlow, VanDerPolType
from analysis.dynamics.models import VectorState
from analysis.stability.periodic import (
    FlowPeriodMap,
    PeriodicOrbit,
    ShootingFailure,
    approach_orbit,
    attach_multipliers,
    locate_period_doubling,
    orbit_bifurcation,
    shoot,
)


def _orbit(flow, start, *, section, direction, returns=None, transient=200.0, method="auto", **options):
    near, period, k = approach_orbit(flow, VectorState(0.0, start), section=section, direction=direction,
                                     sample=0.01, transient=transient, returns=returns)
    period_map = FlowPeriodMap(flow, near)
    return shoot(period_map, period_map.scaled(near), period, section=section, method=method, **options), k


def test_van_der_pol_period_and_floquet_multipliers():
    orbit, k = _orbit(VanDerPolType(0.2), [0.5, 0.0], section=1, direction=-1, transient=60.0, tol=1e-12)
    assert k == 1
    # 6.298877 and 0.282827 are this fixed-step flow's own values, quoted to 7 digits
    # (rounding 5e-7): the flow has no adaptive step or stopping test, so they are the same
    # on every machine to round-off (~1e-13 after shooting to 1e-12); the dense multipliers'
    # central differences (1e-6) err by ~1e-10. 1e-5 is twenty times the quoting error.
    assert orbit.period == pytest.approx(6.298877, abs=1e-5)
    np.testing.assert_allclose(np.sort(orbit.multipliers.real)[::-1], [1.0, 0.282827], atol=1e-5)
    assert orbit.stable and orbit_bifurcation(orbit) == "stable"
    # the orbit's section point really returns to itself after one period
    period_map = FlowPeriodMap(VanDerPolType(0.2), VectorState(0.0, orbit.x))
    np.testing.assert_allclose(period_map(orbit.x, orbit.period), orbit.x, atol=1e-11)


def _rossler_doubling(c_start: float, low: float, high: float, returns: int) -> float:
    first, k = _orbit(RosslerFlow(c_start), [1.0, 1.0, 0.0], section=1, direction=1, transient=300.0,
                      returns=returns, tol=1e-11)
    assert k == returns
    orbits = {c_start: first}

    def orbit_at(c: float) -> PeriodicOrbit:
        nearest = orbits[min(orbits, key=lambda q: abs(q - c))]   # natural-parameter continuation
        period_map = FlowPeriodMap(RosslerFlow(c), VectorState(0.0, nearest.x))
        orbits[c] = shoot(period_map, nearest.x, nearest.period, section=1, tol=1e-11, parameter=c)
        return orbits[c]

    crossing = locate_period_doubling(orbit_at, low, high, tol=1e-7, grid=np.linspace(low, high, 5)[1:-1])
    after = orbit_at(crossing.high + 1e-3)
    assert orbit_bifurcation(after) == "period doubling"
    return crossing.speed


def test_rossler_first_two_period_doublings():
    # period-1 from c = 2.7 (stable), period-2 (two section returns) from c = 3.5 (stable).
    # Located to 1e-7 from dense multipliers (central differences, error ~1e-10, so the
    # zero of mu + 1 moves by ~1e-10 / |d mu / d c| ~ 1e-9); the references are quoted to
    # 6 decimals of this computation (the literature gives 2.83 and 3.84), and 1e-4 is what
    # they are asked to agree to: two hundred times the quoting error (5e-7).
    assert _rossler_doubling(2.7, 2.7, 2.95, returns=1) == pytest.approx(2.832445, abs=1e-4)
    assert _rossler_doubling(3.5, 3.5, 3.95, returns=2) == pytest.approx(3.837358, abs=1e-4)


class VanDerPolWithModes:
    """The van der Pol-type oscillator driving decaying modes ``z_k' = -kappa_k z_k + x^2``
    (one-way coupling): its multipliers are van der Pol's plus ``exp(-kappa_k T)``. Numpy RK4."""

    def __init__(self, p: float = 0.2, kappa=(0.7, 1.5, 3.0, 6.0, 12.0, 25.0, 40.0, 60.0), max_step: float = 0.02):
        self.p, self.kappa, self.max_step = p, np.asarray(kappa), max_step

    def rhs(self, u: np.ndarray) -> np.ndarray:
        x, v = u[0], u[1]
        return np.concatenate([[v, (self.p - x * x) * v - x], -self.kappa * u[2:] + x * x])

    def advance(self, state: VectorState, duration: float) -> VectorState:
        n = max(1, int(np.ceil(duration / self.max_step - 1e-9)))
        h = duration / n
        u = state.values.copy()
        for _ in range(n):
            k1 = self.rhs(u)
            k2 = self.rhs(u + 0.5 * h * k1)
            k3 = self.rhs(u + 0.5 * h * k2)
            k4 = self.rhs(u + h * k3)
            u = u + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return VectorState(state.time + duration, u)


def _van_der_pol_orbit():
    """The Van der Pol flow with decaying modes, the period map near its LCO, the start
    ``(x0, period)`` and the orbit by dense Newton to 1e-11."""
    flow = VanDerPolWithModes()
    start = VectorState(0.0, np.concatenate([[0.9, 0.0], np.zeros(8)]))
    near, period, _ = approach_orbit(flow, start, section=1, direction=-1, sample=0.02, transient=60.0, returns=1)
    period_map = FlowPeriodMap(flow, near)
    x0 = period_map.scaled(near)
    return flow, period_map, x0, period, shoot(period_map, x0, period, section=1, method="dense", tol=1e-11)


def test_newton_picard_agrees_with_dense_newton():
    # Same period map, two solvers: dense Newton on the bordered (n+1) system, and
    # Newton--Picard with a 3-vector subspace (multipliers 1, 0.28, 0.012) and Picard
    # iteration on the rest (multipliers <= exp(-1.5 T) = 8e-5). Both converge to 1e-11.
    flow, period_map, x0, period, dense = _van_der_pol_orbit()
    picard = shoot(period_map, x0, period, section=1, method="newton-picard", subspace=3, tol=1e-11,
                   n_multipliers=4)
    assert picard.period == pytest.approx(dense.period, abs=1e-9)
    np.testing.assert_allclose(picard.x, dense.x, atol=1e-9)
    # Newton--Picard's multipliers come from ARPACK on forward differences (eps = 1e-6), the
    # dense ones from central differences: the difference is the forward truncation
    # (eps / 2) |Phi''| ~ 2.4e-7, which scales with eps (4.8e-7 at 2 eps, 1.2e-7 at eps / 2)
    # and is the same on every machine (the RK4 flow has no stopping test whose last bits
    # vary; round-off / eps ~ 1e-10, ARPACK's tol 1e-8). 1e-6 is four times it.
    np.testing.assert_allclose(picard.multipliers[:3], dense.multipliers[:3], atol=1e-6)
    T = dense.period
    expected = sorted([1.0, float(np.sort(dense.multipliers.real)[-2]), *np.exp(-flow.kappa * T)], reverse=True)
    np.testing.assert_allclose(np.sort(dense.multipliers.real)[::-1][:4], expected[:4], atol=1e-7)


def test_ritz_multipliers_on_the_newton_picard_subspace_match_arpack_with_fewer_maps():
    # The orbit of test_newton_picard_agrees_with_dense_newton. Its multipliers again, by
    # Rayleigh--Ritz on the Newton subspace the shooting kept (4 vectors: 1, 0.28, 0.012 and
    # the next mode's 8e-5) instead of ARPACK: the same values to the difference quotients'
    # truncation (2.4e-7, see that test; 1e-6 is four times it), each with an error estimate
    # (condition number x eigen-residual measured on M itself) below the 1e-4 asked, in
    # fewer period maps than ARPACK's.
    _, period_map, x0, period, dense = _van_der_pol_orbit()
    ritz = shoot(period_map, x0, period, section=1, method="newton-picard", subspace=3, tol=1e-11,
                 multipliers="ritz")
    arnoldi = shoot(period_map, x0, period, section=1, method="newton-picard", subspace=3, tol=1e-11,
                    n_multipliers=4)
    np.testing.assert_allclose(ritz.multipliers[:3], dense.multipliers[:3], atol=1e-6)
    assert ritz.ritz_error is not None and ritz.ritz_error <= 1e-4
    assert ritz.counts["multipliers"] < arnoldi.counts["multipliers"]
    # the phases account for every period map, and only the multipliers' phase differs
    for orbit in (ritz, arnoldi):
        assert sum(orbit.counts.values()) == orbit.evaluations
        assert set(orbit.counts) == {"residual", "subspace", "newton", "picard", "multipliers"}
    assert {k: v for k, v in ritz.counts.items() if k != "multipliers"} == \
        {k: v for k, v in arnoldi.counts.items() if k != "multipliers"}
    # a dense orbit has no subspace: "ritz" falls back to the dense multipliers
    again = PeriodicOrbit(x=dense.x, period=dense.period, multipliers=np.zeros(0, dtype=complex), residual=0.0,
                          iterations=0, method="dense", evaluations=0)
    attach_multipliers(period_map, again, 4, method="ritz")
    np.testing.assert_allclose(again.multipliers, dense.multipliers, atol=1e-12)
    with pytest.raises(ValueError, match="multipliers must be 'arnoldi' or 'ritz'"):
        attach_multipliers(period_map, again, 4, method="lapack")


def test_orbit_bifurcation_labels():
    def orbit(*mu):
        return PeriodicOrbit(x=np.zeros(2), period=1.0, multipliers=np.array([1.0, *mu], dtype=complex),
                             residual=0.0, iterations=0, method="dense", evaluations=0)

    assert orbit_bifurcation(orbit(0.5)) == "stable"
    assert orbit_bifurcation(orbit(-1.2)) == "period doubling"
    assert orbit_bifurcation(orbit(1.3)) == "fold"
    assert orbit_bifurcation(orbit(0.9 + 0.6j, 0.9 - 0.6j)) == "Neimark-Sacker"
    assert not orbit(-1.2).stable and orbit(0.5).stable


def test_a_decaying_motion_has_no_orbit():
    # van der Pol with p < 0: the origin is a stable focus, the section points stop moving
    with pytest.raises(ShootingFailure):
        approach_orbit(VanDerPolType(-0.5), VectorState(0.0, [0.5, 0.0]), section=1, direction=-1,
                       sample=0.01, transient=100.0, max_time=200.0)
    with pytest.raises(ValueError, match="direction"):
        approach_orbit(VanDerPolType(0.2), VectorState(0.0, [0.5, 0.0]), section=1, direction=0, sample=0.01,
                       transient=1.0)


def test_continuation_halves_a_failing_step_and_names_the_speeds_when_it_gives_up():
    from analysis.stability.periodic import ShootingFailure, continue_with_halving

    # A fake branch whose Newton converges only within 0.1 of the start: 21.5 -> 21.9 must go
    # through 21.7 and 21.6 / 21.8 (midpoints), and each step must start from the nearest.
    accepted = []

    def step(entry, U):
        if abs(U - entry) > 0.1 + 1e-12:
            raise RuntimeError("Newton diverged")
        accepted.append((entry, U))
        return U

    known = {21.5: 21.5}
    continue_with_halving(known, 21.9, step, max_halvings=3)
    assert known[21.9] == 21.9
    assert sorted(known) == pytest.approx([21.5, 21.6, 21.7, 21.8, 21.9])
    assert [U for _, U in accepted] == pytest.approx([21.6, 21.7, 21.8, 21.9])  # each from its neighbour
    # a branch that never continues: the error names the step that failed last and the halvings
    with pytest.raises(ShootingFailure, match="from 21.5 to 21.6 failed after 2 step halvings: x"):
        continue_with_halving({21.5: 21.5}, 21.9, lambda entry, U: (_ for _ in ()).throw(RuntimeError("x")),
                              max_halvings=2)


class _LinearMap:
    """Period map ``x -> A x`` of a linear system with a chosen eigenvector of a multiplier
    below -1 (the doubling direction), for :func:`doubling_direction`."""

    def __init__(self, A):
        self.A = A

    def __call__(self, x, period):
        return self.A @ x


@pytest.mark.parametrize("with_subspace", [False, True])
def test_doubling_direction_is_the_eigenvector_of_the_negative_multiplier(with_subspace):
    from analysis.stability.periodic import doubling_direction

    rng = np.random.default_rng(3)
    n = 7
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    # multipliers 1 (trivial), -1.3 (past a doubling), 0.6, and small ones; a non-normal A
    values = np.array([1.0, -1.3, 0.6, 0.05, -0.02, 0.01, 0.001])
    S = Q @ np.diag(1.0 + rng.uniform(0, 1, n)) @ Q.T        # a non-orthogonal eigenbasis
    A = S @ np.diag(values) @ np.linalg.inv(S)
    expected = S[:, 1] / S[:, 1][np.argmax(np.abs(S[:4, 1]))]
    # Newton--Picard keeps an orthonormal basis of the dominant subspace (here 3 vectors)
    subspace = np.linalg.qr(S[:, :3])[0] if with_subspace else None
    orbit = PeriodicOrbit(x=np.zeros(n), period=1.0, multipliers=values.astype(complex), residual=0.0,
                          iterations=0, method="test", evaluations=0, subspace=subspace)
    v, mu, residual = doubling_direction(_LinearMap(A), orbit)
    assert mu == pytest.approx(-1.3, abs=1e-8)        # finite differences of a linear map: exact to rounding
    np.testing.assert_allclose(v, expected, atol=1e-7)
    assert residual < 1e-7
    assert np.max(np.abs(v[:4])) == pytest.approx(1.0)


def test_doubling_transient_needs_a_multiplier_past_minus_one():
    from analysis.stability.periodic import doubling_transient

    # ln 100 / ln 1.5 = 11.36 periods of growth, plus 20 to settle
    assert doubling_transient(0.5, -1.5) == pytest.approx(0.5 * (np.log(100) / np.log(1.5) + 20))
    for mu in (-1.0, -0.9, 1.2, float("nan")):
        with pytest.raises(ValueError, match="past a period doubling"):
            doubling_transient(0.5, mu)


def test_floquet_cli_locates_the_rossler_doubling_through_the_grid_it_is_given(tmp_path):
    # The grid's speeds are continued through in order: the sign change lies between 2.8 and
    # 2.85, so Brent starts from that bracket; the required 2.832445 within 1e-4.
    import json

    from analysis.cli import main

    path = tmp_path / "pd.json"
    assert main(["floquet", "--system", "rossler", "--c", "2.7", "--pd", "2.7", "2.95", "--grid", "2.8", "2.85",
                 "--tol", "1e-6", "--json", str(path)]) == 0
    crossing = json.loads(path.read_text())["period_doubling"]
    assert abs(crossing["speed"] - 2.832445) < 1e-4
    assert 2.8 <= crossing["bracket_low"] <= crossing["bracket_high"] <= 2.85
