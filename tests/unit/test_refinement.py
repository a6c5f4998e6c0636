"""The bifurcation sweep's refinement by bisection: analysis.paper.reproduction.refinement_plan
round by round on synthetic sweeps whose boundaries are known, against running every grid point."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from analysis.paper.speeds import refinement_grid, refinement_plan, response_labels
from solver.io import canonical
from workflow.sweeps import grid_values, refinement_rounds

COARSE = grid_values({"start": 15.0, "stop": 24.0, "step": 0.5}, "U")
STEP = 0.1
#: Known boundaries (m/s) of each branch: trivial fixed point -> static (pitchfork), static ->
#: period-1 (Hopf), period-1 -> period-2, period-2 -> aperiodic. Off the 0.1 grid on purpose.
BOUNDARIES = {1: (16.23, 18.71, 21.37, 22.05), -1: (16.23, 18.64, 21.52, 23.87)}


def response(U: float, branch: int) -> tuple[str, int, int]:
    """(regime, period_number, branch_sign) of the synthetic sweep at U on ``branch``."""
    pitchfork, hopf, doubling, chaos = BOUNDARIES[branch]
    if U < pitchfork:
        return "fixed point", 0, 0
    if U < hopf:
        return "fixed point", 0, branch
    if U < doubling:
        return "period-k", 1, branch
    if U < chaos:
        return "period-k", 2, branch
    return "aperiodic", -1, branch


def summary(runs: dict[tuple[float, int], tuple[str, int, int]]) -> xr.Dataset:
    """A summary over U x branch of ``runs`` ((U, branch) -> response), "no run" elsewhere,
    as analysis.response.summary.summarise_runs fills a sparse sweep."""
    speeds = sorted({U for U, _ in runs})
    branches = [-1, 1]
    shape = (len(speeds), len(branches))
    regime = np.full(shape, "no run", dtype=object)
    period = np.full(shape, -1)
    sign = np.zeros(shape, dtype=int)
    for (U, b), (r, k, s) in runs.items():
        i, j = speeds.index(U), branches.index(b)
        regime[i, j], period[i, j], sign[i, j] = r, k, s
    return xr.Dataset({"regime": (("U", "branch"), regime.astype(str)), "period_number": (("U", "branch"), period),
                       "branch_sign": (("U", "branch"), sign)},
                      coords={"U": np.asarray(speeds, dtype=float), "branch": np.asarray(branches, dtype=float)})


def bisect(runs: dict, respond=response) -> tuple[dict, list[dict]]:
    """Every round of the workflow's chain on the synthetic sweep: the final runs and the plans."""
    plans = []
    for round_ in range(1, refinement_rounds(COARSE, STEP) + 1):
        plan = refinement_plan(summary(runs), COARSE, STEP, round_)
        plans.append(plan)
        for U, b in plan["extend"]:  # the lengthened run reads its real response
            runs[(U, b)] = respond(U, b)
        for U, b in plan["refine"]:
            assert (U, b) not in runs, "a round adds only points not yet run"
            runs[(U, b)] = respond(U, b)
    return runs, plans


def brackets(runs: dict, branch: int) -> list[tuple[float, float]]:
    """Neighbouring speeds of ``branch`` whose labels differ."""
    labels = [(U, label) for U, label in response_labels(summary(runs), branch)
              if (U, branch) in runs]
    return [(a, b) for (a, la), (b, lb) in zip(labels, labels[1:]) if la != lb]


def test_bisection_brackets_each_boundary_as_the_grid_does_with_fewer_runs():
    coarse = {(U, b): response(U, b) for U in COARSE for b in (1, -1)}
    final, plans = bisect(dict(coarse))
    # the grid refinement: every grid point of each coarse interval whose ends differ, on both branches
    grid_runs = dict(coarse)
    for grid in refinement_grid(COARSE, STEP):
        if any(response(grid[0], b) != response(grid[-1], b) for b in (1, -1)):  # one label per response
            grid_runs.update({(U, b): response(U, b) for U in grid for b in (1, -1)})
    for branch, known in BOUNDARIES.items():
        found = brackets(final, branch)
        assert found == brackets(grid_runs, branch), branch  # the same brackets as running every grid point
        assert len(found) == len(known)
        for (low, high), boundary in zip(found, known):
            assert low < boundary < high and high - low <= STEP + 1e-9, (branch, low, high, boundary)
    refined = len(final) - len(coarse)
    grid_refined = len(grid_runs) - len(coarse)
    # 8 boundaries, each alone in an interval of 5 grid gaps: at most ceil(log2 5) = 3 runs each, on
    # its own branch (24), against the grid's 4 interior points on both branches of each of the 6
    # intervals where a branch changes (48)
    assert refined <= 8 * 3 and grid_refined == 6 * 4 * 2, (refined, grid_refined)
    assert plans[-1]["refine"] == [] and all(b["located"] for b in plans[-1]["boundaries"])


def test_round_one_lengthens_unsettled_coarse_runs_and_waits_for_them():
    """An unsettled coarse run is lengthened in round 1, and the pairs beside it are bisected
    from round 2, on its lengthened run's response: the located brackets do not change."""
    coarse = {(U, b): response(U, b) for U in COARSE for b in (1, -1)}
    slow = (18.5, 1)  # unsettled by t_end: the lengthened run settles on the static branch
    coarse[slow] = ("unsettled", -1, 0)
    first = refinement_plan(summary(coarse), COARSE, STEP, 1)
    assert first["extend"] == [[18.5, 1]]
    assert not any(U in (18.25, 18.7, 18.2, 18.8) and b == 1 for U, b in first["refine"])  # 18-18.5, 18.5-19 wait
    final, _ = bisect(dict(coarse))
    assert final[slow] == response(*slow)
    reference, _ = bisect({(U, b): response(U, b) for U in COARSE for b in (1, -1)})
    assert brackets(final, 1) == brackets(reference, 1)


def test_the_refinement_grid_and_the_rounds():
    grids = refinement_grid([15.0, 15.5, 16.0], 0.1)
    assert grids == [[15.0, 15.1, 15.2, 15.3, 15.4, 15.5], [15.5, 15.6, 15.7, 15.8, 15.9, 16.0]]
    assert refinement_grid([15.0, 16.5], 0.75) == [[15.0, 15.75, 16.5]]  # the quick config: the middle only
    assert refinement_rounds(COARSE, 0.1) == 1 + math.ceil(math.log2(5))
    assert refinement_rounds([15.0, 16.5], 0.75) == 2 and refinement_rounds(COARSE, 0.0) == 1
    assert all(canonical(U) == U for grid in grids for U in grid)


def test_a_summary_off_the_refinement_grid_is_refused():
    runs = {(U, b): response(U, b) for U in COARSE for b in (1, -1)}
    runs[(18.63, 1)] = response(18.63, 1)
    with pytest.raises(ValueError, match="not neighbours on the refinement grid of step 0.1 m/s"):
        refinement_plan(summary(runs), COARSE, STEP, 2)
    with pytest.raises(ValueError, match="step must be a speed >= 0 m/s"):
        refinement_plan(summary(runs), COARSE, -1.0)
