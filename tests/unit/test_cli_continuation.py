"""``python -m analysis continue``: a user's factory through the same path as the built-in
systems, the netCDF and the JSON summary, and every kind of bad input refused with a message
and exit code 2 (no traceback); a branch that stops is a result (exit 0, status recorded)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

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


def test_the_documented_users_system_runs_and_doubles_at_three(capsys):
    """The block of docs/stability.md that shows a user's system, run as written: the logistic
    map's doubling at r = 3 (closed form; the location's tolerance 1e-9 in the arclength)."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "stability.md").read_text()
    start = page.index("A user's system (this block runs")
    block = re.search(r"```python\n(.*?)```", page[start:], re.S).group(1)
    exec(compile(block, "docs/stability.md", "exec"), {"__name__": "docs_snippet"})
    kind, value = capsys.readouterr().out.split("\n")[0].rsplit(" ", 1)
    assert kind == "period doubling" and float(value) == pytest.approx(3.0, abs=1e-8)


def test_lyapunov_of_a_users_map_is_ln_two_at_r_four(capsys):
    """`lyapunov --system`: the logistic map at r = 4 is conjugate to the tent map, whose exponent
    is ln 2 exactly (Ott, Chaos in Dynamical Systems, 2nd ed., sec. 2.3); Benettin's estimate and
    the one-exponent spectrum each lie within 4 of their standard errors of it."""
    for extra in ([], ["--spectrum", "1"]):
        assert main(["lyapunov", "--system", f"{HERE}:logistic_factory", "--param", "r=4", "--interval", "1",
                     "--n", "4000", *extra]) == 0
        result = json.loads(capsys.readouterr().out)
        value = result["exponent"] if not extra else result["exponents"][0]
        error = result["standard_error"] if not extra else result["standard_errors"][0]
        assert 0 < error < 0.1 and abs(value - math.log(2.0)) < 4 * error


@pytest.mark.parametrize("argv, message", [
    (["--system", f"{HERE}:logistic_factory", "--param", "r=4"], "--system needs --interval"),
    (["--system", f"{HERE}:logistic_factory", "--model", "lorenz", "--interval", "1"], "give one of --model"),
    (["--system", f"{HERE}:logistic_factory", "--interval", "1", "--spectrum", "2"], "--spectrum must be an integer in [1, 1]"),
    (["--system", f"{HERE}:logistic_factory", "--interval", "1", "--U", "20"], "are for --model wing"),
])
def test_lyapunov_of_a_users_system_refuses_bad_input(capsys, argv, message):
    assert main(["lyapunov", *argv]) == 2
    assert message in capsys.readouterr().err


def test_symmetric_bautin_cycles_are_reported_as_whole_orbits(tmp_path, capsys):
    """--symmetric: the Bautin cycles (circles, x(t + pi) = -x(t)) on the reflected half-period
    map, written as whole orbits: the fold at mu = -1 with the period 2 pi, every mean 0, the
    amplitude the closed-form radius and the multiplier exp(2 pi 4 r^2 (1 - r^2)) of the whole
    period (RK4 error ~1e-8; the multiplier's relative error 1e-5 as the whole-period test's)."""
    out = tmp_path / "sym.nc"
    code, text, _ = _run(capsys, "--system", "bautin", "--symmetric", "--continue", "mu", "--from", "-0.5",
                         "--to", "-1.5", "--section", "1", "--observe", "x=0", "--tol", "1e-10", "--max-step", "0.2",
                         "--max-points", "12", "--quiet", "--out", str(out))
    assert code == 0
    (fold,) = [sp for sp in json.loads(text)["special_points"] if sp["kind"] == "fold"]
    assert fold["mu"] == pytest.approx(-1.0, abs=1e-7) and fold["period"] == pytest.approx(2 * math.pi, abs=1e-7)
    from analysis.dynamics.normal_forms import bautin_cycle_radius

    with xr.open_dataset(out) as ds:
        assert ds.attrs["symmetric_orbits"] == 1
        assert float(abs(ds["period"] - 2 * math.pi).max()) < 1e-6
        assert float(abs(ds["x_mean"]).max()) < 1e-12
        after = int(ds["special_after_point"][0])
        for i, mu in enumerate(ds["mu"].values):
            r = bautin_cycle_radius(float(mu), +1 if i <= after else -1)
            assert float(ds["x_amplitude"][i]) == pytest.approx(r, abs=1e-6)
            assert float(ds["multiplier_real"][i, 0]) == pytest.approx(math.exp(2 * math.pi * 4 * r**2 * (1 - r**2)),
                                                                        rel=1e-5)


