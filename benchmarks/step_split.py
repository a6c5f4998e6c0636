"""Where one coupled UVLM step's time goes, part by part.

One process, one thread (what a sweep job uses). A coupled run at each speed starts from
the config's initial state and steps until its wake has reached ``wake.max_rows`` (and
40 steps more); then ``--steps`` steps are taken with each part of the step timed where
it runs (thread CPU time of each call, summed per step; each timer adds about 1 us to
the step it measures). The figures are medians over the steps (s). Parts:

- per evaluation (a step makes ``corrector iterations + 1``): the placement of the
  lattice, the newest wake row's velocity at the control points, the flow and the
  no-penetration right-hand side there (``uvlm._control_point_flow``), the lattice solve
  (LAPACK getrs on the wing's factors), the loads (``loads.wing_loads``: pressures,
  downwash, totals), the rest of ``UnsteadyVLM.solve`` (the trailing legs' downwash
  product, the gust, the result) and the structure's right-hand side;
- once per step: the older rows' velocity at the control points (the lumping of the far
  field, ``solver.wake.far_field``, the kernel, and the rest of the call), and in ``UnsteadyVLM.advance`` the free
  nodes' induced velocity (the lumping and one kernel call on the wing, the exact rows and
  the lumped rows; the kernel's time is split between those two sets of rows in the ratio
  of their costs timed alone on the same points) and the rest of the advance (free
  stream, convection, shedding);
- the Python between the parts (the integrator, the model's wrappers): the step less the
  sum of the parts.

Also the corrector iterations per step of the timed window and the step's median cost by
iteration count. Writes ``benchmarks/out/step_split.json``.

Run: ``python benchmarks/step_split.py [--steps N] [--speeds 24 21] [--alpha0 RAD] [--first-guess modifier]``
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

# The tree this file is in, not an installed copy: the figures are this checkout's.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numba  # noqa: E402
import numpy as np  # noqa: E402

import solver.uvlm as uvlm_module  # noqa: E402
from solver import CoupledDynamics, Parameters, simulate  # noqa: E402
from solver.integrator import FIRST_GUESSES  # noqa: E402
from solver.io import write_text  # noqa: E402
from solver.uvlm import Kinematics  # noqa: E402

OUT = Path(__file__).resolve().parent / "out"
#: the parts, in the order of the module docstring
PARTS = ("placement", "newest_row_velocity", "control_point_flow", "lattice_solve", "loads", "solve_rest", "structure_rhs",
         "older_rows_lumping", "older_rows_kernel", "older_rows_rest", "free_nodes_lumping",
         "free_nodes_kernel_wing_and_exact_rows",
         "free_nodes_kernel_lumped_rows", "advance_rest", "python_between_parts")


class _Timers:
    """Thread CPU time of wrapped calls, summed per part, with the enclosing call's
    context (``advance``, ``older``) deciding which part a shared function's call is."""

    def __init__(self):
        self.totals: dict[str, float] = {}
        self.context: list[str] = []
        self.exact_fraction = 0.5  # of the free nodes' kernel time; set per step

    def add(self, name: str, seconds: float) -> None:
        self.totals[name] = self.totals.get(name, 0.0) + seconds

    def wrap(self, name: str, function, context: str | None = None):
        def timed(*args, **kwargs):
            if context is not None:
                self.context.append(context)
            start = time.thread_time()
            try:
                return function(*args, **kwargs)
            finally:
                self.add(name, time.thread_time() - start)
                if context is not None:
                    self.context.pop()
        return timed


def _kernel_ratio(vlm, placement) -> float:
    """The wing-and-exact-rows share of the free nodes' kernel cost, the two sets of rows
    timed alone (fastest of three) on the free nodes of the current wake."""
    nodes, gamma_w = vlm._wake_lattice(placement)
    first, last = vlm._target_blocks(nodes.shape[0])[0]
    lumped_nodes, lumped_gamma = uvlm_module.far_field(nodes, gamma_w, first, last, vlm.settings.lump_ratio)
    n_exact = last + 1  # node lines 0..last: never lumped
    wing_and_exact = (np.concatenate((placement.ring_nodes, lumped_nodes[1:n_exact]), axis=0),
                      np.concatenate((vlm.gamma_previous, lumped_gamma[:n_exact - 1]), axis=0))
    lumped = (lumped_nodes[n_exact - 1:], lumped_gamma[n_exact - 1:])
    points = nodes[first:last + 1]

    def fastest(lattice):
        best = np.inf
        for _ in range(3):
            start = time.thread_time()
            vlm._lattice_velocity(points, *lattice)
            best = min(best, time.thread_time() - start)
        return best

    exact, far = fastest(wing_and_exact), fastest(lumped)
    return exact / (exact + far)


