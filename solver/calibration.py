"""Static aeroelastic divergence and the calibration of the elastic-axis location.

The paper does not give the elastic-axis location ``x_ea``. Its results fix the static
divergence speed (R1: the pitchfork at U_s = 19 m/s), so the project calibrates ``x_ea``
to it: the trivial equilibrium of Eq. 1 loses static stability when the aerodynamic
pitch stiffness equals the spring's,

    d M_ea / d alpha (U_s) = k_alpha0,      M_ea = q S c C_M,ea(alpha),  q = rho U^2 / 2,

with the steady UVLM moment about the elastic axis on the configured lattice. Plunge
does not enter (a steady rigid wing's loads do not depend on ``h``) and neither does the
cubic spring (it vanishes at alpha = 0). The moment slope is linear in ``x_ea``
(``dM_ea/dalpha = dM_ref/dalpha + dL/dalpha (x_ea - x_ref)``), so the calibration has a
single root when the elastic axis lies behind the aerodynamic centre.

A second calibration, on the paper's static point at 32 m/s (R8), fixes the
lift magnitude. At a static equilibrium of Eq. 1 the plunge spring carries the steady
lift, ``k_h(h_s) h_s + L(alpha_s, U) = 0``, and neither the elastic axis nor the inertia
enters that row; so the paper's own (U, alpha_s, |h_s|) = (32 m/s, 0.157 rad, 0.032 m)
measure its lift per radian, ``L / (q alpha_s)`` = 0.93 m^2/rad, where this project's
lattice gives 1.4. :func:`calibrate_density` finds the effective air density (every
aerodynamic load scales with it, and nothing else does) that makes this project's steady
lift balance the paper's spring there: a closed form, since the steady coefficients do not
depend on the density. :func:`calibrate_static` then recalibrates ``x_ea`` on U_s with
that density, so that both of the paper's static results hold (R1 and R8's plunge row;
R8's pitch row, ``alpha_s``, follows from R1 and the cubic spring whatever the lift, so it
is a check, not a target).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize

from .aero_uvlm import UVLMAero, wing_from  # the lattice as the coupled runs build it
from .parameters import Parameters, check_value
from .structure import Structure
from .uvlm import steady

#: Small pitch angle for the steady slopes (rad): the loads are linear to ~1e-8 there.
_PROBE_ALPHA = 1e-4


def _slopes(params: Parameters) -> tuple[float, float, float]:
    """(dL/dalpha per unit q (m^2/rad), dM/dalpha about the leading edge per unit q (m^3/rad), x_ref)."""
    wing = wing_from(params)
    ds = steady(wing, _PROBE_ALPHA, U=1.0, rho=2.0, x_ref=0.0)  # q = rho U^2 / 2 = 1 Pa
    lift_slope = float(ds.CL[0]) * wing.area / _PROBE_ALPHA
    moment_slope = float(ds.CM[0]) * wing.area * wing.chord / _PROBE_ALPHA
    return lift_slope, moment_slope, 0.0


def aerodynamic_pitch_stiffness(params: Parameters, x_ea: float | None = None) -> float:
    """dM_ea/dalpha per unit dynamic pressure (m^3/rad) at alpha = 0, about ``x_ea`` (m from the LE)."""
    lift_slope, moment_slope_le, x_ref = _slopes(params)
    x = params.x_ea if x_ea is None else x_ea
    # M about x = M about the LE + L x (a force L at the LE side moves the arm by x).
    return moment_slope_le + lift_slope * (x - x_ref)


def divergence_speed(params: Parameters) -> float:
    """Static divergence speed (m/s) of the trivial equilibrium; ``inf`` when the elastic
    axis is at or ahead of the aerodynamic centre (no divergence)."""
    stiffness = aerodynamic_pitch_stiffness(params)
    if stiffness <= 0.0:
        return math.inf
    return math.sqrt(2.0 * params.k_alpha0 / (params.rho * stiffness))


def aerodynamic_centre(params: Parameters) -> float:
    """Aerodynamic centre of the configured wing (m from the leading edge)."""
    lift_slope, moment_slope_le, x_ref = _slopes(params)
    return x_ref - moment_slope_le / lift_slope


def calibrate_elastic_axis(params: Parameters, target_divergence_speed: float) -> float:
    """The ``x_ea`` (m from the leading edge) whose divergence speed is the target (m/s)."""
    U = check_value("U", target_divergence_speed)
    needed = 2.0 * params.k_alpha0 / (params.rho * U**2)   # dM_ea/dalpha per unit q at divergence
    lift_slope, moment_slope_le, x_ref = _slopes(params)
    # Linear in x_ea; solve it, then confirm with a root finder on the UVLM itself so
    # that the value is exact for the lattice (the steady solve is linear in alpha).
    guess = x_ref + (needed - moment_slope_le) / lift_slope
    if not 0.0 <= guess <= params.chord:
        raise ValueError(f"divergence speed {U} m/s needs x_ea = {guess:.4g} m, outside the chord [0, {params.chord}] m")

    def residual(x: float) -> float:
        return aerodynamic_pitch_stiffness(params, x) - needed

    span = 0.05 * params.chord
    lo, hi = max(0.0, guess - span), min(params.chord, guess + span)
    return float(scipy.optimize.brentq(residual, lo, hi, xtol=1e-12 * params.chord, rtol=1e-14))


def static_branch(params: Parameters, U: float) -> tuple[float, float]:
    """Linear-aerodynamics estimate of the nontrivial static branch at speed U (m/s):
    ``(alpha_s (rad, positive branch), h_s (m, positive down))`` from
    ``k_alpha0 a + k_alpha2 a^3 = q dM/dalpha a`` and ``k_h0 h = -L``; ``(0, 0)`` below divergence.
    Used as a cross-check of the time marching and as a starting guess for continuation."""
    q = 0.5 * params.rho * U**2
    excess = q * aerodynamic_pitch_stiffness(params) - params.k_alpha0
    if excess <= 0.0 or params.k_alpha2 <= 0.0:
        return 0.0, 0.0
    alpha = math.sqrt(excess / params.k_alpha2)
    lift_slope, _, _ = _slopes(params)
    return alpha, -q * lift_slope * alpha / params.k_h0


def steady_lift(params: Parameters, U: float, alpha: float) -> float:
    """Steady lift (N, up) of the configured wing at pitch ``alpha`` (rad) and speed ``U``
    (m/s): the UVLM model's own steady loads (:meth:`solver.aero_uvlm.UVLMAero.steady_loads`,
    the lattice the coupled runs use), which the equilibria use too."""
    lift, _ = UVLMAero.steady_loads(params)(0.0, alpha, U)
    return lift


def check_static_point(static_point) -> tuple[float, float, float]:
    """``(U m/s, alpha_s rad, |h_s| m)``, checked: a nose-up pitch lifts the wing, so the
    plunge is given as its magnitude (the paper's R3 and R8 do the same)."""
    try:
        U, alpha, h = (float(v) for v in static_point)
    except (TypeError, ValueError):
        raise ValueError(f"static point must be three numbers (U m/s, alpha rad, |h| m); got {static_point!r}") from None
    U = check_value("U", U)
    if not (math.isfinite(alpha) and 0.0 < alpha < 0.5 * math.pi):
        raise ValueError(f"static point pitch alpha must be in (0, pi/2) rad; got {alpha!r}")
    if not (math.isfinite(h) and 0.0 < h <= 10.0):
        raise ValueError(f"static point plunge |h| must be in (0, 10] m; got {h!r}")
    return U, alpha, h


def calibrate_density(params: Parameters, static_point) -> float:
    """The effective air density (kg/m^3) whose steady lift at ``static_point`` = (U m/s,
    alpha_s rad, |h_s| m) balances the plunge spring there: ``L = -k_h(h_s) h_s`` with
    ``h_s = -|h_s|`` (a nose-up wing lifts, and ``h`` is positive down). The steady
    coefficients do not depend on the density, so this is exact in one steady solve."""
    U, alpha, h = check_static_point(static_point)
    spring_force, _ = Structure(params).restoring_force(-h, alpha)
    unit_density_lift = steady_lift(params.replace(rho=1.0), U, alpha)
    if not unit_density_lift > 0.0:
        raise ValueError(f"the wing has no positive lift at alpha = {alpha} rad; no density balances the spring")
    return -spring_force / unit_density_lift


def calibrate_static(params: Parameters, target_divergence_speed: float, static_point) -> tuple[float, float]:
    """``(rho kg/m^3, x_ea m)``: the effective density from ``static_point``
    (:func:`calibrate_density`; independent of ``x_ea``, since the lift is), then the
    elastic axis whose divergence speed with that density is the target (m/s)."""
    rho = calibrate_density(params, static_point)
    return rho, calibrate_elastic_axis(params.replace(rho=rho), target_divergence_speed)


def _main_values(params: Parameters, U: float) -> dict[str, float]:
    x_ea = calibrate_elastic_axis(params, U)
    return {"x_ea": x_ea, "x_ea_over_chord": x_ea / params.chord, "aerodynamic_centre": aerodynamic_centre(params),
            "lift_slope_per_rad": _slopes(params)[0] / params.area}


__all__ = ["divergence_speed", "calibrate_elastic_axis", "aerodynamic_centre", "aerodynamic_pitch_stiffness",
           "static_branch", "steady_lift", "check_static_point", "calibrate_density", "calibrate_static"]
_ = np  # numpy is used through the steady dataset
