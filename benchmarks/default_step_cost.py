"""Cost of one simulated second of the coupled wing: the default against the second-order shedding at c/(4U).

Default: explicit shedding (wake.shed_weight 0), dt = c/(8U) (numerics.dt_factor 0.5), 10 free
and 160 kept rows, lumped far field. The option measured: trapezoidal shedding
(wake.shed_weight 0.5) at c/(4U) with 5 and 80 rows, the same wake lengths in chords (not
the default: docs/studies/first-look.md says why). Both at
24 m/s on the large LCO (from alpha0 = 0.3 rad, after the wake reached its kept length),
one thread, alternated ``--repeats`` times in one process; CPU time (time.process_time).

    python benchmarks/default_step_cost.py [--seconds 1.0] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numba

from solver import CoupledDynamics, Parameters

SECOND_ORDER = {"wake.shed_weight": 0.5, "numerics.dt_factor": 1.0, "wake.free_rows": 5, "wake.max_rows": 80}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per sample")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    numba.set_num_threads(1)
    cases = {"default": Parameters(), "second order": Parameters().updated(SECOND_ORDER)}
    states, dynamics = {}, {}
    for name, params in cases.items():
        dyn = dynamics[name] = CoupledDynamics(params, U=24.0)
        state = dyn.initial_state([0.0, 0.0, 0.3, 0.0])
        states[name] = dyn.advance(state, (params.wake.max_rows + 20) * dyn.dt)
    samples: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(args.repeats):
        for name, dyn in dynamics.items():
            n = round(args.seconds / dyn.dt)
            start = time.process_time()
            states[name] = dyn.advance(states[name], n * dyn.dt)
            samples[name].append(time.process_time() - start)
    for name, values in samples.items():
        dyn = dynamics[name]
        per_second = statistics.median(values) / args.seconds
        print(f"{name:12s} dt = {dyn.dt * 1e3:.4f} ms: {per_second:6.2f} CPU s per simulated second, "
              f"{per_second * dyn.dt * 1e3:.3f} ms per step")
    ratio = statistics.median(samples["default"]) / statistics.median(samples["second order"])
    print(f"default / second order: {ratio:.2f}")


if __name__ == "__main__":
    main()
