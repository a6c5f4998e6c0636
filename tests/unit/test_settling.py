"""The early-stop rule of basin runs (solver.settling, numerics.settle_stop)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from analysis.response.response import analyse_run
from solver import Parameters
from solver.coupled import simulate
from solver.parameters import RunConfig
from solver.settling import APPROACH, RATE_AGREEMENT, SettleDetector, limit_attribute

OMEGA = 2 * math.pi * 2.2  # rad/s, the wing's LCO frequency
DT = 1e-3


def _states(alpha, alpha_dot, h=None, h_dot=None):
    """Rows [h, h_dot, alpha, alpha_dot] (the solver's record layout)."""
    h = -0.1 * alpha if h is None else h
    h_dot = -0.1 * alpha_dot if h_dot is None else h_dot
    return np.column_stack([h, h_dot, alpha, alpha_dot])


def _first_stop(detector, time, x):
    for n in range(2, time.size + 1):
        if detector.update(time, x, n):
            return n
    return None


def test_period_two_orbit_stops_after_the_required_repetitions():
    t = np.arange(0, 30, DT)
    # a period-2 orbit: fundamental plus a subharmonic
    alpha = 0.05 + 0.03 * np.cos(OMEGA * t) + 0.006 * np.cos(OMEGA * t / 2)
    alpha_dot = -0.03 * OMEGA * np.sin(OMEGA * t) - 0.003 * OMEGA * np.sin(OMEGA * t / 2)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    assert n is not None and detector.reason.startswith("period-2")
    # 2 x 10 repeating points plus the 2 they are compared with, at one crossing per 1/2.2 s
    # (the first at t ~ 0.45 s): no stop before the 22nd crossing
    assert t[n - 1] >= 21 / 2.2
    assert t[n - 1] < 21 / 2.2 + 2.0


def test_section_points_are_located_to_order_dt4():
    """Pitch maxima of a sinusoid sampled 100 times per cycle: the Hermite estimate of the
    maximum value is exact to ~ (omega dt)^4 A, far below the default 1e-4 tolerance."""
    dt = 1 / (2.2 * 100)
    t = np.arange(0, 10, dt) + 0.3 * dt  # crossings fall between samples
    alpha = 0.2 * np.cos(OMEGA * t)
    alpha_dot = -0.2 * OMEGA * np.sin(OMEGA * t)
    detector = SettleDetector(1e-4, 10, 1.0, 100.0, dt)
    detector.update(t, _states(alpha, alpha_dot), t.size)
    values = np.array([p[1] for p in detector.points])
    times = np.array([p[0] for p in detector.points])
    assert values.size >= 20
    # Hermite error bound for the value: A (omega dt)^4 / 384 (the fourth derivative of the
    # cubic's remainder); measured 5.7e-9 rad here, bound 8e-9
    assert np.max(np.abs(values - 0.2)) < 0.2 * (OMEGA * dt) ** 4 / 384
    # maxima at t = k / 2.2 (cos peaks); the crossing time is O(dt^3): (omega dt)^3 / omega
    # is 1.8e-5 s here, measured 1.3e-7 s
    assert np.max(np.abs(times - np.round(times * 2.2) / 2.2)) < (OMEGA * dt) ** 3 / OMEGA


def test_a_slowly_decaying_oscillation_is_not_taken_for_an_orbit():
    """Successive maxima of a lightly damped oscillation differ by A (1 - r) per cycle, under
    the tolerance once A is small, and the drift over `cycles` orbits falls under it too; but
    the orbit's own range still falls by 2.2 % per cycle, far more than AMPLITUDE_STEADINESS
    over 10 orbits, so the detector never stops it as an orbit: it runs on until the motion
    has gone (a fixed point), which at this damping is beyond 200 s."""
    t = np.arange(0, 200, DT)
    sigma = 0.05  # 1/s: the amplitude falls by 2.2 % per cycle
    alpha = 0.02 + 0.05 * np.exp(-sigma * t) * np.cos(OMEGA * t)
    alpha_dot = np.gradient(alpha, DT)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    # the fixed-point test needs 2 x amplitude <= 1e-4 x 0.05 over the last quarter of the run:
    # 0.05 exp(-sigma t) <= 2.5e-6 from t = ln(2e4) / sigma = 198 s, at the end of the record
    assert n is None


def test_aperiodic_motion_never_stops():
    t = np.arange(0, 60, DT)
    # quasi-periodic: two incommensurate frequencies
    alpha = 0.05 * np.cos(OMEGA * t) + 0.02 * np.cos(math.sqrt(2) * OMEGA * t)
    alpha_dot = -0.05 * OMEGA * np.sin(OMEGA * t) - 0.02 * math.sqrt(2) * OMEGA * np.sin(math.sqrt(2) * OMEGA * t)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    assert _first_stop(detector, t, _states(alpha, alpha_dot)) is None


def test_no_stop_before_min_time():
    t = np.arange(0, 10, DT)
    x = np.zeros((t.size, 4))  # at rest from the start
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    n = _first_stop(detector, t, x)
    assert n is not None and 3.0 <= t[n - 1] < 3.0 + 1.0 / 20 + DT


@pytest.mark.parametrize("key, value, message", [
    ("numerics.settle_tolerance", 0.0, "numerics.settle_tolerance"),
    ("numerics.settle_cycles", 1, "numerics.settle_cycles"),
    ("numerics.settle_window", -1.0, "numerics.settle_window"),
])
def test_bad_settings_are_refused_naming_the_key(key, value, message):
    with pytest.raises(ValueError, match=message):
        RunConfig.load(None, [f"{key}={value}"])


# ---------------------------------------------------------------- on the coupled wing
STRIP_SPEEDS = {15.0: "fixed point", 23.0: "period-1"}  # strip model: rest, large symmetric LCO


@pytest.mark.parametrize("U", sorted(STRIP_SPEEDS))
def test_a_stopped_strip_run_classifies_as_the_full_run(U):
    params = Parameters().updated({"numerics.settle_stop": True})
    stopped = simulate(params, U=U, t_end=40.0, aero="strip", initial_state=[0.0, 0.0, 0.05, 0.0])
    full = simulate(Parameters(), U=U, t_end=40.0, aero="strip", initial_state=[0.0, 0.0, 0.05, 0.0])
    assert "stopped at" in stopped.attrs["settle_stop"] and stopped.attrs["status"] == "ok"
    assert float(stopped["time"][-1]) < 0.5 * float(full["time"][-1])
    # the shortened record is the beginning of the full one, bit for bit
    n = stopped.sizes["time"]
    np.testing.assert_array_equal(stopped["alpha"].values, full["alpha"].values[:n])
    a, b = analyse_run(stopped), analyse_run(full)
    assert a.classification.regime == b.classification.regime == STRIP_SPEEDS[U]
    assert a.mean_alpha == pytest.approx(b.mean_alpha, abs=1e-3 * 0.05)
    if STRIP_SPEEDS[U] == "period-1":
        assert a.amplitudes["alpha_max"] == pytest.approx(b.amplitudes["alpha_max"], rel=1e-4)
        assert a.frequency == pytest.approx(b.frequency, rel=1e-3)


def test_a_resumed_run_stops_where_the_uninterrupted_one_does(tmp_path):
    params = Parameters().updated({"numerics.settle_stop": True})
    start = [0.0, 0.0, 0.05, 0.0]
    whole = simulate(params, U=23.0, t_end=40.0, aero="strip", initial_state=start)
    checkpoint = tmp_path / "run.npz"
    simulate(params, U=23.0, t_end=4.0, aero="strip", initial_state=start, checkpoint=checkpoint)
    resumed = simulate(params, U=23.0, t_end=40.0, aero="strip", resume=checkpoint)
    xr.testing.assert_equal(whole[["alpha", "h"]], resumed[["alpha", "h"]])
    assert whole.attrs["settle_stop"] == resumed.attrs["settle_stop"]


def test_a_decaying_oscillation_far_below_the_range_is_not_stopped_as_an_orbit():
    """The default wing at 20.4 m/s: a pitch excursion of 0.05 rad at the start,
    then an oscillation decaying at 0.3 1/s (1e-5 -> 1e-6 rad). Its maxima drift by less than
    1e-4 of the range over 10 orbits, so the periodic test alone would stop it as period-1.
    The orbit's own range falls by far more than 1 % over those orbits, so it runs on until the
    fixed-point test passes."""
    t = np.arange(0, 40, DT)
    sigma = 0.3  # 1/s: 13 % per cycle
    alpha = 0.04 + 0.05 * np.exp(-2.0 * t) * np.cos(OMEGA * t) + 1e-4 * np.exp(-sigma * t) * np.cos(OMEGA * t)
    alpha_dot = np.gradient(alpha, DT)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    assert n is not None and detector.reason.startswith("fixed point"), detector.reason


def test_a_limit_cycle_still_stops_as_an_orbit_soon_after_it_settles():
    """A steady period-1 orbit after a decaying transient (the settled LCO): its range is
    steady, so the periodic test stops it within a few orbits beyond the settle_cycles ones."""
    t = np.arange(0, 40, DT)
    alpha = 0.04 + 0.05 * np.exp(-2.0 * t) * np.cos(1.3 * OMEGA * t) + 0.01 * np.cos(OMEGA * t)
    alpha_dot = np.gradient(alpha, DT)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    assert n is not None and detector.reason.startswith("period-1"), detector.reason
    # the transient is below 1e-4 x range of the section points from t = ln(0.05/(1e-4 x 0.12))/2 = 4.2 s,
    # then 11 orbits (settle_cycles + 1) of 0.45 s
    assert t[n - 1] < 4.2 + 12 / 2.2 + 1.0


# ---------------------------------------------------------------- the exponential approach (test 3)
DT_SLOW = 5e-3  # s: a coarser step keeps these sample-by-sample loops cheap


def test_a_slow_real_approach_stops_once_its_limit_is_predicted():
    """The 19 m/s case: a real mode decaying at 0.0211 1/s (amplitude 2e-3 rad after a
    0.008 rad oscillation that dies at 1.5 1/s) towards a nonzero static pitch. The
    fixed-point test needs the motion to fall to 1e-4 of the 0.01 rad excursion, about
    300 s here, and does not stop it within 150 s; the approach test stops it within a
    few tens of seconds, recording the rate and the limit (window B's) to the tolerance."""
    t = np.arange(0, 150, DT_SLOW)
    sigma, limit = 0.0211, 0.03
    alpha = limit + 2e-3 * np.exp(-sigma * t) + 8e-3 * np.exp(-1.5 * t) * np.cos(OMEGA * t)
    alpha_dot = -sigma * 2e-3 * np.exp(-sigma * t) + 8e-3 * np.exp(-1.5 * t) * (
        -1.5 * np.cos(OMEGA * t) - OMEGA * np.sin(OMEGA * t))
    x = _states(alpha, alpha_dot)
    off = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW)
    assert _first_stop(off, t, x) is None
    on = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW, approach=True)
    n = _first_stop(on, t, x)
    assert n is not None and on.reason.startswith(APPROACH), on.reason
    assert t[n - 1] < 40.0
    attrs = on.attributes()
    assert attrs["settle_frequency"] == 0.0
    assert attrs["settle_rate"] == pytest.approx(-sigma, rel=1e-6)
    excursion = np.max(np.abs(alpha[:n] - alpha[n - 1]))
    assert abs(attrs[limit_attribute("alpha")] - limit) <= 1e-4 * excursion
    assert abs(attrs[limit_attribute("h")] + 0.1 * limit) <= 1e-4 * 0.1 * excursion
    assert attrs[limit_attribute("alpha") + "_standard_error"] < 1e-4 * excursion


