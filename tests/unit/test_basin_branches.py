"""Attractors of a basin map followed over U (analysis.wing.basins.follow_attractors) and
their figure, on a hand-made map whose branches are known."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from analysis.figures import basins as basin_figures
from analysis.figures.style import save_figure
from analysis.wing.basins import attractor_events, follow_attractors

#: (label, mean pitch rad, half amplitude rad, frequency Hz) of each attractor; plunge follows
#: pitch at a tenth (m per rad), as the wing's does roughly.
REST = ("rest", 0.0, math.nan, math.nan)


def _lco(side: str, mean: float, amplitude: float, frequency: float):
    label = "large symmetric LCO" if side == "" else f"small LCO {side}"
    return (label, mean, amplitude, frequency)


def _basin_map(levels: dict[float, list[tuple[tuple, int]]], shape=(4, 5)) -> xr.Dataset:
    """A map like basin_map's output: per speed, attractors and how many starts reach each, in
    grid order; the remaining starts read 'not settled'."""
    speeds = sorted(levels)
    dims = ("U", "alpha0", "h0")
    full = (len(speeds),) + shape
    label = np.full(full, "not settled", dtype=object)
    attractor = np.full(full, -1, dtype=np.int32)
    numbers = {name: np.full(full, math.nan) for name in ("mean_alpha", "alpha_amplitude", "mean_h", "h_amplitude",
                                                           "frequency")}
    width = max(len(v) for v in levels.values())
    table = np.full((len(speeds), width), "", dtype=object)
    fraction = np.zeros((len(speeds), width))
    for j, U in enumerate(speeds):
        flat = [(i, a) for i, (a, count) in enumerate(levels[U]) for _ in range(count)]
        assert len(flat) <= shape[0] * shape[1]
        for cell, (i, (name, mean, amplitude, frequency)) in enumerate(flat):
            where = (j,) + np.unravel_index(cell, shape)
            label[where], attractor[where] = name, i
            numbers["mean_alpha"][where], numbers["alpha_amplitude"][where] = mean, amplitude
            numbers["mean_h"][where], numbers["h_amplitude"][where] = 0.1 * mean, 0.1 * amplitude
            numbers["frequency"][where] = frequency
        for i, (a, count) in enumerate(levels[U]):
            table[j, i], fraction[j, i] = a[0], count / (shape[0] * shape[1])
    return xr.Dataset(
        {"label": (dims, label.astype(str)), "attractor": (dims, attractor),
         **{name: (dims, values) for name, values in numbers.items()},
         "attractor_label": (("U", "attractor_index"), table.astype(str)),
         "attractor_fraction": (("U", "attractor_index"), fraction)},
        coords={"U": speeds, "alpha0": np.linspace(-0.3, 0.3, shape[0]), "h0": np.linspace(-0.04, 0.04, shape[1])})


@pytest.fixture
def followed_map():
    return _basin_map({
        20.0: [(REST, 20)],
        21.0: [(_lco("+", 0.050, 0.020, 2.00), 12), (_lco("-", -0.050, 0.020, 2.00), 8)],
        22.0: [(_lco("-", -0.052, 0.025, 2.05), 6), (_lco("+", 0.052, 0.025, 2.05), 10),
               (_lco("", 0.0, 0.30, 1.80), 4)],
        # the '+' orbit here sits at 8 x the mean pitch of 22 m/s: another attractor, not the same one
        23.0: [(_lco("", 0.0, 0.32, 1.82), 15), (_lco("+", 0.40, 0.030, 2.10), 4)],
    })


def test_attractors_are_followed_by_their_features(followed_map):
    followed = follow_attractors(followed_map)
    labels = list(followed["branch_label"].values.astype(str))
    assert labels == ["rest", "small LCO +", "small LCO -", "large symmetric LCO", "small LCO +"]
    fraction = followed["fraction"].values
    # small LCO +: 12 of 20 starts at 21 m/s, 10 at 22 m/s (listed second there: matched by its
    # features, not its index), then gone: the 23 m/s '+' orbit is a new branch
    np.testing.assert_allclose(fraction[:, 1], [np.nan, 0.6, 0.5, np.nan])
    np.testing.assert_allclose(fraction[:, 4], [np.nan, np.nan, np.nan, 0.2])
    np.testing.assert_allclose(fraction[:, 3], [np.nan, np.nan, 0.2, 0.75])
    assert list(followed["event"].values[:, 1]) == ["", "appears", "present", "vanishes"]
    assert list(followed["event"].values[:, 0]) == ["present", "vanishes", "", ""]
    # the binomial standard error of sampling the region on 20 starts
    assert followed["fraction_se"].values[1, 1] == pytest.approx(math.sqrt(0.6 * 0.4 / 20))
    assert followed["fraction_se"].values[0, 0] == 0.0
    assert list(followed["leading_branch"].values) == [0, 1, 1, 3]
    np.testing.assert_allclose(followed["unsettled_fraction"].values, [0, 0, 0, 0.05])
    events = attractor_events(followed)
    assert "branch 3 (large symmetric LCO) appears at 22 m/s (absent at 21 m/s)" in events
    assert "branch 1 (small LCO +) vanishes at 23 m/s (present at 22 m/s)" in events


def test_a_tighter_tolerance_splits_a_branch(followed_map):
    # Between 21 and 22 m/s each small LCO's amplitude moves 0.005 rad, 0.065 of its pitch
    # excursion (0.077 rad); between 22 and 23 m/s the large one's moves 0.02 rad, 0.0625 of
    # 0.32 rad. A tolerance below both splits those three branches in two.
    assert follow_attractors(followed_map, follow_tol=0.1)["branch"].size == 5
    assert follow_attractors(followed_map, follow_tol=0.05)["branch"].size == 5 + 3


def test_bad_maps_are_refused(followed_map):
    with pytest.raises(ValueError, match="at least two speeds"):
        follow_attractors(followed_map.isel(U=[0]))
    with pytest.raises(ValueError, match="at least two starts per speed, got 1"):
        follow_attractors(followed_map.isel(alpha0=[0], h0=[0]))
    with pytest.raises(ValueError, match=r"follow_tol must lie in \(0, 1\]"):
        follow_attractors(followed_map, follow_tol=0.0)


def test_the_branch_figure_is_drawn(followed_map, tmp_path):
    fig = basin_figures.basin_branches(followed_map)
    paths = save_figure(fig, tmp_path / "branches.png")
    assert all(p.stat().st_size > 0 for p in paths)


def test_the_side_of_the_branch_is_matched_where_the_label_has_none():
    # period≥k labels carry no side: the sign of the mean pitch keeps the mirror images apart,
    # though the '+' orbit lists first at one speed and second at the other.
    up, down = ("period≥9", 0.032, 0.098, 2.13), ("period≥9", -0.032, 0.098, 2.13)
    up2, down2 = ("period≥12", 0.034, 0.10, 2.14), ("period≥12", -0.034, 0.10, 2.14)
    followed = follow_attractors(_basin_map({21.0: [(up, 10), (down, 10)], 21.5: [(down2, 9), (up2, 11)]}))
    assert list(followed["branch_label"].values.astype(str)) == ["period≥9 +", "period≥9 -"]
    np.testing.assert_allclose(followed["fraction"].values, [[0.5, 0.5], [0.55, 0.45]])


def test_the_shares_figure_carries_the_branches_with_two_speeds(followed_map, tmp_path):
    fig = basin_figures.basin_fractions(followed_map)
    assert len(fig.axes) == 3  # shares, most-reached attractor, followed fractions
    assert save_figure(fig, tmp_path / "shares.png")[0].stat().st_size > 0
    assert len(basin_figures.basin_fractions(followed_map.isel(U=[1])).axes) == 1
