"""The readings study: the readings file, the calibration of every reading, the
inertia rules, one strip reading end to end (its first period doubling and the orbit's
depression there against direct Floquet calls), the outcomes where the doubling is not
measured, and the study's dataset, tables and figure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from analysis.paper import sensitivity
from analysis.paper.sensitivity import (
    DOUBLING_OUTCOMES,
    DOUBLING_TOL,
    Reading,
    ReadingsFile,
    calibrate_elastic_axis,
    collect,
    doubling_table_markdown,
    draw,
    first_period_doubling,
    load_readings,
    pitch_stiffness_line,
    reading_dataset,
    reading_parameters,
    table_markdown,
)
from analysis.stability.periodic import ShootingFailure, most_negative_multiplier
from analysis.wing.equilibria import wing_branches
from analysis.wing.orbits import orbit_extent, wing_orbit
from solver import Parameters
from solver.calibration import calibrate_elastic_axis as calibrate_with_uvlm

REPO = Path(__file__).resolve().parents[2]
READINGS = REPO / "config" / "readings.yaml"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "readings.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_shipped_readings_file_is_valid_and_covers_the_paper_s_unstated_choices():
    study = load_readings(READINGS)
    assert study.target_divergence_speed == 19.0
    assert {22.0, 32.0} <= set(study.speeds)           # the paper's static points
    names = {r.name for r in study.readings}
    # load magnitude, inertial coupling, damping and numerics each have at least one reading
    assert {"half-loads", "half-span-1.3", "load-factor-0.675", "cg-held", "cg-held-parallel-axis",
            "plunge-mass-wing", "no-damping", "lattice-8x28", "wake-frozen", "dt-1"} <= names
    # the cubic plunge spring, the rig's axis with the moment reversed, the dGamma/dt slips
    assert {"k_h2-1e4", "k_h2-1e8", "rig-axis-moment-reversed", "dgamma-dt-omitted", "dgamma-dt-reversed"} <= names


def test_every_shipped_reading_builds_each_of_its_models():
    """A reading lists only models that take its changes (the strip model refuses a dGamma/dt
    slip), so no job of the study fails on its configuration; the rig's axis is held."""
    from solver.coupled import aero_model_type

    study = load_readings(READINGS)
    for reading in study.readings:
        params = Parameters().updated(reading.changes)
        for model in reading.models:
            aero_model_type(model)(params, U=study.target_divergence_speed)
    rig = study.reading("rig-axis-moment-reversed")
    assert rig.elastic_axis == "held" and rig.changes["x_ea"] == study.reference_axis
    assert [r.name for r in study.readings if r.elastic_axis == "held"] == ["rig-axis-moment-reversed"]


@pytest.mark.parametrize("text, words", [
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {rho: -1}}]",
     ["readings[0] (a)", "rho", "valid"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {no_such_key: 1}}]",
     ["readings[0] (a)", "no_such_key"]),
    ("target_divergence_speed: 19\nspeeds: [22, 20]\nreadings: [{name: a, question: q, changes: {}}]",
     ["'speeds'", "increase"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {}, inertia: cg_held}]",
     ["reference_axis"]),
    ("target_divergence_speed: -3\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {}}]",
     ["target_divergence_speed"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {}, extra: 1}]",
     ["readings.0", "extra"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {}},"
     " {name: a, question: r, changes: {}}]", ["unique"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q, changes: {}, elastic_axis: fixed}]",
     ["readings.0.elastic_axis", "fixed"]),
    ("target_divergence_speed: 19\nspeeds: [20, 22]\nreadings: [{name: a, question: q,"
     " changes: {load_method.pitching_moment: backwards}}]", ["readings[0] (a)", "load_method.pitching_moment"]),
])
def test_a_bad_readings_file_is_refused_naming_the_key(tmp_path, text, words):
    with pytest.raises(ValueError) as err:
        load_readings(_write(tmp_path, text))
    for word in words:
        assert word in str(err.value)


def test_an_unknown_reading_names_the_valid_ones():
    with pytest.raises(ValueError, match="as-read"):
        load_readings(READINGS).reading("no-such-reading")


def test_the_calibration_matches_the_solver_s_for_the_uvlm():
    # Both solve dM_ea/dalpha = k_alpha0 from a steady solve at the probe pitch 1e-4 rad; one takes
    # the moment about the leading edge and moves it to the axis, the other takes it about the
    # configured axis. At a finite pitch the panel forces have a chordwise part ~alpha at heights
    # ~alpha c, so moving the moment is exact only to O(alpha^2 c) = 1e-8 x 0.27 m = 2.7e-9 m.
    params = Parameters().updated({"rho": 0.9})
    assert abs(calibrate_elastic_axis(params, "uvlm", 19.0) - calibrate_with_uvlm(params, 19.0)) < 1e-8


