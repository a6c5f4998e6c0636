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
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize

from .aero_uvlm import wing_from  # the lattice as the coupled runs build it
from .parameters import Parameters, check_value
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


def _main_values(params: Parameters, U: float) -> dict[str, float]:
    x_ea = calibrate_elastic_axis(params, U)
    return {"x_ea": x_ea, "x_ea_over_chord": x_ea / params.chord, "aerodynamic_centre": aerodynamic_centre(params),
            "lift_slope_per_rad": _slopes(params)[0] / params.area}


__all__ = ["divergence_speed", "calibrate_elastic_axis", "aerodynamic_centre", "aerodynamic_pitch_stiffness",
           "static_branch"]
_ = np  # numpy is used through the steady dataset
