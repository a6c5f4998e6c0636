"""The full bifurcation diagram (analysis.figures.diagram) drawn from small synthetic datasets:
the stable/unstable split of a continued branch by its multipliers, the title naming the
pieces drawn without, the refusal of a piece of the other model, and the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from analysis.__main__ import main
from analysis.figures import diagram, style
from solver.io import write_dataset

#: Nontrivial multipliers' moduli of the synthetic branch, point by point (NaN: fewer at that
#: point). Stable: points 0, 1 (|mu| < 1, the NaN ignored); unstable: 2 (|mu| = 1 exactly
#: counts as not inside), 3, 4.
MODULI = [[0.5, 0.2], [0.9, np.nan], [1.0, 0.3], [3.0, 1.1], [5.0, 0.1]]
SPEEDS = [12.0, 10.0, 9.0, 10.0, 12.0]


def _branch(aero: str = "strip") -> xr.Dataset:
    """A continued branch's layout (``python -m analysis continue``): a fold between points 1 and 3."""
    n = len(SPEEDS)
    return xr.Dataset(
        {"alpha_amplitude": ("point", np.linspace(0.3, 0.1, n), {"units": "rad"}),
         "alpha_mean": ("point", np.zeros(n), {"units": "rad"}),
         "multiplier_modulus": (("point", "multiplier"), np.array(MODULI)),
         "special_kind": ("special", np.array(["fold"], dtype=object)),
         "special_U": ("special", [8.9]), "special_after_point": ("special", np.array([2], dtype=np.int32))},
        coords={"U": ("point", SPEEDS, {"units": "m s-1"})},
        attrs={"parameter": "U", "aero_model": aero, "parameters": json.dumps({"initial_state.alpha": 0.3})})


def _equilibria(aero: str = "strip") -> xr.Dataset:
    """Three static branches over four speeds: the trivial one stable, then the two others (past
    the pitchfork), then none (past their Hopf)."""
    U = np.array([10.0, 15.0, 20.0, 25.0])
    alpha = np.array([[0.0, 0.0, 0.0, 0.0], [np.nan, 0.05, 0.1, 0.12], [np.nan, -0.05, -0.1, -0.12]]).T
    stable = np.array([[1, 0, 0, 0], [-1, 1, 0, 0], [-1, 1, 0, 0]]).T
    return xr.Dataset({"alpha": (("U", "branch"), alpha), "h": (("U", "branch"), -0.1 * alpha),
                       "stable": (("U", "branch"), stable)},
                      coords={"U": U, "branch": ["trivial", "upper", "lower"]}, attrs={"aero_model": aero})


def _lines(ax, colour: str, linestyle: str) -> list[np.ndarray]:
    return [np.asarray(line.get_xdata(), dtype=float) for line in ax.get_lines()
            if line.get_color() == colour and line.get_linestyle() == linestyle and len(line.get_xdata()) > 1]


def test_a_branch_is_split_into_stable_and_unstable_by_its_multipliers():
    assert diagram.orbit_stability(_branch()).tolist() == [True, True, False, False, False]
    fig = diagram.bifurcation_diagram("strip", continued=[_branch()])
    try:
        top = fig.axes[0]
        colour = diagram.BRANCH_COLOURS[0]
        # the stable stretch (points 0, 1) joined to the first unstable point; the unstable one 2-4
        assert [x.tolist() for x in _lines(top, colour, "-")] == [SPEEDS[0:3]]
        assert [x.tolist() for x in _lines(top, colour, "--")] == [SPEEDS[2:5]]
        labels = top.get_legend_handles_labels()[1]
        assert "fold" in labels
    finally:
        style.pyplot().close(fig)


