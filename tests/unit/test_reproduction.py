"""The stability column of the reproduction table: which speeds it takes from equilibria.nc."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from analysis.reproduction import _equilibria_speeds


def _equilibria(located: bool) -> xr.Dataset:
    U = np.array([19.0, 21.0, 23.0])
    stable = np.array([[1, 0, 0], [1, 1, 0], [1, 1, 0]]).T  # (U, branch): upper unstable from 23 m/s
    ds = xr.Dataset(
        {"stable": (("U", "branch"), stable), "alpha": (("U", "branch"), np.ones((3, 3))),
         "frequency": (("U", "branch", "mode"), np.full((3, 3, 1), 2.0))},
        coords={"U": U, "branch": ["trivial", "upper", "lower"]},
        attrs={"pitchfork_speed": 19.0})
    if located:
        ds.attrs.update(hopf_speed=21.93, hopf_speed_bracket=np.array([21.93, 21.94]), hopf_frequency=2.15,
                        restabilisation_speed=np.nan, pitchfork_speed_map=19.01)
    return ds


def test_grid_brackets_without_located_speeds():
    speeds = _equilibria_speeds(_equilibria(located=False))
    assert speeds["pitchfork"] == 19.0
    assert speeds["hopf"] == pytest.approx(22.0)  # middle of the grid's bracket 21-23
    assert (speeds["hopf_bracket_low"], speeds["hopf_bracket_high"]) == (21.0, 23.0)
    assert "hopf_located" not in speeds


def test_located_speeds_replace_the_grid_brackets():
    speeds = _equilibria_speeds(_equilibria(located=True))
    assert speeds["hopf"] == 21.93 and speeds["hopf_located"]
    assert (speeds["hopf_bracket_low"], speeds["hopf_bracket_high"]) == (21.93, 21.94)
    assert speeds["hopf_frequency"] == 2.15 and speeds["pitchfork_map"] == 19.01
    assert "restabilisation" not in speeds  # NaN: none in the grid