def test_the_strip_calibration_is_strip_theory_s_divergence_axis():
    # Steady strip theory: L = q S a0 e alpha at the quarter chord, so divergence at U_s needs
    # (x_ea - c/4) q S a0 e = k_alpha0. The loads are exactly linear in alpha, so only rounding differs.
    params = Parameters().updated({"strip.finite_span_factor": 0.6, "span": 1.1})
    q = 0.5 * params.rho * 19.0**2
    expected = 0.25 * params.chord + params.k_alpha0 / (q * params.area * params.strip.lift_slope * 0.6)
    assert calibrate_elastic_axis(params, "strip", 19.0) == pytest.approx(expected, rel=1e-12)


def test_an_axis_outside_the_chord_is_refused():
    with pytest.raises(ValueError, match="outside the chord"):
        calibrate_elastic_axis(Parameters(), "strip", 3.0)


def _study(**kwargs) -> ReadingsFile:
    return ReadingsFile(target_divergence_speed=19.0, speeds=(12.0, 18.0, 20.0, 22.0, 24.0, 32.0, 44.0),
                        readings=(), reference_axis=0.042566, **kwargs)


def test_cg_held_keeps_the_centre_of_gravity_and_the_parallel_axis_keeps_the_inertia_about_it():
    study, table1 = _study(), Parameters()
    b = table1.semi_chord
    x_cg = study.reference_axis + table1.x_alpha * b
    I_cg = table1.I_alpha - table1.m_wing * (table1.x_alpha * b) ** 2
    held = reading_parameters(Reading("h", "q", {}, "cg_held"), "strip", study)
    moved = reading_parameters(Reading("p", "q", {}, "cg_held_parallel_axis"), "strip", study)
    as_given = reading_parameters(Reading("g", "q", {}), "strip", study)
    for params in (held, moved, as_given):
        assert params.x_ea == pytest.approx(calibrate_elastic_axis(table1, "strip", 19.0), abs=1e-12)
    assert as_given.x_alpha == table1.x_alpha and as_given.I_alpha == table1.I_alpha
    assert held.x_ea + held.x_alpha * b == pytest.approx(x_cg, abs=1e-15)
    assert held.I_alpha == table1.I_alpha
    assert moved.x_alpha == held.x_alpha
    assert moved.I_alpha - moved.m_wing * (moved.x_alpha * b) ** 2 == pytest.approx(I_cg, abs=1e-15)


def test_a_held_axis_is_kept_and_a_reversed_moment_calibrates_to_the_mirror_axis():
    """elastic_axis: held keeps the x_ea the changes give. With the moment reversed the
    aerodynamic pitch stiffness about x is -(x - x_ac) dL/dalpha, so the axis that diverges
    at U_s is the calibrated one mirrored about the aerodynamic centre x_ac (where
    dM/dalpha = 0), exactly (the stiffness is linear in the axis; round-off 1e-12 m)."""
    study, table1 = _study(), Parameters()
    held = Reading("held", "q", {"x_ea": 0.042566, "load_method.pitching_moment": "reversed"}, elastic_axis="held")
    assert reading_parameters(held, "strip", study).x_ea == 0.042566
    reversed_moment = table1.updated({"load_method.pitching_moment": "reversed"})
    for aero in ("strip", "uvlm"):
        slope_moment, slope_lift = pitch_stiffness_line(table1, aero, 19.0)
        centre = table1.x_ea - slope_moment / slope_lift
        mirrored = 2 * centre - calibrate_elastic_axis(table1, aero, 19.0)
        assert calibrate_elastic_axis(reversed_moment, aero, 19.0) == pytest.approx(mirrored, abs=1e-12)


@pytest.fixture(scope="module")
def strip_readings(tmp_path_factory):
    """Two strip readings on a short grid: the default, and a smaller inertial coupling."""
    out = tmp_path_factory.mktemp("sensitivity")
    study = _study()
    paths = []
    for reading in (Reading("as-read", "Table 1", {}), Reading("x_alpha-0.2", "less coupling", {"x_alpha": 0.2})):
        ds = reading_dataset(reading, "strip", study, tol=0.01)
        paths.append(out / f"{reading.name}.nc")
        ds.to_netcdf(paths[-1])
    return paths


