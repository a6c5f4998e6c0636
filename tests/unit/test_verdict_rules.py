"""Each row of the reproduction table reads its verdict by its own written rule (analysis/paper/paper.yaml,
key rows), from its own cells: one test per rule, each with a case that must read "differs" or
"not judged" beside the one that agrees."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from analysis.paper.reproduction import ROWS, paper_values, reproduction_table, row_rule
from analysis.paper.table import VERDICTS

#: A static sweep below the Hopf speed (trivial, then on the branch), the LCO born at U_H and the
#: speeds the rows read: U -> (regime, period number, branch sign, mean alpha, mean h, frequency).
BASE = {
    18.0: ("fixed point", 0, 0, 0.0, 0.0, math.nan),
    20.0: ("fixed point", 0, 1, 0.04, -0.004, math.nan),
    21.0: ("period-1", 1, 1, 0.06, -0.005, 2.15),
    22.0: ("period-1", 1, 1, 0.057, -0.0058, 2.2),
    23.0: ("period-1", 1, 1, 0.055, -0.0062, 2.2),
    24.0: ("period-1", 1, 1, 0.052, -0.0066, 2.2),
    25.0: ("period-2", 2, 1, 0.05, -0.007, 1.1),
    26.0: ("period-4", 4, 1, 0.048, -0.0074, 0.55),
    27.0: ("aperiodic", -1, 1, 0.04, -0.008, 2.0),
    32.0: ("fixed point", 0, 1, 0.157, -0.032, math.nan),
}


def sweep(changes: dict | None = None) -> xr.Dataset:
    """A bifurcation summary (dims U, branch = [1]) of BASE with ``changes`` (U -> tuple, or None to drop)."""
    points = {**BASE, **(changes or {})}
    points = {U: p for U, p in sorted(points.items()) if p is not None}
    U = list(points)
    column = {name: np.array([[p[i]] for p in points.values()]) for i, name in
              enumerate(("regime", "period_number", "branch_sign", "mean_alpha", "mean_h", "frequency"))}
    amplitude = 0.01
    data = {
        "regime": (("U", "branch"), column["regime"].astype(str)),
        "period_number": (("U", "branch"), column["period_number"].astype(int)),
        "branch_sign": (("U", "branch"), column["branch_sign"].astype(int)),
        "mean_alpha": (("U", "branch"), column["mean_alpha"].astype(float)),
        "mean_h": (("U", "branch"), column["mean_h"].astype(float)),
        "frequency": (("U", "branch"), column["frequency"].astype(float)),
    }
    ds = xr.Dataset(data, coords={"U": U, "branch": [1.0]})
    oscillating = ds["period_number"] != 0
    ds["alpha_max"] = ds["mean_alpha"] + xr.where(oscillating, amplitude, 0.0)
    ds["alpha_min"] = ds["mean_alpha"] - xr.where(oscillating, amplitude, 0.0)
    for name in ("h_max", "h_min"):
        ds[name] = ds["mean_h"]
    for name in ("level_2f", "level_3f"):
        ds[name] = ds["mean_h"] * 0.0 - 20.0
    return ds


def equilibria(**attrs) -> xr.Dataset:
    """An equilibria file with only the located speeds given (m/s, Hz)."""
    ds = xr.Dataset({"stable": (("U", "branch"), np.ones((1, 3), dtype=int)),
                     "alpha": (("U", "branch"), np.zeros((1, 3))), "h": (("U", "branch"), np.zeros((1, 3)))},
                    coords={"U": [10.0], "branch": ["trivial", "upper", "lower"]})
    ds.attrs.update(attrs)
    if "hopf_speed" in attrs:
        ds.attrs["hopf_speed_bracket"] = np.array([attrs["hopf_speed"] - 0.001, attrs["hopf_speed"] + 0.001])
    return ds


def row(result: str, occurrence: int = 0, **evidence):
    rows = [r for r in reproduction_table(evidence.pop("bifurcation", sweep()), **evidence) if r.result == result]
    return rows[occurrence]


def test_every_row_prints_its_rule_and_reads_one_of_the_verdicts():
    rules = paper_values()["rows"]
    assert set(rules) == set(ROWS) == {f"R{i}" for i in range(1, 15)}
    for r in reproduction_table(sweep()):
        rule = row_rule(r.result)
        assert rule["claim"] and rule["figure"] and rule["rule"]
        assert r.note.startswith(f"Rule ({rule['figure']}): {rule['rule']}")
        assert r.verdict.startswith(VERDICTS), (r.result, r.verdict)


def test_r1_pitchfork_within_half_the_papers_last_digit():
    assert row("R1", equilibria=equilibria(pitchfork_speed=19.2)).verdict == "agrees"
    assert row("R1", equilibria=equilibria(pitchfork_speed=19.6)).verdict == "differs"


def test_r2_hopf_speed_within_half_the_papers_last_digit():
    assert row("R2", equilibria=equilibria(hopf_speed=21.42, hopf_frequency=2.2)).verdict == "agrees"
    assert row("R2", equilibria=equilibria(hopf_speed=20.9, hopf_frequency=2.15)).verdict == "differs"
    no_lco = sweep({U: ("fixed point", 0, 1, 0.1, -0.01, math.nan) for U in BASE if U > 20})
    assert row("R2", bifurcation=no_lco).verdict == "not judged (no Hopf found)"


def test_r3_oscillation_about_the_papers_mean_at_22():
    assert row("R3").verdict == "agrees"
    assert row("R3", bifurcation=sweep({22.0: ("period-1", 1, 1, 0.048, -0.0072, 2.2)})).verdict == "differs"
    # the paper's values on a fixed point: not an oscillation
    assert row("R3", bifurcation=sweep({22.0: ("fixed point", 0, 1, 0.057, -0.0058, math.nan)})).verdict == "differs"
    assert row("R3", bifurcation=sweep({22.0: ("unsettled", -1, 1, 0.05, -0.005, 2.2)})).verdict.startswith("not judged")


def test_r4_reads_the_papers_axes_and_shows_eq1s():
    r = row("R4")  # |alpha| falls and |h| rises past U_H (21-25 m/s)
    assert r.verdict == "agrees" and "d(mean h)/dU = -" in r.note
    falling_plunge = sweep({U: (p[0], p[1], p[2], p[3], -0.01 + 0.0005 * (U - 21), p[5])
                            for U, p in BASE.items() if 21 <= U <= 25})
    r = row("R4", bifurcation=falling_plunge)
    assert r.verdict == "differs" and "would read agrees on that reading" in r.note
    few = sweep({23.0: None, 24.0: None, 25.0: None, 22.0: ("unsettled", -1, 0, math.nan, math.nan, math.nan)})
    assert row("R4", bifurcation=few).verdict.startswith("not judged (fewer than 3")


def test_r5_the_period_one_lco_about_the_branch_at_24_or_at_other_speeds():
    assert row("R5").verdict == "agrees"
    large_lco = sweep({24.0: ("period-1", 1, 0, 0.0, 0.0, 3.14)})
    assert row("R5", bifurcation=large_lco).verdict == "differs"
    doubling = [{"period_doubling": {"speed": 21.65}}]
    r = row("R5", bifurcation=large_lco, equilibria=equilibria(hopf_speed=20.9, hopf_frequency=2.151),
            period_doubling=doubling)
    assert r.verdict == "agrees in kind at another speed (stable period-1 LCO about the branch from 20.9 to 21.65 m/s, " \
                        "2.151 Hz at U_H)"
    far_off = equilibria(hopf_speed=20.9, hopf_frequency=2.3)  # 0.1 Hz from 2.2: outside the paper's last digit
    assert row("R5", bifurcation=large_lco, equilibria=far_off, period_doubling=doubling).verdict == "differs"


def test_r6_period_two_at_25_or_a_floquet_doubling_elsewhere():
    assert row("R6", 0).verdict == "agrees" and row("R6", 1).verdict == "agrees"
    period_one = sweep({25.0: ("period-1", 1, 1, 0.05, -0.007, 2.2), 26.0: ("period-1", 1, 1, 0.05, -0.007, 2.2)})
    assert row("R6", 0, bifurcation=period_one).verdict == "differs"
    doublings = [{"period_doubling": {"speed": 21.647}}, {"period_doubling": {"speed": 22.326}}]
    assert row("R6", 0, bifurcation=period_one, period_doubling=doublings).verdict == \
        "agrees in kind at another speed (first doubling at 21.65 m/s, Floquet)"
    assert row("R6", 1, bifurcation=period_one, period_doubling=doublings).verdict == \
        "agrees in kind at another speed (second doubling at 22.33 m/s, Floquet)"


def lifetimes(kinds: dict[float, tuple[str, float, float]]) -> xr.Dataset:
    """A lifetimes table: U -> (kind, survivors' exponent 1/s, its standard error)."""
    U = sorted(kinds)
    return xr.Dataset({"kind": ("U", [kinds[u][0] for u in U]), "verdict": ("U", [kinds[u][0] for u in U]),
                       "lifetime": ("U", [math.nan] * len(U)),
                       "survivor_exponent": ("U", [kinds[u][1] for u in U]),
                       "survivor_exponent_se": ("U", [kinds[u][2] for u in U]),
                       "survivor_n": ("U", [3] * len(U)), "survivor_candidates": ("U", [8] * len(U))},
                      coords={"U": U})


def test_r7_needs_a_positive_exponent_on_an_aperiodic_set_at_the_judged_speed():
    chaotic_27 = lifetimes({23.0: ("chaotic attractor", 1.2, 0.3), 27.0: ("chaotic attractor", 0.9, 0.2)})
    assert row("R7", lifetimes=chaotic_27).verdict == "agrees"
    regular_27 = lifetimes({23.0: ("chaotic attractor", 1.2, 0.3), 27.0: ("regular", math.nan, math.nan)})
    assert row("R7", lifetimes=regular_27).verdict == \
        "agrees in kind at another speed (23 m/s: chaotic attractor, survivors' exponent > 0 by more than 2 SE)"
    # an exponent within two standard errors of zero is not shown positive
    weak = lifetimes({23.0: ("chaotic attractor", 0.4, 0.3), 27.0: ("regular", math.nan, math.nan)})
    assert row("R7", lifetimes=weak).verdict == "differs"
    transient = lifetimes({24.0: ("transient chaos", 1.6, 0.1), 27.0: ("regular", math.nan, math.nan)})
    assert row("R7", lifetimes=transient).verdict == "differs"
    assert row("R7").verdict == "not judged (no lifetimes at 27 m/s)"


def test_r8_static_again_at_32_or_at_another_speed():
    assert row("R8").verdict == "agrees"
    large_lco = {32.0: ("period-1", 1, 0, 0.0, 0.0, 3.3)}
    assert row("R8", bifurcation=sweep(large_lco)).verdict == "differs"
    static_later = sweep({**large_lco, 34.0: ("fixed point", 0, 1, 0.17, -0.05, math.nan)})
    assert row("R8", bifurcation=static_later).verdict == "agrees in kind at another speed (fixed point off zero at 34 m/s)"
    wrong_point = sweep({32.0: ("fixed point", 0, 1, 0.161, -0.0526, math.nan)})
    assert row("R8", bifurcation=wrong_point).verdict == "differs"


def gust(outcomes: dict[float, dict[float, tuple[str, int]]]) -> xr.Dataset:
    """A gust summary: U -> {amplitude: (regime, branch sign)}; the no-gust run (amplitude 0) included."""
    U = sorted(outcomes)
    amplitudes = sorted({a for runs in outcomes.values() for a in runs})
    regime = [[outcomes[u].get(a, ("no run", 0))[0] for a in amplitudes] for u in U]
    sign = [[outcomes[u].get(a, ("no run", 0))[1] for a in amplitudes] for u in U]
    period = [[0 if r == "fixed point" else 1 for r in line] for line in regime]
    return xr.Dataset({"regime": (("U", "gust_amplitude"), np.array(regime).astype(str)),
                       "branch_sign": (("U", "gust_amplitude"), np.array(sign, dtype=np.int32)),
                       "period_number": (("U", "gust_amplitude"), np.array(period))},
                      coords={"U": U, "gust_amplitude": amplitudes})


STAY, JUMP = ("period-1", 1), ("period-1", -1)


def test_r10_jump_only_at_13_percent():
    runs = {0.0: STAY, 0.05: STAY, 0.10: STAY, 0.13: JUMP}
    assert row("R10", gust=gust({21.0: runs})).verdict == "agrees"
    assert row("R10", gust=gust({21.0: {**runs, 0.13: STAY}})).verdict == "differs"
    assert row("R10", gust=gust({21.0: {**runs, 0.13: ("unsettled", 1)}})).verdict == \
        "not judged (no settled run at 13 %)"


def test_r11_jump_at_10_percent():
    runs = {0.0: STAY, 0.05: STAY, 0.08: STAY, 0.10: JUMP}
    assert row("R11", gust=gust({22.0: runs})).verdict == "agrees"
    assert row("R11", gust=gust({22.0: {**runs, 0.05: JUMP}})).verdict == "differs"


def test_r12_needs_jumps_at_both_speeds():
    at_22 = {0.0: STAY, 0.05: STAY, 0.10: JUMP}
    at_24 = {0.0: STAY, 0.03: JUMP, 0.10: JUMP}
    assert row("R12", gust=gust({22.0: at_22, 24.0: at_24})).verdict == "agrees"
    assert row("R12", gust=gust({22.0: {0.0: STAY, 0.03: JUMP}, 24.0: {0.0: STAY, 0.05: JUMP}})).verdict == "differs"
    no_jump_22 = gust({22.0: {0.0: STAY, 0.05: STAY, 0.10: STAY}, 24.0: at_24})
    assert row("R12", gust=no_jump_22).verdict == \
        "not judged (no gust run jumps at 22 m/s: the claim compares two jumping amplitudes)"


def test_r13_every_settled_gust_run_keeps_the_regime():
    assert row("R13", gust=gust({22.0: {0.0: STAY, 0.05: JUMP, 0.1: STAY}})).verdict == "agrees"
    assert row("R13", gust=gust({22.0: {0.0: STAY, 0.05: ("fixed point", 1)}})).verdict == "differs"
    assert row("R13", gust=gust({22.0: {0.0: STAY, 0.05: ("unsettled", 1)}})).verdict == "not judged (no settled gust run)"


def stiffness(slopes: dict[float, float], settled: int = 3) -> xr.Dataset:
    """A stiffness summary: U -> d|mean alpha|/dk_alpha2 over k = 100, 500, 1000 (the first ``settled`` runs)."""
    k = np.array([100.0, 500.0, 1000.0])
    U = sorted(slopes)
    mean = np.array([[0.05 + slopes[u] * (kk - 100.0) if i < settled else math.nan for i, kk in enumerate(k)] for u in U])
    return xr.Dataset({"mean_alpha": (("U", "k_alpha2"), mean), "alpha_max": (("U", "k_alpha2"), mean + 0.01),
                       "alpha_min": (("U", "k_alpha2"), mean - 0.01)}, coords={"U": U, "k_alpha2": k})


def test_r14_lower_deflections_and_a_larger_change_at_24():
    assert row("R14", stiffness=stiffness({22.0: -1e-5, 24.0: -3e-5})).verdict == "agrees"
    assert row("R14", stiffness=stiffness({22.0: -3e-5, 24.0: -1e-5})).verdict == "differs"
    assert row("R14", stiffness=stiffness({22.0: -1e-5, 24.0: -3e-5}, settled=1)).verdict.startswith("not judged")


@pytest.mark.parametrize("result", ["R9", "R10", "R11"])
def test_gust_rows_without_runs_are_not_judged(result):
    assert row(result).verdict.startswith("not judged")


def test_the_departure_from_the_initial_state_is_half_the_largest_excursion():
    """A start that leaves an unstable state exponentially (rate 2 1/s) and saturates at 1:
    the departure is where it has come half of its 0.99 way, ln((0.495 + 0.01) / 0.01) / 2 s after the
    start, to the sampling."""
    from analysis.paper.evidence import departure_time

    t = np.linspace(0.0, 6.0, 6001)
    alpha = np.minimum(0.01 * np.exp(2.0 * t), 1.0) - 0.01
    run = xr.Dataset({name: ("time", alpha if name == "alpha" else np.zeros_like(t))
                      for name in ("h", "h_dot", "alpha", "alpha_dot")}, coords={"time": t})
    assert departure_time(run) == pytest.approx(math.log((0.5 * 0.99 + 0.01) / 0.01) / 2.0, abs=t[1] - t[0])
    assert departure_time(run * 0.0) == 0.0


def test_r2_reads_the_time_marched_onset_from_the_damping_trend():
    """Rates linear in U through zero at 21.42 m/s on the decaying runs: the onset is read there, and
    against eigenvalues at 21.43 m/s the row says the two agree within 0.5 %."""
    U = np.array([20.0, 20.5, 21.0, 21.2, 21.3])
    ds = sweep({u: ("fixed point", 0, 1, 0.05, -0.005, math.nan) for u in U})
    rate = xr.where(ds["U"].isin(U), 0.3 * (ds["U"] - 21.42), np.nan).expand_dims(branch=[1.0], axis=1)
    ds["oscillation_rate"] = rate
    ds["oscillation_rate_standard_error"] = rate * 0 + 1e-4
    ds["oscillation_frequency"] = rate * 0 + 2.2
    r = row("R2", bifurcation=ds)
    assert r.ours.startswith("21.42 m/s (zero of the damping trend") and r.verdict == "agrees"
    r = row("R2", bifurcation=ds, equilibria=equilibria(hopf_speed=21.43, hopf_frequency=2.2))
    assert "against the eigenvalues: -0.05 % (within 0.5 %)" in r.note
    assert row("R2", bifurcation=ds, equilibria=equilibria(hopf_speed=20.9)).verdict == "differs"
