"""Chaos diagnostics through the State/Dynamics protocols (analysis.response.chaos, analysis.dynamics.models)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy.linalg import expm

from analysis.dynamics.models import HenonMap, LogisticMap, LorenzFlow, VectorState, synthetic_run
from analysis.dynamics.protocols import Dynamics, State
from analysis.response.chaos import (
    benettin_lyapunov,
    run_separation,
    separation_exponent,
    twin_separation,
    weighted_norm,
    zero_one_test,
)


def test_reference_models_satisfy_the_protocols():
    state = VectorState(0.0, (1.0, 2.0, 3.0))
    assert isinstance(state, State)
    for model in (LorenzFlow(), HenonMap(), LogisticMap()):
        assert isinstance(model, Dynamics)
    moved = LorenzFlow().advance(state, 0.5)
    assert moved is not state and moved.time == pytest.approx(0.5)
    np.testing.assert_array_equal(state.vector(), [1.0, 2.0, 3.0])  # argument untouched
    twin = state.with_vector(np.array([4.0, 5.0, 6.0]))
    assert twin.time == state.time and np.array_equal(twin.vector(), [4.0, 5.0, 6.0])
    with pytest.raises(ValueError, match="shape"):
        state.with_vector(np.zeros(2))
    with pytest.raises(ValueError, match="whole multiple"):
        LorenzFlow(step=0.01).advance(state, 0.015)
    with pytest.raises(ValueError, match="whole multiple"):
        HenonMap().advance(VectorState(0, (0.1, 0.1)), 2.5)


def test_lorenz_largest_exponent():
    # Reference 0.9056 (Sprott); RK4 at h = 0.01 changes the map's exponent by O(h^4),
    # negligible. 3000 time units give a segment standard error of ~0.003, a tenth of
    # the +-0.03 tolerance.
    estimate = benettin_lyapunov(LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0)), renormalisation_interval=1.0,
                                 n_renormalisations=3000, transient=50.0, n_segments=10)
    assert estimate.exponent == pytest.approx(0.9056, abs=0.03)
    assert estimate.standard_error < 0.01
    assert estimate.segment_exponents.size == 10
    assert np.mean(estimate.segment_exponents) == pytest.approx(estimate.exponent, rel=1e-12)


def test_henon_largest_exponent():
    # Reference 0.4192 (Sprott). 10^6 iterations give a standard error ~4e-4, an
    # order below the +-0.005 tolerance; renormalising every 10 iterations keeps the
    # separation below 1e-8 * e^4.2 ~ 7e-7, deep in the linear regime.
    estimate = benettin_lyapunov(HenonMap(), VectorState(0.0, (0.1, 0.1)), renormalisation_interval=10,
                                 n_renormalisations=100_000, transient=100, n_segments=20)
    assert estimate.exponent == pytest.approx(0.4192, abs=0.005)
    assert estimate.standard_error < 0.005 / 3


def test_logistic_map_exponent_is_ln2():
    # At r = 4 the map is conjugate to the tent map: the sum of ln|f'| telescopes to
    # n ln 2 plus a bounded term, so 20000 iterations are already far inside +-0.005.
    estimate = benettin_lyapunov(LogisticMap(4.0), VectorState(0.0, (0.3,)), renormalisation_interval=1,
                                 n_renormalisations=20_000, perturbation=1e-9, transient=100)
    assert estimate.exponent == pytest.approx(math.log(2.0), abs=0.005)


class _LinearState:
    """A composite state like the wing's: structure (2), wake (3), kept apart internally."""

    def __init__(self, time, structure, wake):
        self.time = float(time)
        self.structure = np.array(structure, dtype=float)
        self.wake = np.array(wake, dtype=float)

    def copy(self):
        return _LinearState(self.time, self.structure, self.wake)

    def vector(self):
        return np.concatenate([self.structure, self.wake])

    def with_vector(self, v):
        return _LinearState(self.time, v[:2], v[2:])


class _LinearFlow:
    """x' = A x, advanced exactly by the matrix exponential."""

    def __init__(self, matrix):
        self.matrix = matrix
        self._propagators = {}

    def advance(self, state, duration):
        if duration not in self._propagators:
            self._propagators[duration] = expm(self.matrix * duration)
        v = self._propagators[duration] @ state.vector()
        return _LinearState(state.time + duration, v[:2], v[2:])


