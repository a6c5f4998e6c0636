"""The lumped far field of the frozen wake rows: cost and accuracy.

One process, one thread (what a sweep job uses):

1. Cost of one accepted coupled step (Hamming, strong coupling) at U = 24 m/s on the
   default lattice, wake at its full kept length, for each far-field candidate
   (``wake.lump_ratio``, ``wake.free_rows``) and the exact far field. The candidates are
   stepped round-robin, one step each in turn, so that every candidate sees the same
   machine load; the cost is the median thread CPU time per step over the last steps,
   and the ratio is against the exact far field of the same script.
2. Where the step's time goes, exact and chosen: the free nodes' induced velocity in
   ``UnsteadyVLM.advance``, the older rows' velocity at the control points (once per
   step, ``UVLMAero.solve``), the rest (corrector iterations, loads, Python).
3. Accuracy on the wake convergence study's LCO-like pitch-plunge (docs/studies/wake-convergence.md)
   at the final defaults (4 x 14, dt = c/(8U), 160 rows kept): max |C - C_exact| / max |C_exact|
   over the last two cycles of 2.5 s, against the exact far field, and against 640 rows
   kept (the study's stand-in for an untruncated wake).

Writes benchmarks/out/far_wake.json. Run: python benchmarks/far_wake.py [--steps N]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import replace
from pathlib import Path

import numba
import numpy as np

from solver import CoupledDynamics, Parameters, simulate
from solver.aero_uvlm import UVLMAero
from solver.io import write_text
from solver.parameters import WakeSettings
from solver.uvlm import RectangularWing, UnsteadyVLM, prescribed

OUT = Path(__file__).resolve().parent / "out"
U = 24.0
#: (name, free_rows, lump_ratio); "exact" is the far field without lumping (lump_ratio 0).
CANDIDATES = [("exact", 10, 0.0), ("lump 0.1", 10, 0.1), ("lump 0.2", 10, 0.2), ("lump 0.3", 10, 0.3),
              ("lump 0.5", 10, 0.5), ("5 free", 5, 0.0), ("2 free", 2, 0.0), ("0 free", 0, 0.0),
              ("5 free + lump 0.3", 5, 0.3)]
F_MOTION, C = 2.2, 0.27
OMEGA = 2 * math.pi * F_MOTION


def lco_like(t: float):
    return (0.01 + 0.01 * math.sin(OMEGA * t - 1.0), 0.01 * OMEGA * math.cos(OMEGA * t - 1.0),
            0.05 + 0.10 * math.sin(OMEGA * t), 0.10 * OMEGA * math.cos(OMEGA * t))


def with_wake(params: Parameters, free_rows: int, lump_ratio: float) -> Parameters:
    return replace(params, wake=WakeSettings(free_rows=free_rows, max_rows=params.wake.max_rows,
                                             core_radius_fraction=params.wake.core_radius_fraction,
                                             lump_ratio=lump_ratio))


def step_costs(params: Parameters, steps: int, warm: int) -> dict[str, float]:
    """Median thread CPU seconds per accepted coupled step, candidates round-robin."""
    runs = {}
    for name, free, ratio in CANDIDATES:
        p = with_wake(params, free, ratio)
        dyn = CoupledDynamics(p, U=U, aero=UVLMAero(p, U=U))
        runs[name] = [dyn, dyn.initial_state([0.0, 0.0, 0.01, 0.0]).history, []]
    for n in range(warm + steps):
        for run in runs.values():
            start = time.thread_time()
            run[1], _ = run[0].integrator.step(run[1])
            if n >= warm:
                run[2].append(time.thread_time() - start)
    return {name: float(np.median(run[2])) for name, run in runs.items()}


def breakdown(params: Parameters, steps: int, warm: int) -> dict[str, float]:
    """Median thread CPU seconds per step of the parts named in the module docstring."""
    parts = {"advance_induced": 0.0, "control_points_older": 0.0}
    in_advance = [False]
    lattice_velocity, wake_velocity, advance = (UnsteadyVLM._lattice_velocity, UnsteadyVLM.wake_velocity,
                                                UnsteadyVLM.advance)

    def timed_lattice_velocity(self, *args):
        start = time.thread_time()
        out = lattice_velocity(self, *args)
        if in_advance[0]:
            parts["advance_induced"] += time.thread_time() - start
        return out

    def timed_wake_velocity(self, placement, rows="all"):
        start = time.thread_time()
        out = wake_velocity(self, placement, rows)
        if rows == "older":
            parts["control_points_older"] += time.thread_time() - start
        return out

    def flagged_advance(self, solution):
        in_advance[0] = True
        try:
            advance(self, solution)
        finally:
            in_advance[0] = False

    dyn = CoupledDynamics(params, U=U, aero=UVLMAero(params, U=U))
    dyn.aero.vlm._lattice_velocity = timed_lattice_velocity.__get__(dyn.aero.vlm)
    dyn.aero.vlm.wake_velocity = timed_wake_velocity.__get__(dyn.aero.vlm)
    dyn.aero.vlm.advance = flagged_advance.__get__(dyn.aero.vlm)
    history = dyn.initial_state([0.0, 0.0, 0.01, 0.0]).history
    samples: dict[str, list[float]] = {"step": [], **{k: [] for k in parts}}
    for n in range(warm + steps):
        for k in parts:
            parts[k] = 0.0
        start = time.thread_time()
        history, _ = dyn.integrator.step(history)
        if n >= warm:
            samples["step"].append(time.thread_time() - start)
            for k in parts:
                samples[k].append(parts[k])
    med = {k: float(np.median(v)) for k, v in samples.items()}
    med["rest"] = med["step"] - med["advance_induced"] - med["control_points_older"]
    return med


def accuracy(params: Parameters) -> dict[str, dict[str, float]]:
    wing = RectangularWing(params.chord, params.span, params.lattice.n_chord, params.lattice.n_span)
    dt = params.time_step(U)
    t_end = 2.5
    tail = slice(int(round((t_end - 2 / F_MOTION) / dt)), None)

    def run(free: int, rows: int, ratio: float):
        ds = prescribed(wing, lco_like, U, dt, t_end, pivot=0.35 * C, free_rows=free, max_rows=rows,
                        lump_ratio=ratio)
        return {k: ds[k].values[tail] for k in ("CL", "CM")}

    def err(a, b, k):
        return float(np.max(np.abs(a[k] - b[k])) / np.max(np.abs(b[k])))

    long = run(10, 640, 0.0)
    exact = run(10, params.wake.max_rows, 0.0)
    out = {}
    for name, free, ratio in CANDIDATES:
        res = exact if name == "exact" else run(free, params.wake.max_rows, ratio)
        out[name] = {"CL_vs_exact": err(res, exact, "CL"), "CM_vs_exact": err(res, exact, "CM"),
                     "CL_vs_640_rows": err(res, long, "CL"), "CM_vs_640_rows": err(res, long, "CM")}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="timed steps per candidate (default 300)")
    args = parser.parse_args()
    numba.set_num_threads(1)
    params = Parameters()
    simulate(params, U=U, t_end=0.02)  # load the numba cache
    warm = params.wake.max_rows + 40  # wake at its full kept length
    cpu0 = time.process_time()
    costs = step_costs(params, args.steps, warm)
    chosen = params.wake.lump_ratio
    parts = {"exact": breakdown(with_wake(params, params.wake.free_rows, 0.0), args.steps, warm),
             f"default (lump_ratio {chosen})": breakdown(params, args.steps, warm)}
    acc = accuracy(params)
    result = {
        "threads": 1, "U": U, "dt": params.time_step(U), "lattice": params.lattice.to_mapping(),
        "wake_default": params.wake.to_mapping(),
        "candidates": [{"name": n, "free_rows": f, "lump_ratio": r, "step_cpu_s": costs[n],
                        "ratio_to_exact": costs[n] / costs["exact"], **acc[n]} for n, f, r in CANDIDATES],
        "breakdown_cpu_s": parts, "cpu_s": time.process_time() - cpu0,
    }
    OUT.mkdir(exist_ok=True)
    write_text(OUT / "far_wake.json", json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
