"""PteraSoftware 5.1 half of the issue-2 §5 speed benchmark (the peer code).

Runs the benchmark case with PteraSoftware's unsteady ring vortex lattice solver and a
free, untruncated wake, and writes a JSON record of the per-step wall time, the wake
size, and CL(t). It must be run by the benchmark's own interpreter, never by the
project's, because the project never imports ``pterasoftware``::

    benchmarks/.venv-ptera/bin/python benchmarks/ptera_case.py --steps 400 \
        --out benchmarks/out/ptera_400.json

The case: a rectangular flat-plate wing, chord 0.27 m, span 1.3 m (full
span, no symmetry plane), 4 chordwise x 13 spanwise uniform panels, U = 20 m/s,
rho = 1.225 kg/m^3, pitching alpha(t) = 5 deg + 2 deg sin(2 pi 5 t) about the quarter
chord, dt = c / (4 U) = 0.003375 s.

How the case maps onto PteraSoftware (checked against its 5.1.0 source):

* Airfoil. Ptera meshes the mean camber line of its airfoil, not the thick section, so
  its lattice is a thin surface like ours. ``Airfoil("NACA0012")`` is generated
  analytically and its mean camber line is exactly z = 0, i.e. a flat plate; the
  thickness plays no part in the solution. The script asserts the mesh is flat.
* Span. A non-symmetric (type 1) Wing whose root cross section sits at y = -span/2 and
  whose tip cross section is span away, with 13 spanwise panels. Ptera's symmetric
  option would mirror a half wing and so needs an even panel count; 13 is odd, and a
  full-span lattice is what the issue's ``n_span`` means anyway.
* Motion. Pitch is a WingMovement oscillation of the Wing's y angle
  (``angles_Gs_to_Wn_ixyz[1]``): base 5 deg, amplitude 2 deg, period 0.2 s, "sine"
  spacing, phase 0, rotated about ``rotationPointOffset_Gs_Ler = (c/4, 0, 0)``, i.e.
  the quarter-chord line. The freestream (OperatingPoint alpha = 0) is fixed, so the
  pitch rate enters through the panels' motion velocities, as it does in our solver.
* Time step. ``Movement(delta_time=c/(4U))`` uses the value as given (Ptera only
  estimates dt when delta_time is None or "optimize").
* Lift. ``CL = -forceCoefficients_W[2]``: the wind-axes force normal to the freestream,
  made non-dimensional with q = rho U^2 / 2 and ``s_ref = c * span`` (set explicitly).
  Ptera's force is Kutta-Joukowski on every ring leg with the local velocity, plus the
  unsteady term rho * (Gamma_now - Gamma_last) * area * n / dt. At step 0 Gamma_last is
  zero, so step 0 is an impulsive start and carries a large added-mass spike.

Timing. ``TimedSolver`` subclasses Ptera's solver and wraps two of the methods its run
loop calls once per step (``_initialize_step_vortices`` at the top of the step,
``_populate_next_airplanes_wake`` at the bottom). ``step_wall_s[i]`` is the wall time
from the end of step i's ``_initialize_step_vortices`` to the end of its wake shedding:
the influence matrices, the solve, the loads and the free-wake convection. Ptera builds
the bound geometry of every step up front inside step 0's
``_initialize_step_vortices``; that one-off cost is reported separately
(``upfront_bound_geometry_s``), as is the problem construction. Numba compilation is
excluded by a short warm-up run in the same process before the timed run (Ptera's
kernels are also ``cache=True``, so later processes load them from disk).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class BenchmarkCase:
    """Parameters of the issue-2 §5 benchmark case (SI units, angles in degrees)."""

    chord_m: float = 0.27
    span_m: float = 1.3
    n_chord: int = 4
    n_span: int = 13
    spacing: str = "uniform"
    camber: str = "flat (Ptera Airfoil NACA0012: its mean camber line is z = 0)"
    symmetric: bool = False
    freestream_speed_m_per_s: float = 20.0
    density_kg_per_m3: float = 1.225
    mean_pitch_deg: float = 5.0
    pitch_amplitude_deg: float = 2.0
    pitch_frequency_hz: float = 5.0
    pitch_axis_fraction_of_chord: float = 0.25
    wake: str = "free, untruncated (prescribed_wake=False, max_wake_rows=None)"

    @property
    def time_step_s(self) -> float:
        """dt = c / (4 U), in s: one wake row per quarter chord of travel."""
        return self.chord_m / (4.0 * self.freestream_speed_m_per_s)

    @property
    def pitch_period_s(self) -> float:
        """One pitching cycle, in s."""
        return 1.0 / self.pitch_frequency_hz


def parse_arguments(argv: list[str] | None = None) -> argparse.Namespace:
    """Read the command line; bad values raise before any work."""
    parser = argparse.ArgumentParser(
        description=(
            "Run the issue-2 §5 benchmark case with PteraSoftware's unsteady ring "
            "vortex lattice solver (free, untruncated wake) and write per-step wall "
            "times and CL(t) to JSON."
        )
    )
    parser.add_argument(
        "--steps", type=int, required=True, help="number of time steps N (>= 2)"
    )
    parser.add_argument("--out", type=Path, required=True, help="output JSON path")
    parser.add_argument(
        "--warmup-steps",
        type=int,
        default=5,
        help="steps of the untimed warm-up run that compiles Numba (>= 2; default 5)",
    )
    parser.add_argument(
        "--numba-threads",
        type=int,
        default=None,
        help=(
            "size of Numba's thread pool (sets NUMBA_NUM_THREADS before import); "
            "default: Numba's own default, i.e. the number of CPUs"
        ),
    )
    arguments = parser.parse_args(argv)
    if arguments.steps < 2:
        raise ValueError(f"--steps must be an integer >= 2, got {arguments.steps}")
    if arguments.warmup_steps < 2:
        raise ValueError(
            f"--warmup-steps must be an integer >= 2, got {arguments.warmup_steps}"
        )
    if arguments.numba_threads is not None and arguments.numba_threads < 1:
        raise ValueError(
            f"--numba-threads must be an integer >= 1, got {arguments.numba_threads}"
        )
    return arguments


def build_problem(case: BenchmarkCase, num_steps: int) -> Any:
    """Build Ptera's UnsteadyProblem for the case (see the module docstring)."""
    import pterasoftware as ps

    airfoil = ps.geometry.airfoil.Airfoil(name="NACA0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=case.n_span,
        chord=case.chord_m,
        Lp_Wcsp_Lpp=(0.0, 0.0, 0.0),
        spanwise_spacing=case.spacing,
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=None,
        chord=case.chord_m,
        Lp_Wcsp_Lpp=(0.0, case.span_m, 0.0),
        spanwise_spacing=None,
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        name="benchmark wing",
        # The root leading edge sits at y = -span/2 so the full span is centred on y=0.
        Ler_Gs_Cgs=(0.0, -case.span_m / 2.0, 0.0),
        angles_Gs_to_Wn_ixyz=(0.0, case.mean_pitch_deg, 0.0),
        symmetric=False,
        num_chordwise_panels=case.n_chord,
        chordwise_spacing=case.spacing,
    )
    airplane = ps.geometry.airplane.Airplane(
        wings=[wing],
        name="benchmark",
        Cg_GP1_CgP1=(0.0, 0.0, 0.0),
        # Reference values set explicitly so they cannot follow the projected area
        # of a pitched wing.
        s_ref=case.chord_m * case.span_m,
        c_ref=case.chord_m,
        b_ref=case.span_m,
    )
    operating_point = ps.operating_point.OperatingPoint(
        rho=case.density_kg_per_m3,
        vCg__E=case.freestream_speed_m_per_s,
        alpha=0.0,
        beta=0.0,
    )
    wing_movement = ps.movements.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=[
            ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                base_wing_cross_section=root
            ),
            ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                base_wing_cross_section=tip
            ),
        ],
        ampAngles_Gs_to_Wn_ixyz=(0.0, case.pitch_amplitude_deg, 0.0),
        periodAngles_Gs_to_Wn_ixyz=(0.0, case.pitch_period_s, 0.0),
        spacingAngles_Gs_to_Wn_ixyz=("sine", "sine", "sine"),
        phaseAngles_Gs_to_Wn_ixyz=(0.0, 0.0, 0.0),
        rotationPointOffset_Gs_Ler=(
            case.pitch_axis_fraction_of_chord * case.chord_m,
            0.0,
            0.0,
        ),
    )
    operating_point_movement = (
        ps.movements.operating_point_movement.OperatingPointMovement(
            base_operating_point=operating_point
        )
    )
    movement = ps.movements.movement.Movement(
        airplane_movements=[
            ps.movements.airplane_movement.AirplaneMovement(
                base_airplane=airplane, wing_movements=[wing_movement]
            )
        ],
        operating_point_movement=operating_point_movement,
        delta_time=case.time_step_s,
        num_steps=num_steps,
        max_wake_rows=None,
    )
    return ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)


