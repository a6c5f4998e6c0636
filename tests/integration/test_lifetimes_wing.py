"""``python -m analysis lifetimes`` on the strip wing: runs, escape times, dataset, figure.

At 22 m/s the strip wing's aperiodic motion from the default start escapes to the large
symmetric LCO within about 20 s (docs/chaos.md), so two 25 s runs are cheap (a few
seconds) and exercise escape and the early stop; a 1 s horizon censors both.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from analysis.cli import main


def test_lifetimes_command_writes_dataset_and_figure(tmp_path):
    out, fig = tmp_path / "lifetimes.nc", tmp_path / "lifetimes.png"
    assert main(["lifetimes", "--U", "22", "--n", "2", "--horizon", "25", "--t0", "0", "--seed-time", "10",
                 "--out", str(out), "--figure", str(fig), "--quiet"]) == 0
    ds = xr.open_dataset(out)
    assert ds.sizes["run"] == 2 and ds["escape_time"].attrs["units"] == "s"
    assert np.all(ds["escape_time"].values <= 25.0 + 1e-9)
    escaped = ds["escaped"].values == 1
    # an escape ends on an attractor label; a censored run is still aperiodic or unsettled
    assert all(("LCO" in lab or "static" in lab or "period" in lab or lab == "rest")
               for lab in ds["final_regime"].values[escaped].astype(str))
    assert ds.attrs["fit_n"] == 2 and ds.attrs["fit_horizon"] >= 25.0 - 2e-3  # stops within a step of the horizon
    assert "Conventions" in ds.attrs and fig.is_file() and fig.with_suffix(".pdf").is_file()


def test_short_horizon_censors_and_says_so(tmp_path):
    out = tmp_path / "l.nc"
    assert main(["lifetimes", "--U", "22", "--n", "2", "--horizon", "1", "--t0", "0", "--seed-time", "10",
                 "--out", str(out), "--quiet"]) == 0
    ds = xr.open_dataset(out)
    assert int(ds["escaped"].sum()) == 0 and ds.attrs["fit_censored"] == 2
    assert "no escape" in ds.attrs["fit"]


@pytest.mark.parametrize("args, word", [(["--n", "1"], "n_runs"), (["--t0", "200"], "t0"),
                                        (["--horizon", "-1"], "horizon"), (["--n", "2", "--survivors", "3"], "survivors"),
                                        (["--survivors", "1", "--interval", "0"], "interval"),
                                        (["--survivors", "1", "--plunge-offset", "0"], "plunge_offset"),
                                        (["--survivors", "1", "--segments", "1"], "segments")])
def test_bad_input_is_refused_before_work(tmp_path, capsys, args, word):
    assert main(["lifetimes", "--U", "22", "--out", str(tmp_path / "x.nc"), *args]) == 2
    assert word in capsys.readouterr().err


def test_exponent_on_survivors_is_measured_on_runs_aperiodic_through_the_window(tmp_path):
    """The exponent on survivors, on the strip wing at 22 m/s: with a 2 s Benettin window (10 alignment + 10
    averaged renormalisations of 0.1 s) the survivors are exactly the runs whose escape or
    censoring time is at least 2 s, the first ``--survivors`` of them are measured, and
    their exponent is that of the aperiodic motion: positive (the strip wing's saddle
    has lambda ~ 2 1/s, docs/chaos.md; a regular orbit gives <= 0 within the
    window's noise)."""
    out = tmp_path / "l.nc"
    assert main(["lifetimes", "--U", "22", "--n", "3", "--horizon", "25", "--t0", "0", "--seed-time", "10",
                 "--survivors", "2", "--renormalisations", "10", "--segments", "2", "--out", str(out),
                 "--quiet"]) == 0
    ds = xr.open_dataset(out)
    window = ds.attrs["survivor_window_end"]
    # 20 intervals of 0.1 s, each rounded to whole steps of dt = c/(8U) = 1.53 ms: within 20 dt/2
    assert window == pytest.approx(2.0, abs=20 * 0.5 * 0.27 / (8 * 22))
    qualified = np.flatnonzero(ds["escape_time"].values >= window)
    assert ds.attrs["survivor_candidates"] == qualified.size
    assert list(np.flatnonzero(ds["benettin_survivor"].values)) == list(qualified[:2])
    assert ds.attrs["survivor_n"] == min(2, qualified.size) >= 1
    assert ds.attrs["survivor_exponent"] > 0
    assert f"on {ds.attrs['survivor_n']} of the {qualified.size} runs" in ds.attrs["survivor_note"]


def test_no_survivor_when_the_window_outlasts_every_run(tmp_path):
    """A 1 s horizon is shorter than the 11 s default window: no run can qualify, the
    exponent is NaN and the note says why (not an exponent of a mixture)."""
    out = tmp_path / "l.nc"
    assert main(["lifetimes", "--U", "22", "--n", "2", "--horizon", "1", "--t0", "0", "--seed-time", "10",
                 "--survivors", "2", "--out", str(out), "--quiet"]) == 0
    ds = xr.open_dataset(out)
    assert ds.attrs["survivor_n"] == 0 and np.isnan(ds.attrs["survivor_exponent"])
    assert int(ds["benettin_survivor"].sum()) == 0 and "no run of 2 stayed aperiodic" in ds.attrs["survivor_note"]
