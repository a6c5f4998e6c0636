"""Basin maps (analysis.wing.basins): a Duffing double well with known basins, labels, matching."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import solve_ivp

from analysis.dynamics.models import duffing_run, synthetic_run
from analysis.figures import basins as basin_figures
from analysis.figures.style import save_figure
from analysis.paper.basins import basin_rows
from analysis.response.response import analyse_run
from analysis.wing.basins import attractor_fractions, attractor_label, basin_map, read_basin_map
from solver.io import write_dataset

DELTA = 0.5
T_END = 60.0
#: An even number of points per axis keeps the saddle (0, 0) off the grid.
GRID = np.linspace(-2.0, 2.0, 8)


def _scipy_well(x0: float, v0: float) -> int:
    """The well (+1 / -1) that x'' + delta x' - x + x^3 = 0 settles in, by an implicit
    integrator (Radau) independent of the DOP853 behind duffing_run: after 60 time units
    the energy has decayed by e^-30, so the sign of x is the well."""
    sol = solve_ivp(lambda t, u: (u[1], -DELTA * u[1] + u[0] - u[0] ** 3), (0.0, T_END), [x0, v0],
                    method="Radau", rtol=1e-9, atol=1e-11)
    return int(np.sign(sol.y[0, -1]))


@pytest.fixture(scope="module")
def duffing(tmp_path_factory):
    folder = tmp_path_factory.mktemp("duffing")
    paths = []
    for i, x0 in enumerate(GRID):
        for j, v0 in enumerate(GRID):
            paths.append(write_dataset(duffing_run(x0, v0, delta=DELTA, t_end=T_END), folder / f"d{i}_{j}.nc"))
    return paths


def test_duffing_basins_match_an_independent_integration(duffing):
    basins = basin_map(duffing, axes=("initial_state.alpha", "initial_state.alpha_dot"))
    assert basins["label"].dims == ("U", "alpha0", "alpha_dot0")
    np.testing.assert_allclose(basins["alpha0"].values, GRID)
    expected = np.array([[_scipy_well(x0, v0) for v0 in GRID] for x0 in GRID])
    labels = basins["label"].isel(U=0).values
    got = np.where(labels == "static +", 1, np.where(labels == "static -", -1, 0))
    np.testing.assert_array_equal(got, expected)
    # both wells are reached, and the spirals interleave: neither basin is a half plane
    assert {1, -1} == set(expected.ravel())
    assert (expected[GRID > 0] == -1).any() and (expected[GRID < 0] == 1).any()
    # exactly two attractors, at x = +-1, sharing the grid
    row = basins.isel(U=0)
    names = [str(v) for v in row["attractor_label"].values if str(v)]
    assert sorted(names) == ["static +", "static -"]
    np.testing.assert_allclose(sorted(row["attractor_mean_alpha"].values), [-1.0, 1.0], atol=1e-4)
    assert float(row["attractor_fraction"].sum()) == pytest.approx(1.0)
    plus = float(row["attractor_fraction"].values[names.index("static +")])
    assert plus == pytest.approx(np.mean(expected == 1))
    assert set(np.unique(row["attractor"].values)) == {0, 1}


def _orbit(mean: float, amplitude: float, *, subharmonic: float = 0.0, t_end: float = 20.0, U: float = 27.0,
           alpha0: float = 0.1, h0: float = 0.0):
    w = 2 * math.pi * 3.0
    t = np.arange(0.0, t_end, 2e-3)
    alpha = mean + amplitude * np.cos(w * t) + subharmonic * np.cos(w * t / 2)
    alpha_dot = -amplitude * w * np.sin(w * t) - subharmonic * w / 2 * np.sin(w * t / 2)
    attrs = {"initial_state.alpha": alpha0, "initial_state.h": h0}
    return synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot, U=U, attrs=attrs)


@pytest.mark.parametrize("mean, amplitude, subharmonic, label", [
    (0.0, 0.3, 0.0, "large symmetric LCO"),
    (0.05, 0.02, 0.0, "small LCO +"),
    (-0.05, 0.02, 0.0, "small LCO -"),
    (0.05, 0.02, 0.004, "period-2 +"),
    (0.0, 0.3, 0.05, "period-2"),
])
def test_labels_of_periodic_responses(mean, amplitude, subharmonic, label):
    assert attractor_label(analyse_run(_orbit(mean, amplitude, subharmonic=subharmonic))) == label


def test_fixed_points_and_failures_are_labelled():
    t = np.arange(0.0, 20.0, 2e-3)
    for target, label in ((0.0, "rest"), (0.08, "static +"), (-0.08, "static -")):
        alpha = target + 0.1 * np.exp(-t) * np.cos(10 * t)
        alpha_dot = np.gradient(alpha, t)
        run = synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot)
        assert attractor_label(analyse_run(run)) == label
    failed = _orbit(0.0, 0.3).isel(time=slice(0, 500))
    failed.attrs["status"] = "failed: corrector diverged at t=1 s"
    assert attractor_label(analyse_run(failed)) == "failed"


def test_same_label_different_orbits_are_different_attractors(tmp_path):
    """Two large symmetric LCOs of amplitudes 0.30 and 0.20 rad (far apart on the 0.6 rad
    range of the speed) are two attractors; 0.300 and 0.301 rad (0.2 % of the range, under
    match_tol = 2 %) are one; a missing grid point reads "no run"."""
    paths = [write_dataset(_orbit(0.0, a, alpha0=a0, h0=h0), tmp_path / f"r{i}.nc")
             for i, (a, a0, h0) in enumerate(((0.30, 0.1, 0.0), (0.301, 0.2, 0.0), (0.20, 0.1, 0.01)))]
    basins = basin_map(paths)
    row = basins.sel(U=27.0)
    assert row.sizes["attractor_index"] == 2
    assert list(row["attractor_label"].values) == ["large symmetric LCO", "large symmetric LCO"]
    assert int(row["attractor"].sel(alpha0=0.1, h0=0.0)) == int(row["attractor"].sel(alpha0=0.2, h0=0.0)) == 0
    assert int(row["attractor"].sel(alpha0=0.1, h0=0.01)) == 1
    assert str(row["label"].sel(alpha0=0.2, h0=0.01).values) == "no run"
    assert int(row["attractor"].sel(alpha0=0.2, h0=0.01)) == -1
    np.testing.assert_allclose(row["attractor_fraction"].values, [2 / 3, 1 / 3])
    assert attractor_fractions(basins)[27.0] == pytest.approx({"large symmetric LCO": 1.0})
    assert basins["alpha0"].attrs["units"] == "rad" and basins["h0"].attrs["units"] == "m"
    assert basins["settling_time"].attrs["units"] == "s"


def test_bad_input_is_refused_naming_the_problem(tmp_path):
    path = write_dataset(_orbit(0.0, 0.3), tmp_path / "a.nc")
    twin = write_dataset(_orbit(0.0, 0.3), tmp_path / "b.nc")
    with pytest.raises(ValueError, match="two runs at"):
        basin_map([path, twin])
    with pytest.raises(ValueError, match="axes must be distinct names"):
        basin_map([path], axes=("initial_state.alpha", "alpha"))
    with pytest.raises(ValueError, match="match_tol must lie in"):
        basin_map([path], match_tol=0.0)
    with pytest.raises(ValueError, match="not found"):
        basin_map([tmp_path / "missing.nc"])


def test_reproduction_rows_and_figures(duffing, tmp_path):
    basins = basin_map(duffing, axes=("initial_state.alpha", "initial_state.alpha_dot"))
    rows = basin_rows(basins)
    assert [r.result for r in rows] == ["R2 (basins)", "R8 (basins)"]
    assert "static + 50 %" in rows[0].ours or "static - 50 %" in rows[0].ours
    assert rows[1].difference.startswith("100 % of the initial states reach a static equilibrium")

    path = write_dataset(basins, tmp_path / "basins.nc")
    reread = read_basin_map(path)
    for name, fig in (("basins", basin_figures.basins(reread, basin_figures.BasinOptions(U=1.0))),
                      ("basin_fractions", basin_figures.basin_fractions(reread))):
        png, pdf = save_figure(fig, tmp_path / f"{name}.png", dpi=60)
        assert png.read_bytes()[:4] == b"\x89PNG" and pdf.read_bytes()[:4] == b"%PDF"
    with pytest.raises(ValueError, match="U = 5 m/s is not a speed of the basin map; valid: 1"):
        basin_figures.basins(reread, basin_figures.BasinOptions(U=5.0))
    with pytest.raises(ValueError, match=r"figure 'basins' needs U \(--U, m/s\), one of 1"):
        basin_figures.basins(reread, basin_figures.BasinOptions())
    with xr.open_dataset(path) as reread:
        assert reread["label"].dtype.kind in "UO"
