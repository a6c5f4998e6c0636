"""The Lyapunov spectrum by QR of finite-difference tangent vectors
(analysis.response.chaos.lyapunov_spectrum), against published spectra and exact sums.

References: Sprott, "Chaos and Time-Series Analysis" (Oxford 2003), Table of Lyapunov
exponents: Lorenz (10, 28, 8/3) 0.9056, 0, -14.5723; Henon (1.4, 0.3) 0.4192, -1.6232;
Rossler (0.2, 0.2, 5.7) 0.0714, 0, -5.3943.
The sums are exact: the Lorenz flow contracts volumes at the constant rate
-(sigma + 1 + beta), the Henon map's Jacobian determinant is -b everywhere.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from analysis.cli.main import main
from analysis.dynamics.models import HenonMap, LorenzFlow, VectorState
from analysis.response.chaos import benettin_lyapunov, kaplan_yorke_dimension, lyapunov_spectrum

LORENZ_SPECTRUM = (0.9056, 0.0, -14.5723)
HENON_SPECTRUM = (0.4192, -1.6232)
ROSSLER_SPECTRUM = (0.0714, 0.0, -5.3943)


class _RosslerFlow:
    """The Rossler flow ``(-y - z, x + a y, b + z (x - c))``, a = b = 0.2, c = 5.7, by classical
    RK4 at a fixed step of 0.02 (the models' Rossler is a scipy run, not a Dynamics); plain
    floats, as LorenzFlow, because the spectrum advances four trajectories."""

    step = 0.02

    def advance(self, state: VectorState, duration: float) -> VectorState:
        n = int(round(duration / self.step))
        a, b, c, h = 0.2, 0.2, 5.7, self.step
        x, y, z = (float(v) for v in state.values)
        for _ in range(n):
            k1 = (-y - z, x + a * y, b + z * (x - c))
            x2, y2, z2 = x + 0.5 * h * k1[0], y + 0.5 * h * k1[1], z + 0.5 * h * k1[2]
            k2 = (-y2 - z2, x2 + a * y2, b + z2 * (x2 - c))
            x3, y3, z3 = x + 0.5 * h * k2[0], y + 0.5 * h * k2[1], z + 0.5 * h * k2[2]
            k3 = (-y3 - z3, x3 + a * y3, b + z3 * (x3 - c))
            x4, y4, z4 = x + h * k3[0], y + h * k3[1], z + h * k3[2]
            k4 = (-y4 - z4, x4 + a * y4, b + z4 * (x4 - c))
            x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
            y += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
            z += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
        return VectorState(state.time + n * h, (x, y, z))


@pytest.fixture(scope="module")
def lorenz_spectrum():
    # 500 time units renormalised every 0.1 (stretches between e^-1.5 and e^0.1, far inside
    # the interval limit of about 0.65): the segment standard errors are about 0.01.
    return lyapunov_spectrum(LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0)), 3, renormalisation_interval=0.1,
                             n_renormalisations=5000, transient=20.0, n_segments=10)


def test_lorenz_spectrum_matches_the_published_one(lorenz_spectrum):
    s = lorenz_spectrum
    assert np.all(s.standard_errors < 0.02)  # else the 3-SE tolerance below would say nothing
    for value, error, reference in zip(s.exponents, s.standard_errors, LORENZ_SPECTRUM):
        assert abs(value - reference) <= 3 * error, (value, error, reference)
    # The sum is the phase-space contraction -(sigma + 1 + beta) = -13.667 up to the RK4
    # step's volume error, ~(h |lambda_3|)^5 / 5! per step = 5.5e-5 per time unit at h = 0.01.
    assert s.total == pytest.approx(-(10.0 + 1.0 + 8.0 / 3.0), abs=1e-3)
    # Kaplan-Yorke: 2 + (l1 + l2) / |l3| = 2.062 from the published values.
    assert s.kaplan_yorke_dimension == pytest.approx(2.0 + 0.9056 / 14.5723, abs=3 * s.kaplan_yorke_standard_error
                                                     + 1e-3)


def test_the_leading_exponent_is_benettins(lorenz_spectrum):
    benettin = benettin_lyapunov(LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0)), renormalisation_interval=1.0,
                                 n_renormalisations=2000, transient=50.0, n_segments=10)
    spread = math.hypot(benettin.standard_error, lorenz_spectrum.standard_errors[0])
    assert abs(lorenz_spectrum.exponents[0] - benettin.exponent) <= 3 * spread
    # One tangent vector is Benettin's twin itself: the same offset, pull-back and logs.
    one = lyapunov_spectrum(HenonMap(), VectorState(0.0, (0.1, 0.1)), 1, renormalisation_interval=10,
                            n_renormalisations=500, transient=100, perturbation=1e-8)
    twin = benettin_lyapunov(HenonMap(), VectorState(0.0, (0.1, 0.1)), renormalisation_interval=10,
                             n_renormalisations=500, transient=100, perturbation=1e-8)
    assert one.exponents[0] == pytest.approx(twin.exponent, rel=1e-12)
    np.testing.assert_allclose(one.segment_exponents[:, 0], twin.segment_exponents, rtol=1e-12)


def test_henon_spectrum_and_its_exact_sum():
    # 20000 iterations renormalised every one: standard errors ~1.4e-3.
    s = lyapunov_spectrum(HenonMap(), VectorState(0.0, (0.1, 0.1)), 2, renormalisation_interval=1,
                          n_renormalisations=20_000, transient=100, n_segments=10)
    assert np.all(s.standard_errors < 0.005)
    for value, error, reference in zip(s.exponents, s.standard_errors, HENON_SPECTRUM):
        assert abs(value - reference) <= 3 * error + 1e-4, (value, error, reference)  # 1e-4: the reference's rounding
    # ln|det J| = ln b at every point: the sum is exact up to the finite differences'
    # relative error (~sqrt(eps) per column), far below the 1e-6 tolerance.
    assert s.total == pytest.approx(math.log(0.3), abs=1e-6)
    assert s.kaplan_yorke_dimension == pytest.approx(1.0 + 0.4192 / 1.6232, abs=3 * s.kaplan_yorke_standard_error
                                                     + 1e-3)


def test_rossler_spectrum_matches_the_published_one():
    # 2000 time units renormalised every 0.5 (the weakest column shrinks by e^-2.7 per
    # interval): standard errors ~0.004 on the leading exponent, ~0.008 on the last.
    s = lyapunov_spectrum(_RosslerFlow(), VectorState(0.0, (1.0, 1.0, 0.0)), 3, renormalisation_interval=0.5,
                          n_renormalisations=4000, transient=100.0, n_segments=10)
    assert s.standard_errors[0] < 0.01 and s.exponents[0] > 3 * s.standard_errors[0]  # chaotic, resolved
    for value, error, reference in zip(s.exponents, s.standard_errors, ROSSLER_SPECTRUM):
        assert abs(value - reference) <= 3 * error + 1e-4, (value, error, reference)  # 1e-4: the reference's rounding


def test_exponents_do_not_depend_on_the_norms_weights():
    # A constant change of norm changes each interval's logs by a bounded amount, the
    # exponents by O(ln(weight ratio) / time) = ln 4 / 5000 ~ 3e-4 at most.
    start = VectorState(0.0, (0.1, 0.1))
    plain = lyapunov_spectrum(HenonMap(), start, 2, renormalisation_interval=1, n_renormalisations=5000,
                              transient=100)
    weighted = lyapunov_spectrum(HenonMap(), start, 2, renormalisation_interval=1, n_renormalisations=5000,
                                 transient=100, weights=[2.0, 0.5])
    np.testing.assert_allclose(weighted.exponents, plain.exponents, atol=math.log(4.0) / 5000)


def test_kaplan_yorke_dimension():
    assert kaplan_yorke_dimension([0.9056, 0.0, -14.5723]) == pytest.approx(2.0 + 0.9056 / 14.5723)
    assert kaplan_yorke_dimension([-0.1, -1.0]) == 0.0  # a stable fixed point
    assert math.isnan(kaplan_yorke_dimension([0.5, 0.1]))  # more exponents are needed


def test_spectrum_refuses_bad_settings_before_the_tangent_integration():
    lorenz, start = LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0))
    cases = [
        ({"n_exponents": 4}, r"n_exponents must be an integer in \[1, 3\]"),
        ({"n_exponents": 0}, r"n_exponents must be an integer in \[1, 3\]"),
        ({"n_exponents": 2, "weights": [1.0, 0.0, 0.0]}, r"n_exponents must be an integer in \[1, 1\]"),
        ({"renormalisation_interval": 0.0}, "renormalisation_interval must be > 0"),
        ({"renormalisation_interval": 0.015}, "renormalisation_interval 0.015 is not accepted.*whole multiple of 0.01"),
        ({"perturbation": 1.0}, r"perturbation must lie in \["),
        ({"perturbation": -1e-8}, "perturbation must be a positive finite size"),
        ({"n_renormalisations": 5}, "n_renormalisations"),
    ]
    for change, message in cases:
        settings = {"n_exponents": 3, "renormalisation_interval": 0.1, "n_renormalisations": 20, **change}
        with pytest.raises(ValueError, match=message):
            lyapunov_spectrum(lorenz, start, **settings)


def test_an_interval_too_long_for_the_spectrum_is_refused_with_the_limit():
    # Over 1 time unit the Lorenz tangent columns shrink by e^-14.6: the weakest one is
    # lost in the differences' round-off, so the interval is refused after the alignment
    # renormalisations, naming a limit below it; two exponents (no -14.6) allow it.
    with pytest.raises(ValueError, match=r"renormalisation_interval 1.0 is too long.*<= 0\.[0-9]+"):
        lyapunov_spectrum(LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0)), 3, renormalisation_interval=1.0,
                          n_renormalisations=20, transient=20.0)
    two = lyapunov_spectrum(LorenzFlow(), VectorState(0.0, (1.0, 1.0, 1.0)), 2, renormalisation_interval=1.0,
                            n_renormalisations=20, transient=20.0)
    assert two.exponents.shape == (2,)


def test_the_lyapunov_command_prints_the_spectrum_and_refuses_bad_options(capsys):
    # 1000 Henon iterations: the JSON's numbers are the function's, so only the layout and
    # the exact sum ln b (to the finite differences' ~1e-6) are checked here.
    assert main(["lyapunov", "--model", "henon", "--spectrum", "2", "--n", "1000"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["model"] == "henon" and len(printed["exponents"]) == 2
    assert printed["sum"] == pytest.approx(math.log(0.3), abs=1e-6)
    assert printed["renormalisation_interval"] == 1.0
    for argv, message in [
        (["--model", "lorenz", "--spectrum", "4"], r"--spectrum must be an integer in [1, 3]"),
        (["--model", "wing", "--U", "27", "--spectrum", "5"], r"--spectrum must be an integer in [1, 4]"),
        (["--model", "lorenz", "--spectrum", "3", "--interval", "0.015"], "--interval 0.015 is not accepted"),
        (["--model", "henon", "--spectrum", "2", "--interval", "10"], "--interval 10.0 is too long"),
    ]:
        assert main(["lyapunov", *argv]) == 2
        assert message in capsys.readouterr().err
