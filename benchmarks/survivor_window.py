"""The lifetimes' survivor exponent against the Benettin window, from one run per survivor.

``python -m analysis lifetimes`` measures Benettin's exponent on the first ``--survivors``
runs whose own records stay aperiodic through the window (``analysis.wing.lifetimes``). This
script makes the same seed state and the same seeded start offsets (``--seed``, ``--spread``,
``--n-runs``: the offsets are drawn for all runs, the first ones are the survivors where their
records qualify, as at 22.5-24 m/s in the default), and runs each survivor's renormalised
twin once for ``--renormalisations`` renormalisations with every renormalisation kept as its
own segment. A shorter window of ``n`` renormalisations repeats the first ``n`` of them
exactly (the same reference, twin and renormalisations), so every shorter window is read off
the same record: the survivors' mean exponent over the first ``n``, and the standard error of
that mean from their spread, as ``analysis.response.lifetimes.survivor_lyapunov`` computes
them. The longest window reproduces the lifetimes job's own number.

    python benchmarks/survivor_window.py --U 22.5 23 --windows 30 40 50 60 100

Writes benchmarks/out/survivor_window.json.
"""

from __future__ import annotations

import argparse
import math
import resource

import numba
import numpy as np
from lifetimes_plan import write_out  # benchmarks/ is the script's own directory

from analysis.wing.chaos import wing_survivor_lyapunov
from solver import CoupledDynamics, Parameters


def cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--aero", choices=("strip", "uvlm"), default="uvlm")
    parser.add_argument("--U", nargs="+", type=float, default=[22.5, 23.0], help="m/s")
    parser.add_argument("--survivors", type=int, default=3)
    parser.add_argument("--n-runs", dest="n_runs", type=int, default=8, help="offsets drawn (the lifetimes' n_runs)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--spread", type=float, default=1e-3, help="m")
    parser.add_argument("--seed-time", dest="seed_time", type=float, default=10.0, help="s")
    parser.add_argument("--interval", type=float, default=0.1, help="s")
    parser.add_argument("--renormalisations", type=int, default=100, help="the longest window")
    parser.add_argument("--windows", nargs="+", type=int, default=[30, 40, 50, 60, 100],
                        help="renormalisations averaged, each read off the longest record")
    parser.add_argument("--initial-state", dest="initial_state", nargs=4, type=float, default=[0.0, 0.0, 0.01, 0.0],
                        metavar=("H", "H_DOT", "ALPHA", "ALPHA_DOT"), help="of the seed run (SI units)")
    parser.add_argument("--plunge-offset", dest="plunge_offset", type=float, default=1e-6, help="m")
    args = parser.parse_args()
    if not (args.survivors <= args.n_runs and max(args.windows) <= args.renormalisations):
        parser.error("need --survivors <= --n-runs and every --windows entry <= --renormalisations")
    numba.set_num_threads(1)
    params = Parameters().updated(["numerics.settle_stop=true"])
    results = {}
    for U in args.U:
        cpu = cpu_seconds()
        dynamics = CoupledDynamics(params, U=U, aero=args.aero)
        seed_state = dynamics.advance(dynamics.initial_state(args.initial_state),
                                      round(args.seed_time / dynamics.dt) * dynamics.dt)
        offsets = np.random.default_rng(args.seed).uniform(-args.spread, args.spread, args.n_runs)
        starts = [seed_state.perturb("h", float(o)) for o in offsets[:args.survivors]]
        result = wing_survivor_lyapunov(dynamics, starts, interval=args.interval,
                                        n_renormalisations=args.renormalisations,
                                        n_segments=args.renormalisations, plunge_offset=args.plunge_offset)
        spent = cpu_seconds() - cpu
        # each survivor's exponent of each renormalisation (1/s); a window's exponent is their mean
        per_step = np.array([e.segment_exponents for e in result.estimates])
        rows = []
        for n in sorted(args.windows):
            values = per_step[:, :n].mean(axis=1)
            se = float(np.std(values, ddof=1) / math.sqrt(values.size)) if values.size > 1 else math.nan
            mean = float(values.mean())
            rows.append({"renormalisations": n, "exponent": mean, "standard_error": se,
                         "positive_by_se": mean / se if se > 0 else math.nan, "survivors": values.tolist(),
                         "simulated_s": 2 * args.survivors * (10 + n) * args.interval})
        results[f"{U:g}"] = {"cpu_s": spent, "rows": rows}
        print(f"U = {U:g} m/s ({args.aero}): {spent:.0f} CPU s (seed and {args.survivors} survivors)", flush=True)
        for row in rows:
            print(f"  n = {row['renormalisations']:4d}: {row['exponent']:+.3f} +- {row['standard_error']:.3f} 1/s "
                  f"({row['positive_by_se']:.2f} SE); survivors {np.round(row['survivors'], 3).tolist()}", flush=True)
    write_out("survivor_window", {"args": vars(args), "results": results})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
