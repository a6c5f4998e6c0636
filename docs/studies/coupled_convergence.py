"""Coupled time-step convergence (issue 3 §5): the LCO at U = 24 m/s for dt_factor 1, 1/2, 1/4.

Lattice fixed (default 4 x 14). Writes docs/studies/coupled_convergence.json.
Run: python docs/studies/coupled_convergence.py [--t-end 20] [--set wake.shed_weight=0]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numba

from analysis import analyse_run
from solver import Parameters, simulate


def lco(dt_factor: float, t_end: float, U: float = 24.0, alpha0: float = 0.01, settings: tuple = ()) -> dict:
    params = Parameters().updated([*settings, f"numerics.dt_factor={dt_factor!r}"])
    start = time.perf_counter()
    ds = simulate(params, U=U, t_end=t_end, initial_state=[0.0, 0.0, alpha0, 0.0])
    wall = time.perf_counter() - start
    result = analyse_run(ds)
    amp = result.amplitudes
    return {"settings": list(settings),
            "alpha0": alpha0, "dt_factor": dt_factor, "dt": params.time_step(U), "steps": ds.sizes["time"], "wall_s": wall,
            "regime": result.classification.regime, "frequency": result.frequency,
            "alpha_amplitude": 0.5 * (amp["alpha_max"] - amp["alpha_min"]),
            "h_amplitude": 0.5 * (amp["h_max"] - amp["h_min"]), "mean_iterations": float(ds.corrector_iterations.mean())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=20.0)
    parser.add_argument("--factors", type=float, nargs="+", default=[1.0, 0.5, 0.25])
    parser.add_argument("--alpha0", type=float, default=0.01, help="initial pitch (rad)")
    parser.add_argument("--out", default="coupled_convergence.json")
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                        help="config overrides for every run, e.g. wake.shed_weight=0 (the explicit shedding)")
    args = parser.parse_args()
    numba.set_num_threads(1)
    rows = []
    for f in args.factors:
        rows.append(lco(f, args.t_end, alpha0=args.alpha0, settings=tuple(args.set)))
        print(rows[-1], flush=True)
    (Path(__file__).parent / args.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
