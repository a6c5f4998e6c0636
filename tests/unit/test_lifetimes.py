"""Lifetimes of chaotic transients (analysis.response.lifetimes) against the open tent map's saddle.

The open tent map x -> s min(x, 1-x), s > 2, keeps exactly the fraction (2/s)^n of [0, 1]
for n iterations: the escape rate is ln(s/2) per iteration and the exponent on the saddle
ln s. With N uniform starts every iteration at risk is a Bernoulli trial with
p = 1 - 2/s, so the estimator's own standard error is sqrt(p / ((1-p) trials)) with
trials ~ N/p: N = 10^5 gives SE ~ 3e-3 kappa, cheap with numpy (about 0.1 s), and sharp
enough that an off-by-one in the trials (p = events/(trials - N) instead) fails by tens
of SE. Each check allows 3 SE (a correct estimator fails it with probability 0.3 %; the
seed is fixed, so the outcome is deterministic).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.models import TentMap, VectorState
from analysis.response.lifetimes import (
    escape_rate_fit,
    lifetime_dataset,
    map_escape_times,
    survival_curve,
    survivor_lyapunov,
)

N = 100_000


def _tent_escapes(s: float, horizon: int, seed: int = 17):
    tent = TentMap(s)
    x0 = np.random.default_rng(seed).uniform(0.0, 1.0, N)
    return map_escape_times(tent.iterate, x0, tent.escaped, horizon)


@pytest.mark.parametrize("s", [2.5, 3.0])
@pytest.mark.parametrize("t0", [0, 5])
def test_tent_map_escape_rate_within_its_standard_error(s, t0):
    times, escaped = _tent_escapes(s, horizon=200)
    fit = escape_rate_fit(times, escaped, t0=t0, step=1.0)
    exact = math.log(s / 2.0)
    assert abs(fit.escape_rate - exact) < 3 * fit.escape_rate_se, fit
    # The SE is the one predicted from the exact p = 1 - 2/s and the trials, to within the
    # estimate's own scatter: p_hat is within 3 SE(p) of p, a relative 3 sqrt((1-p)/(p trials)),
    # and the SE goes as sqrt(p/(1-p)), whose log-derivative in p is 1/(2(1-p)).
    p = 1.0 - 2.0 / s
    scatter = 3 * math.sqrt((1 - p) / (p * fit.exposure)) / (2 * (1 - p))
    assert fit.escape_rate_se == pytest.approx(math.sqrt(p / ((1 - p) * fit.exposure)), rel=scatter)
    assert abs(fit.lifetime - 1.0 / exact) < 3 * fit.lifetime_se
    assert fit.censored == 0 and fit.surviving_fraction == 0.0  # (2/s)^200 N << 1


@pytest.mark.parametrize("s", [2.5, 3.0])
def test_censored_runs_are_kept_not_dropped(s):
    """A horizon of 5 iterations leaves (2/s)^5 (33 % at s = 2.5) unescaped: kept as censored
    they give the exact rate; dropped, the rate would come out high by far more than 3 SE."""
    times, escaped = _tent_escapes(s, horizon=5)
    fit = escape_rate_fit(times, escaped, step=1.0)
    exact = math.log(s / 2.0)
    assert abs(fit.escape_rate - exact) < 3 * fit.escape_rate_se
    expected = (2.0 / s) ** 5
    assert fit.censored == int((~escaped).sum())
    # binomial spread of the fraction still inside: sqrt(q (1-q) / N)
    assert abs(fit.surviving_fraction - expected) < 4 * math.sqrt(expected * (1 - expected) / N)
    dropped = escape_rate_fit(times[escaped], escaped[escaped], step=1.0)
    assert dropped.escape_rate - exact > 10 * dropped.escape_rate_se


def test_survival_curve_is_geometric():
    s = 2.5
    times, escaped = _tent_escapes(s, horizon=30)
    t, S = survival_curve(times, escaped)
    for n in (1, 5, 10, 20):
        q = (2.0 / s) ** n
        assert abs(S[t == n][0] - q) < 4 * math.sqrt(q * (1 - q) / N)


def test_continuous_exponential_with_censoring():
    """Exponential lifetimes tau = 7 s, censored at 10 s (24 % never escape): kappa within 3 SE."""
    rng = np.random.default_rng(3)
    tau, horizon = 7.0, 10.0
    life = rng.exponential(tau, 20_000)
    fit = escape_rate_fit(np.minimum(life, horizon), life < horizon, t0=2.0)
    assert abs(fit.escape_rate - 1 / tau) < 3 * fit.escape_rate_se
    assert abs(fit.surviving_fraction - math.exp(-horizon / tau)) < 4 * math.sqrt(0.24 * 0.76 / 20_000)
    ds = lifetime_dataset(np.minimum(life, horizon), life < horizon, fit)
    assert ds["escape_time"].attrs["units"] == "s" and float(ds["survival"][0]) == 1.0
    assert "mean lifetime" in ds.attrs["fit"]


def test_no_escape_gives_a_lower_bound():
    fit = escape_rate_fit([10.0] * 32, [False] * 32)
    assert fit.escape_rate == 0.0 and math.isinf(fit.lifetime)
    assert fit.lifetime_lower_bound == pytest.approx(320.0 / 3.0)
    assert "no escape" in fit.words()


def test_every_escape_before_t0_leaves_no_tail():
    """All runs settled by t0 (a regular speed): nothing to fit, NaN rather than an error,
    so that a workflow job at such a speed still writes its dataset."""
    fit = escape_rate_fit([3.0, 4.0, 5.0], [True] * 3, t0=8.0, horizon=40.0)
    assert fit.events == 0 and fit.exposure == 0 and math.isnan(fit.lifetime) and math.isnan(fit.lifetime_lower_bound)
    assert fit.surviving_fraction == 0.0 and "no tail" in fit.words()


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="equal length"):
        escape_rate_fit([1.0, 2.0], [True])
    with pytest.raises(ValueError, match="whole multiples"):
        escape_rate_fit([1.5], [True], step=1.0)
    with pytest.raises(ValueError, match="t0"):
        escape_rate_fit([1.0], [True], t0=-1.0)
    with pytest.raises(ValueError, match="s must be"):
        TentMap(2.0)


@pytest.mark.parametrize("s", [2.5, 3.0])
def test_benettin_on_survivors_gives_ln_s(s):
    """Only starts that stay in [0, 1] through the window (2 alignment + 10 averaged
    iterations) are measured: their count is binomial with q = (2/s)^12 per start, and
    each survivor's exponent is ln s up to round-off (|f'| = s exactly; the separation
    1e-8 carries a relative rounding error ~ 1e-16 / 1e-8 per step, so 1e-6 is generous)."""
    tent = TentMap(s)
    starts = np.random.default_rng(5).uniform(0.0, 1.0, 5000)
    result = survivor_lyapunov(tent, [VectorState(0.0, (x,)) for x in starts],
                               lambda state: bool(tent.escaped(state.values)[0]),
                               renormalisation_interval=1, n_renormalisations=10, alignment=2, n_segments=2)
    q = (2.0 / s) ** 12
    assert abs(result.n_survivors - 5000 * q) < 4 * math.sqrt(5000 * q * (1 - q))
    assert result.n_survivors < result.n_started
    assert abs(result.exponent - math.log(s)) < 1e-6
    assert "still aperiodic through [0, 12]" in result.note


# ----------------------------------------------------------------- the workflow's table and plan
def _speed(U: float, times, escaped, t0: float, horizon: float):
    """A `python -m analysis lifetimes` dataset at U (m/s) from given escape times."""
    fit = escape_rate_fit(times, escaped, t0=t0, horizon=horizon)
    return lifetime_dataset(times, escaped, fit).assign_coords(U=((), float(U), {"units": "m s-1"}))


def test_lifetimes_table_gives_each_speed_its_kind(tmp_path):
    """Three synthetic speeds, one per kind: no escape within 40 s (attractor), exponential
    escapes after t0 (transient chaos, tau as the fit), every run settled before t0
    (regular). The table is sorted by U and its tau is the per-speed fit's."""
    from analysis.response.lifetimes import lifetimes_table

    rng = np.random.default_rng(5)
    life = 8.0 + rng.exponential(10.0, 200)
    transient = _speed(24.0, np.minimum(life, 40.0), life < 40.0, 8.0, 40.0)
    table = lifetimes_table([transient, _speed(27.0, [40.0] * 8, [False] * 8, 8.0, 40.0),
                             _speed(22.0, [3.0, 4.0, 5.0], [True] * 3, 8.0, 40.0)])
    assert table["U"].values.tolist() == [22.0, 24.0, 27.0]
    assert table["kind"].values.tolist() == ["regular", "transient chaos", "chaotic attractor"]
    row = table.sel(U=24.0)
    assert float(row["lifetime"]) == pytest.approx(transient.attrs["fit_lifetime"], rel=1e-12)
    # the fit's own error: tau = 10 s within 3 SE (SE = tau / sqrt(events) ~ 0.7 s)
    assert abs(float(row["lifetime"]) - 10.0) < 3 * float(row["lifetime_se"])
    assert str(row["verdict"].values).startswith("transient chaos (tau = ")
    assert "no escape of 8 runs within 40 s" in str(table.sel(U=27.0)["verdict"].values)
    assert int(table.sel(U=27.0)["escapes"]) == 0 and int(table.sel(U=22.0)["events"]) == 0
    with pytest.raises(ValueError, match="repeat a speed"):
        lifetimes_table([transient, transient])
    with pytest.raises(ValueError, match="without its speed"):
        lifetimes_table([transient.drop_vars("U")])
    assert lifetimes_table([]).sizes["U"] == 0
    # no survivor measured (datasets without the attributes): NaN and 0, "not measured"
    assert np.isnan(table["survivor_exponent"].values).all() and (table["survivor_n"].values == 0).all()
    assert set(table["survivor_note"].values.tolist()) == {"not measured"}
    # two settled at once, two never escaped: an attractor beside another, not "regular"
    mixed = lifetimes_table([_speed(25.0, [3.0, 4.0, 40.0, 40.0], [True, True, False, False], 8.0, 40.0)])
    assert mixed["kind"].values.tolist() == ["chaotic attractor"]
    assert "2 of 4 runs never escaped" in str(mixed["verdict"].values[0])


