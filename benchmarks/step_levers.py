"""Each lever of the coupled UVLM step on its own: an A/B in one process.

One thread. Variants of the same coupled run (the default config at ``--speed``, from
``--alpha0``), each with one lever turned back to its earlier form, are stepped
round-robin, one step each in turn, so that every variant sees the same machine load;
the cost is the mean and the median thread CPU time per step over ``--steps`` steps
after ``--warm`` steps (at least the wake's cap, ``wake.max_rows`` + 40 steps), and each
ratio is against the variant with every lever on. A lever that changes the iteration
count is judged by the mean (what a run costs), the others by the median. The levers (``docs/studies/step-split.md``):

- ``first guess: modifier``: the corrector starts at the paper's modifier (Eq. 9)
  instead of the extrapolated fixed point (``solver.integrator``, ``first_guess``);
- ``lumping twice``: the far field is lumped again in the advance instead of reusing
  the step's first solve's lumped rows (``UnsteadyVLM._inducing_rows``);
- ``solve in NumPy``: the control points' flow and the loads as the NumPy operations
  they are compiled from (``uvlm._control_point_flow``, ``loads.wing_loads``);
- ``Hamming in NumPy``: the Hamming phase's predictor, guess, corrector and Eq. 12-13 as
  NumPy operations instead of their compiled loops (``solver.integrator``);
- ``all four back``: every lever in its earlier form.

The second to fourth give the same bits as every lever on (checked here: the variants'
states are compared after every round); the first changes the converged values below
the corrector tolerance. Writes ``benchmarks/out/step_levers.json``.

Run: ``python benchmarks/step_levers.py [--speed 27] [--alpha0 0.3] [--warm 1200] [--steps 600]``
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

# The tree this file is in, not an installed copy.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numba  # noqa: E402
import numpy as np  # noqa: E402

import solver.integrator as integrator_module  # noqa: E402
from solver import CoupledDynamics, Parameters, simulate  # noqa: E402
from solver.io import write_text  # noqa: E402
from solver.loads import integrate_loads, panel_pressure  # noqa: E402
from solver.uvlm import Solution, SolutionDiverged, UnsteadyVLM  # noqa: E402
from solver.wake import far_field  # noqa: E402

OUT = Path(__file__).resolve().parent / "out"
VARIANTS = ("every lever on", "first guess: modifier", "lumping twice", "solve in NumPy", "Hamming in NumPy",
            "all four back")


def _lumping_twice(self, nodes, gamma, block):
    """``UnsteadyVLM._inducing_rows`` without its cache: far_field at every call."""
    coarse_nodes, coarse_gamma = far_field(nodes, gamma, block[0], block[1], self.settings.lump_ratio)
    return coarse_nodes[1:], coarse_gamma


def _solve_in_numpy(self, t, kin, *, wake_velocity, placement, rate_interval=None):
    """``UnsteadyVLM.solve`` on the coupled path (explicit shedding), its flow and loads
    as NumPy operations and the two load functions."""
    pl = placement
    kinematic = self._free_stream(pl.control_points, t) - pl.body_velocity
    q = kinematic + wake_velocity
    rhs = -np.einsum("ijk,ijk->ij", q, pl.normals).ravel()
    gamma = self._solve_influence(rhs).reshape(self.gamma_previous.shape)
    interval = self.dt if rate_interval is None else float(rate_interval)
    dp = panel_pressure(gamma, self.gamma_previous, interval, q, pl.chord_tangent, pl.span_tangent,
                        self._chord_length, self._span_length, self.rho, self.symmetric, self.circulation_rate_factor)
    wash = (self._trailing_wash @ gamma.ravel()).reshape(gamma.shape) \
        + np.einsum("ijk,ijk->ij", wake_velocity, pl.normals)
    totals = integrate_loads(dp, gamma, self.gamma_previous, interval, wash, pl.normals, pl.body_z, self.wing.areas,
                             self._span_length, pl.force_points, pl.moment_point, self.rho, self.symmetric,
                             self.circulation_rate_factor)
    if not (np.all(np.isfinite(gamma)) and all(math.isfinite(v) for v in totals.values())):
        raise SolutionDiverged(self.step, t, "non-finite circulation or loads")
    return Solution(time=t, kinematics=kin, placement=pl, gamma=gamma, wake_velocity=wake_velocity, pressure=dp,
                    **totals)


def _numpy_first_guess(y, f, te, te_past, dt, extrapolate):
    predicted = y[3] + (4.0 * dt / 3.0) * (2.0 * f[0] - f[1] + 2.0 * f[2])
    if extrapolate:
        return predicted, integrator_module._extrapolated_guess(predicted, te, te_past)
    return predicted, predicted + integrator_module.MODIFIER_COEFFICIENT * te


def _numpy_corrector(y, f, f_new, trial, dt, tol):
    corrected = (9.0 * y[0] - y[2] + 3.0 * dt * (f_new + 2.0 * f[0] - f[1])) / 8.0
    change = np.abs(corrected - trial)
    return corrected, float(change.max()), bool(np.all(change < tol))


def _numpy_truncation_corrected(corrected, predicted):
    te_new = integrator_module.TRUNCATION_COEFFICIENT * (corrected - predicted)
    return te_new, corrected - te_new


_NUMPY_HAMMING = {"_hamming_first_guess": _numpy_first_guess, "_hamming_corrector": _numpy_corrector,
                  "_truncation_corrected": _numpy_truncation_corrected}


def _hamming_in_numpy(step):
    """``step`` with the integrator module's compiled Hamming functions swapped for their
    NumPy forms for the duration of the call (this variant's steps only)."""
    def numpy_step(history):
        compiled = {name: getattr(integrator_module, name) for name in _NUMPY_HAMMING}
        for name, function in _NUMPY_HAMMING.items():
            setattr(integrator_module, name, function)
        try:
            return step(history)
        finally:
            for name, function in compiled.items():
                setattr(integrator_module, name, function)
    return numpy_step


def variant(params: Parameters, U: float, name: str) -> CoupledDynamics:
    dyn = CoupledDynamics(params, U=U)
    vlm = dyn.aero.vlm
    if name in ("first guess: modifier", "all four back"):
        dyn.integrator.first_guess = "modifier"
    if name in ("lumping twice", "all four back"):
        vlm._inducing_rows = _lumping_twice.__get__(vlm, UnsteadyVLM)
    if name in ("solve in NumPy", "all four back"):
        vlm.solve = _solve_in_numpy.__get__(vlm, UnsteadyVLM)
    if name in ("Hamming in NumPy", "all four back"):
        dyn.integrator.step = _hamming_in_numpy(dyn.integrator.step)
    return dyn


def compare(params: Parameters, U: float, alpha0: float | None, steps: int, warm: int) -> dict:
    runs = {name: variant(params, U, name) for name in VARIANTS}
    x0 = None if alpha0 is None else [0.0, 0.0, alpha0, 0.0]
    histories = {name: dyn.initial_state(x0).history for name, dyn in runs.items()}
    warm = max(warm, params.wake.max_rows + 40)
    cpu = {name: [] for name in VARIANTS}
    iterations = {name: [] for name in VARIANTS}
    identical = {"lumping twice": True, "solve in NumPy": True, "Hamming in NumPy": True}
    for n in range(warm + steps):
        for name, dyn in runs.items():
            start = time.thread_time()
            histories[name], its = dyn.integrator.step(histories[name])
            if n >= warm:
                cpu[name].append(time.thread_time() - start)
                iterations[name].append(its)
        for name in identical:
            identical[name] &= bool(np.array_equal(histories[name].y, histories["every lever on"].y))
    # the mean is what a run costs; a median of a mix of 1- and 2-iteration steps is one or
    # the other, so it misses a change of the mix (the first guess's lever)
    mean = {name: float(np.mean(v)) for name, v in cpu.items()}
    median = {name: float(np.median(v)) for name, v in cpu.items()}
    return {"U": U, "alpha0": alpha0, "warm_steps": warm, "timed_steps": steps,
            "variants": {name: {"step_cpu_s_mean": mean[name], "step_cpu_s_median": median[name],
                                "mean_ratio_to_every_lever_on": mean[name] / mean["every lever on"],
                                "median_ratio_to_every_lever_on": median[name] / median["every lever on"],
                                "mean_corrector_iterations": float(np.mean(iterations[name]))}
                         for name in VARIANTS},
            "bit_identical_to_every_lever_on": identical}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speed", type=float, default=27.0, help="m/s (default 27)")
    parser.add_argument("--alpha0", type=float, help="initial pitch (rad; default: the config's initial state; "
                                                     "0.3 reaches the large LCO within a second)")
    parser.add_argument("--warm", type=int, default=1200,
                        help="steps before the timed ones (default 1200; at least wake.max_rows + 40)")
    parser.add_argument("--steps", type=int, default=600, help="timed steps per variant (default 600)")
    args = parser.parse_args()
    if args.steps < 1:
        parser.error(f"--steps must be an integer >= 1, got {args.steps}")
    if args.alpha0 is not None and not (math.isfinite(args.alpha0) and abs(args.alpha0) < 0.5):
        parser.error(f"--alpha0 must be a finite pitch in (-0.5, 0.5) rad, got {args.alpha0}")
    numba.set_num_threads(1)
    params = Parameters()
    simulate(params, U=args.speed, t_end=0.02)  # load the numba cache
    result = {"threads": 1, **compare(params, args.speed, args.alpha0, args.steps, args.warm)}
    OUT.mkdir(exist_ok=True)
    write_text(OUT / "step_levers.json", json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