def test_a_strip_reading_honours_r1_and_brackets_its_bifurcations(strip_readings):
    ds = collect(strip_readings).sel(reading="as-read", model="strip")
    # The steady continuation's pitchfork is the calibration's target: its Newton tolerance
    # (1e-12 scaled) and the branch-point location (1e-10 scaled arclength) leave 1e-6 m/s.
    assert abs(float(ds.divergence_speed) - 19.0) < 1e-6
    # The one-step map's pitchfork is located to the 0.01 m/s bracket.
    assert abs(float(ds.divergence_speed_map) - 19.0) < 0.01 + 1e-9
    assert float(ds.trivial_stable_below_divergence) == 1.0
    U_H, U_R = float(ds.hopf_speed), float(ds.restabilisation_speed)
    assert 20.0 < U_H < 22.0 and 32.0 < U_R < 44.0         # bracketed by the grid's neighbours
    # Between U_H and U_R the upper static branch is unstable, below U_H stable.
    stable = dict(zip(ds.U_point.values, ds.static_stable.values))
    assert stable[22.0] == (1 if U_H > 22.0 else 0) and stable[32.0] == (1 if U_R < 32.0 else 0)
    # Static pitch: k_alpha0 a + k_alpha2 a^3 = k_alpha0 (U/U_s)^2 a for steady strip theory (linear loads).
    for U in (22.0, 32.0):
        expected = math.sqrt(6.833 * ((U / 19.0) ** 2 - 1.0) / 500.0)
        assert float(ds.alpha_static.sel(U_point=U)) == pytest.approx(expected, rel=1e-8)


def test_less_inertial_coupling_narrows_the_flutter_window(strip_readings):
    ds = collect(strip_readings).sel(model="strip")
    default, less = ds.sel(reading="as-read"), ds.sel(reading="x_alpha-0.2")
    # The probes' finding (shared/notes/fidelity-probes.md): a smaller x_alpha delays the Hopf
    # and brings the restabilisation forward.
    assert float(less.hopf_speed) > float(default.hopf_speed)
    assert float(less.restabilisation_speed) < float(default.restabilisation_speed)


def test_the_study_dataset_table_and_figure(strip_readings, tmp_path):
    ds = collect(strip_readings)
    assert set(ds.sizes) == {"reading", "model", "U_point"} and ds.sizes["reading"] == 2
    assert np.isfinite(ds.hopf_speed.sel(reading="x_alpha-0.2", model="strip"))
    table = table_markdown(ds)
    assert table.count("\n") == 3 + 2            # header, rule, the paper, one row per reading
    assert "| as-read | strip |" in table and "| paper |" in table
    written = draw(ds, tmp_path / "sensitivity.png")
    assert all(p.stat().st_size > 0 for p in written)


# ----------------------------------------------------------------------------- first period doubling
def _static_pitch(U: float) -> float:
    """Upper static pitch (rad) of the strip wing calibrated to U_s = 19 m/s: steady strip
    theory's loads are linear, so k_alpha0 a + k_alpha2 a^3 = k_alpha0 (U / U_s)^2 a."""
    return math.sqrt(6.833 * ((U / 19.0) ** 2 - 1.0) / 500.0)


def _orbit_from_focus(params, U: float):
    """The strip wing's period-1 orbit at ``U`` shot directly (a march from the upper static
    focus, no continuation), as ``floquet --system wing`` shoots one."""
    h, alpha = wing_branches(params, "strip", U_max=U + 1.0).equilibrium("upper", U)
    return wing_orbit(params, U, aero="strip", initial_state=(h, 0.0, alpha + 0.01, 0.0), transient=8.0,
                      returns=1, multipliers="ritz")


