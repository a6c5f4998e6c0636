"""Which lifetimes plan (runs per speed, horizon) keeps each speed's verdict, from runs already made.

``python -m analysis lifetimes`` draws the start offsets of all ``n_runs`` runs at once from
``numpy.random.default_rng(seed).uniform``, which yields them in sequence: the first ``N``
offsets of a larger draw are those of a draw of ``N``. Each run is deterministic (the same
seed state, offset and solver), so the first ``N`` runs of a measured speed *are* the runs
of a plan with ``N`` runs and the same horizon: its escape times, its fit
(:func:`analysis.response.lifetimes.escape_rate_fit`), its verdict
(:func:`analysis.response.lifetimes.lifetime_kind`) and its survivors (the first
``survivors`` runs whose records last through the Benettin window) follow exactly, without a
run. A shorter horizon ``H`` is read off with one assumption: an escape at ``t`` is seen
only where ``t + lag <= H`` (the record must show the settled orbit for a while; ``--lag``
defaults to 13.2 s, the longest gap between an escape and the 40 s horizon among the
default's detected escapes, a period-3 orbit at 23.5 m/s), otherwise the run is censored at
``H``.

For each plan the script prints, per speed, the verdict, the escapes fitted, tau or its 95 %
lower bound, whether the survivors' exponent is measured on the same runs as in the measured
plan (then it is the same number), and the simulated seconds of the runs (the seed, each run
to ``min(t + lag, H)`` or ``H``) against the measured plan's.

``--write DIR --runs N`` (one plan, at the measured horizon) also writes each speed's
lifetimes dataset of that plan to ``DIR`` (the first ``N`` runs, their fit, and the survivors'
exponent where the plan's survivors are the measured ones: the same runs give the same
number), for ``python -m analysis lifetimes-table``; a speed whose plan would measure other
survivors is refused (that needs the runs).

    python benchmarks/lifetimes_plan.py results/analysis/lifetimes/lifetimes_U~*.nc
    python benchmarks/lifetimes_plan.py results/analysis/lifetimes/lifetimes_U~*.nc --runs 4 --horizons 40 \
        --write /tmp/plan4

Writes benchmarks/out/lifetimes_plan.json.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import xarray as xr

from analysis.response.lifetimes import escape_rate_fit, lifetime_dataset, lifetime_kind
from analysis.wing.lifetimes import survivor_attributes
from solver.io import json_safe, write_text

OUT = Path(__file__).resolve().parent / "out"


def write_out(name: str, record: dict) -> Path:
    """``record`` as benchmarks/out/NAME.json (NaN and numpy values made JSON-safe)."""
    OUT.mkdir(exist_ok=True)
    path = OUT / f"{name}.json"
    write_text(str(path), json.dumps(json_safe(record), indent=2) + "\n")
    print(f"wrote {path}")
    return path


def plan_row(times: np.ndarray, escaped: np.ndarray, *, n: int, horizon: float, measured_horizon: float, t0: float,
             lag: float, window: float, survivors: int, seed_time: float) -> dict:
    """One speed under a plan of ``n`` runs to ``horizon`` s, from the measured runs' records."""
    t, e = times[:n].astype(float), escaped[:n].astype(bool)
    if horizon < measured_horizon:
        seen = e & (t + lag <= horizon)
        t = np.where(seen, t, np.minimum(t, horizon))
        t[e & ~seen] = horizon
        e = seen
    fit = escape_rate_fit(t, e, t0=t0, horizon=float(horizon))
    kind, words = lifetime_kind(int(e.sum()), fit.events, n, horizon, t0, fit.lifetime, fit.lifetime_se,
                                fit.lifetime_lower_bound)
    chosen = [i for i in range(n) if t[i] >= window][:survivors]
    simulated = seed_time + float(np.sum(np.where(e, np.minimum(t + lag, horizon), t)))
    return {"kind": kind, "verdict": words, "events": fit.events, "escapes": int(e.sum()), "lifetime": fit.lifetime,
            "lifetime_se": fit.lifetime_se, "lower_bound": fit.lifetime_lower_bound, "survivors": chosen,
            "simulated_s": simulated}


