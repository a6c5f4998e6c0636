"""The convected one-minus-cosine gust (solver.gust), docs/model.md, the gust read as documented there."""

from __future__ import annotations

import numpy as np
import pytest

from solver.gust import DEFAULT_WAVELENGTH, OneMinusCosineGust, gust_speed, gust_speed_rate
from solver.parameters import GustSettings

U = 22.0


def make(**kw) -> OneMinusCosineGust:
    return OneMinusCosineGust(**({"amplitude": 0.1, "front_time": 0.5, "U": U} | kw))


def test_profile_at_the_leading_edge():
    g = make()
    lam = g.wavelength
    assert lam == pytest.approx(0.4 * 0.27)
    assert g.speed(0.0, 0.5 - 1e-9) == 0.0  # before the front arrives
    assert g.speed(0.0, 0.5) == 0.0  # the front itself: 1 - cos(0)
    assert g.speed(0.0, 0.5 + lam / (2 * U)) == pytest.approx(0.1 * U, rel=1e-14)  # peak = amplitude U
    assert g.speed(0.0, 0.5 + lam / (4 * U)) == pytest.approx(0.05 * U, rel=1e-12)  # half-way up
    assert g.speed(0.0, 0.5 + lam / U + 1e-9) == 0.0  # passed
    assert g.passage_time(0.27) == pytest.approx((0.5 + 0.27 / U, 0.5 + (0.27 + lam) / U))


def test_frozen_profile_convects_downstream_at_U():
    g = make()
    x = np.linspace(-0.1, 0.5, 61)
    for t in (0.5, 0.503, 0.51):
        np.testing.assert_allclose(g.speed(x + U * 0.004, t + 0.004), g.speed(x, t), atol=1e-12)
    # at one time, points further downstream have been reached later: the gust is behind the front
    t = 0.5 + 0.05 / U
    profile = g.speed(x, t)
    inside = (x < 0.05 - 1e-6) & (x > 0.05 - g.wavelength + 1e-6)
    assert np.all(profile[x > 0.05 + 1e-6] == 0.0) and profile[inside].min() > 0


def test_velocity_field_is_streamwise_and_per_point():
    g = make()
    points = np.array([[0.0, 0.0, 0.0], [0.0675, 0.3, -0.01], [2.0, 0.6, 0.0]])
    t = 0.5 + 0.0675 / U + g.wavelength / (2 * U)  # peak at the quarter chord
    v = g.velocity(points, t)
    assert v.shape == (3, 3) and np.all(v[:, 1:] == 0.0)
    assert v[1, 0] == pytest.approx(0.1 * U) and v[2, 0] == 0.0
    with pytest.raises(ValueError, match="shape"):
        g.velocity(np.zeros(3), t)


def test_numba_scalar_form_agrees_and_rate_is_the_time_derivative():
    g = make(amplitude=0.13, wavelength=0.2)
    args = g.kernel_parameters()
    for x in (0.0, 0.1, 0.27):
        for t in np.linspace(0.49, 0.52, 31):
            assert gust_speed(x, t, *args) == g.speed(x, t)
            assert gust_speed_rate(x, t, *args) == pytest.approx(g.speed_rate(x, t), abs=1e-12)
    # central difference of U_G, error ~ (k U dt)^2/6 relative with dt = 1e-7 s: tiny
    x, t, dt = 0.1, 0.5 + 0.1 / U + 0.03 / U, 1e-7
    numeric = (g.speed(x, t + dt) - g.speed(x, t - dt)) / (2 * dt)
    assert g.speed_rate(x, t) == pytest.approx(numeric, rel=1e-6)


@pytest.mark.parametrize("kw, name", [(dict(amplitude=1.0), "amplitude"), (dict(amplitude=-0.1), "amplitude"),
                                      (dict(wavelength=0.0), "wavelength"), (dict(U=0.0), "U"),
                                      (dict(front_time=float("nan")), "front_time"), (dict(amplitude="x"), "amplitude")])
def test_bad_gusts_are_refused(kw, name):
    with pytest.raises(ValueError, match=name):
        make(**kw)


def test_from_config_settings():
    assert GustSettings().build(0.27, U) is None  # amplitude 0: no gust
    g = GustSettings(amplitude=0.05, wavelength_chords=0.4, front_time=2.0).build(0.27, U)
    assert g.wavelength == pytest.approx(DEFAULT_WAVELENGTH) and g.U == U and g.front_time == 2.0
