"""The reproduction table: the stability column (which speeds it takes from equilibria.nc) and the readings side by side."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from analysis.paper.evidence import _equilibria_speeds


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


def test_period_doublings_in_order_of_speed(tmp_path):
    import json

    from analysis.paper.evidence import read_period_doublings, stability_speeds

    paths = []
    for i, speed in enumerate((21.9, 21.65)):
        path = tmp_path / f"pd{i}.json"
        path.write_text(json.dumps({"system": "wing", "period_doubling": {"speed": speed}}))
        paths.append(str(path))
    speeds = stability_speeds(_equilibria(located=True), read_period_doublings(paths))
    assert (speeds["period_2"], speeds["period_4"]) == (21.65, 21.9)
    assert speeds["hopf"] == 21.93
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(ValueError, match="holds no period_doubling result"):
        read_period_doublings([str(tmp_path / "bad.json")])
    with pytest.raises(ValueError, match="file not found"):
        read_period_doublings([str(tmp_path / "missing.json")])


def test_floquet_refuses_an_empty_speed_bracket(capsys):
    from analysis.cli import main

    assert main(["floquet", "--system", "wing", "--aero", "strip", "--U", "19.6", "--pd", "19.8", "19.5"]) == 2
    assert "--pd needs LOW < HIGH" in capsys.readouterr().err


def _rows(tag: str):
    from analysis.paper.table import Row

    return [Row("R1", "U_s", "19 m/s", f"{tag} 19.0", f"{tag} 19"),
            Row("R6", "period at 25 m/s (first period-2 speed)", "period 2", f"{tag} p1", f"{tag} 21.6"),
            Row("R6", "period at 26 m/s (first period-4 speed)", "period 4", f"{tag} p1", f"{tag} 22.3")]


def test_readings_side_by_side_match_row_by_row(tmp_path):
    """Another reading's table (read back from its CSV) is placed beside this run's, each row
    beside the same result; the CSV keeps this run's rows only; a row the other reading lacks
    reads n/a."""
    from analysis.paper.table import read_table, write_table

    write_table(_rows("B"), tmp_path / "b.csv", tmp_path / "b.md")
    other = read_table(tmp_path / "b.csv")
    assert [r.ours for r in other] == ["B 19.0", "B p1", "B p1"]
    rows = _rows("A") + [_rows("A")[0].__class__("R9", "gust at 19 m/s", "none", "A none")]
    write_table(rows, tmp_path / "a.csv", tmp_path / "a.md", label="as-read", compare={"calibrated": other})
    lines = [line for line in (tmp_path / "a.md").read_text().splitlines() if line]
    assert lines[0].startswith("| # | what | paper | as-read (time marching) | as-read (stability) | "
                               "calibrated (time marching) | calibrated (stability) | calibrated (verdict) | "
                               "difference (as-read) | verdict (as-read) |")
    assert "| A p1 | A 22.3 | B p1 | B 22.3 |" in lines[4]
    assert "| A none | not available | n/a | n/a | n/a |" in lines[5]
    assert [r.ours for r in read_table(tmp_path / "a.csv")] == ["A 19.0", "A p1", "A p1", "A none"]


def test_compare_refuses_what_is_not_a_reproduction_table(tmp_path, capsys):
    from analysis.cli import main
    from analysis.paper.table import read_table

    bad = tmp_path / "x.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a reproduction table"):
        read_table(bad)
    with pytest.raises(ValueError, match="file not found"):
        read_table(tmp_path / "missing.csv")
    summary = tmp_path / "s.nc"
    xr.Dataset({"regime": (("U", "branch"), [["fixed point"]])}, coords={"U": [20.0], "branch": [1.0]}).to_netcdf(summary)
    assert main(["reproduce", "--bifurcation", str(summary), "--compare", "no-equals-sign",
                 "--csv", str(tmp_path / "t.csv"), "--md", str(tmp_path / "t.md")]) == 2
    assert "LABEL=PATH" in capsys.readouterr().err


def test_a_row_that_differs_carries_the_studys_explanation_and_one_that_agrees_does_not():
    """analysis/paper/explanations.yaml: rows of the table by id (R1-R14), one non-empty
    sentence each; `explained` appends it to a differing row's note, after what was there."""
    from analysis.paper.reproduction import explained, explanations
    from analysis.paper.table import Row

    sentences = explanations()
    assert sentences and set(sentences) <= {f"R{i}" for i in range(1, 15)}
    assert all(text and text.endswith((".", ")")) for text in sentences.values())
    key = sorted(sentences)[0]
    rows = explained([Row(key, "q", "p", "o", verdict="differs", note="before"),
                      Row(key, "q", "p", "o", verdict="agrees", note="kept")])
    assert rows[0].note == f"before; {sentences[key]}" and rows[1].note == "kept"


def _gust_summary(rows: dict) -> xr.Dataset:
    """A gust summary at one speed: amplitude -> (regime, branch_sign)."""
    amplitudes = sorted(rows)
    regime = [[rows[a][0] for a in amplitudes]]
    sign = [[rows[a][1] for a in amplitudes]]
    return xr.Dataset({"regime": (("U", "gust_amplitude"), np.array(regime, dtype=object).astype(str)),
                       "branch_sign": (("U", "gust_amplitude"), np.array(sign, dtype=np.int32)),
                       "period_number": (("U", "gust_amplitude"),
                                         [[0 if rows[a][0] == "fixed point" else 1 for a in amplitudes]])},
                      coords={"U": [19.0], "gust_amplitude": amplitudes})


