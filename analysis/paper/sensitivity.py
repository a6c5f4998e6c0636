"""The readings study: each unstated or ambiguous choice of the paper against the
bifurcation speeds.

A *reading* is a named set of changes to the run configuration (``config/readings.yaml``,
schema ``analysis/paper/readings.schema.yaml``). For each reading and aerodynamic model:

1. the changes are applied to the default configuration;
2. the elastic axis ``x_ea`` is recalibrated so that the static divergence speed is the
   target (R1, 19 m/s), so every reading honours R1 (:func:`calibrate_elastic_axis`);
   a reading with ``elastic_axis: held`` keeps the axis its changes give instead, and
   its divergence speed is a measurement;
3. with ``inertia: cg_held`` the CG stays where Table 1 puts it relative to the rig's
   axis while the axis moves, so ``x_alpha`` follows (and ``cg_held_parallel_axis`` moves
   ``I_alpha`` too, by the parallel-axis theorem with the wing mass);
4. the static equilibria and their stability are computed on the speed grid and the
   bifurcation speeds it brackets are located (:mod:`analysis.stability.equilibria`): the
   pitchfork U_s, the Hopf speed U_H and its frequency f_H, the restabilisation speed U_R
   and the static points at 22 and 32 m/s (R3, R8);
5. where the upper branch has a Hopf, the first period doubling U_PD of the LCO born there
   (a Floquet multiplier through -1, :func:`first_period_doubling`) and the orbit's
   depression there, D = 1 - mean(alpha) / alpha_s (R3 has the mean pitch below the
   unstable static one: D > 0).

One reading of one model is one netCDF (:func:`reading_dataset`, ``python -m analysis
sensitivity-reading``), so the study fans out as independent jobs and resumes where it
stopped; :func:`collect` stacks them over ``(reading, model)`` into
``results/analysis/sensitivity.nc`` and writes the table and the figure
(``python -m analysis sensitivity``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import jsonschema
import numpy as np
import xarray as xr

from solver import Parameters
from solver.coupled import aero_model_type
from solver.io import existing_file, provenance, read_dataset
from solver.parameters import load_yaml

from ..figures.style import save_figure, subplots
from ..stability.periodic import PeriodicOrbit, most_negative_multiplier
from ..wing.equilibria import WingBranches
from ..wing.orbits import (
    WING_PD_ORBIT_TOL,
    continue_wing_orbit_to,
    locate_wing_period_doubling,
    orbit_extent,
    wing_orbit,
)
from ..wing.stability import locate_wing_bifurcations, wing_equilibria
from .reproduction import paper_values

#: Speeds (m/s) whose static points the paper gives: R3 (22 m/s) and R8 (32 m/s).
STATIC_POINT_SPEEDS = (22.0, 32.0)
#: How x_alpha and I_alpha follow the recalibrated axis (schema ``inertia``).
INERTIA_RULES = ("as_given", "cg_held", "cg_held_parallel_axis")
#: Pitch (rad) of the steady probe of the calibration: the steady loads are linear in alpha
#: to ~alpha^2 relative there (1e-8), far below the 1e-9 m the axis is reported to.
_PROBE_ALPHA = 1e-4


# ----------------------------------------------------------------------------- readings
@dataclass(frozen=True)
class Reading:
    """One reading: ``changes`` (dotted config keys -> values) and the inertia rule."""

    name: str
    question: str
    changes: Mapping[str, Any] = field(default_factory=dict)
    inertia: str = "as_given"
    models: tuple[str, ...] = ("strip", "uvlm")
    #: "calibrated" (x_ea recalibrated to the study's divergence speed) or "held" (as ``changes`` give it)
    elastic_axis: str = "calibrated"


@dataclass(frozen=True)
class ReadingsFile:
    """A validated readings file (``config/readings.yaml``)."""

    target_divergence_speed: float
    speeds: tuple[float, ...]
    readings: tuple[Reading, ...]
    reference_axis: float | None = None

    def reading(self, name: str) -> Reading:
        for reading in self.readings:
            if reading.name == name:
                return reading
        raise ValueError(f"--reading {name!r} is not in the readings file; valid: "
                         f"{', '.join(r.name for r in self.readings)}")


@cache
def _schema() -> dict:
    return load_yaml(resources.files("analysis.paper").joinpath("readings.schema.yaml").read_text(encoding="utf-8"))


def load_readings(path: str | Path) -> ReadingsFile:
    """Read and validate a readings file. Every problem is a ``ValueError`` that names the
    file and the key path, before any work starts; each reading's changes are checked
    against the solver's schema (:meth:`solver.Parameters.updated`)."""
    path = existing_file(path, "readings file", "a readings file (config/readings.yaml)")
    try:
        mapping = load_yaml(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise ValueError(f"readings file {str(path)!r} cannot be read: {err.strerror}") from None
    errors = sorted(jsonschema.Draft202012Validator(_schema()).iter_errors(mapping), key=lambda e: list(e.path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        raise ValueError(f"readings file {str(path)!r}, key '{where}': {err.message}")
    speeds = tuple(float(u) for u in mapping["speeds"])
    if any(b <= a for a, b in zip(speeds, speeds[1:])):
        raise ValueError(f"readings file {str(path)!r}, key 'speeds': must increase strictly, got {list(speeds)}")
    readings = []
    for i, item in enumerate(mapping["readings"]):
        reading = Reading(name=item["name"], question=item["question"], changes=dict(item["changes"]),
                          inertia=item.get("inertia", "as_given"), models=tuple(item.get("models", ("strip", "uvlm"))),
                          elastic_axis=item.get("elastic_axis", "calibrated"))
        try:
            Parameters().updated(reading.changes)
        except ValueError as err:
            raise ValueError(f"readings file {str(path)!r}, readings[{i}] ({reading.name}): {err}") from None
        if reading.inertia != "as_given" and mapping.get("reference_axis") is None:
            raise ValueError(f"readings file {str(path)!r}, readings[{i}] ({reading.name}): inertia "
                             f"{reading.inertia!r} needs the key 'reference_axis' (m from the leading edge)")
        readings.append(reading)
    names = [r.name for r in readings]
    if len(set(names)) != len(names):
        raise ValueError(f"readings file {str(path)!r}, key 'readings': names must be unique, got {names}")
    reference = mapping.get("reference_axis")
    return ReadingsFile(float(mapping["target_divergence_speed"]), speeds, tuple(readings),
                        None if reference is None else float(reference))


# ----------------------------------------------------------------------------- calibration
def pitch_stiffness_line(params: Parameters, aero: str, U: float) -> tuple[float, float]:
    """``(dM/dalpha about the configured axis, dL/dalpha)`` of the steady wing at ``U`` (N m/rad, N/rad).

    The aerodynamic pitch stiffness about any other axis ``x`` follows exactly, since a
    moment moves with its force: ``dM_x/dalpha = dM/dalpha + s dL/dalpha (x - x_ea)``, with
    ``s = -1`` where ``load_method.pitching_moment`` reverses the moment, else 1."""
    lift, moment = aero_model_type(aero).steady_loads(params)(0.0, _PROBE_ALPHA, U)
    return moment / _PROBE_ALPHA, lift / _PROBE_ALPHA


def calibrate_elastic_axis(params: Parameters, aero: str, divergence_speed: float) -> float:
    """The ``x_ea`` (m from the leading edge) whose static divergence speed is ``divergence_speed``
    (m/s) for the aerodynamic model ``aero``: where the aerodynamic pitch stiffness equals the
    spring's, ``dM_ea/dalpha (U_s) = k_alpha0``.

    The stiffness is linear in the axis (:func:`pitch_stiffness_line`), so one steady solve
    gives the root exactly; for the UVLM it is the root that
    :func:`solver.calibration.calibrate_elastic_axis` brackets (a test checks the two agree)."""
    if not (math.isfinite(divergence_speed) and divergence_speed > 0):
        raise ValueError(f"divergence speed must be a finite speed > 0 m/s, got {divergence_speed!r}")
    slope_moment, slope_lift = pitch_stiffness_line(params, aero, divergence_speed)
    if not slope_lift > 0:
        raise ValueError(f"the {aero} wing has no positive lift slope ({slope_lift:.4g} N/rad); cannot calibrate x_ea")
    x_ea = params.x_ea + params.load_method.moment_sign * (params.k_alpha0 - slope_moment) / slope_lift
    if not 0.0 <= x_ea <= params.chord:
        raise ValueError(f"divergence speed {divergence_speed} m/s needs x_ea = {x_ea:.4g} m with the {aero} model, "
                         f"outside the chord [0, {params.chord}] m")
    return float(x_ea)


def reading_parameters(reading: Reading, aero: str, study: ReadingsFile) -> Parameters:
    """The reading's wing: the default configuration with its changes, ``x_ea`` recalibrated to
    the study's divergence speed (unless the reading holds it) and the inertia rule applied
    (module docstring)."""
    params = Parameters().updated(reading.changes)
    if reading.elastic_axis == "held":
        x_ea = params.x_ea
    else:
        # Rounded to 1e-12 m (far below the calibration's own 1e-9 m) so that the stored value
        # rebuilds the same wing; x_alpha below is computed from the rounded axis.
        x_ea = round(calibrate_elastic_axis(params, aero, study.target_divergence_speed), 12)
    changes: dict[str, float] = {"x_ea": x_ea}
    if reading.inertia != "as_given":
        b, reference = params.semi_chord, float(study.reference_axis)
        x_cg = reference + params.x_alpha * b           # Table 1's CG, from the leading edge (m)
        x_alpha = (x_cg - x_ea) / b
        changes["x_alpha"] = x_alpha
        if reading.inertia == "cg_held_parallel_axis":
            # I about the CG is Table 1's I_alpha less m_W d^2 at the reference axis; add back at the new one.
            I_cg = params.I_alpha - params.m_wing * (params.x_alpha * b) ** 2
            changes["I_alpha"] = I_cg + params.m_wing * (x_alpha * b) ** 2
    return params.updated(changes)


# ----------------------------------------------------------------------------- first period doubling
#: Speeds past U_H (m/s) where the LCO born at the Hopf is sought by a march, in order: the
#: first is where docs/fidelity.md's doublings were started (U_H + 0.6), less a margin for a
#: reading that doubles sooner; the second serves a reading whose orbit has doubled already
#: at the first (the LCO grows from zero, so nearer U_H the march settles more slowly).
DOUBLING_START_OFFSETS = (0.5, 0.25)
#: Pitch (rad) added to the upper static equilibrium to start the march onto the LCO: the
#: order of the small LCO's pitch amplitude at U_H + 0.5 m/s (0.02-0.03 rad on the strip wing),
#: so that the march neither waits long for growth nor starts outside the small LCO's basin.
START_PITCH_DISPLACEMENT = 0.01
#: How far past U_H (m/s) the period-1 orbit is followed: the question of the study is whether
#: any reading keeps period 1 to U_H + 3 m/s (the paper: period 1 to 24 m/s, U_H = 21.4 m/s).
DOUBLING_REACH = 3.0
#: Continuation step (m/s) of the scan for the doubling: the UVLM's LCO branch continues in
#: steps of 0.5 m/s (analysis.wing.orbits.CONTINUATION_STEP); half that keeps the secant start
#: close, so that a step rarely needs halving.
DOUBLING_SCAN_STEP = 0.25
#: Bracket width (m/s) of the located doubling. The question is U_PD - U_H against 3 m/s and
#: D against 0.35; D changes by about 0.1-0.3 per m/s along the small LCO (0.16 at U_H + 0.6 in
#: the paper), so 0.05 m/s moves D by at most about 0.015, far inside either margin.
DOUBLING_TOL = 0.05

#: Outcomes of :func:`first_period_doubling` (flag values of ``period_doubling_outcome``).
DOUBLING_OUTCOMES = {
    "not_computed": -1,          # the pair (reading, model) is not in the study
    "measured": 0,               # U_PD located; D at U_PD
    "beyond_reach": 1,           # no doubling up to U_H + DOUBLING_REACH: period 1 kept that far
    "no_hopf": 2,                # the upper branch has no Hopf in the grid: no LCO to follow
    "not_small_lco": 3,          # the march did not settle onto the small LCO about the upper branch
    "continuation_lost": 4,      # the shooting lost the orbit on the way
    "doubled_before_start": 5,   # the orbit has doubled already at the nearest start
}


def _torus_note(known: Mapping[float, tuple], below: float) -> str:
    """A note where an orbit followed below the speed ``below`` has a complex multiplier pair
    outside the unit circle (a Neimark-Sacker bifurcation before the doubling), else ''."""
    for U in sorted(known):
        if U >= below:
            break
        rest = known[U][0].nontrivial()
        pair = rest[(np.abs(rest.imag) > 1e-9 * np.maximum(1.0, np.abs(rest))) & (np.abs(rest) > 1.0)]
        if pair.size:
            return (f"; the period-1 orbit is already unstable at {U:.4g} m/s through a complex pair "
                    f"(|mu| = {float(np.abs(pair[0])):.4f}, a Neimark-Sacker bifurcation before the doubling)")
    return ""


def first_period_doubling(params: Parameters, aero: str, hopf_speed: float, branches: WingBranches, *,
                          tol: float = DOUBLING_TOL, reach: float = DOUBLING_REACH,
                          log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The first period doubling of the LCO born at the Hopf speed ``hopf_speed`` (m/s) of
    the upper static branch, and the orbit's depression there.

    The LCO is found by a march from the upper static equilibrium, its pitch displaced by
    :data:`START_PITCH_DISPLACEMENT`, and shooting at ``U_H + offset`` (the first of
    :data:`DOUBLING_START_OFFSETS` where it has not doubled yet; :func:`wing_orbit`), followed
    in speed in steps of :data:`DOUBLING_SCAN_STEP` to ``U_H + reach`` and the multiplier's
    crossing of -1 located to ``tol`` m/s (:func:`locate_wing_period_doubling`); the orbit at
    that speed is continued to (:func:`continue_wing_orbit_to`), and its mean pitch is
    compared with the upper branch's static pitch there (``branches``, the reading's
    equilibria): ``D = 1 - mean(alpha) / alpha_s``.

    Returns a dict: ``outcome`` (a key of :data:`DOUBLING_OUTCOMES`), ``note`` (what was
    found, and for every outcome but ``measured`` why there is no number), ``speed`` (U_PD,
    m/s), ``multiplier`` (the most negative one of the orbit at U_PD), ``mean_pitch`` and
    ``static_pitch`` (rad), ``depression`` (1), ``start_speed`` (m/s), and how far the period-1
    orbit was followed before it doubled or was lost: ``reach_speed`` (m/s; U_PD when
    measured, ``U_H + reach`` beyond it) and ``reach_depression`` (D there); NaN where not
    measured. Never raises for a failed orbit: the failure is the outcome."""
    result: dict[str, Any] = {"outcome": "no_hopf", "note": "", "speed": math.nan, "multiplier": math.nan,
                              "mean_pitch": math.nan, "static_pitch": math.nan, "depression": math.nan,
                              "start_speed": math.nan, "reach_speed": math.nan, "reach_depression": math.nan}
    if not math.isfinite(hopf_speed):
        result["note"] = "the upper static branch has no Hopf in the speed grid: no LCO to follow"
        return result
    start = None
    for offset in DOUBLING_START_OFFSETS:
        U0 = round(hopf_speed + offset, 6)
        upper = branches.equilibrium("upper", U0)
        if upper is None:
            result.update(outcome="not_small_lco", start_speed=U0,
                          note=f"the upper static branch does not reach {U0:g} m/s: no focus to march from")
            return result
        # Marched from the unstable focus: near it a supercritical Hopf's small LCO is the
        # attractor, where a march from the trivial equilibrium can reach a larger LCO that
        # circles both static branches.
        initial = (float(upper[0]), 0.0, float(upper[1]) + START_PITCH_DISPLACEMENT, 0.0)
        try:
            orbit, period_map = wing_orbit(params, U0, aero=aero, initial_state=initial, transient=8.0, returns=1,
                                           multipliers="ritz", log=log)
        except (RuntimeError, ValueError) as exc:  # the march did not settle, or the shooting diverged
            result.update(outcome="not_small_lco", start_speed=U0,
                          note=f"no period-1 orbit at U_H + {offset:g} = {U0:g} m/s: {type(exc).__name__}: {exc}")
            return result
        extent = orbit_extent(orbit, period_map)
        if not extent["alpha_min"] > 0.0:
            # The LCO born at the upper branch's Hopf circles that branch; an orbit whose pitch
            # reaches zero circles the trivial equilibrium too: the large LCO (a subcritical Hopf,
            # or the march left the small LCO's basin).
            result.update(outcome="not_small_lco", start_speed=U0,
                          note=f"the orbit marched to at {U0:g} m/s is not the small LCO about the upper branch "
                               f"(pitch {extent['alpha_min']:.4f} to {extent['alpha_max']:.4f} rad, through zero): "
                               f"a subcritical Hopf, or the march left the small LCO's basin")
            return result
        mu = most_negative_multiplier(orbit)
        if mu > -1.0:
            start = (U0, orbit, period_map)
            break
        result.update(outcome="doubled_before_start", start_speed=U0,
                      note=f"the period-1 orbit at {U0:g} m/s has doubled already (multiplier {mu:.4f})")
    if start is None:
        return result
    U0, orbit, period_map = start
    high = round(hopf_speed + reach, 6)
    grid = list(np.arange(U0 + DOUBLING_SCAN_STEP, high - 1e-9, DOUBLING_SCAN_STEP))
    known: dict[float, tuple] = {}
    result["start_speed"] = U0
    try:
        crossing, _ = locate_wing_period_doubling(orbit, period_map, params, U0, high, aero=aero, tol=tol, grid=grid,
                                                  secant=True, orbit_tol=WING_PD_ORBIT_TOL, multipliers="ritz",
                                                  known=known, log=log)
    except RuntimeError as exc:  # ShootingFailure after the step halvings, or the solver failed
        reached = max(known)
        result.update(outcome="continuation_lost", reach_speed=reached,
                      reach_depression=_depression(branches, *known[reached])[0],
                      note=f"the continuation lost the period-1 orbit past {reached:.4g} m/s "
                           f"(U_H + {reached - hopf_speed:.2f}): {exc}" + _torus_note(known, math.inf))
        return result
    except ValueError:  # no sign change in the bracket: the multiplier stays above -1 to U_H + reach
        if high not in known:
            raise
        far, far_map = known[high]
        depression, _, extent = _depression(branches, far, far_map)
        result.update(outcome="beyond_reach", reach_speed=high, reach_depression=depression,
                      note=f"no doubling up to U_H + {reach:g} = {high:g} m/s (most negative multiplier "
                           f"{most_negative_multiplier(far):.4f} there, D = {depression:.3f}, "
                           f"pitch {extent['alpha_min']:.4f} to {extent['alpha_max']:.4f} rad)"
                           + _torus_note(known, math.inf))
        return result
    U_PD = float(crossing.speed)
    try:
        at, at_map = continue_wing_orbit_to(known, params, U_PD, aero=aero, multipliers="ritz", log=log)
    except RuntimeError as exc:
        result.update(outcome="continuation_lost", speed=U_PD,
                      note=f"doubling at {U_PD:.4g} m/s, but the orbit there is lost: {exc}")
        return result
    depression, alpha_s, extent = _depression(branches, at, at_map)
    result.update(outcome="measured", speed=U_PD, multiplier=most_negative_multiplier(at),
                  mean_pitch=extent["alpha_mean"], static_pitch=alpha_s, depression=depression,
                  reach_speed=U_PD, reach_depression=depression,
                  note=f"doubling in [{crossing.low:.3f}, {crossing.high:.3f}] m/s from the orbit at {U0:g} m/s"
                       + _torus_note(known, U_PD))
    return result


def _depression(branches: WingBranches, orbit: PeriodicOrbit, period_map) -> tuple[float, float, dict]:
    """``(D, alpha_s, extent)`` of a converged orbit: its depression below the upper static
    branch at its speed, that branch's pitch (rad) and :func:`orbit_extent`."""
    extent = orbit_extent(orbit, period_map)
    alpha_s = _static_pitch(branches, float(orbit.parameter))
    return 1.0 - extent["alpha_mean"] / alpha_s, alpha_s, extent


def _static_pitch(branches: WingBranches, U: float) -> float:
    """Pitch (rad) of the upper static branch at ``U`` (m/s); NaN where it does not exist."""
    point = branches.equilibrium("upper", U)
    return math.nan if point is None else float(point[1])


#: Variables of the doubling in the one-reading dataset: (key of first_period_doubling, name, units, long name).
DOUBLING_VARIABLES = (
    ("speed", "period_doubling_speed", "m s-1",
     "first period doubling U_PD of the LCO born at U_H (Floquet multiplier through -1)"),
    ("multiplier", "period_doubling_multiplier", "1", "most negative Floquet multiplier of the orbit at U_PD"),
    ("mean_pitch", "period_doubling_mean_pitch", "rad", "mean pitch of the period-1 orbit at U_PD"),
    ("static_pitch", "period_doubling_static_pitch", "rad", "pitch of the unstable upper static branch at U_PD"),
    ("depression", "period_doubling_depression", "1",
     "depression of the orbit at U_PD, D = 1 - mean(alpha) / alpha_s"),
    ("start_speed", "period_doubling_start_speed", "m s-1", "speed where the LCO was found by a march"),
    ("reach_speed", "period_one_reach_speed", "m s-1",
     "highest speed to which the period-1 orbit was followed before it doubled (U_PD), was lost, or the "
     "followed range ended (U_H + 3 m/s)"),
    ("reach_depression", "period_one_reach_depression", "1", "depression D of the period-1 orbit at period_one_reach_speed"),
)


def doubling_variables(found: Mapping[str, Any], hopf_speed: float, tol: float) -> dict[str, tuple]:
    """The result of :func:`first_period_doubling` as dataset variables (name -> (dims, value,
    attrs)), with U_PD - U_H, the outcome flag and its note."""
    data: dict[str, tuple] = {}
    for key, name, units, long_name in DOUBLING_VARIABLES:
        data[name] = ((), float(found[key]), {"units": units, "long_name": long_name})
    data["period_doubling_speed"][2]["comment"] = f"located to {tol:g} m/s"
    data["period_doubling_past_hopf"] = ((), float(found["speed"]) - hopf_speed,
                                         {"units": "m s-1", "long_name": "U_PD - U_H"})
    data["period_doubling_outcome"] = ((), np.int8(DOUBLING_OUTCOMES[found["outcome"]]),
                                       {"units": "1", "long_name": "outcome of the period-doubling measurement",
                                        "flag_values": np.array(list(DOUBLING_OUTCOMES.values()), dtype=np.int8),
                                        "flag_meanings": " ".join(DOUBLING_OUTCOMES)})
    data["period_doubling_note"] = ((), str(found["note"]),
                                    {"long_name": "what the period-doubling measurement found, or why it has no number"})
    return data


# ----------------------------------------------------------------------------- one reading
#: Located quantities of one reading: (dataset variable, equilibria attribute, units, long name).
LOCATED = (
    ("divergence_speed", "pitchfork_speed", "m s-1", "static divergence (pitchfork) speed U_s of the steady continuation "
                                                     "(the calibration's target, a check)"),
    ("divergence_speed_map", "pitchfork_speed_map", "m s-1", "pitchfork speed of the one-step map (the trivial branch's "
                                                             "real multiplier through +1; NaN: the branch is already "
                                                             "unstable, see trivial_flutter_speed)"),
    ("hopf_speed", "hopf_speed", "m s-1", "Hopf speed U_H: the static branches lose stability through a complex pair"),
    ("hopf_frequency", "hopf_frequency", "Hz", "frequency f_H of the pair at the Hopf speed"),
    ("restabilisation_speed", "restabilisation_speed", "m s-1",
     "restabilisation speed U_R: the static branches regain stability"),
    ("trivial_flutter_speed", "trivial_flutter_speed", "m s-1", "flutter speed of the trivial branch (NaN: none in the grid)"),
    ("trivial_stable_below_divergence", "", "1", "1 if the trivial branch is stable at every grid speed below U_s (R1), "
                                                 "else 0"),
)


def reading_dataset(reading: Reading, aero: str, study: ReadingsFile, *, tol: float = 0.01,
                    doubling_tol: float | None = DOUBLING_TOL,
                    log: Callable[[str], None] | None = None, command: str | None = None) -> xr.Dataset:
    """The reading's numbers for the model ``aero`` (module docstring) as a dataset with the
    scalar coordinates ``reading`` and ``model``; the calibrated parameters are in its
    provenance. ``tol`` (m/s) is the width of every located bifurcation speed's bracket of
    the equilibria, ``doubling_tol`` (m/s) that of the first period doubling
    (:func:`first_period_doubling`; ``None``: not measured, outcome ``not_computed``)."""
    if aero not in reading.models:
        raise ValueError(f"reading {reading.name!r} is for the models {list(reading.models)}, not {aero!r}")
    params = reading_parameters(reading, aero, study)
    if log:
        log(f"{reading.name} ({aero}): x_ea = {params.x_ea:.9f} m, x_alpha = {params.x_alpha:.6g}, "
            f"I_alpha = {params.I_alpha:.6g} kg m2")
    speeds = sorted(set(study.speeds) | set(STATIC_POINT_SPEEDS))
    equilibria, found = wing_equilibria(params, aero, speeds, log=log)
    locate_wing_bifurcations(equilibria, params, aero, tol=tol, found=found, log=log)
    data: dict[str, tuple] = {}
    below = equilibria.U.values < equilibria.attrs["pitchfork_speed"]
    trivial_stable = equilibria["stable"].sel(branch="trivial").values[below] == 1
    equilibria.attrs["trivial_stable_below_divergence"] = float(trivial_stable.all())
    for name, attr, units, long_name in LOCATED:
        data[name] = ((), float(equilibria.attrs.get(attr or name, math.nan)), {"units": units, "long_name": long_name})
    upper = equilibria.sel(branch="upper", U=list(STATIC_POINT_SPEEDS))
    point = {"units": "m s-1", "long_name": "speed of the paper's static points (R3, R8)"}
    data["alpha_static"] = (("U_point",), upper["alpha"].values,
                            {"units": "rad", "long_name": "pitch of the upper static branch (steady loads)"})
    data["h_static"] = (("U_point",), np.abs(upper["h"].values),
                        {"units": "m", "long_name": "plunge magnitude of the upper static branch (steady loads)"})
    data["static_stable"] = (("U_point",), upper["stable"].values,
                             {"units": "1", "long_name": "linear stability of the upper static branch",
                              "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                              "flag_meanings": "not_computed unstable stable"})
    for name, value, units in (("x_ea", params.x_ea, "m"), ("x_alpha", params.x_alpha, "1"),
                               ("I_alpha", params.I_alpha, "kg m2")):
        data[name] = ((), value, {"units": units, "long_name": f"{name} of the calibrated reading"})
    data["grid_max_speed"] = ((), float(speeds[-1]), {"units": "m s-1", "long_name": "highest speed of the "
                                                      "equilibria grid (a crossing beyond it is NaN)"})
    U_H = float(data["hopf_speed"][1])
    if doubling_tol is None:
        doubling = {key: math.nan for key, *_ in DOUBLING_VARIABLES}
        doubling.update(outcome="not_computed", note="not asked for")
    else:
        doubling = first_period_doubling(params, aero, U_H, found, tol=doubling_tol, log=log)
    if log:
        log(f"{reading.name} ({aero}): period doubling {doubling['outcome']}: U_PD = {doubling['speed']:.4g} m/s, "
            f"D = {doubling['depression']:.4g}; {doubling['note']}")
    data.update(doubling_variables(doubling, U_H, math.nan if doubling_tol is None else doubling_tol))
    ds = xr.Dataset({k: xr.Variable(*v) for k, v in data.items()},
                    coords={"U_point": ("U_point", np.array(STATIC_POINT_SPEEDS), point),
                            "reading": ((), reading.name, {"long_name": "reading of the paper's unstated choices"}),
                            "model": ((), aero, {"long_name": "aerodynamic model"})})
    ds.attrs.update(provenance(parameters={"aero": aero, "reading": reading.name, "question": reading.question,
                                           "changes": dict(reading.changes), "inertia": reading.inertia,
                                           "elastic_axis": reading.elastic_axis,
                                           "target_divergence_speed": study.target_divergence_speed,
                                           "speeds": list(speeds), "tol": tol, "doubling_tol": doubling_tol,
                                           **params.to_mapping()},
                                command=command))
    ds.attrs.update(title=f"Readings study: {reading.name} ({aero})", question=reading.question)
    return ds


# ----------------------------------------------------------------------------- the study
def collect(paths: Sequence[str | Path]) -> xr.Dataset:
    """Stack one-reading datasets over the dims ``(reading, model)`` (missing pairs are NaN).
    ``ds.sel(reading="as-read", model="uvlm")`` gives one reading's numbers."""
    parts = [read_dataset(path, "a readings-study dataset (python -m analysis sensitivity-reading)",
                          variables=("reading", "model", "hopf_speed")) for path in paths]
    if not parts:
        raise ValueError("no readings-study datasets given")
    expanded = [p.expand_dims(["reading", "model"]) for p in parts]
    ds = xr.combine_by_coords([p.drop_attrs() for p in expanded], combine_attrs="drop")
    for name in ds.variables:  # the stacking drops every attribute: the units and long names back
        for part in parts:
            if name in part.variables:
                ds[name].attrs.update(part[name].attrs)
                break
    if "period_doubling_outcome" in ds:
        # A pair not in the study (a UVLM-only reading's strip model) is not_computed, not the
        # fill value the stacking gives it.
        absent = ~np.isfinite(ds["x_ea"])
        ds["period_doubling_outcome"] = ds["period_doubling_outcome"].where(
            ~absent, DOUBLING_OUTCOMES["not_computed"]).astype(np.int8)
        ds["period_doubling_note"] = ds["period_doubling_note"].where(~absent, "not in the study")
    questions = {str(p.reading.values): p.attrs.get("question", "") for p in parts}
    ds["question"] = ("reading", [questions[str(r)] for r in ds.reading.values],
                      {"long_name": "the choice each reading answers"})
    ds.attrs.update(provenance(parameters={"datasets": [str(p) for p in paths],
                                           "per_reading": [json.loads(p.attrs["parameters"]) for p in parts]}))
    ds.attrs["title"] = "Readings of the paper's unstated choices against the bifurcation speeds"
    return ds


# ----------------------------------------------------------------------------- table and figure
def _cell(value: float, digits: int = 2) -> str:
    return "–" if not math.isfinite(value) else f"{value:.{digits}f}"


def _percent(value: float, target: float) -> str:
    return "" if not math.isfinite(value) else f" ({100 * (value - target) / target:+.1f} %)"


def table_markdown(ds: xr.Dataset) -> str:
    """One row per (reading, model): the located speeds and the static points against the paper."""
    paper = paper_values()
    points = {p["U"]: p for p in paper["static_points"]}
    titles = ["reading", "model", "x_ea (m)", "x_alpha", "U_s (m/s)", "below U_s", "U_H (m/s)", "f_H (Hz)", "U_R (m/s)"]
    titles += [f"alpha_s, h_s at {U:g} m/s" for U in ds.U_point.values]
    lines = ["| " + " | ".join(titles) + " |", "|" + "---|" * len(titles),
             "| paper | | | | {:g} | stable | {:g} | {:g} (R5) | < {:g} (static at {:g}) | ".format(
                 paper["divergence_speed"], paper["hopf_speed"], paper["hopf_frequency"],
                 paper["static_stable_at"], paper["static_stable_at"])
             + " | ".join(f"{points[U]['alpha']:g} rad, {points[U]['h']:g} m" for U in ds.U_point.values) + " |"]
    for reading in ds.reading.values:
        for model in ds.model.values:
            row = ds.sel(reading=reading, model=model)
            if not np.isfinite(float(row.x_ea)):
                continue
            U_H = float(row.hopf_speed)
            cells = [str(reading), str(model), f"{float(row.x_ea):.5f}", f"{float(row.x_alpha):.3f}",
                     _cell(float(row.divergence_speed)),
                     "stable" if float(row.trivial_stable_below_divergence) == 1
                     else f"flutter at {_cell(float(row.trivial_flutter_speed))}",
                     _cell(U_H) + _percent(U_H, paper["hopf_speed"]),
                     _cell(float(row.hopf_frequency), 3), _cell(float(row.restabilisation_speed))]
            for U in ds.U_point.values:
                at = row.sel(U_point=U)
                stable = {1: "stable", 0: "unstable"}.get(int(at.static_stable), "")
                cells.append(f"{_cell(float(at.alpha_static), 3)} rad, {_cell(float(at.h_static), 4)} m {stable}".strip())
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def doubling_table_markdown(ds: xr.Dataset) -> str:
    """One row per (reading, model): U_H, the first period doubling U_PD, U_PD - U_H and the
    orbit's depression D there; where there is no U_PD, the outcome, how far the period-1
    orbit was followed (and D there) and why."""
    paper = paper_values()
    titles = ["reading", "model", "U_H (m/s)", "U_PD (m/s)", "U_PD - U_H (m/s)", "D at U_PD",
              "period 1 followed to (m/s), D there", "note"]
    lines = ["| " + " | ".join(titles) + " |", "|" + "---|" * len(titles),
             f"| paper | | {paper['hopf_speed']:g} | 25 (period 1 to 24) | 3.6 | | | R6; R3: D = 0.16 at 22 m/s "
             "(mean pitch 0.057 rad) |"]
    meanings = {v: k for k, v in DOUBLING_OUTCOMES.items()}
    for reading in ds.reading.values:
        for model in ds.model.values:
            row = ds.sel(reading=reading, model=model)
            if not np.isfinite(float(row.x_ea)) or "period_doubling_outcome" not in row:
                continue
            outcome = meanings.get(int(row.period_doubling_outcome), "not_computed")
            reach = float(row.period_one_reach_speed)
            followed = "" if not math.isfinite(reach) else (
                f"{reach:.2f} (U_H + {reach - float(row.hopf_speed):.2f}), "
                f"D = {_cell(float(row.period_one_reach_depression), 3)}")
            note = str(row.period_doubling_note.values).replace("|", "/") if outcome != "measured" else ""
            label = "" if outcome == "measured" else f"{outcome.replace('_', ' ')}: "
            lines.append("| " + " | ".join([str(reading), str(model), _cell(float(row.hopf_speed)),
                                            _cell(float(row.period_doubling_speed)),
                                            _cell(float(row.period_doubling_past_hopf)),
                                            _cell(float(row.period_doubling_depression), 3), followed,
                                            (label + note).strip().rstrip(":")]) + " |")
    return "\n".join(lines) + "\n"


def draw(ds: xr.Dataset, out: str | Path, dpi: int = 150) -> list[Path]:
    """The flutter window of each reading: U_H to U_R as a bar per (reading, model), with
    the paper's U_H and the paper's static 32 m/s as lines."""
    paper = paper_values()
    readings = list(ds.reading.values)
    models = list(ds.model.values)
    fig, ax = subplots(figsize=(7.5, 0.32 * len(readings) * len(models) + 1.5))
    colours = {"uvlm": "C0", "strip": "C1"}
    y = 0
    ticks, labels = [], []
    right = float(ds.grid_max_speed.max())
    for reading in readings[::-1]:
        for model in models:
            row = ds.sel(reading=reading, model=model)
            U_H, U_R = float(row.hopf_speed), float(row.restabilisation_speed)
            colour = colours.get(str(model), "k")
            if math.isfinite(U_H):
                end = U_R if math.isfinite(U_R) else right
                ax.plot([U_H, end], [y, y], color=colour, lw=5, solid_capstyle="butt",
                        label=str(model) if str(model) not in ax.get_legend_handles_labels()[1] else None)
                if not math.isfinite(U_R):
                    ax.annotate("beyond the grid", xy=(end, y), xytext=(end - 4, y + 0.25), fontsize=6)
            elif float(row.trivial_stable_below_divergence) == 0:
                ax.text(20, y, f"trivial branch flutters at {float(row.trivial_flutter_speed):.1f} m/s",
                        fontsize=6, va="center", color=colour)
            elif np.isfinite(float(row.x_ea)):
                ax.text(20, y, "static branches stable on the whole grid", fontsize=6, va="center", color=colour)
            ticks.append(y)
            labels.append(f"{reading} ({model})")
            y += 1
    ax.axvline(paper["hopf_speed"], color="k", ls="--", lw=1, label=f"paper U_H = {paper['hopf_speed']:g} m/s")
    ax.axvline(paper["static_stable_at"], color="k", ls=":", lw=1,
               label=f"paper static at {paper['static_stable_at']:g} m/s")
    ax.set_yticks(ticks, labels, fontsize=7)
    ax.set_xlabel("U (m/s): unstable static branches from U_H to U_R")
    ax.set_title(f"Flutter window of each reading (x_ea calibrated to U_s = {paper['divergence_speed']:g} m/s)")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return save_figure(fig, out, dpi)


#: Heading of the second table of the study's Markdown (``sensitivity --table``).
DOUBLING_TABLE_HEADING = (f"First period doubling of the LCO born at U_H (Floquet multiplier through -1, located to "
                          f"{DOUBLING_TOL:g} m/s; followed to U_H + {DOUBLING_REACH:g} m/s) and the orbit's depression "
                          "D = 1 - mean(alpha) / alpha_s there:\n\n")
