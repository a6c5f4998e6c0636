"""``python -m analysis continue``: a user's factory through the same path as the built-in
systems, the netCDF and the JSON summary, and every kind of bad input refused with a message
and exit code 2 (no traceback); a branch that stops is a result (exit 0, status recorded)."""

from __future__ import annotations

import json
import math

import pytest
import xarray as xr

from analysis.cli import main
from analysis.dynamics.models import LogisticMap, VectorState
from analysis.dynamics.systems import check_parameters


def logistic_factory(params):
    """A user's factory: the logistic map with its parameter r checked by name."""
    values = check_parameters(params, {"r": 2.5}, "user logistic")
    return LogisticMap(values["r"]), VectorState(0.0, [0.3])


def wrong_return_factory(params):
    """Returns the dynamics alone, not (dynamics, initial_state)."""
    return LogisticMap(params.get("r", 2.5))


def no_state_factory(params):
    """Returns a plain list as the initial state."""
    return LogisticMap(params.get("r", 2.5)), [0.3]


HERE = __name__


def _run(capsys, *argv):
    code = main(["continue", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_users_map_doubles_at_three(tmp_path, capsys):
    """The logistic map from a user's module: its fixed point doubles at r = 3 (closed form;
    the location tolerance 1e-9 in the arclength, the map exact)."""
    out = tmp_path / "branch.nc"
    code, text, _ = _run(capsys, "--system", f"{HERE}:logistic_factory", "--continue", "r", "--from", "2.5", "--to",
                         "3.3", "--iterations", "1", "--observe", "x=0", "--locate-tol", "1e-9", "--tol", "1e-12",
                         "--quiet", "--out", str(out))
    assert code == 0
    summary = json.loads(text)
    assert summary["status"] == "range"
    (doubling,) = summary["special_points"]
    assert doubling["kind"] == "period doubling" and doubling["r"] == pytest.approx(3.0, abs=1e-8)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "range" and ds["r"].attrs["long_name"] == "r"
        assert float(ds["special_r"][0]) == pytest.approx(3.0, abs=1e-8)
        assert ds["x_mean"].values[0] == pytest.approx(1 - 1 / 2.5, abs=1e-9)


def test_the_built_in_bautin_flow_goes_through_its_fold(tmp_path, capsys):
    """The built-in Bautin normal form through the same path: from the stable cycle at
    mu = -0.5, marched onto it, down through the fold of cycles at mu = -1 (RK4 error ~1e-8,
    the fold's location of second order in the arclength tolerance)."""
    code, text, _ = _run(capsys, "--system", "bautin", "--continue", "mu", "--from", "-0.5", "--to", "-1.5",
                         "--section", "1", "--tol", "1e-10", "--max-step", "0.2", "--max-points", "12", "--quiet",
                         "--out", str(tmp_path / "b.nc"))
    assert code == 0
    folds = [sp for sp in json.loads(text)["special_points"] if sp["kind"] == "fold"]
    assert len(folds) == 1 and folds[0]["mu"] == pytest.approx(-1.0, abs=1e-7)
    assert folds[0]["period"] == pytest.approx(2 * math.pi, abs=1e-7)


def test_a_branch_that_stops_records_its_last_point_and_reason(tmp_path, capsys):
    out = tmp_path / "short.nc"
    code, text, _ = _run(capsys, "--system", "logistic", "--continue", "r", "--from", "2.5", "--to", "3.5",
                         "--iterations", "1", "--max-points", "3", "--quiet", "--out", str(out))
    assert code == 0 and json.loads(text)["status"] == "max_points"
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "max_points" and ds.attrs["last_point"] == 2
        assert "max_points" in ds.attrs["status_reason"]


@pytest.mark.parametrize("argv, message", [
    (["--system", "no_such_package.module:factory"], "cannot import module 'no_such_package.module'"),
    (["--system", f"{HERE}:missing"], "has no callable 'missing'"),
    (["--system", "not-a-spec"], "PKG.MODULE:FACTORY"),
    (["--system", f"{HERE}:wrong_return_factory"], "must return (dynamics, initial_state)"),
    (["--system", f"{HERE}:no_state_factory"], "initial state without time"),
    (["--system", f"{HERE}:logistic_factory", "--param", "q=1"], "unknown parameter 'q'"),
    (["--system", f"{HERE}:logistic_factory", "--param", "r"], "--param must be NAME=VALUE"),
    (["--system", "logistic", "--min-step", "1"], "--min-step <= --step <= --max-step"),
    (["--system", "rossler", "--iterations", "0"], "--iterations must be an integer >= 1"),
])
def test_bad_input_is_a_message_and_exit_code_two(tmp_path, capsys, argv, message):
    defaults = ["--continue", "r", "--from", "2.5", "--to", "3.0", "--out", str(tmp_path / "x.nc")]
    if "--iterations" not in argv:
        defaults += ["--iterations", "1"]
    code, _, err = _run(capsys, *argv, *defaults)
    assert code == 2
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "x.nc").exists()


def test_a_flow_without_a_section_is_refused(tmp_path, capsys):
    code, _, err = _run(capsys, "--system", "bautin", "--continue", "mu", "--from", "-0.5", "--to", "0",
                        "--out", str(tmp_path / "x.nc"))
    assert code == 2 and "--section" in err


def test_a_start_far_from_any_orbit_gives_the_residual(tmp_path, capsys):
    """Shot from the initial state itself (--period) at mu = -2, where the Bautin flow has no
    cycle: Newton fails and the message gives the start's residual."""
    code, _, err = _run(capsys, "--system", "bautin", "--continue", "mu", "--from", "-2", "--to", "-1",
                        "--section", "1", "--period", "6.28", "--quiet", "--out", str(tmp_path / "x.nc"))
    assert code == 2
    assert "no periodic orbit found near the start at mu = -2" in err and "residual is" in err


def test_a_start_that_decays_is_refused(tmp_path, capsys):
    """Marched from inside the unstable cycle, the Bautin flow decays onto its equilibrium,
    which solves the shooting equations for any period: refused, with the residual."""
    code, _, err = _run(capsys, "--system", "bautin", "--param", "x0=0.1", "--continue", "mu", "--from", "-0.5",
                        "--to", "0", "--section", "1", "--transient", "50", "--quiet", "--out", str(tmp_path / "x.nc"))
    assert code == 2
    assert "converged onto an equilibrium" in err and "residual" in err
