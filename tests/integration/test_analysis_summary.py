"""Summary datasets from run files, and the ``python -m analysis`` entry points."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from analysis.cli import main
from analysis.dynamics.models import synthetic_run
from analysis.response.summary import summarise_runs
from analysis.settings import AnalysisSettings
from solver.io import provenance, write_dataset

F = 2.2
W = 2 * np.pi * F
REPO = Path(__file__).resolve().parents[2]


def _lco_run(U, sign, *, period_two=False, gust=0.0, status="ok", t_end=20.0, dt=4e-3):
    """A synthetic run on the branch of sign ``sign``: alpha(0) has that sign."""
    t = np.arange(0.0, t_end, dt)
    amplitude = 0.02 * (U - 20.0) / 4.0
    alpha = sign * 0.05 + amplitude * np.cos(W * t)
    alpha_dot = -amplitude * W * np.sin(W * t)
    if period_two:
        alpha = alpha + 0.1 * amplitude * np.cos(W / 2 * t)
        alpha_dot = alpha_dot - 0.1 * amplitude * W / 2 * np.sin(W / 2 * t)
    attrs = provenance({"U": U, "gust": {"amplitude": gust}}, command=f"python -m solver simulate --set U={U}")
    attrs["status"] = status
    return synthetic_run(t, h=-0.1 * alpha, h_dot=-0.1 * alpha_dot, alpha=alpha, alpha_dot=alpha_dot,
                         U=U, gust_amplitude=gust, status=status, attrs=attrs)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Runs at U = 22, 24 (period-1), 25 (period-2) on both branches, 26 failed (upper only)."""
    folder = tmp_path_factory.mktemp("runs")
    paths = []
    for U in (22.0, 24.0, 25.0):
        for sign in (1, -1):
            path = folder / f"U{U:g}_{'up' if sign > 0 else 'down'}.nc"
            write_dataset(_lco_run(U, sign, period_two=U == 25.0), path)
            paths.append(path)
    failed = _lco_run(26.0, 1, status="failed: corrector diverged at t=3.2 s").isel(time=slice(0, 800))
    paths.append(write_dataset(failed, folder / "U26_up.nc"))
    return paths


def test_summary_over_speed_and_branch(sweep):
    summary = summarise_runs(sweep)
    assert summary["regime"].dims == ("U", "branch")
    np.testing.assert_array_equal(summary["U"].values, [22.0, 24.0, 25.0, 26.0])
    np.testing.assert_array_equal(summary["branch"].values, [-1.0, 1.0])
    assert summary["gust_amplitude"].ndim == 0 and summary["k_alpha2"].ndim == 0  # did not vary

    at25 = summary.sel(U=25)
    assert list(at25["regime"].values) == ["period-2", "period-2"]
    assert at25.sel(branch=1)["period"] == pytest.approx(2 / F, rel=1e-9)
    assert at25.sel(branch=1)["frequency"] == pytest.approx(F, abs=1e-6)
    # the 0.1-amplitude subharmonic at f/2: -20 dB re the fundamental
    assert at25.sel(branch=1)["level_f2"] == pytest.approx(-20.0, abs=0.01)
    assert at25.sel(branch=1)["mean_alpha"] == pytest.approx(0.05, abs=1e-6)
    assert at25.sel(branch=-1)["branch_sign"] == -1
    at24 = summary.sel(U=24, branch=1)
    assert at24["regime"] == "period-1"
    assert at24["alpha_max"] == pytest.approx(0.05 + 0.02, abs=1e-9)
    assert at24["h_min"] == pytest.approx(-0.1 * 0.07, abs=1e-9)

    # failed run kept with its status; missing combination filled
    at26 = summary.sel(U=26)
    assert at26.sel(branch=1)["regime"] == "failed"
    assert "corrector diverged at t=3.2 s" in str(at26.sel(branch=1)["status"].values)
    assert at26.sel(branch=-1)["regime"] == "no run"
    assert int(at26.sel(branch=-1)["poincare_count"]) == 0
    assert math.isnan(float(at26.sel(branch=1)["mean_alpha"]))


