"""Hamming's predictor-corrector (solver.integrator) against docs/model.md, the coupling and known solutions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from solver.integrator import (
    CorrectorDidNotConverge,
    HammingHistory,
    HammingIntegrator,
    NonFiniteState,
)

OMEGA = 2 * np.pi  # linear oscillator x'' = -omega^2 x, period 1 s


def oscillator(t: float, y: np.ndarray) -> np.ndarray:
    return np.array([y[1], -OMEGA**2 * y[0]])


def oscillator_exact(t: float) -> np.ndarray:
    return np.array([np.cos(OMEGA * t), -OMEGA * np.sin(OMEGA * t)])


def observed_orders(errors: np.ndarray) -> np.ndarray:
    return np.log2(errors[:-1] / errors[1:])


# ------------------------------------------------------------------ the formulas, one step at a time
def test_each_step_is_the_fixed_point_of_its_corrector_with_the_paper_coefficients():
    """For y' = lam y the converged corrector has a closed form; compute every step of
    docs/model.md, the coupling by hand (start-up pairs, then Hamming with modifier, Eq. 12-13) and
    compare. Tolerance: the corrector stops at |dy| < 1e-15 with contraction
    3 dt |lam| / 8 ~ 0.04, so the result is the fixed point to ~1e-16."""
    lam, dt = -0.7, 0.1
    integ = HammingIntegrator(lambda t, y: lam * y, dt, tol=1e-15, max_iter=200, startup="paper")
    _, ys, _ = integ.integrate(0.0, [1.0], 6)
    y = [1.0]
    f = [lam]
    te = 0.0
    # step 1: modified Euler y1 = y0 + dt/2 (lam y1 + f0)
    y.append((y[0] + dt / 2 * f[0]) / (1 - dt / 2 * lam))
    f.append(lam * y[1])
    # step 2: AM2 y2 = y1 + dt/12 (5 lam y2 + 8 f1 - f0)
    y.append((y[1] + dt / 12 * (8 * f[1] - f[0])) / (1 - 5 * dt / 12 * lam))
    f.append(lam * y[2])
    # step 3: AM3 y3 = y2 + dt/24 (9 lam y3 + 19 f2 - 5 f1 + f0)
    y.append((y[2] + dt / 24 * (19 * f[2] - 5 * f[1] + f[0])) / (1 - 9 * dt / 24 * lam))
    f.append(lam * y[3])
    for i in range(3, 6):  # Hamming: predictor (7), corrector (10), te (12), final (13)
        p = y[i - 3] + 4 * dt / 3 * (2 * f[i] - f[i - 1] + 2 * f[i - 2])
        c = (9 * y[i] - y[i - 2] + 3 * dt * (2 * f[i] - f[i - 1])) / 8 / (1 - 3 * dt / 8 * lam)
        te = 9 / 121 * (c - p)
        y.append(c - te)
        f.append(lam * y[-1])
    np.testing.assert_allclose(ys[:, 0], y, rtol=2e-15, atol=0)


def test_modifier_sets_the_first_corrector_guess():
    """Eq. 8-9 (``first_guess="modifier"``): the first evaluation of a Hamming step is at
    p + 112/9 te(i), and te = 0 on the first Hamming step (i = 3)."""
    dt = 0.05
    trials: list[tuple[float, np.ndarray]] = []

    def rhs(t, y):
        trials.append((t, y.copy()))
        return oscillator(t, y)

    integ = HammingIntegrator(rhs, dt, tol=1e-13, max_iter=100, first_guess="modifier")
    history = integ.start(0.0, [1.0, 0.0])
    for _ in range(5):
        previous = history
        trials.clear()
        history, _ = integ.step(previous)
        if previous.step >= 3:
            y, f = previous.y, previous.f
            p = y[3] + 4 * dt / 3 * (2 * f[0] - f[1] + 2 * f[2])
            expected = p + 112 / 9 * previous.te
            if previous.step == 3:
                assert np.all(previous.te == 0.0)
            np.testing.assert_allclose(trials[0][1], expected, rtol=0, atol=1e-15)
    assert np.any(history.te != 0.0)


def test_extrapolated_first_guess_starts_at_the_extrapolated_fixed_point_and_saves_iterations():
    """The default first guess: from the fifth Hamming step (i >= 7) on, the first
    evaluation is at p + 121/9 (4 te(i) - 6 te(i-1) + 4 te(i-2) - te(i-3)) in every
    component whose te has a third difference smaller than its first, elsewhere and
    before it at the modifier's p + 112/9 te(i). On the Duffing oscillator at tol 1e-12 it takes
    fewer corrector iterations than the modifier, and the two runs agree to the
    corrector's own error: each step's converged value is within about tol of the
    fixed point whatever the start, and 2000 such differences, carried by a flow that
    does not amplify them much over 20 s, stay below 1e-10 (1e-12 measured)."""
    dt = 0.01
    trials: list[np.ndarray] = []

    def rhs(t, y):
        trials.append(y.copy())
        return duffing(t, y)

    integ = HammingIntegrator(rhs, dt, tol=1e-12, max_iter=100)
    history = integ.start(0.0, [1.0, 0.0])
    used: list[np.ndarray] = []
    for _ in range(12):
        previous = history
        trials.clear()
        history, _ = integ.step(previous)
        i = previous.step
        if i < 3:
            continue
        y, f = previous.y, previous.f
        p = y[3] + 4 * dt / 3 * (2 * f[0] - f[1] + 2 * f[2])
        te, past = previous.te, previous.te_past
        smooth = np.abs(te - 3 * past[0] + 3 * past[1] - past[2]) < np.abs(te - past[0])
        extrapolated = smooth & (i >= 7)
        expected = np.where(extrapolated, p + 121 / 9 * (4 * te - 6 * past[0] + 4 * past[1] - past[2]),
                            p + 112 / 9 * te)
        np.testing.assert_allclose(trials[0], expected, rtol=0, atol=1e-14)
        used.append(extrapolated)
        np.testing.assert_array_equal(history.te_past, np.stack((te, past[0], past[1])))
    assert np.any(used)  # the extrapolation was taken, not only the modifier
    runs = {guess: HammingIntegrator(duffing, dt, tol=1e-12, max_iter=100, first_guess=guess).integrate(
        0.0, [1.0, 0.0], 2000) for guess in ("modifier", "extrapolated")}
    assert runs["extrapolated"][2].sum() < runs["modifier"][2].sum()
    np.testing.assert_allclose(runs["extrapolated"][1], runs["modifier"][1], rtol=0, atol=1e-10)


# ------------------------------------------------------------------ observed order
def test_rk4_start_up_steps_are_classical_runge_kutta_with_no_corrector():
    """The default start-up on y' = lam y: each of the first three steps multiplies y by
    RK4's stability polynomial 1 + z + z^2/2 + z^3/6 + z^4/24 (z = lam dt), to round-off
    (a few ulps of 1), and reports 0 corrector iterations; the fourth is Hamming's."""
    lam, dt = -0.7, 0.1
    _, ys, iterations = HammingIntegrator(lambda t, y: lam * y, dt, tol=1e-15, max_iter=200).integrate(0.0, [1.0], 4)
    z = lam * dt
    growth = 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24
    np.testing.assert_allclose(ys[:4, 0], growth ** np.arange(4), rtol=4e-16, atol=0)
    assert list(iterations[:4]) == [0, 0, 0, 0] and iterations[4] >= 1