def test_benettin_on_a_composite_state_with_weights():
    # A linear flow with eigenvalues 0.3 (in the coupled structure-wake block), -0.2, -1,
    # -0.5 +- 2i: the largest exponent is exactly 0.3, in any norm. Weights as the
    # wing would use them (1/m, 1/rad, 1/wake scale) must not change it.
    rng = np.random.default_rng(1)
    basis = rng.standard_normal((5, 5))
    block = np.diag([0.3, -0.2, -1.0, 0.0, 0.0])
    block[3:, 3:] = [[-0.5, 2.0], [-2.0, -0.5]]
    flow = _LinearFlow(basis @ block @ np.linalg.inv(basis))
    # the reference sits on the equilibrium (an unstable trajectory would outgrow d0 in
    # round-off); the twin then measures the linearisation, which here is the flow itself
    start = _LinearState(0.0, [0.0, 0.0], [0.0, 0.0, 0.0])
    assert isinstance(start, State) and isinstance(flow, Dynamics)
    for weights in (None, [100.0, 10.0, 1.0, 1.0, 0.0]):
        estimate = benettin_lyapunov(flow, start, renormalisation_interval=1.0, n_renormalisations=40,
                                     alignment=30, n_segments=4, weights=weights, perturbation=1e-6)
        # after 30 alignment intervals the slower modes are e^-15 of the leading one
        assert estimate.exponent == pytest.approx(0.3, abs=1e-6)
    offset = np.array([1e-6, 0.0, 0.0, 0.0, 0.0])  # "d0 = 1e-6 in plunge"
    estimate = benettin_lyapunov(flow, start, renormalisation_interval=1.0, n_renormalisations=40,
                                 alignment=30, n_segments=4, perturbation=offset)
    assert estimate.perturbation_size == pytest.approx(1e-6)
    assert estimate.exponent == pytest.approx(0.3, abs=1e-6)


class _GrowingWakeState:
    """An unstable oscillator (exponent 0.2) that sheds one 'wake' value per step, up to 50.

    Like the wing's wake before the far-wake policy caps it, the vector grows with time.
    """

    def __init__(self, time, structure, wake):
        self.time, self.structure, self.wake = float(time), np.array(structure, float), np.array(wake, float)

    def copy(self):
        return _GrowingWakeState(self.time, self.structure, self.wake)

    def vector(self):
        return np.concatenate([self.structure, self.wake])

    def with_vector(self, v):
        return _GrowingWakeState(self.time, v[:2], v[2:])


class _SheddingFlow:
    step = 0.1
    propagator = expm(0.1 * np.array([[0.2, 3.0], [-3.0, 0.2]]))  # growth 0.2, rotation 3 rad/s

    def advance(self, state, duration):
        structure, wake = state.structure, state.wake
        for _ in range(int(round(duration / self.step))):
            structure = self.propagator @ structure
            wake = np.concatenate([[structure[0]], wake])[:50]
        return _GrowingWakeState(state.time + duration, structure, wake)


def test_benettin_with_weights_of_a_growing_state():
    # The wake holds past structure values, so it grows at the structure's rate: exponent
    # 0.2 exactly (rotation makes ln d oscillate; over whole rotation periods 2 pi / 3 s it
    # cancels, and 50 renormalisations of 2.1 s leave a bounded-term error ~1/T).
    weights = lambda state: np.concatenate([[1.0, 1.0], np.full(state.wake.size, 0.1)])  # noqa: E731
    start = _GrowingWakeState(0.0, [0.0, 0.0], [])
    estimate = benettin_lyapunov(_SheddingFlow(), start, renormalisation_interval=2.1, n_renormalisations=50,
                                 alignment=5, n_segments=5, weights=weights, perturbation=1e-6)
    assert estimate.exponent == pytest.approx(0.2, abs=0.01)
    with pytest.raises(ValueError, match="weights must have shape"):  # fixed weights cannot follow the growth
        benettin_lyapunov(_SheddingFlow(), start, renormalisation_interval=2.1, n_renormalisations=50,
                          weights=[1.0, 1.0], perturbation=1e-6)


def test_benettin_reports_bad_settings_and_collapse():
    lorenz, start = LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0))
    for kwargs, word in [({"renormalisation_interval": 0.0}, "renormalisation_interval"),
                         ({"n_renormalisations": 5, "n_segments": 10}, "n_renormalisations"),
                         ({"perturbation": -1.0}, "perturbation"),
                         ({"weights": [1.0, 1.0]}, "weights"),
                         ({"transient": -1.0}, "transient")]:
        settings = {"renormalisation_interval": 1.0, "n_renormalisations": 20, **kwargs}
        with pytest.raises(ValueError, match=word):
            benettin_lyapunov(lorenz, start, **settings)
    # 1e-300 next to values of order 1 is lost in round-off: the twin equals the reference
    with pytest.raises(FloatingPointError, match="round-off"):
        benettin_lyapunov(HenonMap(), VectorState(0.0, (0.1, 0.1)), renormalisation_interval=1,
                          n_renormalisations=20, perturbation=1e-300)


def test_weighted_norm():
    assert weighted_norm(np.array([3.0, 4.0])) == pytest.approx(5.0)
    assert weighted_norm(np.array([3.0, 4.0]), np.array([0.0, 2.0])) == pytest.approx(8.0)


