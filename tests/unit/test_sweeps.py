"""workflow/sweeps.py without Snakemake: the runs of each sweep, their configurations, names
and batches, and the messages of a bad config."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from solver.parameters import RunConfig, default_mapping, dump_manifest, load_manifest, merge
from workflow import sweeps
from workflow.sweeps import ConfigError, Run, Sweeps, canonical, grid_values

REPO = Path(__file__).resolve().parents[2]
CONFIG_FILES = [REPO / "config" / name for name in ("config.yaml", "workflow.yaml")]
QUICK_FILES = [*CONFIG_FILES, REPO / "config" / "quick.yaml"]


@pytest.fixture(scope="module")
def default_config() -> dict:
    return sweeps.load_config_files(CONFIG_FILES)


@pytest.fixture(scope="module")
def quick() -> Sweeps:
    return Sweeps(sweeps.load_config_files(QUICK_FILES))


def with_changes(config: dict, changes: dict) -> dict:
    return merge(config, changes)


# ----------------------------------------------------------------------------- grids
def test_a_range_grid_has_no_float_noise_and_snaps_zero():
    assert grid_values({"start": 15.0, "stop": 15.7, "step": 0.1}, "k")[-1] == 15.7  # not 15.700000000000001
    assert 0.0 in grid_values({"start": -0.3, "stop": 0.3, "step": 0.06}, "k")  # -0.3 + 5 * 0.06 = 5.6e-17
    assert grid_values([2.0, 1.0, 2.0], "k") == [1.0, 2.0]
    assert canonical(-0.0) == 0.0 and str(canonical(-0.0)) == "0.0"
    with pytest.raises(ConfigError, match="config key 'k': start 2 > stop 1 gives an empty grid"):
        grid_values({"start": 2.0, "stop": 1.0, "step": 0.1}, "k")


# ----------------------------------------------------------------------------- the sweeps
def test_the_quick_sweeps_have_the_config_grids(quick):
    config = sweeps.load_config_files(QUICK_FILES)["sweeps"]
    bif = config["bifurcation"]
    assert len(quick.bifurcation_coarse) == len(grid_values(bif["U"], "U")) * len(bif["branches"])
    assert {r.branch for r in quick.bifurcation_coarse} == {1, -1}
    assert [r.k_alpha2 for r in quick.stiffness_runs if r.U == quick.stiffness_U[0]] == quick.stiffness_k
    # every twin pair: same run but the plunge, larger by plunge_offset
    for reference, twin in quick.twins.values():
        assert twin == reference.with_(h0=reference.h0 + quick.twin_offset)
    # the gust sweep holds the zero-amplitude reference at every speed it visits
    speeds = {r.U for r in quick.gust_runs}
    assert {r.U for r in quick.gust_runs if r.gust == 0.0} == speeds


def test_gust_outcomes_next_to_a_bifurcation_run_long_and_the_figures_keep_their_own_runs(default_config):
    """R9, R10: at sweeps.gust.long_runs.U every outcome run (cases, jump map, reference) goes
    to long_runs.t_end and stops once settled; Figs. 13-16 draw runs of gust.t_end there, and
    elsewhere the figures' runs are the outcome runs themselves."""
    sw = Sweeps(default_config)
    gust = default_config["sweeps"]["gust"]
    assert sw.gust_long_U and all(U in sw.gust_cases or U in sw.gust_map_U for U in sw.gust_long_U)
    for run in sw.gust_runs:
        long = run.U in sw.gust_long_U
        assert run.t_end == (gust["long_runs"]["t_end"] if long else gust["t_end"])
        assert run.settle or not long
    outcomes = set(sw.gust_runs)
    for run in sw.gust_case_runs:
        assert run.t_end == gust["t_end"] and not run.settle
        assert (run in outcomes) == (run.U not in sw.gust_long_U)
    # exactly one outcome run per (U, amplitude), so that gust.nc has no duplicate
    assert len({(r.U, r.gust) for r in sw.gust_runs}) == len(sw.gust_runs)
    assert set(sw.gust_case_runs) <= set(sw.static_runs) and outcomes <= set(sw.static_runs)
    # U = [] switches them off: the outcome runs are the figures' where they overlap
    off = Sweeps(with_changes(default_config, {"sweeps": {"gust": {"long_runs": {"U": [], "t_end": 600.0}}}}))
    assert off.gust_long_U == [] and all(r.t_end == gust["t_end"] for r in off.gust_runs)
    assert set(off.gust_case_runs) <= set(off.gust_runs)