def plan_dataset(ds: xr.Dataset, n: int) -> xr.Dataset:
    """The lifetimes dataset ``ds`` of a measured speed as the plan of its first ``n`` runs would
    have made it (the same horizon); ``ValueError`` where that plan's survivors are other runs."""
    times, escaped = ds["escape_time"].values[:n], ds["escaped"].values[:n].astype(bool)
    a = ds.attrs
    horizon = float(a["horizon"])
    fit = escape_rate_fit(times, escaped, t0=float(a["t0"]), horizon=max(horizon, float(times.max())))
    out = lifetime_dataset(times, escaped, fit, regimes=ds["final_regime"].values[:n])
    out["start_offset"] = ds["start_offset"].isel(run=slice(0, n)).assign_coords(run=out["run"])
    keep = {k: v for k, v in a.items() if not (k.startswith("fit") or k.startswith("survivor_"))}
    if "benettin_survivor" in ds:
        window = float(a["survivor_window_end"])
        candidates = [i for i in range(n) if times[i] >= window]
        chosen = candidates[:int(a["survivors"])]
        if chosen != np.flatnonzero(ds["benettin_survivor"].values).tolist() and chosen:
            raise ValueError(f"U = {float(ds['U']):g} m/s: the plan of {n} runs measures the survivors {chosen}, "
                             "not those measured: run it")
        out["benettin_survivor"] = ds["benettin_survivor"].isel(run=slice(0, n)).assign_coords(run=out["run"])
        keep.update(survivor_attributes(len(chosen), len(candidates), n, window, float(a["survivor_exponent"]),
                                        float(a["survivor_exponent_se"])))
    out.attrs.update({**keep, "n_runs": n, "history": f"{a.get('history', '')}; the first {n} runs, "
                      "by benchmarks/lifetimes_plan.py --write (the same runs as a plan of that many)"})
    return out.assign_coords(U=ds["U"])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", help="lifetimes datasets (python -m analysis lifetimes --out)")
    parser.add_argument("--runs", nargs="+", type=int, default=[3, 4, 5, 6, 8], help="plans' runs per speed")
    parser.add_argument("--horizons", nargs="+", type=float, default=[24.0, 32.0, 40.0], help="plans' horizons (s)")
    parser.add_argument("--lag", type=float, default=13.2, help="s an escape needs before the horizon to be seen")
    parser.add_argument("--write", metavar="DIR", help="write the plan's datasets here (one --runs, no --horizons "
                                                          "below the measured horizon)")
    args = parser.parse_args()
    if args.write:
        if len(args.runs) != 1:
            parser.error("--write takes one plan: give one --runs")
        out = Path(args.write)
        out.mkdir(parents=True, exist_ok=True)
        for path in args.files:
            plan_dataset(xr.open_dataset(path), args.runs[0]).to_netcdf(out / Path(path).name)
            print(f"wrote {out / Path(path).name}")
    speeds = {}
    for path in args.files:
        ds = xr.open_dataset(path)
        flags = ds["benettin_survivor"].values if "benettin_survivor" in ds else np.zeros(ds.sizes["run"])
        speeds[float(ds["U"])] = {"times": ds["escape_time"].values, "escaped": ds["escaped"].values.astype(bool),
                                  "n": int(ds.attrs["n_runs"]), "horizon": float(ds.attrs["horizon"]),
                                  "t0": float(ds.attrs["t0"]), "seed_time": float(ds.attrs["seed_time"]),
                                  "survivors": int(ds.attrs["survivors"]),
                                  "window": float(ds.attrs.get("survivor_window_end", np.inf)),
                                  "measured_survivors": np.flatnonzero(flags).tolist()}
    plans = []
    for n in args.runs:
        for horizon in args.horizons:
            rows = {}
            for U, s in sorted(speeds.items()):
                if n > s["n"] or horizon > s["horizon"]:
                    break
                row = plan_row(s["times"], s["escaped"], n=n, horizon=horizon, measured_horizon=s["horizon"],
                               t0=s["t0"], lag=args.lag, window=s["window"], survivors=s["survivors"],
                               seed_time=s["seed_time"])
                measured = plan_row(s["times"], s["escaped"], n=s["n"], horizon=s["horizon"],
                                    measured_horizon=s["horizon"], t0=s["t0"], lag=args.lag, window=s["window"],
                                    survivors=s["survivors"], seed_time=s["seed_time"])
                row["same_kind"] = row["kind"] == measured["kind"]
                row["same_survivors"] = row["survivors"] == s["measured_survivors"]
                row["measured_simulated_s"] = measured["simulated_s"]
                rows[f"{U:g}"] = row
            else:
                plans.append({"runs": n, "horizon": horizon, "exact": horizon == max(s["horizon"] for s in
                                                                                      speeds.values()),
                              "speeds": rows})
    for plan in plans:
        rows = plan["speeds"].values()
        cost = sum(r["simulated_s"] for r in rows) / sum(r["measured_simulated_s"] for r in rows)
        kept = all(r["same_kind"] for r in rows)
        print(f"N = {plan['runs']}, horizon {plan['horizon']:g} s ({'exact' if plan['exact'] else 'read off'}): "
              f"every kind kept: {kept}; runs' simulated time {100 * cost:.0f} % of the measured plan's")
        for U, r in plan["speeds"].items():
            figure = (f"tau > {r['lower_bound']:.3g} s" if r["events"] == 0 and r["escapes"] == 0 else
                      f"tau = {r['lifetime']:.3g} +- {r['lifetime_se']:.2g} s" if r["events"] else "")
            print(f"  {U:>5} m/s: {r['kind']:<17} {r['events']} escapes after t0; {figure}; survivors "
                  f"{r['survivors']}{' (the same runs)' if r['same_survivors'] else ''}")
    write_out("lifetimes_plan", {"args": vars(args), "plans": plans})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
