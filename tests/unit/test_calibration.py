"""The calibration on two of the paper's static results: the elastic axis on the
divergence speed (R1) and the effective air density on the static point at 32 m/s (R8).

The targets are read from the paper's numbers as data (analysis/paper/paper.yaml), the
stored result from config/calibrated.yaml; neither is written here.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from solver import Parameters, RunConfig
from solver.calibration import (
    calibrate_density,
    calibrate_static,
    check_static_point,
    divergence_speed,
    steady_lift,
)
from solver.parameters import load_yaml
from solver.structure import Structure

REPO = Path(__file__).resolve().parents[2]
PAPER = load_yaml((REPO / "analysis" / "paper" / "paper.yaml").read_text(encoding="utf-8"))
#: R8: the static point at the speed where the paper's wing is static again.
R8 = next(p for p in PAPER["static_points"] if p["U"] == PAPER["static_stable_at"])
STATIC_POINT = (R8["U"], R8["alpha"], R8["h"])
CALIBRATED = REPO / "config" / "calibrated.yaml"


def test_the_stored_calibrated_config_is_the_calibration_of_the_paper_targets():
    rho, x_ea = calibrate_static(Parameters(), PAPER["divergence_speed"], STATIC_POINT)
    stored = RunConfig.load(CALIBRATED).parameters
    # The file stores both to 9 decimals (the calibrate command's rounding): 5e-10 in each.
    # The density is a closed form of one steady solve; x_ea's root finder stops at 1e-12 c.
    assert stored.rho == pytest.approx(rho, abs=1e-9)
    assert stored.x_ea == pytest.approx(x_ea, abs=1e-9)
    # and it is a different wing from the default: the lift the paper implies is about 2/3 of ours
    assert 0.5 < rho / Parameters().rho < 0.8


def test_the_calibrated_wing_honours_both_targets():
    stored = RunConfig.load(CALIBRATED).parameters
    U, alpha, h = STATIC_POINT
    # R1: the divergence speed is an algebraic function of the steady slopes (9 digits of x_ea:
    # dU/dx_ea ~ 1e3 s^-1 at the calibrated axis, so 5e-10 m moves it by ~5e-7 m/s)
    assert divergence_speed(stored) == pytest.approx(PAPER["divergence_speed"], abs=1e-5)
    # R8's plunge row: the steady lift balances the spring at the paper's |h_s| (9 digits of rho:
    # relative 6e-10)
    spring = -Structure(stored).restoring_force(-h, alpha)[0]
    assert steady_lift(stored, U, alpha) == pytest.approx(spring, rel=1e-8)


def test_the_density_calibration_does_not_depend_on_the_elastic_axis():
    # The lift of a rigid wing does not depend on the moment reference: the calibration of the
    # density must not either (so the order density-then-axis is not a choice). Round-off only.
    params = Parameters()
    moved = params.replace(x_ea=0.5 * params.chord)
    assert calibrate_density(moved, STATIC_POINT) == pytest.approx(calibrate_density(params, STATIC_POINT),
                                                                   rel=1e-12)


def test_the_density_scales_the_lift_only():
    # Doubling the spring's deflection doubles the density needed (linear plunge spring, and the
    # steady coefficients do not depend on the density): exact up to round-off.
    U, alpha, h = STATIC_POINT
    params = Parameters()
    assert calibrate_density(params, (U, alpha, 2 * h)) == pytest.approx(2 * calibrate_density(params, STATIC_POINT),
                                                                          rel=1e-12)


@pytest.mark.parametrize("bad, key", [((32.0, 0.0, 0.032), "alpha"), ((32.0, 0.157, -0.032), "|h|"),
                                      ((-1.0, 0.157, 0.032), "U"), ((32.0, math.nan, 0.032), "alpha")])
def test_a_bad_static_point_is_refused_naming_the_value(bad, key):
    with pytest.raises(ValueError, match=key.replace("|", r"\|")):
        check_static_point(bad)


def test_the_calibrate_command_prints_the_stored_values():
    out = subprocess.run([sys.executable, "-m", "solver", "calibrate", "--divergence-speed",
                          repr(PAPER["divergence_speed"]), "--static-point", *(repr(v) for v in STATIC_POINT)],
                         capture_output=True, text=True, check=True, cwd=REPO)
    result = json.loads(out.stdout)
    stored = RunConfig.load(CALIBRATED).parameters
    assert result["rho"] == stored.rho and result["x_ea"] == stored.x_ea  # the same rounding
    assert result["divergence_speed_check"] == pytest.approx(PAPER["divergence_speed"], rel=1e-9)
    # the paper's own S C_L,alpha from R8 (docs/model.md: about 0.93 m2/rad), with q at Table 1's density
    assert result["lift_per_radian_at_configured_density"] == pytest.approx(
        Structure(Parameters()).k_h[0] * R8["h"] / (0.5 * Parameters().rho * R8["U"] ** 2 * R8["alpha"]), rel=1e-9)