def _coarse_summary():
    import xarray as xr

    regimes = [["fixed point", "fixed point"], ["period≥7", "period-1"], ["period-1", "period-1"],
               ["aperiodic", "aperiodic"], ["unsettled", "period≥5"]]
    until = [[np.nan, np.nan], [np.nan, np.nan], [65.2, np.nan], [150.0, 150.0], [np.nan, np.nan]]
    return xr.Dataset({"regime": (("U", "branch"), np.array(regimes)), "aperiodic_until": (("U", "branch"), until)},
                      coords={"U": [20.0, 21.5, 22.0, 23.0, 24.0], "branch": [1.0, -1.0]})


def test_lifetimes_plan_takes_the_irregular_upper_branch_speeds():
    """Upper branch only: period≥k (21.5), an aperiodic phase then period-1 (22), aperiodic
    (23); not a fixed point, a period-k orbit or an unsettled run (24; the lower branch's
    period≥5 there is not the branch the seed run starts on). `also` joins, canonically."""
    from analysis.paper.speeds import lifetimes_plan

    plan = lifetimes_plan(_coarse_summary(), also=[27.0, 15 + 7 * 0.1, 23.0])
    assert plan["from_sweep"] == [21.5, 22.0, 23.0]
    assert plan["U"] == [15.7, 21.5, 22.0, 23.0, 27.0]