def check_geometry(problem: Any, case: BenchmarkCase) -> dict[str, float]:
    """Assert Ptera's mesh is the intended flat, full-span, quarter-chord-pitched plate.

    Returns the measured pitch angle (deg) and quarter-chord position of step 0 and
    of the step a quarter period later, which the JSON records.
    """
    import numpy as np

    def corners(step: int) -> tuple[Any, Any, Any]:
        wing = problem.steady_problems[step].airplanes[0].wings[0]
        panels = wing.panels
        front = np.array([[p.Flpp_G_Cg for p in row] for row in panels])
        back = np.array([[p.Blpp_G_Cg for p in row] for row in panels])
        right = np.array([p.Frpp_G_Cg for p in panels[0]])
        return front, back, right

    front, back, right = corners(0)
    if front.shape[:2] != (case.n_chord, case.n_span):
        raise RuntimeError(f"unexpected panel grid {front.shape[:2]}")
    y_all = np.concatenate([front[..., 1].ravel(), back[..., 1].ravel(), right[:, 1]])
    if not np.isclose(y_all.max() - y_all.min(), case.span_m, rtol=1e-12):
        raise RuntimeError(f"span is {y_all.max() - y_all.min()} m, not {case.span_m}")
    if not np.isclose(y_all.max() + y_all.min(), 0.0, atol=1e-12):
        raise RuntimeError("the wing is not centred on y = 0")

    def pitch_and_axis(step: int) -> tuple[float, float, float]:
        f, b, _ = corners(step)
        leading = f[0, 0]
        trailing = b[-1, 0]
        # Geometry axes: x aft, z up; nose-up pitch puts the trailing edge below.
        angle = math.degrees(
            math.atan2(leading[2] - trailing[2], trailing[0] - leading[0])
        )
        quarter = leading + case.pitch_axis_fraction_of_chord * (trailing - leading)
        # Flatness: every chordwise node of the first strip lies on the chord line.
        strip = np.concatenate([f[:, 0], b[-1:, 0]])
        chord_direction = (trailing - leading) / np.linalg.norm(trailing - leading)
        offsets = strip - leading
        off_line = offsets - np.outer(offsets @ chord_direction, chord_direction)
        if np.max(np.abs(off_line)) > 1e-12:
            raise RuntimeError("Ptera's mesh is not a flat plate")
        return angle, float(quarter[0]), float(quarter[2])

    angle0, x0, z0 = pitch_and_axis(0)
    # A quarter period after the start the pitch is near its maximum; shorter runs
    # check their last step instead.
    quarter_step = min(
        int(round(case.pitch_period_s / 4.0 / case.time_step_s)),
        len(problem.steady_problems) - 1,
    )
    angle1, x1, z1 = pitch_and_axis(quarter_step)
    expected1 = case.mean_pitch_deg + case.pitch_amplitude_deg * math.sin(
        2.0 * math.pi * case.pitch_frequency_hz * quarter_step * case.time_step_s
    )
    if not (
        math.isclose(angle0, case.mean_pitch_deg, abs_tol=1e-9)
        and math.isclose(angle1, expected1, abs_tol=1e-9)
    ):
        raise RuntimeError(
            f"pitch angles {angle0}, {angle1} deg; expected 5, {expected1}"
        )
    if not (
        math.isclose(x0, x1, abs_tol=1e-12) and math.isclose(z0, z1, abs_tol=1e-12)
    ):
        raise RuntimeError("the pitch axis is not the quarter chord")
    return {
        "pitch_deg_step0": angle0,
        "pitch_deg_at_check_step": angle1,
        "check_step": quarter_step,
        "quarter_chord_x_m": x0,
        "quarter_chord_z_m": z0,
    }