def test_a_nonlinear_approach_waits_for_the_linear_regime():
    """x' = -sigma x - beta x^3 (a hardening spring, as at 19 m/s): the decay is faster
    while x is large, so the two windows' rates and limits differ, and the stop waits
    until the cubic term no longer moves the predicted limit by the tolerance. Exact
    solution: x = x0 e^{-sigma t} / sqrt(1 + (beta/sigma) x0^2 (1 - e^{-2 sigma t})). A
    0.05 rad oscillation dying at 2 1/s makes the excursion large, so that the remaining
    change is soon below REMAINING_FRACTION of it and only the agreement tests decide;
    the linear twin (the same late amplitude, no cubic term) is read sooner."""
    t = np.arange(0, 300, DT_SLOW)
    sigma, beta, x0 = 0.0211, 500.0, 0.01
    e = np.exp(-sigma * t)
    kick = 0.05 * np.exp(-2.0 * t) * np.cos(OMEGA * t)
    kick_dot = 0.05 * np.exp(-2.0 * t) * (-2.0 * np.cos(OMEGA * t) - OMEGA * np.sin(OMEGA * t))
    alpha = x0 * e / np.sqrt(1 + beta / sigma * x0 ** 2 * (1 - e ** 2))
    alpha_dot = -sigma * alpha - beta * alpha ** 3
    linear = x0 * e / np.sqrt(1 + beta / sigma * x0 ** 2)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW, approach=True)
    n = _first_stop(detector, t, _states(alpha + kick, alpha_dot + kick_dot))
    twin = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW, approach=True)
    m = _first_stop(twin, t, _states(linear + kick, -sigma * linear + kick_dot))
    assert n is not None and detector.reason.startswith(APPROACH), detector.reason
    assert m is not None and t[m - 1] < t[n - 1] - 20.0, (t[m - 1], t[n - 1])  # measured: 4 s and 79 s
    assert abs(detector.attributes()[limit_attribute("alpha")]) <= 1e-4 * 0.05
    # the cubic term has faded to the order of RATE_AGREEMENT: at the stop it adds
    # beta x^2 = 2.6 % of sigma to the local decay rate (measured), at the start 240 %
    assert beta * alpha[n - 1] ** 2 < 2 * RATE_AGREEMENT * sigma