def test_segments_follow_a_strongly_unstable_cycle_through_the_cli(tmp_path, capsys):
    """--segments 8: the slow Bautin flow's unstable cycle (omega = 1/4), shot from its
    closed-form radius at mu = -0.2 (--period 8 pi), to mu = -0.75, where its multiplier is
    exp(8 pi) = 8.2e10; the radius to the corrector's 1e-9 and the multiplier as the library
    test's (1e-6)."""
    from analysis.dynamics.normal_forms import bautin_cycle_radius

    out = tmp_path / "ms.nc"
    r = bautin_cycle_radius(-0.2, -1)
    code, text, _ = _run(capsys, "--system", "bautin", "--param", "omega=0.25", "--param", f"x0={r!r}",
                         "--continue", "mu", "--from", "-0.2", "--to", "-0.75", "--section", "1", "--observe", "x=0",
                         "--period", repr(8 * math.pi), "--segments", "8", "--max-step", "0.1", "--quiet",
                         "--out", str(out))
    assert code == 0 and json.loads(text)["status"] == "range"
    with xr.open_dataset(out) as ds:
        assert ds.attrs["shooting_segments"] == 8 and ds.attrs["method"] == "dense"
        for mu, amplitude, multiplier in zip(ds["mu"].values, ds["x_amplitude"].values, ds["multiplier_real"][:, 0].values):
            radius = bautin_cycle_radius(float(mu), -1)
            assert amplitude == pytest.approx(radius, abs=1e-9)
            assert multiplier == pytest.approx(math.exp(8 * math.pi * 4 * radius**2 * (1 - radius**2)), rel=1e-6)
        assert float(ds["multiplier_real"][:, 0].max()) > 5e10


@pytest.mark.parametrize("argv, message", [
    (["--segments", "0"], "--segments must be an integer >= 1; got 0"),
    (["--segments", "4", "--method", "newton-picard"], "--segments 4 (multiple shooting) is for a flow's orbits"),
])
def test_segments_are_refused_where_they_cannot_work(tmp_path, capsys, argv, message):
    code, _, err = _run(capsys, "--system", "bautin", "--continue", "mu", "--from", "-0.5", "--to", "-1",
                        "--section", "1", *argv, "--out", str(tmp_path / "x.nc"))
    assert code == 2 and message in err and "Traceback" not in err


def test_the_switch_follows_the_doubled_orbit_to_its_own_doubling(tmp_path, capsys):
    """--switch-out at the logistic map's doubling at r = 3: the period-two branch, which doubles
    at r = 1 + sqrt 6 (closed form; the map exact, Newton 1e-12, location 1e-9)."""
    code, text, _ = _run(capsys, "--system", "logistic", "--continue", "r", "--from", "2.5", "--to", "3.5",
                         "--iterations", "1", "--tol", "1e-12", "--locate-tol", "1e-9", "--quiet",
                         "--out", str(tmp_path / "one.nc"), "--switch-out", str(tmp_path / "two.nc"))
    assert code == 0
    switched = json.loads(text)["switched"]
    assert switched["out"] == str(tmp_path / "two.nc")
    doublings = [sp for sp in switched["special_points"] if sp["kind"] == "period doubling"]
    assert doublings and doublings[0]["r"] == pytest.approx(1 + math.sqrt(6), abs=1e-8)
    with xr.open_dataset(tmp_path / "two.nc") as ds:
        assert ds.attrs["returns"] == 2 and ds.attrs["symmetric_orbits"] == 0


@pytest.mark.parametrize("argv, message", [
    (["--system", "wing", "--aero", "uvlm", "--param", "k_alpha3=1", "--continue", "U", "--from", "20", "--to", "21"],
     "not its own mirror image: the stiffness has odd-index coefficients (k_alpha3 != 0)"),
    (["--system", "logistic", "--continue", "r", "--from", "2.5", "--to", "3", "--iterations", "1"],
     "--symmetric is for a flow"),
])
def test_symmetric_is_refused_where_it_cannot_hold(tmp_path, capsys, argv, message):
    code, _, err = _run(capsys, *argv, "--symmetric", "--out", str(tmp_path / "x.nc"))
    assert code == 2 and message in err and "Traceback" not in err


def test_a_switch_that_finds_no_orbit_keeps_the_branch_and_says_why(tmp_path, capsys, monkeypatch):
    """The branch is written before the switch; a switch whose first point does not converge
    is exit code 2 with the speed and the corrector's reason, not a traceback."""
    from analysis.cli import continuation
    from analysis.stability.periodic import ShootingFailure

    def failing(*args, **kwargs):
        raise ShootingFailure("the corrector did not converge in 10 iterations (residual 3.8e-08)")

    monkeypatch.setattr(continuation, "switch_at_doubling", failing)
    code, _, err = _run(capsys, "--system", "logistic", "--continue", "r", "--from", "2.5", "--to", "3.2",
                        "--iterations", "1", "--quiet", "--out", str(tmp_path / "one.nc"),
                        "--switch-out", str(tmp_path / "two.nc"))
    assert code == 2 and "Traceback" not in err
    assert "the switch at r = 3" in err and "residual 3.8e-08" in err
    assert (tmp_path / "one.nc").exists() and not (tmp_path / "two.nc").exists()