def test_every_run_name_is_unique_and_looked_up_not_parsed(quick):
    names = [(r.aero, r.name) for r in quick.static_runs]
    assert len(set(names)) == len(names) == len(quick.static_runs)
    for run in quick.static_runs:
        assert quick.run_named(run.aero, run.name) is run
    for run in quick.wake_runs:
        assert quick.run_named("wake", run.name) == run
    with pytest.raises(ValueError, match="is not a run of this workflow config"):
        quick.run_named("strip", "U~99.0_a0~0.1_h0~0.0_g~0.0_k2~500.0_T~1.0")


# ----------------------------------------------------------------------------- runs as data
def test_a_run_config_sets_the_run_keys_and_only_the_changes_that_matter_to_its_model(default_config):
    config = with_changes(default_config, {"lattice": {"n_chord": 6}, "initial_state": {"alpha_dot": 0.25},
                                           "x_ea": 0.09})
    sw = Sweeps(config)
    run = Run("strip", 18.0, -0.1, 0.01, 0.05, 400.0, 12.0)
    mapping = sw.run_config(run).to_mapping()
    assert (mapping["U"], mapping["t_end"], mapping["aero"], mapping["k_alpha2"]) == (18.0, 12.0, "strip", 400.0)
    assert (mapping["initial_state"]["alpha"], mapping["initial_state"]["h"]) == (-0.1, 0.01)
    assert mapping["gust"]["amplitude"] == 0.05
    # a parameter and a run key of the base configuration reach every run ...
    assert mapping["x_ea"] == 0.09 and mapping["initial_state"]["alpha_dot"] == 0.25
    # ... the lattice only a UVLM run: a strip run's file does not depend on it
    assert mapping["lattice"] == default_mapping()["lattice"]
    assert sw.run_config(run.with_(aero="uvlm")).to_mapping()["lattice"]["n_chord"] == 6
    assert mapping["numerics"]["settle_stop"] is False
    assert sw.run_config(run.with_(settle=True)).to_mapping()["numerics"]["settle_stop"] is True


def test_a_gust_free_run_keeps_the_default_gust_section(default_config):
    sw = Sweeps(with_changes(default_config, {"gust": {"front_time": 2.5}}))
    run = Run("strip", 18.0, 0.1, 0.0, 0.0, 500.0, 5.0)
    assert sw.run_config(run).to_mapping()["gust"] == {**default_mapping()["gust"], "amplitude": 0.0}
    assert sw.run_config(run.with_(gust=0.1)).to_mapping()["gust"]["front_time"] == 2.5


def test_configs_and_manifests_give_back_the_same_configs_bit_for_bit(quick, tmp_path):
    """What the workflow writes is what the solver reads: equal dataclasses, float for float
    (a 1e-06-style float included, which YAML 1.1 would read as a string)."""
    runs = quick.static_runs[:5]
    configs = {r.name: quick.run_config(r) for r in runs}
    odd = RunConfig.from_mapping(merge(configs[runs[0].name].to_mapping(), {"numerics": {"corrector_tol": 1e-9}}))
    configs[runs[0].name] = odd
    dump_manifest(tmp_path / "m.yaml", configs)
    assert load_manifest(tmp_path / "m.yaml") == configs
    odd.dump(tmp_path / "one.yaml")
    assert RunConfig.load(tmp_path / "one.yaml") == odd