def test_a_sign_change_that_was_not_a_crossing_is_not_marked():
    """``special_located`` -1: the test function jumped there and no multiplier crossed, so the
    figure marks the fold (1) and the unrefined doubling (0) but not that Neimark-Sacker flag."""
    branch = _branch().drop_vars(["special_kind", "special_U", "special_after_point"]).assign(
        special_kind=("special", np.array(["fold", "period doubling", "Neimark-Sacker"], dtype=object)),
        special_U=("special", [8.9, 9.5, 11.0]), special_after_point=("special", np.array([2, 2, 3], dtype=np.int32)),
        special_located=("special", np.array([1, 0, -1], dtype=np.int8)))
    fig = diagram.bifurcation_diagram("strip", continued=[branch])
    try:
        labels = fig.axes[0].get_legend_handles_labels()[1]
        assert "fold" in labels and "period doubling" in labels and "Neimark-Sacker" not in labels
    finally:
        style.pyplot().close(fig)


def test_a_set_of_shot_orbits_is_labelled_by_its_own_label():
    """Orbits shot one by one (a ``label`` attribute) are not called a continued branch."""
    shot = _branch().assign_attrs(label="orbits shot one by one")
    fig = diagram.bifurcation_diagram("strip", continued=[_branch(), shot])
    try:
        labels = fig.axes[0].get_legend_handles_labels()[1]
        assert any(label.startswith("orbits shot one by one (2)") for label in labels), labels
        assert any(label.startswith("continued LCO 1 (from 12 m/s") for label in labels), labels
    finally:
        style.pyplot().close(fig)


def test_the_title_names_the_pieces_drawn_without():
    fig = diagram.bifurcation_diagram("strip")
    try:
        title = fig.axes[0].get_title()
        for word in ("static branches", "continued orbits", "period doublings", "sweep"):
            assert word in title
    finally:
        style.pyplot().close(fig)
    fig = diagram.bifurcation_diagram("strip", continued=[_branch()], equilibria=_equilibria())
    try:
        title = fig.axes[0].get_title()
        assert "continued orbits" not in title and "static branches" not in title and "sweep" in title
        # at amplitude 0 one line: solid while some static branch is stable (10-15 m/s, joined
        # to 20), dashed where none is (20-25)
        assert [x.tolist() for x in _lines(fig.axes[0], "k", "-")] == [[10.0, 15.0, 20.0]]
        assert [x.tolist() for x in _lines(fig.axes[0], "k", "--")] == [[20.0, 25.0]]
    finally:
        style.pyplot().close(fig)


def test_a_piece_of_the_other_model_or_an_unknown_model_is_refused():
    with pytest.raises(ValueError, match="equilibria is of the uvlm model, but the diagram is of the strip model"):
        diagram.bifurcation_diagram("strip", equilibria=_equilibria("uvlm"))
    with pytest.raises(ValueError, match="continued branch 1 is of the uvlm model"):
        diagram.bifurcation_diagram("strip", continued=[_branch("uvlm")])
    with pytest.raises(ValueError, match="period doubling 1 is of the uvlm model"):
        diagram.bifurcation_diagram("strip", period_doublings=[{"aero": "uvlm", "period_doubling": {"speed": 21.6}}])
    with pytest.raises(ValueError, match="model must be one of uvlm, strip; got 'wagner'"):
        diagram.bifurcation_diagram("wagner")


def test_the_figure_command_draws_it_and_refuses_a_file_that_is_not_a_branch(tmp_path, capsys):
    branch, equilibria = tmp_path / "branch.nc", tmp_path / "equilibria.nc"
    write_dataset(_branch(), branch)
    write_dataset(_equilibria(), equilibria)
    png = tmp_path / "diagram.png"
    assert main(["figure", "bifurcation_diagram", "--model", "strip", "--continued", str(branch),
                 "--equilibria", str(equilibria), "--out", str(png), "--dpi", "50"]) == 0
    assert png.stat().st_size > 0 and png.with_suffix(".pdf").stat().st_size > 0
    assert main(["figure", "bifurcation_diagram", "--continued", str(branch), "--out", str(png)]) == 2
    assert "needs --model uvlm|strip" in capsys.readouterr().err
    assert main(["figure", "bifurcation_diagram", "--model", "strip", "--continued", str(equilibria),
                 "--out", str(png)]) == 2
    assert "is not a wing branch continued in U" in capsys.readouterr().err
