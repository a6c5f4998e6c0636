"""Aerodynamic loads from the ring circulations, after Katz & Plotkin §13.12.

Per panel ``(i, j)`` the pressure jump (lower minus upper surface, Pa) is

    dp = rho * [ (Q . t_c) (G_ij - G_{i-1,j}) / dc  +  (Q . t_s) dG/dy  +  dG_ij/dt ]

with ``Q`` the kinematic plus wake-induced velocity at the control point (the wing's
own induced velocity is excluded, as in K&P), ``t_c`` and ``t_s`` the panel's chordwise
and spanwise unit tangents, ``dc`` its chordwise length, and ``dG/dt`` the backward
difference over the time step. The spanwise derivative is the mean of the backward
and forward differences (zero circulation past the tip, the mirror image past the
root). K&P print the backward difference alone; the mean is its mirror-invariant
form, so that a half span with its image gives the same loads as the full span.

From ``dp``:

- normal force ``N = sum dp dS (n . z_body)``,
- lift ``L = sum dp dS (n . z)`` (perpendicular to the free stream, K&P's ``cos a``),
- induced drag with leading-edge suction, K&P Eq. 13.155:
  ``D = rho sum [ -w (G_ij - G_{i-1,j}) db + dG_ij/dt dS (n . x) ]``,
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

import numpy as np

__all__ = ["panel_pressure", "integrate_loads"]


def panel_pressure(gamma: np.ndarray, gamma_previous: np.ndarray, dt: float, q_velocity: np.ndarray,
                   chord_tangent: np.ndarray, span_tangent: np.ndarray, chord_length: np.ndarray,
                   span_length: np.ndarray, rho: float, symmetric: bool) -> np.ndarray:
    """Pressure jump ``dp`` (Pa) on each panel, shape ``gamma.shape`` = (n_chord, n_half).

    ``q_velocity`` (n_chord, n_half, 3): kinematic + wake-induced velocity at the control
    points (m/s). ``gamma_previous`` is the circulation one step ``dt`` (s) earlier.
    """
    d_chord = np.diff(gamma, axis=0, prepend=0.0)
    # Spanwise neighbours: image (same value) at a symmetric root, zero past a tip.
    left = np.concatenate((gamma[:, :1] if symmetric else np.zeros_like(gamma[:, :1]), gamma[:, :-1]), axis=1)
    right = np.concatenate((gamma[:, 1:], np.zeros_like(gamma[:, :1])), axis=1)
    d_span = 0.5 * (right - left)  # mean of backward and forward differences
    q_c = np.einsum("ijk,ijk->ij", q_velocity, chord_tangent)
    q_s = np.einsum("ijk,ijk->ij", q_velocity, span_tangent)
    return rho * (q_c * d_chord / chord_length + q_s * d_span / span_length + (gamma - gamma_previous) / dt)


def integrate_loads(dp: np.ndarray, gamma: np.ndarray, gamma_previous: np.ndarray, dt: float,
                    normal_wash: np.ndarray, normals: np.ndarray, body_z: np.ndarray, areas: np.ndarray,
                    span_length: np.ndarray, force_points: np.ndarray, moment_point: np.ndarray,
                    rho: float, symmetric: bool) -> dict[str, float]:
    """Whole-wing loads (N and N m) from the panel pressures.

    ``normal_wash`` (n_chord, n_half): K&P's ``w``, normal velocity (m/s) induced at the
    control points by the wing's trailing legs and the wake. ``normals`` are inertial
    unit normals, ``body_z`` the body's z axis, ``force_points`` the bound-vortex
    mid-points (inertial, m), ``moment_point`` the moment reference (inertial, m).
    Returns ``lift``, ``drag``, ``normal_force`` and ``moment`` (about +y through
    ``moment_point``, positive nose up). The x-force of a panel is its drag (normal
    force tilt plus suction), the z-force its normal force's z-component.
    """
    factor = 2.0 if symmetric else 1.0
    force = (dp * areas)[..., None] * normals                                  # (nc, nh, 3)
    d_chord = np.diff(gamma, axis=0, prepend=0.0)
    drag_panel = rho * (-normal_wash * d_chord * span_length
                        + (gamma - gamma_previous) / dt * areas * normals[..., 0])
    arm = force_points - moment_point
    # y-moment (r x F)_y = r_z F_x - r_x F_z of the panel forces.
    moment = np.sum(arm[..., 2] * drag_panel - arm[..., 0] * force[..., 2])
    return {
        "lift": factor * float(force[..., 2].sum()),
        "drag": factor * float(drag_panel.sum()),
        "normal_force": factor * float(np.einsum("ijk,k->ij", force, body_z).sum()),
        "moment": factor * float(moment),
    }