@pytest.mark.parametrize("rows, expected", [
    # on a branch: the side decides (1: jumped), whatever the regime
    ({0.0: ("fixed point", 1), 0.05: ("fixed point", 1), 0.08: ("fixed point", -1), 0.1: ("period-1", 0)},
     [0, 1, 2]),
    # from rest (below U_s): back to rest is no lasting effect; a symmetric LCO (sign 0 too) is not
    ({0.0: ("fixed point", 0), 0.05: ("fixed point", 0), 0.08: ("period-1", 0), 0.1: ("fixed point", 1)},
     [0, 2, 2]),
    # a run or a reference that has not settled is unknown
    ({0.0: ("fixed point", 0), 0.05: ("unsettled", 0), 0.08: ("fixed point", 0), 0.1: ("fixed point", 0)},
     [-1, 0, 0]),
    ({0.0: ("unsettled", 0), 0.05: ("fixed point", 0), 0.08: ("fixed point", 0), 0.1: ("fixed point", 0)},
     [-1, -1, -1]),
])
def test_gust_outcomes_judge_the_side_from_a_branch_and_the_state_from_rest(rows, expected):
    from analysis.paper.evidence import gust_outcomes

    out = gust_outcomes(_gust_summary(rows))
    assert out["outcome"].sel(U=19.0).values[1:].tolist() == expected
    assert int(out["reference_sign"].sel(U=19.0)) == rows[0.0][1]


def test_r9_agrees_only_when_every_gust_leaves_no_lasting_effect():
    """R9 (19 m/s): outcome 0 at 5, 8 and 10 % agrees; a run that settles elsewhere (2) is a
    lasting effect, though not a jump."""
    from analysis.paper.evidence import gust_outcomes
    from analysis.paper.reproduction import reproduction_table

    # the bifurcation summary of a single static run: enough for the table to be made
    bifurcation = _gust_summary({0.0: ("fixed point", 0)}).isel(gust_amplitude=0, drop=True).expand_dims(branch=[1.0])
    for name in ("mean_alpha", "mean_h", "alpha_max", "alpha_min", "h_max", "h_min", "frequency"):
        bifurcation[name] = bifurcation["branch_sign"] * 0.0
    rest = {0.0: ("fixed point", 0), 0.05: ("fixed point", 0), 0.08: ("fixed point", 0), 0.1: ("fixed point", 0)}

    def r9(rows):
        table = reproduction_table(bifurcation, gust=_gust_summary(rows))
        return next(r for r in table if r.result == "R9")

    row = r9(rest)
    assert row.verdict == "agrees" and row.ours.count("no lasting effect") == 3
    assert r9({**rest, 0.08: ("period-1", 0)}).verdict == "differs"
    assert r9({**rest, 0.08: ("unsettled", 0)}).verdict == "not judged (no settled run at 8 %)"
    assert gust_outcomes(_gust_summary(rest))["outcome"].dtype == np.int8


def test_r5_reports_the_continued_period_one_orbit_and_whether_anything_settles_on_it():
    """R5's stability cell: the period-1 orbit about the branch at 24 m/s that `floquet
    --continue-to 24` wrote, its frequency and extremes, and, unstable, that no initial state
    settles on it; without such an orbit the cell keeps the Hopf frequency alone."""
    from analysis.paper.reproduction import reproduction_table

    bifurcation = _gust_summary({0.0: ("period-1", 0)}).isel(gust_amplitude=0, drop=True)
    bifurcation = bifurcation.assign_coords(U=[24.0]).expand_dims(branch=[1.0])
    for name in ("mean_alpha", "mean_h", "alpha_max", "alpha_min", "h_max", "h_min", "level_2f", "level_3f"):
        bifurcation[name] = bifurcation["branch_sign"] * 0.0 - 20.0
    bifurcation["frequency"] = bifurcation["branch_sign"] * 0.0 + 3.1
    orbit = {"U": 24.0, "frequency": 2.125, "alpha_min": -0.012, "alpha_max": 0.11, "stable": False,
             "multipliers_real": [-4.9, 0.45], "multipliers_imag": [0.0, 0.0], "multipliers_modulus": [4.9, 0.45]}
    pd = {"period_doubling": {"speed": 21.65}, "continued": orbit}

    def r5(doublings):
        return next(r for r in reproduction_table(bifurcation, period_doubling=doublings) if r.result == "R5")

    cell = r5([pd]).stability
    assert "2.125 Hz" in cell and "-0.012 to 0.11 rad" in cell and "-4.9" in cell
    assert "no initial state settles on it" in cell
    assert "stable (leading" in r5([{**pd, "continued": {**orbit, "stable": True, "multipliers_real": [-0.8, 0.4],
                                                          "multipliers_modulus": [0.8, 0.4]}}]).stability
    failed = {**pd, "continued": {"U": 24.0, "error": "ShootingFailure: continuation from 23 to 24 failed"}}
    assert "not continued to 24 m/s (ShootingFailure: continuation" in r5([failed]).stability
    far = {**pd, "continued": {**orbit, "U": 26.0}}  # farther than NEAREST_SPEED from 24 m/s
    assert "period-1 LCO about the branch" not in r5([far]).stability


def test_the_table_is_pasted_between_the_pages_markers_and_a_page_without_them_is_refused(tmp_path):
    from analysis.paper.table import TABLE_MARKERS, paste_table

    table, page = tmp_path / "t.md", tmp_path / "page.md"
    table.write_text("| a |\n|---|\n| new |\n")
    page.write_text(f"intro\n{TABLE_MARKERS[0]}\n| old |\n{TABLE_MARKERS[1]}\nafter\n")
    paste_table(table, page)
    assert page.read_text() == f"intro\n{TABLE_MARKERS[0]}\n| a |\n|---|\n| new |\n{TABLE_MARKERS[1]}\nafter\n"
    page.write_text("no markers\n")
    with pytest.raises(ValueError, match="no <!-- reproduction-table:start -->"):
        paste_table(table, page)