def test_plan_and_table_commands(tmp_path):
    import json

    from analysis.cli import main

    summary = tmp_path / "coarse.nc"
    _coarse_summary().to_netcdf(summary)
    assert main(["plan-lifetimes", "--summary", str(summary), "--also", "27", "--out", str(tmp_path / "p.json")]) == 0
    assert json.loads((tmp_path / "p.json").read_text())["U"] == [21.5, 22.0, 23.0, 27.0]
    one = tmp_path / "l27.nc"
    _speed(27.0, [40.0] * 4, [False] * 4, 8.0, 40.0).to_netcdf(one)
    assert main(["lifetimes-table", "--lifetimes", str(one), "--out", str(tmp_path / "t.nc")]) == 0
    assert main(["lifetimes-table", "--lifetimes", "--out", str(tmp_path / "empty.nc")]) == 0


def test_figures_mark_each_speed_with_its_kind(tmp_path):
    """The LLE(U) figure with a lifetimes table: one legend entry per kind present, the
    transient's tau written at its speed, the unmeasured speed drawn as regular."""
    import xarray as xr

    from analysis.figures import chaos, style
    from analysis.figures.bifurcation import lifetime_text
    from analysis.paper.evidence import read_lifetimes_table, read_lyapunov_table
    from analysis.response.lifetimes import lifetimes_table

    rng = np.random.default_rng(5)
    life = 8.0 + rng.exponential(10.0, 50)
    measured = _speed(24.0, np.minimum(life, 40.0), life < 40.0, 8.0, 40.0)
    measured.attrs.update(survivor_exponent=2.1, survivor_exponent_se=0.3, survivor_n=3, survivor_candidates=20,
                          survivor_window_end=11.0, survivor_note="Benettin on 3 of the 20 runs")
    table = lifetimes_table([measured, _speed(27.0, [40.0] * 8, [False] * 8, 8.0, 40.0)])
    assert float(table.sel(U=24.0)["survivor_exponent"]) == 2.1 and int(table.sel(U=24.0)["survivor_n"]) == 3
    assert np.isnan(float(table.sel(U=27.0)["survivor_exponent"]))
    assert "not positive" not in str(table.sel(U=24.0)["verdict"].values)  # 2.1 - 2 x 0.3 > 0
    measured.attrs.update(survivor_exponent=-0.4, survivor_exponent_se=0.1)
    assert "not positive (-0.4 +- 0.1 1/s): aperiodic, not shown chaotic" in str(
        lifetimes_table([measured])["verdict"].values[0])
    measured.attrs.update(survivor_exponent_se=float("nan"))  # one survivor: no SE to print
    assert "not positive (-0.4 1/s, one run)" in str(lifetimes_table([measured])["verdict"].values[0])
    table.to_netcdf(tmp_path / "lifetimes.nc")
    lyapunov = xr.Dataset({"benettin_exponent": ("U", [-0.5, 2.2, 0.8]), "benettin_standard_error": ("U", [0.1] * 3),
                           "benettin_interval": ("U", [0.1] * 3)}, coords={"U": [20.0, 24.0, 27.0]})
    lyapunov.to_netcdf(tmp_path / "lyapunov.nc")
    fig = chaos.lyapunov(read_lyapunov_table(tmp_path / "lyapunov.nc"),
                         lifetimes=read_lifetimes_table(tmp_path / "lifetimes.nc"))
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any(label.startswith("chaotic attractor") for label in labels)
    assert any(label.startswith("transient chaos") for label in labels)
    assert any(label.startswith("regular") for label in labels)
    # the survivors' exponent, at the one speed that has it
    survivors = [c for c in fig.axes[0].containers if c.get_label().startswith("Benettin on the lifetime runs")]
    assert len(survivors) == 1 and survivors[0].lines[0].get_xdata().tolist() == [24.0]
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert lifetime_text(float(table.sel(U=24.0)["lifetime"]), float(table.sel(U=24.0)["lifetime_se"])) in texts
    assert ">40 s" in texts
    style.pyplot().close(fig)