def test_observed_order_of_the_full_scheme_with_the_rk4_start_up_is_that_of_the_hamming_phase():
    """Linear oscillator over 10 periods, dt halved three times, default start-up. Theory:
    RK4's local error is O(dt^5), committed three times, a one-time O(dt^5) error; the
    Hamming phase is order 5 (next test), so the whole scheme is order 5, not the paper
    start-up's 3. The requirement is >= 3.8; 4.8 is what theory allows for the
    same pre-asymptotic spread as the Hamming-phase test (5.27, 5.09)."""
    T = 10.0
    errors = []
    for dt in (0.02, 0.01, 0.005, 0.0025):
        _, ys, _ = HammingIntegrator(oscillator, dt, tol=1e-13, max_iter=100).integrate(0.0, [1.0, 0.0], round(T / dt))
        errors.append(np.linalg.norm(ys[-1] - oscillator_exact(T)))
    orders = observed_orders(np.array(errors))
    assert np.all((orders > 4.8) & (orders < 5.4)), orders


def test_observed_order_of_the_full_scheme_is_three_limited_by_the_modified_euler_start():
    """Linear oscillator over 10 periods, dt halved three times. Theory: the first step
    (modified Euler, local error dt^3 y'''/12) leaves a one-time O(dt^3) error that the
    (higher-order) Hamming steps carry along, so the global order is 3. A wrong
    coefficient anywhere would drop it to 1 or 2."""
    T = 10.0
    errors = []
    for dt in (0.02, 0.01, 0.005, 0.0025):
        integ = HammingIntegrator(oscillator, dt, tol=1e-13, max_iter=100, startup="paper")
        _, ys, _ = integ.integrate(0.0, [1.0, 0.0], round(T / dt))
        errors.append(np.linalg.norm(ys[-1] - oscillator_exact(T)))
    orders = observed_orders(np.array(errors))
    assert np.all((orders > 2.9) & (orders < 3.1)), orders
    # and its size is the start-up estimate: the modified-Euler local error is
    # -dt^3 y'''(0)/12 = (0, -dt^3 omega^4/12) (matched to 0.1 % after one step); the
    # multistep history carries ~92 % of that perturbation on, so allow 10 %.
    assert errors[-1] == pytest.approx(0.0025**3 * OMEGA**4 / 12, rel=0.1)