def test_a_bad_manifest_names_the_file_and_the_run(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("runs:\n  first: {U: 18.0}\n  second: {U: -1.0}\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"run manifest .*bad.yaml', run 'second': config key 'U': -1.0 is out of"):
        load_manifest(bad)
    bad.write_text("runs: {}\n", encoding="utf-8")
    with pytest.raises(ValueError, match="non-empty mapping 'runs'"):
        load_manifest(bad)
    with pytest.raises(ValueError, match="run name 'a/b' is not a plain file name"):
        dump_manifest(tmp_path / "x.yaml", {"a/b": RunConfig()})


# ----------------------------------------------------------------------------- batches
def test_batches_cover_every_run_once_and_stay_near_runs_per_job(quick):
    assert quick.runs_per_job > 1
    members = [r for runs in quick.batches.values() for r in runs]
    # every simulated run once; the mirror images (the lower bifurcation branch) are in none
    assert sorted(members) == quick.simulated(quick.static_runs)
    assert quick.mirrored and not set(quick.mirrored) & set(members)
    assert all(1 <= len(runs) <= 2 * quick.runs_per_job for runs in quick.batches.values())
    for (aero, ident), runs in quick.batches.items():
        assert {r.aero for r in runs} == {aero} and len({r.t_end for r in runs}) == 1
        assert quick.batch(aero, ident) is runs
        assert {quick.run_target(r) for r in runs} == {f"results/runs/{aero}/batch~{ident}"}


def test_one_more_grid_point_regroups_only_its_own_batch():
    """Content-defined cuts: the batches of the other points keep their ids (no rerun)."""
    config = sweeps.load_config_files(QUICK_FILES)
    before = Sweeps(config)
    grid = before.stiffness_k
    after = Sweeps(with_changes(config, {"sweeps": {"stiffness": {"k_alpha2": [*grid, grid[-1] * 2]}}}))
    changed = set(after.batches) ^ set(before.batches)
    assert 1 <= len(changed) <= 4, changed  # at most the two batches of the new point, old and new id each
    assert all(after.batch_of[r] == before.batch_of[r] for r in before.simulated(before.bifurcation_coarse))


@pytest.fixture(scope="module")
def priced(default_config) -> Sweeps:
    """The default config's plan before its checkpoints, batched by price (its
    batching.min_job_seconds)."""
    return Sweeps(default_config)


def _groups(plan: Sweeps) -> dict:
    """The batchable runs by (sweep, model, end time), as the planner groups them."""
    groups: dict = {}
    for run in plan.simulated(plan.static_runs):
        groups.setdefault((plan.sweep_of[run], run.aero, run.t_end), []).append(run)
    return {key: sorted(runs) for key, runs in groups.items()}


def test_priced_batches_cover_every_short_run_once_at_the_floor_or_above(priced):
    floor = priced.min_job_seconds
    assert priced.runs_per_job == 1 and floor > 0 and priced.batches
    members = [r for runs in priced.batches.values() for r in runs]
    assert len(members) == len(set(members))
    for key, runs in _groups(priced).items():
        short = [r for r in runs if priced.run_seconds(r) < floor]
        # a run priced at the floor or more is a job of its own (its own file); every short one is batched
        assert all(r not in priced.batch_of for r in runs if r not in short), key
        assert all(r in priced.batch_of for r in short), key
        batches = {priced.batch_of[r] for r in short}
        prices = [sum(priced.run_seconds(r) for r in priced.batch(key[1], ident)) for ident in batches]
        # every batch at the floor, but the one of a group whose short runs together price below it
        assert all(p >= floor for p in prices) or (len(prices) == 1 and prices[0] == sum(map(priced.run_seconds, short)))
    for (aero, ident), runs in priced.batches.items():
        assert {r.aero for r in runs} == {aero} and len({r.t_end for r in runs}) == 1
        assert {priced.run_target(r) for r in runs} == {f"results/runs/{aero}/batch~{ident}"}
    # deterministic: the same config plans the same batches
    assert Sweeps(sweeps.load_config_files(CONFIG_FILES)).batches == priced.batches


def test_one_more_grid_point_regroups_its_priced_batch_and_at_most_the_next(default_config, priced):
    """The priced cuts are local (a batch ends after a chunk that alone reaches the floor): a new
    grid point changes its own batch, and the next too only where the point removes a cut. Every
    mid-point between neighbouring runs of every group of the default, added one at a time."""
    for key, runs in _groups(priced).items():
        before = {tuple(b) for b in priced._cut_by_price(runs)}
        for a, b in zip(runs, runs[1:]):
            new = a.with_(U=canonical((a.U + b.U) / 2)) if a.U != b.U else a.with_(k_alpha2=(a.k_alpha2 + b.k_alpha2) / 2)
            after = {tuple(batch) for batch in priced._cut_by_price(sorted({*runs, new}))}
            rerun = before - after  # old batches whose members changed
            assert len(rerun) <= 2, (key, new.name, rerun)
            if len(rerun) == 2:  # then they are neighbours: one batch and the next
                first, second = sorted(rerun)
                assert runs.index(first[-1]) + 1 == runs.index(second[0]), (key, new.name)
    # the same through a config change: one more stiffness value
    grid = priced.stiffness_k
    after = Sweeps(with_changes(default_config, {"sweeps": {"stiffness": {"k_alpha2": [*grid, (grid[0] + grid[1]) / 2]}}}))
    gone = set(priced.batches) - set(after.batches)
    assert 1 <= len(gone) <= 2 and {priced.sweep_of[priced.batches[k][0]] for k in gone} == {"stiffness"}, gone
    assert all(after.batch_of.get(r) == priced.batch_of.get(r) for r in priced.static_runs
               if priced.sweep_of[r] != "stiffness")


def test_the_refinement_plans_add_and_extend_runs_and_batch_them(quick, tmp_path):
    """Each round's plan adds its points on the branch it names, and on the other branch too
    where that one is the mirror image (the same simulated run serves both); the rounds' plans
    are read in order, and the refined runs stop once settled as the coarse sweep's do."""
    first = quick.bifurcation_U[0]
    plans = [tmp_path / "round~1.json", tmp_path / "round~2.json"]
    plans[0].write_text(json.dumps({"extend": [[first, 1]], "refine": [[first + 0.25, 1]]}), encoding="utf-8")
    plans[1].write_text(json.dumps({"extend": [], "refine": [[first + 0.5, -1]]}), encoding="utf-8")
    assert quick.mirror_off is None
    final = quick.bifurcation_runs(plans)
    extended = [r for r in final if r.U == first]
    assert [(r.branch, r.t_end) for r in extended] == [(-1, quick.bifurcation_extended_t_end),
                                                        (1, quick.bifurcation_extended_t_end)]
    refined = [r for r in final if r.U in (canonical(first + 0.25), canonical(first + 0.5))]
    assert [(r.U, r.branch) for r in refined] == [(canonical(first + 0.25), -1), (canonical(first + 0.25), 1),
                                                  (canonical(first + 0.5), -1), (canonical(first + 0.5), 1)]
    assert all(r.settle and r.t_end == quick.bifurcation_extended_t_end for r in refined)
    for run in refined + extended:
        # a refined lower-branch run is its upper twin's mirror image: the twin is batched
        simulated = quick.mirror_source(run) if run in quick.mirrored else run
        assert quick.run_named(run.aero, run.name) == run and simulated in quick.batch_of
    # each point costs one simulated run: the lower ones are the upper ones mirrored
    assert {quick.mirror_source(r) for r in refined if r.branch == -1} == {r for r in refined if r.branch == 1}
    assert len(final) == len(quick.bifurcation_coarse) + 4
    assert quick.bifurcation_runs(plans[:1]) == [r for r in final if r not in refined[2:]]
    # with both branches simulated, a point is on the branch its plan names only
    separate = Sweeps(with_changes(sweeps.load_config_files(QUICK_FILES),
                                   {"sweeps": {"bifurcation": {"mirror_lower_branch": False}}}))
    own = separate.bifurcation_runs(plans)
    assert [(r.U, r.branch) for r in own if r.U in (canonical(first + 0.25), canonical(first + 0.5))] == \
        [(canonical(first + 0.25), 1), (canonical(first + 0.5), -1)]
    assert [(r.branch, r.t_end) for r in own if r.U == first] == [(-1, separate.bifurcation_t_end),
                                                                   (1, separate.bifurcation_extended_t_end)]
    # a Sweeps made while the chain is under way (a cluster job) finds the rounds already planned
    folder = tmp_path / "plans"
    folder.mkdir()
    (folder / "round~1.json").write_text(plans[0].read_text(encoding="utf-8"), encoding="utf-8")
    again = Sweeps(sweeps.load_config_files(QUICK_FILES), plan_dir=folder)
    assert again.run_named(refined[0].aero, refined[0].name) == refined[0]
    # the batches of a round do not depend on whether the rounds were read one call at a time
    fresh = Sweeps(sweeps.load_config_files(QUICK_FILES))
    fresh.bifurcation_runs(plans[:1])  # round 1 first, as the chain of checkpoints reads them
    fresh.bifurcation_runs(plans)
    simulated = quick.simulated(final) + [quick.mirror_source(r) for r in final if r in quick.mirrored]
    assert {r: quick.batch_of[r] for r in simulated} == {r: fresh.batch_of[r] for r in simulated}
    # the bifurcation chain goes first: coarse and refined runs, and their batches, before the rest
    assert {quick.job_priority([r]) for r in simulated} == {sweeps.BIFURCATION_PRIORITY}
    assert {quick.job_priority(quick.batch(r.aero, quick.batch_of[r])) for r in simulated} == {sweeps.BIFURCATION_PRIORITY}
    others = [r for r in quick.static_runs if quick.sweep_of[r] != "bifurcation"] + list(quick.wake_runs)
    assert others and {quick.job_priority([r]) for r in others} == {0}


def test_the_lower_branch_is_the_upper_branch_mirrored_where_the_model_is_symmetric(default_config):
    """sweeps.bifurcation.mirror_lower_branch: each lower-branch run is made from its upper
    twin (same speed and length; a full-length twin where a figure draws the upper run),
    unsimulated; every asymmetry of the model, or the switch, turns it off with its reason."""
    sw = Sweeps(default_config)
    assert sw.mirror_off is None
    lower = [r for r in sw.bifurcation_coarse if r.branch == -1]
    assert set(sw.mirrored) == set(lower)
    upper = {(r.U, r.t_end): r for r in sw.bifurcation_coarse if r.branch == 1}
    for run in lower:
        source = sw.mirror_source(run)
        assert source == upper[(run.U, run.t_end)] and source.alpha0 == -run.alpha0 and source.h0 == -run.h0
        # the image is written by the job that makes its source: the source's batch, else a mirror job
        if source in sw.batch_of:
            folder = f"results/runs/{run.aero}/batch~{sw.batch_of[source]}"
            assert sw.run_file(run) == f"{folder}/{run.name}.nc" and sw.run_target(run) == folder
            assert sw.batch_mirrors(run.aero, sw.batch_of[source])[run.name] == source.name
        else:
            assert sw.run_file(run) == sw.run_target(run) == f"results/runs/{run.aero}/mirror/{run.name}.nc"
        assert sw.run_named(run.aero, run.name) == run
    # every batch writes the images of its own runs and no others
    for (aero, ident), members in sw.batches.items():
        assert set(sw.batch_mirrors(aero, ident).values()) <= {r.name for r in members}
    unbatched = Sweeps(with_changes(default_config, {"batching": {"min_job_seconds": 0, "runs_per_job": 1}}))
    assert all(unbatched.run_file(r) == f"results/runs/{r.aero}/mirror/{r.name}.nc" for r in unbatched.mirrored)
    drawn = [r for r in lower if not sw.mirror_source(r).settle]
    assert drawn and all(r.settle for r in drawn)  # settle-stopped lower run, full-length twin (Fig. 6)
    with pytest.raises(ValueError, match="is simulated, not a mirror image"):
        sw.mirror_source(upper[next(iter(upper))])
    for changes, reason in (
            ({"sweeps": {"bifurcation": {"mirror_lower_branch": False}}}, "mirror_lower_branch is false"),
            ({"initial_state": {"h": 0.001}}, "nonzero h, h_dot or alpha_dot"),
            ({"k_alpha3": 10.0}, r"odd-index coefficients \(k_alpha3 != 0\)"),
            ({"lattice": {"camber": "NACA23012"}}, "cambered lattice")):
        off = Sweeps(with_changes(default_config, changes))
        assert off.mirrored == {} and re.search(reason, off.mirror_off), off.mirror_off
        assert all(off.run_file(r).count("/mirror/") == 0 for r in off.bifurcation_coarse)


def test_settled_runs_stop_early_but_those_figures_draw_keep_their_length(default_config):
    """The bifurcation, gust and stiffness runs stop once settled, except the time
    histories of Figs. 6, 11, 13-17, the twins and the dynamics runs; a run that two sweeps
    share is one run; a gust run may not stop before its gust has passed."""
    sw = Sweeps(default_config)
    figures = default_config["figures"]
    drawn = {r for r in sw.bifurcation_coarse if r.branch == 1 and r.U in figures["time_history_U"] + [figures["decay_U"]]}
    drawn |= set(sw.gust_case_runs)
    drawn |= {r for r in sw.stiffness_runs if r.U == figures["stiffness_history_U"]}
    twins = {r for pair in sw.twins.values() for r in pair}
    assert drawn and not any(r.settle for r in drawn | twins | set(sw.dynamics))
    assert drawn <= sw.full_length_runs
    others = [r for r in sw.bifurcation_coarse + sw.gust_runs + sw.stiffness_runs if r not in drawn | twins]
    assert {r.gust for r in drawn if r.U in sw.gust_cases} == {0.0} | set().union(*sw.gust_cases.values())
    assert others and all(r.settle for r in others)
    assert all(r.name.endswith("_settle") for r in others)
    # the gust reference at a jump-map speed is the coarse bifurcation run there: one run
    # (not at the long-run speeds, whose outcome runs are longer)
    coarse = {(r.U, r.branch): r for r in sw.bifurcation_coarse}
    for run in sw.gust_runs:
        if run.gust == 0 and run.U not in sw.gust_long_U:
            assert run == coarse[(run.U, 1)]
    gusted = next(r for r in others if r.gust > 0)
    numerics = sw.run_config(gusted).to_mapping()["numerics"]
    assert numerics["settle_stop"] and numerics["settle_min_time"] > default_config["gust"]["front_time"] + 3.0
    assert sw.run_config(coarse[(15.0, -1)]).to_mapping()["numerics"]["settle_min_time"] == 3.0
    # settle_stop: false keeps every run of that sweep full length
    full = Sweeps(with_changes(default_config, {"sweeps": {"gust": {"settle_stop": False}}}))
    assert not any(r.settle for r in full.gust_runs if r.gust > 0)


def test_the_readings_study_plans_each_reading_for_its_listed_models(quick, monkeypatch):
    monkeypatch.chdir(REPO)  # the readings file's path is relative to the workflow's folder, as in Snakemake
    parts = quick.sensitivity_parts()
    assert "results/analysis/sensitivity/strip/as-read.nc" in parts
    assert len(parts) == len(set(parts)) and all(p.split("/")[3] in quick.sensitivity["models"] for p in parts)


# ----------------------------------------------------------------------------- bad configs
BAD = {
    "an unknown key": ({"sweeps": {"bifurcation": {"t_ned": 20}}}, "unknown config key 'sweeps.bifurcation.t_ned'"),
    "an empty grid": ({"sweeps": {"stiffness": {"k_alpha2": []}}},
                      "config key 'sweeps.stiffness.k_alpha2': the grid is empty; valid: a non-empty list"),
    "a gust amplitude >= 1 (the solver's range, by $ref)": (
        {"sweeps": {"gust": {"cases": [{"U": 19.0, "amplitudes": [0.05, 1.0]}]}}},
        "config key 'sweeps.gust.cases[0].amplitudes[1]': 1.0 is out of range; valid: [0, 1)"),
    "a negative job price floor": ({"batching": {"min_job_seconds": -1.0}},
                                   "config key 'batching.min_job_seconds': -1.0 is out of range; valid: [0, 3600] s"),
    "a non-number": ({"sweeps": {"dynamics": {"t_end": "long"}}},
                     "config key 'sweeps.dynamics.t_end': 'long' is not a number; valid: (0, 100000] s"),
    "a run key out of range": ({"U": -3.0}, "config key 'U': -3.0 is out of range; valid: (0, 100] m s-1"),
    "an unknown top-level key": ({"sweep": {}}, "unknown config key 'sweep'; valid keys: run configuration U,"),
    "a figure speed off its sweep": ({"figures": {"decay_U": 99.0}},
                                     "config key 'figures.decay_U': 99 m/s is not a point of sweeps.bifurcation.U"),
    "a zero initial pitch": ({"initial_state": {"alpha": 0.0}}, "config key 'initial_state.alpha': 0 gives no branch"),
    "a continuation from a period-2 orbit": (
        {"sweeps": {"period_doubling": {"orbits": [{"U": 21.9, "low": 22.0, "high": 22.4, "returns": 2,
                                                    "continue_to": 24.0}]}}},
        "config key 'sweeps.period_doubling.orbits[0].continue_to': with returns 2; valid: only on a period-1 entry"),
    "a long gust run off the gust speeds": (
        {"sweeps": {"gust": {"long_runs": {"U": [19.5], "t_end": 600.0}}}},
        "config key 'sweeps.gust.long_runs.U': 19.5 m/s is not a speed of the gust cases or the jump map"),
    "long gust runs shorter than the others": (
        {"sweeps": {"gust": {"long_runs": {"U": [19.0], "t_end": 10.0}}}},
        "config key 'sweeps.gust.long_runs.t_end': 10 is out of range; valid: >= sweeps.gust.t_end = 20 s"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_config_names_the_key_and_the_valid_range(default_config, case):
    changes, message = BAD[case]
    with pytest.raises(ConfigError) as error:
        Sweeps(with_changes(default_config, changes))
    assert message in str(error.value)


def test_command_line_config_values_are_typed_again():
    """`--config 'lattice={n_chord: 8}'` reaches Snakemake as strings (YAML BaseLoader)."""
    config = {"lattice": {"n_chord": 4, "n_span": 14}, "U": 18.0}
    sweeps.retype_command_line_config(config, {"lattice": {"n_chord": "8"}, "U": 20.0})
    assert config == {"lattice": {"n_chord": 8, "n_span": 14}, "U": 18.0}


def test_the_calibrated_reading_is_a_valid_workflow_config():
    """config/calibrated.yaml with its workflow overlay is what `snakemake --configfile` of the
    two makes: valid, labelled for the side-by-side table, and its period-doubling brackets
    lie past the calibrated wing's Hopf speed (above the default's orbits)."""
    files = [*CONFIG_FILES, REPO / "config" / "calibrated.yaml", REPO / "config" / "calibrated-workflow.yaml"]
    calibrated = Sweeps(sweeps.load_config_files(files))
    default = Sweeps(sweeps.load_config_files(CONFIG_FILES))
    assert calibrated.wf["reproduction"]["label"] == "calibrated"
    assert calibrated.base.parameters.rho < default.base.parameters.rho
    for ours, theirs in zip(calibrated.period_doubling["orbits"], default.period_doubling["orbits"]):
        assert theirs["high"] < ours["low"] < ours["high"]