@pytest.mark.parametrize("lifetime, standard_error, text", [
    (45.217955, 22.608978, "45±23 s"), (2.428863, 1.086221, "2.4±1.1 s"), (110.558535, 78.176690, "111±78 s"),
    (0.41234, 0.0123, "0.412±0.012 s"), (7.0, float("nan"), "7 s")])
def test_a_lifetime_is_written_to_its_standard_errors_two_digits(lifetime, standard_error, text):
    from analysis.figures.bifurcation import lifetime_text
    assert lifetime_text(lifetime, standard_error) == text


def test_the_kinds_along_the_top_keep_neighbouring_texts_apart_with_one_legend_entry_each():
    """Four measured speeds 0.5 m/s apart (the default's spacing): their texts alternate
    between two rows (on one row, "45±23 s" and "111±78 s" overlapped in the full default's
    orbit diagram), and each kind has one legend entry at the marks' own size."""
    from analysis.figures import style
    from analysis.figures.bifurcation import mark_kinds
    from analysis.response.lifetimes import lifetimes_table

    rng = np.random.default_rng(3)
    life = 8.0 + rng.exponential(10.0, 16)
    table = lifetimes_table([_speed(U, np.minimum(life, 40.0), life < 40.0, 8.0, 40.0) for U in (22.0, 22.5, 23.0)]
                            + [_speed(23.5, [40.0] * 8, [False] * 8, 8.0, 40.0)])
    fig, ax = style.pyplot().subplots()
    mark_kinds(ax, table, [21.0, 22.0, 22.5, 23.0, 23.5])
    ax.legend()
    heights = [t.get_position()[1] for t in sorted(ax.texts, key=lambda t: t.get_position()[0])]
    assert len(heights) == 4 and all(a != b for a, b in zip(heights, heights[1:]))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(labels) == len(set(labels)) == 3, labels  # regular (unmeasured), transient, attractor
    assert max(h.get_markersize() for h in ax.get_legend().legend_handles) <= 5
    style.pyplot().close(fig)