def test_twin_separation_exponent_on_lorenz():
    # Twin trajectories 1e-10 apart, fitted between one decade above the floor and one
    # decade below saturation. A single finite-time estimate scatters around the
    # Lyapunov exponent (measured over 12 starts: mean 0.888, s.d. 0.028; reported
    # uncertainties 0.017-0.043, worst deviation 1.9 of them): each must cover 0.9056
    # within 3 of its own uncertainties, and the mean of 4 within 0.06 (2 s.d.
    # of a single fit, covering the -0.02 finite-time bias).
    lorenz = LorenzFlow()
    state = lorenz.advance(VectorState(0.0, (1.0, 1.0, 1.0)), 50.0)
    fits = []
    for seed in range(4):
        distance = twin_separation(lorenz, state, 1e-10, duration=40.0, sample_interval=0.05, seed=seed,
                                   time_units="1")
        fit = separation_exponent(distance)
        assert abs(fit.exponent - 0.9056) < 3 * fit.uncertainty
        assert fit.growth > math.log(1e6)  # the region spans most of the 10 decades of growth
        fits.append(fit.exponent)
        state = lorenz.advance(state, 7.0)
    assert np.mean(fits) == pytest.approx(0.9056, abs=0.06)


def test_separation_fit_on_a_synthetic_curve():
    # d(t): flat at 1e-6 until t = 7 s, then e^{1.3 (t - 7)} with a 2.2 Hz wiggle, saturating
    # at 0.1 (logistic); the fit region must sit inside the growth phase and find 1.3 /s.
    t = np.arange(0.0, 25.0, 0.01)
    growth = 1e-6 * np.exp(1.3 * np.clip(t - 7.0, 0.0, None)) * (1 + 0.3 * np.sin(2 * np.pi * 2.2 * t))
    d = growth / (1 + growth / 0.1)
    fit = separation_exponent(xr.DataArray(d, dims="time", coords={"time": t}))
    # inside the growth phase: after the plateau, before d nears its saturation at 0.1
    assert 7.0 <= fit.t_start < fit.t_end < 7.0 + math.log(0.1 / 1e-6) / 1.3
    # Bias sources: the wiggle (+-0.3 neper) over a ~7-neper rise, and the logistic bend
    # (-0.1 neper at d = 0.01, the region's end) over the same rise: ~0.02 /s each at most.
    assert fit.exponent == pytest.approx(1.3, abs=0.04)
    assert fit.uncertainty < 0.05


def test_separation_without_growth_gives_nan_with_a_reason():
    t = np.arange(0.0, 20.0, 0.01)
    d = 1e-6 * (1 + 0.5 * np.sin(2 * np.pi * 2.2 * t)) + 1e-8 * t  # periodic: linear phase drift only
    fit = separation_exponent(xr.DataArray(d, dims="time", coords={"time": t}))
    assert math.isnan(fit.exponent) and fit.reason
    with pytest.raises(ValueError, match="finite"):
        separation_exponent(xr.DataArray(np.zeros(5), dims="time", coords={"time": np.arange(5.0)}))


def test_run_separation_of_two_runs():
    t = np.arange(0.0, 10.0, 0.01)
    a = synthetic_run(t, h=np.zeros_like(t), h_dot=np.zeros_like(t), alpha=np.sin(t), alpha_dot=np.cos(t))
    b = synthetic_run(t, h=1e-6 * np.exp(t), h_dot=np.zeros_like(t), alpha=np.sin(t), alpha_dot=np.cos(t))
    d = run_separation(a, b)
    np.testing.assert_allclose(d.values, 1e-6 * np.exp(t), rtol=1e-12)
    d_weighted = run_separation(a, b, weights=[100.0, 1.0, 1.0, 1.0])
    np.testing.assert_allclose(d_weighted.values, 1e-4 * np.exp(t), rtol=1e-12)
    with pytest.raises(ValueError, match="same time"):
        run_separation(a, b.assign_coords(time=t + 0.005))


def test_zero_one_test_separates_chaos_from_periodic_data():
    # Logistic map at r = 3.97 is chaotic: K -> 1. A period-2 sequence with 1e-9 jitter
    # is regular: with c kept away from pi its K is the correlation of a bounded
    # oscillation with n, near 0. Thresholds 0.9 / 0.1 as for the Rossler checks.
    x, chaotic = 0.3, []
    for _ in range(1500):
        x = 3.97 * x * (1 - x)
        chaotic.append(x)
    assert zero_one_test(chaotic[500:]).K > 0.9
    rng = np.random.default_rng(0)
    period_two = np.tile([0.2, 0.7], 500) + 1e-9 * rng.standard_normal(1000)
    assert abs(zero_one_test(period_two).K) < 0.1
    with pytest.raises(ValueError, match="at least 50"):
        zero_one_test(np.ones(10))
    with pytest.raises(ValueError, match="c_range"):
        zero_one_test(chaotic, c_range=(0.0, 1.0))
