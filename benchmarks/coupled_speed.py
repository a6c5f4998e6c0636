"""Coupled-step cost, measured in one process on one thread.

1. One UVLM step (solve + advance) on the default lattice and wake policy, with the
   wake at its full kept length (after 400 steps of the LCO-like motion).
2. One accepted coupled step (Hamming, strong coupling) at U = 24 m/s on the same
   lattice and policy, wake at full length: median over 400 steps, with the corrector
   iteration count, and the cost split by corrector iteration count.
3. The wall time of a 20 s run at U = 24 m/s.
4. The default sweep estimate: 1e6 steps on 2 cores.

Writes benchmarks/out/coupled_speed.json. Run: python benchmarks/coupled_speed.py

``--run-only SECONDS`` times one run of that length alone and prints its milliseconds per
step: the number to compare between two checkouts of the project, run alternately in each
(a code change's A/B; docs/studies/levers.md, "the per-solve overhead, compiled").
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

# The tree this file is in, not an installed copy: an A/B of two checkouts times each one's code.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numba  # noqa: E402
import numpy as np  # noqa: E402

from solver import CoupledDynamics, Parameters, simulate  # noqa: E402
from solver.aero_uvlm import UVLMAero, wing_from  # noqa: E402
from solver.io import write_text  # noqa: E402
from solver.uvlm import Kinematics, UnsteadyVLM  # noqa: E402

OUT = Path(__file__).resolve().parent / "out"
U = 24.0


def uvlm_step_cost(params: Parameters, steps: int = 600) -> float:
    wing = wing_from(params)
    vlm = UnsteadyVLM(wing, U=U, dt=params.time_step(U), rho=params.rho, pivot=params.x_ea,
                      wake=params.wake)
    omega = 2 * math.pi * 3.2
    walls = []
    for n in range(steps):
        t = n * vlm.dt
        kin = Kinematics(0.01 * math.sin(omega * t), 0.01 * omega * math.cos(omega * t),
                         0.25 * math.sin(omega * t), 0.25 * omega * math.cos(omega * t))
        start = time.perf_counter()
        vlm.advance(vlm.solve(t, kin))
        walls.append(time.perf_counter() - start)
    return float(np.median(walls[-200:]))


def coupled_step_cost(params: Parameters, steps: int = 600):
    dyn = CoupledDynamics(params, U=U, aero=UVLMAero(params, U=U))
    history = dyn.initial_state([0.0, 0.0, 0.01, 0.0]).history  # sets up the model too
    walls, iterations = [], []
    for _ in range(steps):
        start = time.perf_counter()
        history, its = dyn.integrator.step(history)  # what simulate() does per step
        walls.append(time.perf_counter() - start)
        iterations.append(its)
    walls, iterations = np.array(walls[-200:]), np.array(iterations[-200:])
    by_count = {int(k): float(np.median(walls[iterations == k])) for k in np.unique(iterations)}
    return float(np.median(walls)), float(iterations.mean()), by_count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run-only", type=float, metavar="SECONDS",
                        help="time one coupled run of SECONDS at 24 m/s alone; print ms per step")
    args = parser.parse_args()
    if args.run_only is not None and not (math.isfinite(args.run_only) and args.run_only > 0):
        parser.error(f"--run-only must be a finite time > 0 s, got {args.run_only}")
    numba.set_num_threads(1)
    params = Parameters()
    simulate(params, U=U, t_end=0.02)  # load the numba cache
    if args.run_only is not None:
        start = time.perf_counter()
        ds = simulate(params, U=U, t_end=args.run_only)
        wall = time.perf_counter() - start
        print(f"{args.run_only:g} s run at {U:g} m/s: {ds.sizes['time']} steps, {wall:.3f} s, "
              f"{1e3 * wall / ds.sizes['time']:.3f} ms per step ({ds.attrs['status']})")
        return
    uvlm = uvlm_step_cost(params)
    coupled, iterations, by_count = coupled_step_cost(params)
    start = time.perf_counter()
    ds = simulate(params, U=U, t_end=20.0)
    run_20s = time.perf_counter() - start
    result = {
        "threads": 1, "U": U, "dt": params.time_step(U), "lattice": params.lattice.to_mapping(),
        "wake": params.wake.to_mapping(), "uvlm_step_s": uvlm, "coupled_step_s": coupled,
        "ratio": coupled / uvlm, "mean_corrector_iterations": iterations,
        "coupled_step_s_by_iterations": by_count, "run_20s_wall_s": run_20s, "run_20s_steps": ds.sizes["time"],
        "run_20s_status": ds.attrs["status"],
        "sweep_1e6_steps_on_2_cores_min": 1e6 * coupled / 2 / 60,
    }
    OUT.mkdir(exist_ok=True)
    write_text(OUT / "coupled_speed.json", json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
