"""The wing's Lyapunov spectrum (analysis.wing.chaos.wing_lyapunov_spectrum) on the strip model.

The strip model at 21.25 m/s is aperiodic through 200 s from the default start
(docs/studies/chaotic-transients.md), and a run of it costs a few CPU seconds, so the
spectrum's leading exponent can be held against Benettin's on the same trajectory.
"""

from __future__ import annotations

import json
import math

import pytest

from analysis.cli.main import main
from analysis.figures.chaos import lyapunov_spectra
from analysis.figures.style import save_figure
from analysis.wing.chaos import STRUCTURAL_DIMENSIONS, wing_lyapunov, wing_lyapunov_spectrum
from solver import Parameters

#: A speed where the strip wing moves aperiodically (its chaotic speed).
CHAOTIC_STRIP_U = 21.25


@pytest.fixture(scope="module")
def strip_pair():
    params = Parameters()
    spectrum = wing_lyapunov_spectrum(params, CHAOTIC_STRIP_U, 2, aero="strip", n_renormalisations=300)
    benettin = wing_lyapunov(params, CHAOTIC_STRIP_U, aero="strip", n_renormalisations=300)
    return spectrum, benettin


def test_the_leading_exponent_is_benettins(strip_pair):
    # Both measure the largest exponent on the same trajectory (same transient, interval and
    # window; a random tangent start against a plunge offset): they agree within three
    # standard errors of their difference, which treats their segment errors as independent
    # (an overestimate of the difference's error, as both follow the same reference).
    spectrum, benettin = strip_pair
    error = math.hypot(spectrum.standard_errors[0], benettin.standard_error)
    assert spectrum.exponents[0] > 3 * spectrum.standard_errors[0]  # chaotic: the test compares something
    assert abs(spectrum.exponents[0] - benettin.exponent) <= 3 * error
    assert spectrum.renormalisation_interval == pytest.approx(benettin.renormalisation_interval)


def test_the_second_exponent_is_the_flows_zero(strip_pair):
    # An autonomous flow on a bounded aperiodic set has one zero exponent, along the flow.
    spectrum, _ = strip_pair
    assert abs(spectrum.exponents[1]) <= 3 * spectrum.standard_errors[1]
    assert spectrum.standard_errors[1] < spectrum.exponents[0]  # resolved: zero is not the leading one


def test_bad_settings_are_refused_before_the_integration():
    params = Parameters()
    cases = [
        (dict(n_exponents=STRUCTURAL_DIMENSIONS + 1), r"n_exponents must be an integer in \[1, 4\]"),
        (dict(n_exponents=0), r"n_exponents must be an integer in \[1, 4\]"),
        (dict(n_exponents=1.5), r"n_exponents must be an integer in \[1, 4\]"),
        (dict(interval=1e-5), "interval = 1e-05 s is too short: it must be at least one time step"),
        (dict(interval=math.nan), "interval must be a finite number > 0"),
        (dict(perturbation=1e-8), r"perturbation = 1e-08 must be >= 100 x the corrector tolerance"),
        (dict(transient=-1.0), "transient must be a finite number >= 0"),
        (dict(n_renormalisations=5), "n_renormalisations must be an integer >= n_segments"),
    ]
    for changes, message in cases:
        arguments = dict(n_exponents=2, aero="strip") | changes
        with pytest.raises(ValueError, match=message):
            wing_lyapunov_spectrum(params, CHAOTIC_STRIP_U, arguments.pop("n_exponents"), **arguments)


def test_an_interval_too_long_is_refused_with_the_limit():
    # Over 3 s the weakest column shrinks by ~e^-6 and the strongest grows by ~e^4: the finite
    # differences lose their accuracy, and the refusal names the longest interval allowed.
    with pytest.raises(ValueError, match=r"interval 3\.\d+ is too long .* use an interval <= "):
        wing_lyapunov_spectrum(Parameters(), CHAOTIC_STRIP_U, 4, aero="strip", transient=0.0, interval=3.0,
                               n_renormalisations=2, n_segments=2, alignment=1)


def test_the_lyapunov_command_prints_the_wings_spectrum(capsys):
    argv = ["lyapunov", "--model", "wing", "--aero", "strip", "--U", str(CHAOTIC_STRIP_U), "--spectrum", "3",
            "--n", "20", "--transient", "1"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["model"] == "wing" and printed["aero"] == "strip" and len(printed["exponents"]) == 3
    assert printed["perturbation_size"] == 1e-6
    assert printed["sum"] == pytest.approx(sum(printed["exponents"]), rel=1e-12)
    for extra, message in [(["--spectrum", "5"], r"--spectrum must be an integer in [1, 4]"),
                           (["--spectrum", "2", "--out", "x.nc"], "--out is for the wing's Benettin exponent"),
                           (["--spectrum", "2", "--interval", "1e-5"], "--interval = 1e-05 s is too short")]:
        assert main(["lyapunov", "--model", "wing", "--aero", "strip", "--U", "21.25", *extra]) == 2
        assert message in capsys.readouterr().err


def test_the_spectra_figure_is_drawn_and_refuses_other_json(strip_pair, tmp_path):
    spectrum, _ = strip_pair
    item = {"aero": "strip", "U": CHAOTIC_STRIP_U, **spectrum.as_dict()}
    paths = save_figure(lyapunov_spectra([item, {**item, "U": CHAOTIC_STRIP_U + 0.5}]), tmp_path / "spectra.png")
    assert all(p.stat().st_size > 0 for p in paths)
    with pytest.raises(ValueError, match=r"lacks \['aero', 'U'\]"):
        lyapunov_spectra([spectrum.as_dict()])