def _instrument(dyn: CoupledDynamics, timers: _Timers) -> None:
    """Wrap the step's parts of ``dyn`` (its own objects; the module-level functions that
    ``solver.uvlm`` calls are wrapped in that module, for this process)."""
    vlm = dyn.aero.vlm
    lattice_velocity, wake_velocity = vlm._lattice_velocity, vlm.wake_velocity

    def kernel(points, nodes, gamma):
        where = timers.context[-1] if timers.context else ""
        start = time.thread_time()
        out = lattice_velocity(points, nodes, gamma)
        seconds = time.thread_time() - start
        if where == "advance":
            timers.add("free_nodes_kernel_wing_and_exact_rows", timers.exact_fraction * seconds)
            timers.add("free_nodes_kernel_lumped_rows", (1.0 - timers.exact_fraction) * seconds)
        elif where == "older":
            timers.add("older_rows_kernel", seconds)
        return out  # the newest row's kernel is timed with the rest of its call

    def rows_velocity(placement, rows="all"):
        if rows == "older":
            return timers.wrap("older_rows_whole", wake_velocity, "older")(placement, rows)
        return timers.wrap("newest_row_velocity", wake_velocity, "newest")(placement, rows)

    far_field = uvlm_module.far_field

    def lumping(*args):
        where = timers.context[-1] if timers.context else ""
        name = "free_nodes_lumping" if where == "advance" else "older_rows_lumping"
        return timers.wrap(name, far_field)(*args)

    vlm._lattice_velocity = kernel
    vlm.wake_velocity = rows_velocity
    vlm.placement = timers.wrap("placement", vlm.placement)
    vlm._solve_influence = timers.wrap("lattice_solve", vlm._solve_influence)
    vlm.solve = timers.wrap("solve_whole", vlm.solve, "solve")
    vlm.advance = timers.wrap("advance_whole", vlm.advance, "advance")
    uvlm_module.far_field = lumping
    uvlm_module._control_point_flow = timers.wrap("control_point_flow", uvlm_module._control_point_flow)
    uvlm_module.wing_loads = timers.wrap("loads", uvlm_module.wing_loads)
    dyn.structure.rhs = timers.wrap("structure_rhs", dyn.structure.rhs)


def split(params: Parameters, U: float, steps: int, alpha0: float | None, first_guess: str) -> dict:
    dyn = CoupledDynamics(params, U=U)
    dyn.integrator.first_guess = first_guess
    history = dyn.initial_state(None if alpha0 is None else [0.0, 0.0, alpha0, 0.0]).history
    for _ in range(params.wake.max_rows + 40):  # the wake at its cap, and settled
        history, _ = dyn.integrator.step(history)
    timers = _Timers()
    vlm, placement = dyn.aero.vlm, dyn.aero.vlm.placement  # before the timers wrap them
    _instrument(dyn, timers)
    samples: dict[str, list[float]] = {name: [] for name in ("step", *PARTS)}
    iterations = []
    for _ in range(steps):
        timers.exact_fraction = _kernel_ratio(vlm, placement(Kinematics(*(float(v) for v in history.y[0, :4]))))
        timers.totals = {}
        start = time.thread_time()
        history, its = dyn.integrator.step(history)
        step = time.thread_time() - start
        t = timers.totals
        t["solve_rest"] = t["solve_whole"] - t["control_point_flow"] - t["lattice_solve"] - t["loads"]
        t["older_rows_rest"] = t["older_rows_whole"] - t.get("older_rows_lumping", 0.0) - t.get("older_rows_kernel", 0.0)
        t["advance_rest"] = (t["advance_whole"] - t.get("free_nodes_lumping", 0.0) - t["free_nodes_kernel_wing_and_exact_rows"]
                             - t["free_nodes_kernel_lumped_rows"])
        t["python_between_parts"] = step - sum(t.get(name, 0.0) for name in PARTS if name != "python_between_parts")
        samples["step"].append(step)
        for name in PARTS:
            samples[name].append(t.get(name, 0.0))
        iterations.append(its)
    med = {name: float(np.median(v)) for name, v in samples.items()}
    its = np.array(iterations)
    step = np.array(samples["step"])
    return {
        "U": U, "dt": dyn.dt, "initial_alpha": alpha0, "first_guess": first_guess,
        "timed_steps": steps, "mean_corrector_iterations": float(its.mean()),
        "iterations_histogram": {int(k): int(n) for k, n in zip(*np.unique(its, return_counts=True))},
        "step_s_by_iterations": {int(k): float(np.median(step[its == k])) for k in np.unique(its)},
        "median_thread_cpu_s": med,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400, help="timed steps per speed (default 400)")
    parser.add_argument("--speeds", type=float, nargs="+", default=[24.0, 21.0], help="m/s (default 24 21)")
    parser.add_argument("--alpha0", type=float, help="initial pitch (rad; default: the config's initial state)")
    parser.add_argument("--first-guess", choices=FIRST_GUESSES, default="extrapolated",
                        help="the corrector's first guess (solver.integrator; default extrapolated)")
    args = parser.parse_args()
    if args.steps < 1:
        parser.error(f"--steps must be an integer >= 1, got {args.steps}")
    numba.set_num_threads(1)
    params = Parameters()
    simulate(params, U=args.speeds[0], t_end=0.02)  # load the numba cache
    if args.alpha0 is not None and not (math.isfinite(args.alpha0) and abs(args.alpha0) < 0.5):
        parser.error(f"--alpha0 must be a finite pitch in (-0.5, 0.5) rad, got {args.alpha0}")
    result = {"threads": 1, "speeds": [split(params, U, args.steps, args.alpha0, args.first_guess)
                                       for U in args.speeds]}
    OUT.mkdir(exist_ok=True)
    write_text(OUT / "step_split.json", json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
