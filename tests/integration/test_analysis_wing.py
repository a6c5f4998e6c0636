"""The analysis on the coupled-wing solver itself, through its public API (strip aerodynamics).

A contract test between ``solver`` and ``analysis``: the solver's ``State`` and
``CoupledDynamics`` must satisfy :class:`analysis.dynamics.protocols.State` / :class:`analysis.dynamics.protocols.Dynamics`,
and its run datasets must go through the analysis unchanged. The Wagner strip model
stands in for the UVLM (cheap: ~0.4 s per 30 s of simulated time), with the full
solver state (Hamming history y, f, te and the aerodynamic states) perturbed and
renormalised by Benettin's method.
"""

from __future__ import annotations

import numpy as np
import pytest

import solver
from analysis.dynamics.protocols import Dynamics, State
from analysis.response.chaos import benettin_lyapunov
from analysis.response.response import analyse_run
from analysis.response.summary import summarise_runs
from solver.io import write_dataset

PARAMS = solver.Parameters()
# Speeds relative to the strip model's own stability boundary, so the test does not depend
# on where the calibrated defaults put it (flutter or divergence): well below it the zero
# solution is stable; at 1.5 times it the strip wing oscillates (a symmetric period-1 LCO
# with the current defaults; a response that is not periodic there fails the tests that need one).
BOUNDARY = solver.strip_stability_boundary(PARAMS).speed
U_STABLE = round(0.8 * BOUNDARY, 1)
U_OSCILLATING = round(1.5 * BOUNDARY, 1)


def _dynamics(U):
    return solver.CoupledDynamics(PARAMS, U=U, aero="strip")


def _whole_steps(dynamics, seconds):
    return round(seconds / dynamics.dt) * dynamics.dt


def test_solver_state_satisfies_the_protocol():
    dynamics = _dynamics(U_STABLE)
    state = dynamics.initial_state()
    assert isinstance(state, State) and isinstance(dynamics, Dynamics)
    v = state.vector()
    assert v.dtype == np.float64 and v.ndim == 1
    twin = state.with_vector(v + 1e-6)
    assert twin.time == state.time
    np.testing.assert_array_equal(twin.vector(), v + 1e-6)
    np.testing.assert_array_equal(state.vector(), v)  # the original is untouched


def test_benettin_on_the_solver_state_at_a_stable_equilibrium():
    # Below the boundary the zero solution is stable; the reference sits on it exactly, so
    # Benettin measures the linearised one-step map, whose largest exponent is the largest
    # real part of the strip model's eigenvalues (Hamming's O(dt^4) error is negligible).
    # For a complex leading pair ln d carries a bounded phase term, so the error falls as
    # 1/T (measured over 80 s: -1.1437 vs -1.1487 1/s at 13.3 m/s with the current
    # defaults, -0.7675 vs -0.7674 1/s at 12 m/s with earlier ones).
    dynamics = _dynamics(U_STABLE)
    expected = float(np.max(solver.strip_eigenvalues(PARAMS, U_STABLE).real))
    assert expected < 0
    estimate = benettin_lyapunov(dynamics, dynamics.initial_state([0.0, 0.0, 0.0, 0.0]),
                                 renormalisation_interval=_whole_steps(dynamics, 1.0), n_renormalisations=80,
                                 alignment=5, n_segments=8, perturbation=1e-6)
    assert estimate.exponent == pytest.approx(expected, abs=0.03)


@pytest.fixture(scope="module")
def oscillating_run():
    return solver.simulate(PARAMS, U=U_OSCILLATING, t_end=30.0, aero="strip")


def test_benettin_on_a_limit_cycle_is_zero(oscillating_run):
    # On a stable periodic orbit the largest exponent is the neutral one along the orbit:
    # ln d only follows the tangent vector's size around the orbit, bounded (measured
    # +-0.9 neper over a 4 s segment of the large 25 m/s LCO), so |lambda| <~ 1/T = 0.03
    # over 32 s; 0.1 /s is a tenth of the stable equilibrium's decay rate and far from the
    # O(1) /s of a chaotic response. The paper's "d0 = 1e-6 in plunge" offset: the
    # current h of the Hamming history.
    regime = analyse_run(oscillating_run).classification.regime
    assert regime.startswith("period-"), f"strip wing at {U_OSCILLATING} m/s is {regime!r}, not periodic"
    dynamics = _dynamics(U_OSCILLATING)
    state = dynamics.advance(dynamics.initial_state(), _whole_steps(dynamics, 30.0))
    offset = state.perturb("h", 1e-6).vector() - state.vector()
    estimate = benettin_lyapunov(dynamics, state, renormalisation_interval=_whole_steps(dynamics, 1.0),
                                 n_renormalisations=32, alignment=3, n_segments=8, perturbation=offset)
    assert abs(estimate.exponent) < 0.1
    assert abs(estimate.exponent) < 3 * estimate.standard_error