def test_observed_order_of_the_hamming_phase_from_exact_starting_values_is_five():
    """Start the Hamming phase (step index 3) from exact values: with the corrector
    converged, the truncation-error correction (Eq. 12-13) removes the corrector's
    leading local error (-dt^5 y^(5)/40), so the local error is O(dt^6) and the global
    order 5 (and 4 would mean the correction is missing or wrong)."""
    T = 10.0
    errors = []
    for dt in (0.02, 0.01, 0.005):
        integ = HammingIntegrator(oscillator, dt, tol=1e-14, max_iter=100)
        y = np.array([oscillator_exact(k * dt) for k in (3, 2, 1, 0)])
        f = np.array([oscillator(0.0, row) for row in y[:3]])
        history = HammingHistory(0.0, dt, 3, y, f, np.zeros(2))
        for _ in range(round(T / dt) - 3):
            history, _ = integ.step(history)
        assert history.time == pytest.approx(T)
        errors.append(np.linalg.norm(history.current - oscillator_exact(T)))
    orders = observed_orders(np.array(errors))
    assert np.all((orders > 4.8) & (orders < 5.3)), orders


# ------------------------------------------------------------------ a nonlinear problem
def duffing(t: float, y: np.ndarray) -> np.ndarray:
    """x'' + 0.1 x' + x + x^3 = 0.5 cos(1.2 t) (hardening, forced, non-chaotic)."""
    return np.array([y[1], 0.5 * np.cos(1.2 * t) - 0.1 * y[1] - y[0] - y[0] ** 3])