def test_a_slowly_decaying_oscillation_stops_as_an_approach_to_its_mean():
    """The record that the periodic test must not take for an orbit (above): with the
    approach test, it stops as what it is, a decay at 0.05 1/s to the mean 0.02 rad."""
    t = np.arange(0, 200, DT_SLOW)
    sigma = 0.05
    alpha = 0.02 + 0.05 * np.exp(-sigma * t) * np.cos(OMEGA * t)
    alpha_dot = 0.05 * np.exp(-sigma * t) * (-sigma * np.cos(OMEGA * t) - OMEGA * np.sin(OMEGA * t))
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW, approach=True)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    assert n is not None and detector.reason.startswith(APPROACH), detector.reason
    attrs = detector.attributes()
    assert attrs["settle_rate"] == pytest.approx(-sigma, rel=1e-6)
    assert attrs["settle_frequency"] == pytest.approx(2.2, rel=1e-6)
    assert abs(attrs[limit_attribute("alpha")] - 0.02) <= 1e-4 * 0.05


@pytest.mark.parametrize("case", ["limit cycle", "growing", "aperiodic"])
def test_no_approach_stop_without_a_decay_to_a_point(case):
    """A limit cycle after a decaying transient (its oscillation is neutral: the periodic
    test stops it, as before), a growing oscillation and quasi-periodic motion never stop
    as an approach."""
    t = np.arange(0, 60, DT_SLOW)
    if case == "limit cycle":
        alpha = 0.04 + 0.05 * np.exp(-0.5 * t) * np.cos(1.3 * OMEGA * t) + 0.01 * np.cos(OMEGA * t)
    elif case == "growing":
        alpha = 0.04 + 1e-4 * np.exp(0.05 * t) * np.cos(OMEGA * t)
    else:
        alpha = 0.05 * np.cos(OMEGA * t) + 0.02 * np.cos(math.sqrt(2) * OMEGA * t)
    alpha_dot = np.gradient(alpha, DT_SLOW)
    detector = SettleDetector(1e-4, 10, 1.0, 3.0, DT_SLOW, approach=True)
    n = _first_stop(detector, t, _states(alpha, alpha_dot))
    if case == "limit cycle":
        assert n is not None and detector.reason.startswith("period-1"), detector.reason
    else:
        assert n is None, detector.reason
    assert detector.attributes() == {}


