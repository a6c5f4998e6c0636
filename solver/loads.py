"""Aerodynamic loads from the ring circulations, after Katz & Plotkin §13.12.

Per panel ``(i, j)`` the pressure jump (lower minus upper surface, Pa) is

    dp = rho * [ (Q . t_c) (G_ij - G_{i-1,j}) / dc  +  (Q . t_s) dG/dy  +  f dG_ij/dt ]

with ``Q`` the kinematic plus wake-induced velocity at the control point (the wing's
own induced velocity is excluded, as in K&P), ``t_c`` and ``t_s`` the panel's chordwise
and spanwise unit tangents, ``dc`` its chordwise length, and ``dG/dt`` the backward
difference over the time step. The spanwise derivative is the mean of the backward
and forward differences (zero circulation past the tip, the mirror image past the
root). K&P print the backward difference alone; the mean is its mirror-invariant
form, so that a half span with its image gives the same loads as the full span.
The factor ``f`` on the unsteady term is 1 as derived; the readings study sets 0 or -1
(``load_method.circulation_rate_term``) to measure what leaving it out or a sign slip
in it would change. It multiplies the same term in the induced drag below.

From ``dp``:

- normal force ``N = sum dp dS (n . z_body)``,
- lift ``L = sum dp dS (n . z)`` (perpendicular to the free stream, K&P's ``cos a``),
- induced drag with leading-edge suction, K&P Eq. 13.155:
  ``D = rho sum [ -w (G_ij - G_{i-1,j}) db + f dG_ij/dt dS (n . x) ]``,
  where ``w`` is the normal velocity induced by the wing's chordwise legs, its
  trailing-edge line and the whole wake. Because it uses Kutta--Joukowski on the bound
  vortices rather than the tilt of the normal force, the leading-edge suction is in it:
  a 2-D plate in steady flow has zero drag.
- pitching moment about a point, with each panel's normal force applied at the
  mid-point of its bound (quarter-panel) vortex, the 2-D lumped-vortex centre of
  pressure; positive nose up (about +y).

All loads are for the whole wing (a symmetric half is doubled).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["panel_pressure", "integrate_loads", "wing_loads"]


def panel_pressure(gamma: np.ndarray, gamma_previous: np.ndarray, dt: float, q_velocity: np.ndarray,
                   chord_tangent: np.ndarray, span_tangent: np.ndarray, chord_length: np.ndarray,
                   span_length: np.ndarray, rho: float, symmetric: bool,
                   circulation_rate_factor: float = 1.0) -> np.ndarray:
    """Pressure jump ``dp`` (Pa) on each panel, shape ``gamma.shape`` = (n_chord, n_half).

    ``q_velocity`` (n_chord, n_half, 3): kinematic + wake-induced velocity at the control
    points (m/s). ``gamma_previous`` is the circulation one step ``dt`` (s) earlier.
    ``circulation_rate_factor`` (1): the factor ``f`` on the dG/dt term (module docstring).
    """
    return _panel_pressure(gamma, gamma_previous, float(dt), q_velocity, chord_tangent, span_tangent, chord_length,
                           span_length, float(rho), bool(symmetric), float(circulation_rate_factor))


# Compiled: a coupled step solves twice, and on the 4 x 14 default lattice the NumPy form of
# these two functions (a dozen small array operations each) costs 0.2 ms a solve, about a
# fifth of the step (docs/studies/levers.md, "the per-solve overhead").
@numba.njit(cache=True, error_model="numpy")
def _panel_pressure(gamma, gamma_previous, dt, q, chord_tangent, span_tangent, chord_length, span_length, rho,
                    symmetric, rate_factor):
    n_chord, n_half = gamma.shape
    dp = np.empty((n_chord, n_half))
    for i in range(n_chord):
        for j in range(n_half):
            d_chord = gamma[i, j] - (gamma[i - 1, j] if i > 0 else 0.0)
            # Spanwise neighbours: image (same value) at a symmetric root, zero past a tip.
            if j > 0:
                left = gamma[i, j - 1]
            else:
                left = gamma[i, 0] if symmetric else 0.0
            right = gamma[i, j + 1] if j < n_half - 1 else 0.0
            d_span = 0.5 * (right - left)  # mean of backward and forward differences
            q_c = q[i, j, 0] * chord_tangent[i, j, 0] + q[i, j, 1] * chord_tangent[i, j, 1] \
                + q[i, j, 2] * chord_tangent[i, j, 2]
            q_s = q[i, j, 0] * span_tangent[i, j, 0] + q[i, j, 1] * span_tangent[i, j, 1] \
                + q[i, j, 2] * span_tangent[i, j, 2]
            dp[i, j] = rho * (q_c * d_chord / chord_length[i, j] + q_s * d_span / span_length[i, j]
                              + rate_factor * (gamma[i, j] - gamma_previous[i, j]) / dt)
    return dp


def integrate_loads(dp: np.ndarray, gamma: np.ndarray, gamma_previous: np.ndarray, dt: float,
                    normal_wash: np.ndarray, normals: np.ndarray, body_z: np.ndarray, areas: np.ndarray,
                    span_length: np.ndarray, force_points: np.ndarray, moment_point: np.ndarray,
                    rho: float, symmetric: bool, circulation_rate_factor: float = 1.0) -> dict[str, float]:
    """Whole-wing loads (N and N m) from the panel pressures.

    ``normal_wash`` (n_chord, n_half): K&P's ``w``, normal velocity (m/s) induced at the
    control points by the wing's trailing legs and the wake. ``normals`` are inertial
    unit normals, ``body_z`` the body's z axis, ``force_points`` the bound-vortex
    mid-points (inertial, m), ``moment_point`` the moment reference (inertial, m).
    Returns ``lift``, ``drag``, ``normal_force`` and ``moment`` (about +y through
    ``moment_point``, positive nose up). The x-force of a panel is its drag (normal
    force tilt plus suction), the z-force its normal force's z-component.
    ``circulation_rate_factor`` (1): the factor ``f`` on the drag's dG/dt term, the same as
    :func:`panel_pressure`'s.
    """
    lift, drag, normal_force, moment = _integrate_loads(dp, gamma, gamma_previous, float(dt), normal_wash, normals,
                                                        body_z, areas, span_length, force_points, moment_point,
                                                        float(rho), float(circulation_rate_factor))
    factor = 2.0 if symmetric else 1.0
    return {"lift": factor * lift, "drag": factor * drag, "normal_force": factor * normal_force,
            "moment": factor * moment}


@numba.njit(cache=True, error_model="numpy")
def _integrate_loads(dp, gamma, gamma_previous, dt, normal_wash, normals, body_z, areas, span_length, force_points,
                     moment_point, rho, rate_factor):
    """The half's (or whole wing's) lift, drag, normal force and y-moment, summed panel by
    panel in row-major order."""
    lift = drag = normal_force = moment = 0.0
    n_chord, n_half = dp.shape
    for i in range(n_chord):
        for j in range(n_half):
            f = dp[i, j] * areas[i, j]
            fx = f * normals[i, j, 0]
            fy = f * normals[i, j, 1]
            fz = f * normals[i, j, 2]
            d_chord = gamma[i, j] - (gamma[i - 1, j] if i > 0 else 0.0)
            drag_panel = rho * (-normal_wash[i, j] * d_chord * span_length[i, j]
                                + rate_factor * (gamma[i, j] - gamma_previous[i, j]) / dt * areas[i, j] * normals[i, j, 0])
            # y-moment (r x F)_y = r_z F_x - r_x F_z of the panel forces.
            moment += (force_points[i, j, 2] - moment_point[2]) * drag_panel \
                - (force_points[i, j, 0] - moment_point[0]) * fz
            lift += fz
            drag += drag_panel
            normal_force += fx * body_z[0] + fy * body_z[1] + fz * body_z[2]
    return lift, drag, normal_force, moment


def wing_loads(gamma: np.ndarray, gamma_previous: np.ndarray, dt: float, q_velocity: np.ndarray,
               trailing_wash: np.ndarray, wake_velocity: np.ndarray, normals: np.ndarray, chord_tangent: np.ndarray,
               span_tangent: np.ndarray, chord_length: np.ndarray, span_length: np.ndarray, areas: np.ndarray,
               body_z: np.ndarray, force_points: np.ndarray, moment_point: np.ndarray, rho: float, symmetric: bool,
               circulation_rate_factor: float = 1.0) -> tuple[np.ndarray, dict[str, float], bool]:
    """:func:`panel_pressure` and :func:`integrate_loads` in one compiled call, with K&P's
    ``w`` formed inside: ``trailing_wash`` (n_chord, n_half), the normal velocity (m/s) that
    the wing's trailing legs induce at the control points, plus ``wake_velocity`` (n_chord,
    n_half, 3, m/s) along the ``normals``. The same arithmetic in the same order as the
    two functions and the NumPy sum, so the same bits; one call instead of a dozen on the
    path that every corrector iteration takes.

    Returns the pressure jump ``dp`` (Pa), the totals of :func:`integrate_loads` and whether
    ``gamma`` and the totals are all finite."""
    dp, lift, drag, normal_force, moment, finite = _wing_loads(
        gamma, gamma_previous, float(dt), q_velocity, trailing_wash, wake_velocity, normals, chord_tangent,
        span_tangent, chord_length, span_length, areas, body_z, force_points, moment_point, float(rho),
        bool(symmetric), float(circulation_rate_factor))
    return dp, {"lift": lift, "drag": drag, "normal_force": normal_force, "moment": moment}, finite


@numba.njit(cache=True, error_model="numpy")
def _wing_loads(gamma, gamma_previous, dt, q, trailing_wash, wake_velocity, normals, chord_tangent, span_tangent,
                chord_length, span_length, areas, body_z, force_points, moment_point, rho, symmetric, rate_factor):
    dp = _panel_pressure(gamma, gamma_previous, dt, q, chord_tangent, span_tangent, chord_length, span_length, rho,
                         symmetric, rate_factor)
    n_chord, n_half = gamma.shape
    wash = np.empty((n_chord, n_half))
    finite = True
    for i in range(n_chord):
        for j in range(n_half):
            wash[i, j] = trailing_wash[i, j] + (wake_velocity[i, j, 0] * normals[i, j, 0]
                                                + wake_velocity[i, j, 1] * normals[i, j, 1]
                                                + wake_velocity[i, j, 2] * normals[i, j, 2])
            finite = finite and math.isfinite(gamma[i, j])
    lift, drag, normal_force, moment = _integrate_loads(dp, gamma, gamma_previous, dt, wash, normals, body_z, areas,
                                                        span_length, force_points, moment_point, rho, rate_factor)
    factor = 2.0 if symmetric else 1.0
    lift, drag, normal_force, moment = factor * lift, factor * drag, factor * normal_force, factor * moment
    finite = finite and math.isfinite(lift) and math.isfinite(drag) and math.isfinite(normal_force) \
        and math.isfinite(moment)
    return dp, lift, drag, normal_force, moment, finite