def make_timed_solver_class() -> type:
    """Subclass Ptera's solver so that each step of its run loop is timed."""
    from pterasoftware import unsteady_ring_vortex_lattice_method as urvlm

    class TimedSolver(urvlm.UnsteadyRingVortexLatticeMethodSolver):
        """Records perf_counter stamps at the top and bottom of every step."""

        def __init__(self, unsteady_problem: Any) -> None:
            super().__init__(unsteady_problem)
            self.step_started_s: list[float] = []
            self.step_geometry_ready_s: list[float] = []
            self.step_finished_s: list[float] = []

        def _initialize_step_vortices(self, step: int) -> None:
            self.step_started_s.append(time.perf_counter())
            super()._initialize_step_vortices(step)
            self.step_geometry_ready_s.append(time.perf_counter())

        def _populate_next_airplanes_wake(self) -> None:
            super()._populate_next_airplanes_wake()
            self.step_finished_s.append(time.perf_counter())

    return TimedSolver


def mean_over_last_period(
    times: list[float], values: list[float], period: float
) -> float:
    """Time average of a sampled signal over one period ending at its last sample.

    Trapezoidal rule on the samples, with the value at the window's start found by
    linear interpolation, because a period is not a whole number of steps
    (0.2 s / 0.003375 s = 59.26).
    """
    import numpy as np

    t = np.asarray(times)
    v = np.asarray(values)
    start = t[-1] - period
    if start < t[0]:
        raise ValueError(
            f"the run ({t[-1] - t[0]} s) is shorter than one period ({period} s)"
        )
    inside = t > start
    window_t = np.concatenate([[start], t[inside]])
    window_v = np.concatenate([[np.interp(start, t, v)], v[inside]])
    return float(np.trapezoid(window_v, window_t) / period)