def test_poincare_points_are_padded_with_a_count(sweep):
    summary = summarise_runs(sweep)
    count = summary["poincare_count"].sel(U=24, branch=1).item()
    points = summary["poincare_alpha"].sel(U=24, branch=1).values
    assert count >= 40  # 20 s at 2.2 Hz, all settled
    assert summary.sizes["crossing"] == int(summary["poincare_count"].max())
    assert np.all(np.isfinite(points[:count]))
    assert np.all(np.isnan(summary["poincare_alpha"].sel(U=22, branch=1).values[
        summary["poincare_count"].sel(U=22, branch=1).item():]))
    np.testing.assert_allclose(points[:count], 0.07, atol=1e-9)  # alpha maxima of the LCO
    p2 = summary["poincare_alpha"].sel(U=25, branch=1).values[: summary["poincare_count"].sel(U=25, branch=1).item()]
    assert np.unique(np.round(p2, 6)).size == 2  # two points for period-2


def test_provenance_per_run_and_cf_attributes(sweep, tmp_path):
    summary = summarise_runs(sweep)
    sources = summary["source_file"].sel(branch=1).values
    assert [Path(s).name for s in sources] == ["U22_up.nc", "U24_up.nc", "U25_up.nc", "U26_up.nc"]
    commands = summary["command"].sel(branch=1).values
    assert commands[1] == "python -m solver simulate --set U=24.0"
    assert summary["parameters"].sel(U=22, branch=1).item() == '{"U": 22.0, "gust": {"amplitude": 0.0}}'
    for name, variable in summary.variables.items():
        assert "long_name" in variable.attrs and "units" in variable.attrs, name
    assert summary["mean_alpha"].attrs["units"] == "rad" and summary["frequency"].attrs["units"] == "Hz"
    assert "analysis.recurrence_rel_tol" in summary.attrs
    # it round-trips through netCDF and sel still works
    path = write_dataset(summary, tmp_path / "summary.nc")
    with xr.open_dataset(path) as back:
        assert back.sel(U=25, branch=-1)["regime"].item() == "period-2"


def test_gust_sweep_that_is_not_a_full_grid(tmp_path):
    # Like the paper's Figs. 13-16: different gust amplitudes at different speeds.
    cases = [(21.0, 0.05), (21.0, 0.13), (22.0, 0.05), (22.0, 0.08), (22.0, 0.10)]
    paths = [write_dataset(_lco_run(U, 1, gust=g, t_end=8.0), tmp_path / f"g{U:g}_{g:g}.nc") for U, g in cases]
    summary = summarise_runs(paths)
    assert summary["regime"].dims == ("U", "gust_amplitude")
    assert summary.sizes["gust_amplitude"] == 4
    assert summary.sel(U=21, gust_amplitude=0.08)["regime"] == "no run"
    assert summary.sel(U=22, gust_amplitude=0.08)["regime"] == "period-1"
    assert summary["branch"].item() == 1.0


def test_duplicates_bad_dims_and_corrupt_runs(tmp_path, sweep):
    twin = write_dataset(_lco_run(22.0, 1), tmp_path / "again.nc")
    with pytest.raises(ValueError, match="two runs at"):
        summarise_runs([sweep[0], twin])
    with pytest.raises(ValueError, match="dims"):
        summarise_runs(sweep, dims=["speed"])
    with pytest.raises(ValueError, match="branch varies"):
        summarise_runs(sweep, dims=["U"])
    with pytest.raises(ValueError, match="not found"):
        summarise_runs([tmp_path / "nope.nc"])
    broken = _lco_run(23.0, 1)
    alpha = broken["alpha"].values.copy()
    alpha[100] = np.nan
    broken["alpha"] = ("time", alpha, broken["alpha"].attrs)
    bad = write_dataset(broken, tmp_path / "broken.nc")
    with pytest.raises(ValueError, match=r"broken\.nc: variable 'alpha' is not finite"):
        summarise_runs([sweep[0], bad])