def test_the_strip_doubling_and_depression_agree_with_direct_floquet_calls(strip_readings):
    ds = collect(strip_readings).sel(reading="x_alpha-0.2", model="strip")
    assert int(ds.period_doubling_outcome) == DOUBLING_OUTCOMES["measured"]
    U_H, U_PD = float(ds.hopf_speed), float(ds.period_doubling_speed)
    assert U_H < float(ds.period_doubling_start_speed) < U_PD
    assert float(ds.period_doubling_past_hopf) == pytest.approx(U_PD - U_H, abs=1e-12)
    params = reading_parameters(Reading("x_alpha-0.2", "less coupling", {"x_alpha": 0.2}), "strip", _study())
    # The located speed is bracketed to DOUBLING_TOL: directly shot orbits a bracket's width
    # either side have their multiplier on either side of -1 (d mu / dU is about -0.8 per m/s
    # there, so they sit about 0.04 from -1, far outside the orbits' own error, ~1e-5).
    below, _ = _orbit_from_focus(params, U_PD - DOUBLING_TOL)
    above, _ = _orbit_from_focus(params, U_PD + DOUBLING_TOL)
    assert most_negative_multiplier(below) > -1.0 > most_negative_multiplier(above)
    # D from the orbit shot directly at U_PD and the closed-form static pitch: the study's
    # orbit is the same orbit to its shooting residual (1e-5 scaled, 1e-7 rad of pitch), and
    # its static pitch is the continuation's to its corrector (1e-12), so D agrees to 1e-4.
    orbit, period_map = _orbit_from_focus(params, U_PD)
    extent = orbit_extent(orbit, period_map)
    alpha_s = _static_pitch(U_PD)
    assert float(ds.period_doubling_static_pitch) == pytest.approx(alpha_s, rel=1e-8)
    assert float(ds.period_doubling_depression) == pytest.approx(1.0 - extent["alpha_mean"] / alpha_s, abs=1e-4)
    assert float(ds.period_doubling_multiplier) == pytest.approx(-1.0, abs=0.8 * DOUBLING_TOL)
    # The orbit circles the unstable focus below it: the mean pitch is depressed (R3's kind).
    assert 0.0 < float(ds.period_doubling_mean_pitch) < alpha_s
    assert float(ds.period_one_reach_speed) == U_PD


def test_without_a_hopf_there_is_no_orbit_to_follow():
    found = first_period_doubling(Parameters(), "strip", math.nan, branches=None)
    assert found["outcome"] == "no_hopf" and "no Hopf" in found["note"]
    assert all(math.isnan(found[k]) for k in ("speed", "depression", "reach_speed"))


def test_a_march_onto_the_large_lco_is_not_measured(monkeypatch):
    """Displaced 0.15 rad from the focus (twice the static pitch) the march leaves the small
    LCO's basin and settles onto the LCO that circles both static branches."""
    params = reading_parameters(Reading("x_alpha-0.2", "less coupling", {"x_alpha": 0.2}), "strip", _study())
    monkeypatch.setattr(sensitivity, "START_PITCH_DISPLACEMENT", 0.15)
    found = first_period_doubling(params, "strip", 21.2158, wing_branches(params, "strip", U_max=23.0))
    assert found["outcome"] == "not_small_lco" and "through zero" in found["note"]
    assert math.isnan(found["speed"]) and math.isnan(found["depression"])


def test_a_lost_continuation_is_not_measured_and_says_how_far_it_came(monkeypatch):
    params = reading_parameters(Reading("x_alpha-0.2", "less coupling", {"x_alpha": 0.2}), "strip", _study())

    def lose_it(orbit, period_map, *args, known, **kwargs):
        known[float(orbit.parameter)] = (orbit, period_map)
        raise ShootingFailure("shooting diverged at 22 m/s after 3 halvings")

    monkeypatch.setattr(sensitivity, "locate_wing_period_doubling", lose_it)
    found = first_period_doubling(params, "strip", 21.2158, wing_branches(params, "strip", U_max=23.0))
    assert found["outcome"] == "continuation_lost" and "shooting diverged" in found["note"]
    assert math.isnan(found["speed"])
    assert found["reach_speed"] == found["start_speed"] == pytest.approx(21.7158)
    assert 0.0 < found["reach_depression"] < 1.0


def test_the_doubling_table_names_why_a_reading_is_not_measured(strip_readings):
    ds = collect(strip_readings)
    table = doubling_table_markdown(ds)
    assert table.count("\n") == 3 + 2
    rows = {line.split(" | ")[0].strip("| "): line for line in table.splitlines()[3:]}
    measured = ds.sel(reading="x_alpha-0.2", model="strip")
    assert f"| {float(measured.period_doubling_speed):.2f} |" in rows["x_alpha-0.2"]
    default = ds.sel(reading="as-read", model="strip")
    if int(default.period_doubling_outcome) != DOUBLING_OUTCOMES["measured"]:
        assert str(default.period_doubling_note.values)[:40] in rows["as-read"]


@pytest.mark.parametrize("value", ["0", "-0.1", "nan"])
def test_a_bad_doubling_tolerance_is_refused_before_any_work(value, tmp_path):
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-m", "analysis", "sensitivity-reading", "--reading", "as-read",
                           "--aero", "strip", "--doubling-tol", value, "--out", str(tmp_path / "x.nc")],
                          cwd=REPO, capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "--doubling-tol" in done.stderr and not (tmp_path / "x.nc").exists()
