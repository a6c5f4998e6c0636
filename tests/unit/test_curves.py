"""Two-parameter curves of the wing (analysis.wing.curves) on the strip model, whose located
speeds cost a fraction of a second: what theory fixes about the curves, the codim-2 reading
of synthetic curves, and the refusals of bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from analysis.cli import main as analysis_main
from analysis.wing.curves import _follow, _Point, codim_two_points, curve_parameter, equilibrium_curve, speed_crossings
from solver import Parameters

#: Bracket width of every located speed (m/s): two located speeds of one quantity differ by
#: at most this much.
TOL = 0.01


def _wing(name: str):
    base = Parameters()
    return lambda p: base.updated({name: p})


def test_the_strip_hopf_does_not_move_with_the_cubic_pitch_stiffness():
    """Linear loads and a purely cubic spring: x -> s x maps the wing with k_alpha2 onto the
    wing with k_alpha2 / s^2, so every bifurcation speed is independent of k_alpha2 and the
    Hopf curve is a vertical line; the Lyapunov coefficient keeps its sign."""
    ds = equilibrium_curve(_wing("k_alpha2"), "k_alpha2", [250.0, 1000.0, 4000.0], "hopf", aero="strip",
                           start=18.15, tol=TOL)
    assert ds.attrs["status"] == "complete"
    assert float(np.ptp(ds["U"].values)) <= TOL
    # l1 in fixed scaled coordinates grows as k_alpha2 (the orbit's amplitude as k_alpha2^-1/2):
    # 4x per step of 4x, to the finite differences' O(step^2) and the located speed's TOL
    l1 = ds["lyapunov_coefficient"].values
    assert np.all(l1 < 0)  # supercritical, as docs/stability.md finds at 500
    np.testing.assert_allclose(l1[1:] / l1[:-1], 4.0, rtol=0.02)


def test_the_strip_pitchfork_follows_the_dynamic_pressure():
    """With loads linear in the dynamic pressure, divergence is a fixed rho U^2: U_D(rho) =
    U_D(1.225) sqrt(1.225 / rho), each speed located to TOL."""
    ds = equilibrium_curve(_wing("rho"), "rho", [1.225, 0.9, 0.6125], "pitchfork", aero="strip", start=16.66,
                           tol=TOL)
    rho, U = ds["rho"].values, ds["U"].values
    assert ds["rho"].attrs["units"] == "kg m-3" and ds["U"].attrs["units"] == "m s-1"
    np.testing.assert_allclose(U, U[0] * np.sqrt(rho[0] / rho), atol=2 * TOL)


def test_the_hopf_is_supercritical_and_the_restabilisation_subcritical_on_the_strip_wing():
    hopf = equilibrium_curve(_wing("rho"), "rho", [1.225, 1.1], "hopf", aero="strip", start=18.15, tol=TOL)
    restab = equilibrium_curve(_wing("rho"), "rho", [1.225, 1.1], "restabilisation", aero="strip", start=32.2,
                               tol=TOL)
    assert abs(hopf["U"].values[0] - 18.1496) < TOL and abs(restab["U"].values[0] - 32.218) < TOL
    assert np.all(hopf["lyapunov_coefficient"].values < 0)
    assert np.all(restab["lyapunov_coefficient"].values > 0)


def _curve(kind: str, p, U, *, l1=None, pitchfork=None, name: str = "rho") -> xr.Dataset:
    n = len(p)
    nan = np.full(n, math.nan)
    return xr.Dataset({"lyapunov_coefficient": ("point", nan if l1 is None else np.asarray(l1, float)),
                       "pitchfork_speed": ("point", nan if pitchfork is None else np.asarray(pitchfork, float))},
                      coords={"U": ("point", np.asarray(U, float)), name: ("point", np.asarray(p, float))},
                      attrs={"curve": kind, "parameter": name})


def test_codim_two_points_are_read_where_the_curves_bracket_them():
    hopf = _curve("hopf", [1.0, 0.9, 0.8, 0.7], [20.0, 20.5, 21.0, 21.5], l1=[-2.0, -1.0, 1.0, 2.0],
                  pitchfork=[19.0, 19.5, 20.995, 21.6])
    restab = _curve("restabilisation", [1.0, 0.9, 0.8, 0.7], [30.0, 26.0, 22.0, 18.0])
    found = {(q["kind"], q["p_low"], q["p_high"]): q for q in codim_two_points({"hopf": hopf, "restabilisation": restab})}
    bautin = found[("bautin", 0.9, 0.8)]
    assert bautin["U"] == pytest.approx(20.75)  # l1 linear between the points: zero halfway
    assert ("fold_hopf", 0.8, 0.8) in found  # U_H - U_D = 0.005 < 0.01
    assert ("hopf_window_closes", 0.8, 0.7) in found  # U_R - U_H: +1.0 at 0.8, -3.5 at 0.7
    assert len(found) == 3


def test_speed_crossings_interpolate_the_parameter_where_the_curve_passes_a_speed():
    ds = _curve("hopf", [1.0, 0.8, 0.6], [20.0, 21.0, 22.0])
    assert speed_crossings(ds, 21.4) == pytest.approx([0.72])
    assert speed_crossings(ds, 25.0) == []


@pytest.mark.parametrize(("name", "values", "message"), [
    ("U", [20.0, 21.0], "parameter must be a numeric top-level config key other than U"),
    ("k_alpha", [1.0, 2.0], "parameter must be a numeric top-level config key"),
    ("rho", [1.0], "values of rho must be at least two distinct numbers"),
    ("rho", [1.0, 0.8, 0.9], "values of rho must be in increasing or decreasing order"),
    ("rho", [1.0, 11.0], "rho"),
])
def test_bad_curve_parameters_are_refused_naming_the_argument(name, values, message):
    with pytest.raises(ValueError, match=message):
        curve_parameter(name, values)


def test_the_out_of_range_value_names_the_key_and_its_valid_range():
    with pytest.raises(ValueError) as error:
        curve_parameter("rho", [1.0, 11.0])
    assert "(0, 10] kg m-3" in str(error.value)


@pytest.mark.parametrize(("argv", "message"), [
    (["curve", "--kind", "doubling", "--parameter", "rho", "--values", "1", "0.9"], "--kind doubling needs --hopf"),
    (["curve", "--kind", "hopf", "--parameter", "rho", "--values", "1", "0.9"], "--kind hopf needs --start U"),
    (["curve", "--kind", "hopf", "--parameter", "rho", "--values", "1", "0.9", "--start", "18",
      "--hold-divergence-speed", "-1"], "--hold-divergence-speed must be a speed in (0, 100] m/s"),
    (["curve", "--kind", "hopf", "--parameter", "rho", "--values", "1", "0.9", "--start", "18", "--width", "0"],
     "width must be a finite speed > 0 m/s"),
])
def test_the_curve_command_refuses_bad_options_before_any_work(argv, message, tmp_path, capsys):
    out = tmp_path / "c.nc"
    assert analysis_main([*argv, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_curves_of_one_parameter_are_drawn_and_their_points_written(tmp_path, capsys):
    """The command line end to end on two strip curves: each file, the figure with the
    paper's speeds, and the points JSON with where the Hopf curve passes 21.4 m/s."""
    files = []
    for kind, start in (("hopf", 20.12), ("restabilisation", 40.54)):
        out = tmp_path / f"{kind}.nc"
        assert analysis_main(["curve", "--kind", kind, "--parameter", "x_alpha", "--values", "0.331", "0.2",
                              "--aero", "strip", "--start", str(start), "--hold-divergence-speed", "19",
                              "--out", str(out)]) == 0
        files.append(str(out))
    hopf = xr.load_dataset(files[0])
    # x_ea recalibrated to U_s = 19 m/s at each value: the readings study's as-read and
    # x_alpha-0.2 strip readings, 20.12 and 21.22 m/s (docs/fidelity.md, two decimals)
    np.testing.assert_allclose(hopf["U"].values, [20.12, 21.22], atol=0.005 + TOL)
    assert hopf.attrs["held_divergence_speed"] == 19.0
    png = tmp_path / "curves.png"
    assert analysis_main(["figure", "curves", "--curves", *files, "--out", str(png), "--dpi", "50"]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG" and png.with_suffix(".pdf").exists()
    points = tmp_path / "points.json"
    capsys.readouterr()
    assert analysis_main(["curve-points", "--curves", *files, "--json", str(points)]) == 0
    result = json.loads(points.read_text())
    hopf_row = next(r for r in result["paper_speed_crossings"] if r["curve"] == "hopf")
    assert hopf_row["paper_speed"] == 21.4 and hopf_row["values"] == []  # 21.22 m/s at 0.2: not reached


def test_a_curve_that_keeps_failing_at_a_value_ends_after_its_halvings():
    """The step towards a value where every location fails is halved max_halvings times, then
    the curve is lost: it does not creep towards the value forever."""
    calls = []

    def locate(p: float, low: float, high: float) -> _Point:
        calls.append(p)
        if p >= 2.0:
            raise ValueError("no crossing")
        return _Point(p=p, U=20.0, low=20.0, high=20.0)

    followed = _follow([0.0, 1.0, 2.0], locate, start=20.0, width=0.5, max_halvings=3, log=None)
    assert followed.status == "lost" and [q.p for q in followed.points] == [0.0, 1.0, 1.5, 1.75, 1.875]
    assert len(calls) < 30