def test_parallel_reduction_gives_the_same_summary(sweep):
    pytest.importorskip("dask", reason="dask (the parallel extra) runs the parallel reduction")
    serial, parallel = summarise_runs(sweep), summarise_runs(sweep, parallel=True)
    for name in ("history",):  # the summary's own creation time may differ by a second
        serial.attrs.pop(name), parallel.attrs.pop(name)
    xr.testing.assert_identical(serial, parallel)



_THREAD_STRESS = """
import sys, dask
from analysis.response.summary import summarise_runs
with dask.config.set(scheduler="threads", num_workers=8):
    for _ in range(8):
        summarise_runs(sys.argv[1:], parallel=True)
"""


def test_parallel_without_dask_is_refused_with_what_to_install(sweep, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)  # as if not installed: `import dask` raises ImportError
    with pytest.raises(ValueError, match=r"needs dask; install it with `pip install -e \"\.\[parallel\]\"`"):
        summarise_runs(sweep, parallel=True)


def test_parallel_reads_survive_many_threads(sweep):
    pytest.importorskip("dask", reason="dask (the parallel extra) runs the parallel reduction")
    # HDF5 is not thread-safe: dask threads opening netCDF files side by side segfaulted
    # (CI, and pydata/xarray#9779); without the read lock this loop crashed within a few
    # repetitions on the 2-core machine. In a subprocess, so a crash fails one test.
    done = subprocess.run([sys.executable, "-c", _THREAD_STRESS, *map(str, sweep)],
                          cwd=REPO, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]

def test_summary_keeps_only_max_points(sweep):
    summary = summarise_runs(sweep[:2], AnalysisSettings(max_points=10))
    assert summary.sizes["crossing"] == 10
    assert int(summary["poincare_count"].max()) == 10


def test_cli_summarise_by_subprocess(sweep, tmp_path):
    out = tmp_path / "summary.nc"
    done = subprocess.run([sys.executable, "-m", "analysis", "summarise", "--runs", *map(str, sweep),
                           "--out", str(out), "--set", "transient=1"],
                          cwd=REPO, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    with xr.open_dataset(out) as summary:
        assert summary.sel(U=25, branch=1)["regime"].item() == "period-2"
        assert summary.attrs["analysis.transient"] == 1.0


def test_cli_commands_in_process(sweep, tmp_path, capsys):
    # The same main() that ``python -m analysis`` runs, without paying for new interpreters.
    assert main(["classify", str(sweep[2])]) == 0
    assert '"regime": "period-1"' in capsys.readouterr().out
    assert main(["spectrum", str(sweep[4]), "--out", str(tmp_path / "spectrum.nc")]) == 0
    with xr.open_dataset(tmp_path / "spectrum.nc") as spectrum:
        assert spectrum.attrs["level_f_over_2_dB"] == pytest.approx(-20.0, abs=0.01)
    assert main(["poincare", str(sweep[4]), "--out", str(tmp_path / "section.nc")]) == 0
    with xr.open_dataset(tmp_path / "section.nc") as section:
        assert section.sizes["crossing"] >= 40 and section["alpha"].attrs["units"] == "rad"
    capsys.readouterr()
    assert main(["classify", str(tmp_path / "missing.nc")]) == 2
    assert "missing.nc' does not exist" in capsys.readouterr().err
    assert main(["summarise", "--runs", *map(str, sweep), "--out", str(tmp_path / "x.nc"), "--set", "k_max=0"]) == 2
    assert "'k_max': 0 is out of range; valid: an integer in [1, 1024]" in capsys.readouterr().err
    assert main(["spectrum", str(sweep[-1]), "--out", str(tmp_path / "none.nc")]) == 2  # the failed run
    assert "no spectrum" in capsys.readouterr().err