# Strip wing (cheap): below its U_s = 16.66 m/s the approach to rest is a real mode; at
# 17.9 m/s, below its Hopf speed 18.15 m/s on the upper branch, a 2.13 Hz oscillation
# decaying at 0.214 1/s about the static deflection.
APPROACH_SPEEDS = {16.3: 0, 17.9: 1}  # m/s: the branch sign


@pytest.mark.parametrize("U", sorted(APPROACH_SPEEDS))
def test_a_run_stopped_on_its_approach_reads_as_the_full_run(U):
    start = [0.0, 0.0, 0.05, 0.0]
    stopped = simulate(Parameters().updated({"numerics.settle_stop": True}), U=U, t_end=100.0, aero="strip",
                       initial_state=start)
    full = simulate(Parameters(), U=U, t_end=100.0, aero="strip", initial_state=start)
    assert stopped.attrs["settle_stop"].startswith(APPROACH), stopped.attrs["settle_stop"]
    assert float(stopped["time"][-1]) < 0.3 * float(full["time"][-1])
    a, b = analyse_run(stopped), analyse_run(full)
    assert a.classification.regime == b.classification.regime == "fixed point"
    assert a.classification.settling.criterion == "exponential approach"
    assert a.branch_sign == b.branch_sign == APPROACH_SPEEDS[U]
    # the full run's means lie within its band (1e-3 of the excursion) of its final value;
    # the recorded limit within 1e-4 of the excursion of the true one
    excursion = float(np.max(np.abs(full["alpha"].values - full["alpha"].values[-1])))
    assert a.mean_alpha == pytest.approx(b.mean_alpha, abs=1e-3 * excursion)
    assert a.amplitudes["alpha_max"] == pytest.approx(b.amplitudes["alpha_max"], abs=1e-3 * excursion)
    # where the full record enters the band, predicted from the stopped one's modes
    assert a.classification.settling.time == pytest.approx(b.classification.settling.time, rel=0.03)


def test_a_resumed_run_stops_on_its_approach_where_the_uninterrupted_one_does(tmp_path):
    params = Parameters().updated({"numerics.settle_stop": True})
    start = [0.0, 0.0, 0.05, 0.0]
    whole = simulate(params, U=17.9, t_end=60.0, aero="strip", initial_state=start)
    checkpoint = tmp_path / "run.npz"
    simulate(params, U=17.9, t_end=7.0, aero="strip", initial_state=start, checkpoint=checkpoint)
    resumed = simulate(params, U=17.9, t_end=60.0, aero="strip", resume=checkpoint)
    assert whole.attrs["settle_stop"].startswith(APPROACH)
    xr.testing.assert_equal(whole[["alpha", "h"]], resumed[["alpha", "h"]])
    for key in ("settle_stop", "settle_rate", limit_attribute("alpha"), limit_attribute("h")):
        assert whole.attrs[key] == resumed.attrs[key]