def test_solver_runs_through_the_analysis_and_the_summary(tmp_path, oscillating_run):
    paths = [write_dataset(oscillating_run, tmp_path / "oscillating.nc")]
    stable_run = solver.simulate(PARAMS, U=U_STABLE, t_end=30.0, aero="strip")
    paths.append(write_dataset(stable_run, tmp_path / "stable.nc"))
    stable = analyse_run(stable_run)
    assert stable.classification.regime == "fixed point" and stable.branch_sign == 0
    summary = summarise_runs(paths)
    assert summary.sel(U=U_STABLE)["regime"].item() == "fixed point"
    assert summary["git_commit"].sel(U=U_STABLE).item() == solver.io.git_commit()
    fast = summary.sel(U=U_OSCILLATING)
    k = int(fast["period_number"])
    assert k >= 1, f"strip wing at {U_OSCILLATING} m/s is {fast['regime'].item()!r}, not periodic"
    # the dominant spectral line is a harmonic of the Poincare return frequency
    harmonic = fast["frequency"].item() * fast["period"].item()
    assert 1 <= round(harmonic) <= k and harmonic == pytest.approx(round(harmonic), abs=1e-3)
    assert int(fast["poincare_count"]) >= 8


def test_wing_lyapunov_at_a_stable_equilibrium_is_the_leading_eigenvalue(tmp_path):
    # The workflow's entry point (analysis.wing.chaos.wing_lyapunov, through the CLI) must give
    # the same answer as Benettin above on the same linear problem: from the rest state
    # (no transient), the twin offset in plunge only, whole-state renormalisation.
    # Tolerance as above (bounded phase term of a complex pair over 80 s).
    import subprocess
    import sys

    import xarray as xr

    expected = float(np.max(solver.strip_eigenvalues(PARAMS, U_STABLE).real))
    out = tmp_path / "benettin.nc"
    subprocess.run([sys.executable, "-m", "analysis", "lyapunov", "--model", "wing", "--aero", "strip",
                    "--U", str(U_STABLE), "--initial-state", "0", "0", "0", "0", "--transient", "0",
                    "--interval", "1.0", "--n", "80", "--segments", "8", "--out", str(out)],
                   check=True, capture_output=True, text=True)
    with xr.open_dataset(out) as ds:
        assert ds["benettin_exponent"].attrs["units"] == "s-1"
        lam = float(ds["benettin_exponent"].sel(U=U_STABLE))
        assert float(ds["benettin_interval"].sel(U=U_STABLE)) == pytest.approx(1.0, abs=_dynamics(U_STABLE).dt)
        assert ds.attrs["aero"] == "strip" and "git_commit" in ds.attrs
        # the exponent says whether its trajectory stayed aperiodic; rest is a fixed point
        assert int(ds["benettin_aperiodic_through_window"].sel(U=U_STABLE)) == 0
        assert "settled inside the window" in ds.attrs["benettin_window_note"]
    assert lam == pytest.approx(expected, abs=0.03)


def test_lyapunov_table_joins_benettin_and_twin_speeds(tmp_path):
    # Outer join on U: a speed with only one of the two estimates keeps NaN for the other.
    from analysis.paper.evidence import lyapunov_table
    from analysis.response.chaos import lyapunov_dataset
    from analysis.wing.chaos import wing_lyapunov

    estimates = [(U, wing_lyapunov(PARAMS, U, aero="strip", initial_state=[0.0, 0.0, 0.01, 0.0], transient=0.5,
                                   interval=0.2, n_renormalisations=4, n_segments=2))
                 for U in (U_STABLE, U_OSCILLATING)]
    paths = []
    for U, estimate in estimates:
        path = tmp_path / f"b{U}.nc"
        write_dataset(lyapunov_dataset([(U, estimate)], transient=0.5, plunge_offset=1e-6), path)
        paths.append(str(path))
    reference = solver.simulate(PARAMS, U=U_STABLE, t_end=2.0, aero="strip", initial_state=[0.0, 0.0, 0.01, 0.0])
    twin = solver.simulate(PARAMS, U=U_STABLE, t_end=2.0, aero="strip", initial_state=[1e-6, 0.0, 0.01, 0.0])
    write_dataset(reference, tmp_path / "ref.nc")
    write_dataset(twin, tmp_path / "twin.nc")
    table = lyapunov_table([(str(tmp_path / "ref.nc"), str(tmp_path / "twin.nc"))], paths)
    assert list(table["U"].values) == sorted([U_STABLE, U_OSCILLATING])
    for U, estimate in estimates:
        assert float(table["benettin_exponent"].sel(U=U)) == estimate.exponent
    assert table["note"].sel(U=U_STABLE).item() != ""          # the twin pair's speed
    assert np.isnan(float(table["exponent"].sel(U=U_OSCILLATING)))  # no twin pair there
    with pytest.raises(ValueError, match="--pairs.*--benettin"):
        lyapunov_table([], [])