def test_r7_names_the_exponent_on_survivors_where_measured():
    """R7's lifetimes list gives a speed's survivor exponent, with how many runs it is on,
    and nothing for a speed where none was measured."""
    from analysis.paper.reproduction import _survivor_exponents
    from analysis.response.lifetimes import lifetimes_table

    measured = _speed(23.0, [40.0] * 8, [False] * 8, 8.0, 40.0)
    measured.attrs.update(survivor_exponent=1.864, survivor_exponent_se=0.21, survivor_n=3, survivor_candidates=8)
    words = _survivor_exponents(lifetimes_table([measured, _speed(27.0, [3.0] * 4, [True] * 4, 8.0, 40.0)]))
    assert list(words) == [23.0]
    assert words[23.0][:2] == (1.864, 0.21)
    assert "Benettin on 3 of the 8 runs aperiodic through its window 1.86 +- 0.21 1/s" in words[23.0][2]


def test_rows_at_chaotic_speeds_say_their_cells_are_samples():
    """R12-R14's note names the speeds the lifetimes found chaotic, and only those."""
    from analysis.paper.reproduction import _aperiodic_note
    from analysis.response.lifetimes import lifetimes_table

    rng = np.random.default_rng(5)
    life = 8.0 + rng.exponential(10.0, 50)
    table = lifetimes_table([_speed(24.0, np.minimum(life, 40.0), life < 40.0, 8.0, 40.0),
                             _speed(27.0, [3.0] * 4, [True] * 4, 8.0, 40.0)])
    note = _aperiodic_note(table, [22.0, 24.0, 27.0])
    assert note.startswith("at 24 m/s transient chaos (tau = ") and "27 m/s" not in note
    assert _aperiodic_note(table, [22.0, 27.0]) == "" and _aperiodic_note(None, [24.0]) == ""


def test_a_plan_of_fewer_runs_repeats_the_first_starts_of_a_larger_one():
    """benchmarks/lifetimes_plan.py reads a plan of n runs off the first n runs of a larger
    plan; that holds because the starts are drawn in sequence (and each run is deterministic)."""
    from analysis.wing.lifetimes import start_offsets

    larger, smaller = start_offsets(8, 1e-3, 0), start_offsets(4, 1e-3, 0)
    np.testing.assert_array_equal(smaller, larger[:4])
    assert np.all(np.abs(larger) <= 1e-3) and np.unique(larger).size == 8
    assert not np.array_equal(start_offsets(4, 1e-3, 1), smaller)  # the seed chooses them


def test_the_default_lifetimes_bound_a_chaotic_attractor_past_the_sweeps_longest_run():
    """Where no run escapes, the default plan's 95 % lower bound of the mean lifetime,
    n_runs (horizon - t0) / 3 (escape_rate_fit's rule of three), is longer than the sweep's
    longest run (sweeps.bifurcation.extended_t_end): the schema's reason for n_runs."""
    from pathlib import Path

    from workflow import sweeps

    repo = Path(__file__).resolve().parents[2]
    config = sweeps.load_config_files([repo / "config" / "config.yaml", repo / "config" / "workflow.yaml"])
    life, sweep = config["sweeps"]["lifetimes"], config["sweeps"]["bifurcation"]
    n = life["n_runs"]
    fit = escape_rate_fit([life["horizon"]] * n, [False] * n, t0=life["t0"])
    assert fit.lifetime_lower_bound > sweep["extended_t_end"]
    fewer = escape_rate_fit([life["horizon"]] * (n - 1), [False] * (n - 1), t0=life["t0"])
    assert fewer.lifetime_lower_bound <= sweep["extended_t_end"]  # the fewest runs that do
