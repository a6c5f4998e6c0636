"""UVLM speed benchmark, our code and PteraSoftware 5.1 in one run.

The case: chord 0.27 m, span 1.3 m, 4 x 13 panels over the full span (odd, so no
mirror image), flat plate, U = 20 m/s, pitch 5 deg +- 2 deg at 5 Hz about the quarter
chord, dt = c / (4 U).

1. Ours with an untruncated free wake, 200 and 400 steps: wall time per step; on one
   thread also with the default lumped far field (``wake.lump_ratio``).
2. Ours with the default far-wake policy at 400 and 4000 steps, on one thread (as a
   sweep job runs).
3. Interaction throughput of our lattice kernel (and of our generic segment kernel) on
   the step-400 wake against a minimal direct-sum kernel (plain numba prange, singular
   Biot-Savart, no symmetry) timed on the same points and segments, with 2 threads and
   with 1.
4. PteraSoftware (its own venv, benchmarks/.venv-ptera) on the same case, as a
   subprocess of this script, so both codes see the same machine state.

Writes benchmarks/out/uvlm_speed.json. Run:
    python benchmarks/uvlm_speed.py [--skip-ptera] [--steps 400]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np

from solver.io import write_text
from solver.kernels import induced_velocity, lattice_segments, lattice_velocity
from solver.uvlm import Kinematics, RectangularWing, UnsteadyVLM, WakeSettings

HERE = Path(__file__).resolve().parent
OUT = HERE / "out"
C, SPAN, U = 0.27, 1.3, 20.0
DT = C / (4 * U)
OMEGA = 2 * math.pi * 5.0
#: The untruncated free wake with the exact far field (every row induces on every node).
EXACT_FREE = WakeSettings(free_rows=None, max_rows=None, lump_ratio=0.0)
#: The same wake with the schema's default lumped far field (solver.wake.far_field).
LUMPED_FREE = WakeSettings(free_rows=None, max_rows=None)


def kinematics(t: float) -> Kinematics:
    a0, a1 = math.radians(5), math.radians(2)
    return Kinematics(alpha=a0 + a1 * math.sin(OMEGA * t), alpha_dot=a1 * OMEGA * math.cos(OMEGA * t))


def run_ours(steps: int, wake: WakeSettings):
    wing = RectangularWing(C, SPAN, 4, 13, symmetric=False)
    vlm = UnsteadyVLM(wing, U=U, dt=DT, wake=wake)
    q_area = 0.5 * vlm.rho * U**2 * wing.area
    step_wall, cl = [], []
    for n in range(steps):
        t = n * DT
        start = time.perf_counter()
        sol = vlm.solve(t, kinematics(t))
        vlm.advance(sol)
        step_wall.append(time.perf_counter() - start)
        cl.append(sol.lift / q_area)
    return vlm, np.array(step_wall), np.array(cl)


def mean_last_cycle(cl: np.ndarray) -> float:
    t = np.arange(cl.size) * DT
    t0 = t[-1] - 0.2
    grid = np.linspace(t0, t[-1], 2001)
    return float(np.trapezoid(np.interp(grid, t, cl), grid) / 0.2)


@numba.njit(parallel=True, cache=True)
def _minimal(px, py, pz, ax, ay, az, bx, by, bz, g, ux, uy, uz):
    """Textbook direct sum: one point per parallel iteration, all segments in turn,
    scalar arithmetic, singular kernel, no symmetry. What a plain numba loop gets."""
    for i in numba.prange(px.size):
        vx = vy = vz = 0.0
        for s in range(g.size):
            r1x, r1y, r1z = px[i] - ax[s], py[i] - ay[s], pz[i] - az[s]
            r2x, r2y, r2z = px[i] - bx[s], py[i] - by[s], pz[i] - bz[s]
            cx = r1y * r2z - r1z * r2y
            cy = r1z * r2x - r1x * r2z
            cz = r1x * r2y - r1y * r2x
            c2 = cx * cx + cy * cy + cz * cz + 1e-30
            n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z) + 1e-30
            n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z) + 1e-30
            f = g[s] / (4 * math.pi) / c2 * ((bx[s] - ax[s]) * (r1x / n1 - r2x / n2)
                                             + (by[s] - ay[s]) * (r1y / n1 - r2y / n2)
                                             + (bz[s] - az[s]) * (r1z / n1 - r2z / n2))
            vx += f * cx
            vy += f * cy
            vz += f * cz
        ux[i], uy[i], uz[i] = vx, vy, vz


def throughput(vlm: UnsteadyVLM, repeats: int = 7):
    sol = vlm.solve(vlm.time, kinematics(vlm.time))
    nodes, gamma = vlm.wake.lattice(sol.placement.trailing_edge)
    all_nodes = np.concatenate((sol.placement.ring_nodes, nodes[1:]))
    all_gamma = np.concatenate((sol.gamma, gamma))
    a, b, g = lattice_segments(all_nodes, all_gamma, False)
    points = nodes.reshape(-1, 3)
    pairs = points.shape[0] * g.size
    soa = [np.ascontiguousarray(x.T) for x in (points, a, b)]
    out = np.empty_like(soa[0])

    def minimal():
        _minimal(*soa[0], *soa[1], *soa[2], g, *out)

    minimal()
    ours = lattice_velocity(points, all_nodes, all_gamma, vlm.core_radius, False)
    t_ours, t_generic, t_min = [], [], []
    for _ in range(repeats):
        s = time.perf_counter(); lattice_velocity(points, all_nodes, all_gamma, vlm.core_radius, False); t_ours.append(time.perf_counter() - s)
        s = time.perf_counter(); induced_velocity(points, a, b, g, vlm.core_radius, False); t_generic.append(time.perf_counter() - s)
        s = time.perf_counter(); minimal(); t_min.append(time.perf_counter() - s)
    out = out.T
    return {"points": points.shape[0], "segments": int(g.size), "pairs": pairs,
            "ours_pairs_per_s": pairs / float(np.median(t_ours)),
            "generic_kernel_pairs_per_s": pairs / float(np.median(t_generic)),
            "minimal_pairs_per_s": pairs / float(np.median(t_min)),
            "max_relative_difference": float(np.max(np.abs(ours - out)) / np.max(np.abs(out))),
            "threads": numba.get_num_threads()}


def per_step_summary(step_wall: np.ndarray, at=(50, 100, 200, 396)):
    return {str(k): float(np.median(step_wall[k - 2:k + 3])) for k in at if k + 3 <= step_wall.size}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--long-steps", type=int, default=4000)
    parser.add_argument("--skip-ptera", action="store_true")
    args = parser.parse_args()
    OUT.mkdir(exist_ok=True)
    run_ours(5, EXACT_FREE)  # compile / load the numba cache
    result = {"case": {"chord": C, "span": SPAN, "lattice": "4x13 full span", "U": U, "dt": DT,
                       "motion": "alpha = 5 + 2 sin(2 pi 5 t) deg about c/4"}, "machine": {"cpus": numba.config.NUMBA_NUM_THREADS}}
    for steps in (200, args.steps):
        vlm, wall, cl = run_ours(steps, EXACT_FREE)
        result[f"ours_free_{steps}"] = {"per_step_s": per_step_summary(wall), "total_s": float(wall.sum()),
                                        "step_wall_s": wall.tolist(), "mean_CL_last_cycle": mean_last_cycle(cl)}
        print(f"ours untruncated {steps}: total {wall.sum():.2f} s, per step {per_step_summary(wall)}", flush=True)
    result["throughput"] = throughput(vlm)
    print("throughput", result["throughput"], flush=True)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)  # PteraSoftware runs on one thread here (3/4 of a 2-thread pool)
    result["throughput_1_thread"] = throughput(vlm)
    _, wall, _ = run_ours(args.steps, EXACT_FREE)
    result[f"ours_free_{args.steps}_1_thread"] = {"per_step_s": per_step_summary(wall), "total_s": float(wall.sum())}
    print("ours untruncated, 1 thread", result[f"ours_free_{args.steps}_1_thread"], flush=True)
    _, wall, cl = run_ours(args.steps, LUMPED_FREE)
    result[f"ours_free_lumped_{args.steps}_1_thread"] = {
        "lump_ratio": LUMPED_FREE.lump_ratio, "per_step_s": per_step_summary(wall), "total_s": float(wall.sum()),
        "mean_CL_last_cycle": mean_last_cycle(cl)}
    print("ours untruncated, lumped far field, 1 thread", result[f"ours_free_lumped_{args.steps}_1_thread"], flush=True)
    numba.set_num_threads(threads)
    # The default policy as a sweep job runs it: one thread (one job per core).
    numba.set_num_threads(1)
    for steps in (args.steps, args.long_steps):
        _, wall, cl = run_ours(steps, WakeSettings())
        result[f"ours_default_{steps}"] = {"median_last_100_s": float(np.median(wall[-100:])),
                                           "median_steps_300_400_s": float(np.median(wall[300:400])),
                                           "total_s": float(wall.sum()), "mean_CL_last_cycle": mean_last_cycle(cl)}
        print(f"ours default policy {steps}: {result[f'ours_default_{steps}']}", flush=True)
    if not args.skip_ptera:
        python = HERE / ".venv-ptera" / "bin" / "python"
        for steps in (200, args.steps):
            path = OUT / f"ptera_{steps}.json"
            subprocess.run([str(python), str(HERE / "ptera_case.py"), "--steps", str(steps), "--out", str(path)],
                           check=True)
            peer = json.loads(path.read_text())
            result[f"ptera_{steps}"] = {"per_step_s": per_step_summary(np.array(peer["step_wall_s"])),
                                        "total_s": float(np.sum(peer["step_wall_s"])),
                                        "mean_CL_last_cycle": peer["mean_CL_last_cycle"]}
            print(f"ptera {steps}: {result[f'ptera_{steps}']}", flush=True)
    write_text(OUT / "uvlm_speed.json", json.dumps(result, indent=1))


if __name__ == "__main__":
    sys.exit(main())