def run_case(case: BenchmarkCase, num_steps: int) -> dict[str, Any]:
    """Build, run and time one Ptera simulation of num_steps steps."""
    solver_class = make_timed_solver_class()
    build_start = time.perf_counter()
    problem = build_problem(case, num_steps)
    build_s = time.perf_counter() - build_start
    solver = solver_class(problem)
    run_start = time.perf_counter()
    solver.run(prescribed_wake=False, calculate_streamlines=False, show_progress=False)
    run_s = time.perf_counter() - run_start

    if not (len(solver.step_started_s) == len(solver.step_finished_s) == num_steps):
        raise RuntimeError("the step hooks did not fire once per step")
    step_wall_s = [
        finished - ready
        for ready, finished in zip(solver.step_geometry_ready_s, solver.step_finished_s)
    ]
    cl = []
    for step in range(num_steps):
        coefficients = problem.steady_problems[step].airplanes[0].forceCoefficients_W
        cl.append(float(-coefficients[2]))
    if not all(math.isfinite(value) for value in cl):
        raise RuntimeError("Ptera returned a non-finite CL")
    return {
        "problem": problem,
        "solver": solver,
        "build_s": build_s,
        "run_s": run_s,
        "upfront_bound_geometry_s": (
            solver.step_geometry_ready_s[0] - solver.step_started_s[0]
        ),
        "step_wall_s": step_wall_s,
        "wake_rows": [n // case.n_span for n in solver.list_num_wake_vortices],
        "CL": cl,
    }


def write_json_atomically(path: Path, record: dict[str, Any]) -> None:
    """Write JSON to a temporary file beside path, then rename it over path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(descriptor, "w") as handle:
        json.dump(record, handle, indent=1)
        handle.write("\n")
    os.replace(temporary, path)


def main(argv: list[str] | None = None) -> None:
    arguments = parse_arguments(argv)
    if arguments.numba_threads is not None:
        os.environ["NUMBA_NUM_THREADS"] = str(arguments.numba_threads)
    from importlib.metadata import version

    import numba
    import numpy as np
    from pterasoftware import _aerodynamics_functions

    case = BenchmarkCase()
    load_before = os.getloadavg()

    warmup_start = time.perf_counter()
    run_case(case, arguments.warmup_steps)
    warmup_s = time.perf_counter() - warmup_start

    result = run_case(case, arguments.steps)
    load_after = os.getloadavg()
    geometry_check = check_geometry(result["problem"], case)

    dt = float(result["solver"].delta_time)
    if not math.isclose(dt, case.time_step_s, rel_tol=1e-15):
        raise RuntimeError(f"Ptera used dt = {dt} s, not {case.time_step_s} s")
    times = [step * dt for step in range(arguments.steps)]
    period = case.pitch_period_s
    last_59 = float(np.mean(result["CL"][-59:])) if arguments.steps >= 59 else None
    mean_cl = (
        mean_over_last_period(times, result["CL"], period)
        if times[-1] - times[0] >= period
        else None
    )
    step_wall = result["step_wall_s"]
    # The last step sheds no wake (nothing follows it), so it is cheaper than the rest
    # and is left out of the summary. Medians of five neighbouring steps damp the
    # jitter of a shared machine.
    last_convecting_centre = arguments.steps - 4  # window ends at step N-2
    summary_centres = sorted(
        {c for c in (50, 100, 200) if c <= last_convecting_centre}
        | ({last_convecting_centre} if last_convecting_centre >= 2 else set())
    )
    step_wall_median_of_5 = {
        str(centre): float(np.median(step_wall[centre - 2 : centre + 3]))
        for centre in summary_centres
    }

    record = {
        "code": "pterasoftware",
        "version": version("pterasoftware"),
        "case": {
            **asdict(case),
            "time_step_s": case.time_step_s,
            "pitch_period_s": period,
        },
        "dt": dt,
        "steps": arguments.steps,
        "step_wall_s": step_wall,
        "wake_rows": result["wake_rows"],
        "CL": result["CL"],
        "time": times,
        "mean_CL_last_cycle": mean_cl,
        "mean_CL_last_59_steps": last_59,
        "total_step_wall_s": float(sum(step_wall)),
        "step_wall_s_median_of_5": step_wall_median_of_5,
        "solver_run_wall_s": result["run_s"],
        "upfront_bound_geometry_s": result["upfront_bound_geometry_s"],
        "problem_build_s": result["build_s"],
        "warmup_steps": arguments.warmup_steps,
        "warmup_wall_s": warmup_s,
        "geometry_check": geometry_check,
        "machine": {
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "processor": platform.processor(),
            "cpu_count": os.cpu_count(),
            "numba": numba.__version__,
            "numpy": np.__version__,
            "numba_num_threads": int(numba.config.NUMBA_NUM_THREADS),
            "ptera_kernel_thread_ceiling": int(_aerodynamics_functions._ceiling()),
            "numba_threading_layer": str(numba.config.THREADING_LAYER),
            "loadavg_before": list(load_before),
            "loadavg_after": list(load_after),
        },
        "notes": (
            "time[i] = i*dt is the instant of step i's geometry; step 0 is at t = 0 "
            "with no wake (wake_rows[i] = i rows of 13 rings are present while step i"
            " is solved) and is an impulsive start: Ptera's unsteady term "
            "rho*dGamma/dt*A*n uses Gamma_last = 0 there, so CL[0] is a large added-"
            "mass spike. CL = -forceCoefficients_W[2] (wind axes, freestream fixed "
            "along geometry x, q = rho U^2/2, s_ref = c*span). step_wall_s[i] times "
            "Ptera's run loop for step i from after _initialize_step_vortices to the "
            "end of _populate_next_airplanes_wake (influences, solve, loads, free-"
            "wake convection; the last step convects nothing, so it is cheap and the "
            "median-of-5 summary, keyed by centre step, stays clear of it). Ptera's "
            "one-off construction of every step's bound geometry, done inside step 0,"
            " is upfront_bound_geometry_s, and building the UnsteadyProblem is "
            "problem_build_s; neither is in step_wall_s. Numba compile time is "
            "excluded by a warm-up run in the same process. mean_CL_last_cycle is the"
            " trapezoidal time average over exactly one period (0.2 s = 59.26 steps) "
            "ending at the last step, with the window start linearly interpolated; "
            "mean_CL_last_59_steps is the plain mean of the last 59 samples. Ptera's "
            "vortex cores: r_c0 = 0.03 * standard mean chord, growing with age as "
            "r_c^2 = r_c0^2 + 4*1.25643*(nu + 1e-4*|Gamma|)*age (nu = 15.06e-6 "
            "m^2/s), on bound and wake rings alike. Ptera launches its parallel "
            "kernels on at most 3/4 of Numba's pool (ptera_kernel_thread_ceiling)."
        ),
    }
    write_json_atomically(arguments.out, record)
    print(
        f"pterasoftware {record['version']}: {arguments.steps} steps, dt = {dt} s, "
        f"total step wall {record['total_step_wall_s']:.2f} s, "
        f"mean CL last cycle {mean_cl}, written to {arguments.out}"
    )


if __name__ == "__main__":
    main()
