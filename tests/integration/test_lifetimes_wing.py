"""``python -m analysis lifetimes`` on the strip wing: runs, escape times, dataset, figure.

At 22 m/s the strip wing's aperiodic motion from the default start escapes to the large
symmetric LCO within about 20 s (docs/analysis.md), so two 25 s runs are cheap (a few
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
                                        (["--horizon", "-1"], "horizon")])
def test_bad_input_is_refused_before_work(tmp_path, capsys, args, word):
    assert main(["lifetimes", "--U", "22", "--out", str(tmp_path / "x.nc"), *args]) == 2
    assert word in capsys.readouterr().err