@pytest.mark.parametrize("startup", ["paper", "rk4"])
def test_duffing_against_dop853(startup):
    """Reference: DOP853 at rtol 1e-12 (its error ~1e-11, far below ours). With the
    paper's start-up our error at dt = 0.01 over 20 s must be the start-up error size:
    |dt^3 y'''(0)|/12 ~ 1e-7 for y(0) = (1, 0), amplified by the flow's
    sensitivity over 20 s (a few); bound it by 1e-6, and check it falls at order ~3 when
    dt halves. With the RK4 start-up the start-up error is O(dt^5) ~ 1e-10 and the
    Hamming phase's O(dt^5) global error is of the same size: bound 1e-8 (two orders
    below the paper start-up's) and order 4.5-5.5 (an order-5 error's pre-asymptotic
    spread, as on the oscillator)."""
    y0 = [1.0, 0.0]
    T = 20.0
    reference = solve_ivp(duffing, (0.0, T), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    errors = []
    for dt in (0.01, 0.005):
        integ = HammingIntegrator(duffing, dt, tol=1e-12, max_iter=100, startup=startup)
        t, ys, iterations = integ.integrate(0.0, y0, round(T / dt))
        errors.append(np.abs(ys - reference.sol(t).T).max())
        first_corrected = 1 if startup == "paper" else 4
        assert np.all(iterations[:first_corrected] == 0) and np.all(iterations[first_corrected:] >= 1)
    bound, (low, high) = (1e-6, (2.7, 3.3)) if startup == "paper" else (1e-8, (4.5, 5.5))
    assert errors[0] < bound, errors
    assert low < np.log2(errors[0] / errors[1]) < high, errors


# ------------------------------------------------------------------ iterations, failures, hooks
def test_corrector_iterations_are_recorded_and_grow_with_a_tighter_tolerance():
    counts = []
    for tol in (1e-6, 1e-12):
        _, _, iterations = HammingIntegrator(oscillator, 0.01, tol=tol, max_iter=100).integrate(0.0, [1.0, 0.0], 50)
        counts.append(iterations[1:].sum())
    assert counts[1] > counts[0]


@pytest.mark.parametrize(("startup", "failing_step"), [("paper", 1), ("rk4", 4)])
def test_non_convergence_raises_with_the_time_of_the_step(startup, failing_step):
    """y' = -k y with 3 dt k / 8 = 1.5 > 1: the fixed-point iteration of the Hamming
    corrector diverges. The paper's start-up contractions are dt k/2 = 2, so step 1
    fails; the RK4 start-up has no corrector, so the first Hamming step (4) fails."""
    dt, k = 0.1, 40.0
    integ = HammingIntegrator(lambda t, y: -k * y, dt, tol=1e-10, max_iter=30, startup=startup)
    with pytest.raises(CorrectorDidNotConverge) as info:
        integ.integrate(0.0, [1.0], 10)
    assert info.value.time == pytest.approx(failing_step * dt)
    assert info.value.iterations == 30
    assert info.value.status == f"failed: corrector did not converge at t={failing_step * dt:g} s"


def test_non_finite_right_hand_side_raises_with_its_time():
    def blow_up(t, y):
        return np.array([np.nan]) if t > 0.25 else -y

    with pytest.raises(NonFiniteState) as info:
        HammingIntegrator(blow_up, 0.1, tol=1e-10).integrate(0.0, [1.0], 10)
    assert info.value.time == pytest.approx(0.3)
    assert info.value.status.startswith("failed: non-finite state at t=0.3")


@pytest.mark.parametrize("startup", ["paper", "rk4"])
def test_hooks_are_called_once_per_time_level_and_accept_sees_the_final_value(startup):
    events: list[tuple] = []
    dt = 0.01

    def rhs(t, y):
        events.append(("loads", t, y.copy()))
        return oscillator(t, y)

    integ = HammingIntegrator(rhs, dt, tol=1e-12, begin_step=lambda t: events.append(("begin", t)),
                              accept=lambda t, y, f: events.append(("accept", t, y.copy())), startup=startup)
    history = integ.start(0.0, [1.0, 0.0])
    for _ in range(6):
        history, _ = integ.step(history)
    begins = [e for e in events if e[0] == "begin"]
    accepts = [e for e in events if e[0] == "accept"]
    assert len(begins) == len(accepts) == 7
    np.testing.assert_array_equal(accepts[-1][2], history.current)
    for i, event in enumerate(events):
        if event[0] == "accept":  # the evaluation just before accept is at exactly its (t, y)
            assert events[i - 1][0] == "loads" and events[i - 1][1] == event[1]
            np.testing.assert_array_equal(events[i - 1][2], event[2])
        if event[0] == "begin":  # nothing but loads between a begin and its accept
            j = i + 1
            times = []
            while events[j][0] == "loads":
                times.append(events[j][1])
                j += 1
            assert events[j][0] == "accept"
            step = round(event[1] / dt)
            if startup == "rk4" and 1 <= step <= 3:  # RK4 stages: two at the midpoint, k4 and the final value
                assert times == [pytest.approx(event[1] - dt / 2)] * 2 + [event[1]] * 2
            else:
                assert times and all(time == event[1] for time in times)


@pytest.mark.parametrize("kwargs", [dict(dt=0.0), dict(dt=np.nan), dict(tol=0.0), dict(max_iter=0), dict(max_iter=2.5),
                                    dict(startup="euler"), dict(first_guess="newton")])
def test_bad_settings_are_refused(kwargs):
    settings = dict(dt=0.1, tol=1e-9, max_iter=10) | kwargs
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        HammingIntegrator(oscillator, settings.pop("dt"), **settings)
