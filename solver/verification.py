"""Classical verification cases of the UVLM, shared by the tests and docs/studies/verification.py.

Each returns the UVLM result next to what theory says, nondimensional (chord 1 m,
U = 1 m/s), so that a user can rerun any check of docs/verification.md.
"""

from __future__ import annotations

import numpy as np

from solver.theory import heave_lift_coefficient
from solver.uvlm import RectangularWing, prescribed, steady

#: The 2-D limit: a 1000-chord span, one panel per half. The tip vortices are then
#: 250 chords from the control points; their downwash changes CL_alpha by ~1 % (a
#: ratio to the steady CL of the same lattice cancels most of it).
TWO_D_SPAN = 1000.0


def lift_slope(aspect_ratio: float, n_chord: int, n_span: int) -> float:
    """Steady CL_alpha (1/rad) of a flat rectangular plate, from CL at 1 deg."""
    wing = RectangularWing(1.0, aspect_ratio, n_chord, n_span)
    return float(steady(wing, np.radians(1.0)).CL[0]) / np.radians(1.0)


def impulsive_start(aspect_ratio: float, n_chord: int, n_span: int, s_end: float = 10.0,
                    alpha_deg: float = 5.0):
    """CL(s)/CL_steady after an impulsive start at alpha, planar wake; s = U t / b."""
    wing = RectangularWing(1.0, aspect_ratio, n_chord, n_span)
    alpha = np.radians(alpha_deg)
    dt = 1.0 / n_chord  # wake panels as long as the wing panels (K&P's choice)
    ds = prescribed(wing, lambda t: (0.0, 0.0, alpha, 0.0), 1.0, dt, s_end / 2 + dt, free_rows=0, max_rows=None)
    return ds.time.values * 2.0, ds.CL.values / float(steady(wing, alpha).CL[0])


def first_harmonic(t: np.ndarray, y: np.ndarray, omega: float) -> complex:
    """Complex amplitude A of y ~ Im(A e^{i omega t}) + const, by least squares."""
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(basis, y, rcond=None)[0]
    return complex(a, b)


def heave_2d(k: float, n_chord: int = 32, amplitude: float = 0.01, periods: int = 3):
    """2-D heave h = h0 sin(omega t): (UVLM, Theodorsen) complex CL amplitudes, last period."""
    wing = RectangularWing(1.0, TWO_D_SPAN, n_chord, 2)
    omega = 2.0 * k  # k = omega b / U with b = 0.5, U = 1
    period = 2 * np.pi / omega
    ds = prescribed(wing, lambda t: (amplitude * np.sin(omega * t), amplitude * omega * np.cos(omega * t), 0.0, 0.0),
                    1.0, 1.0 / n_chord, periods * period, free_rows=0, max_rows=None)
    t = ds.time.values
    last = t >= (periods - 1) * period
    uvlm = first_harmonic(t[last], ds.CL.values[last], omega)
    # Correct for the 2-D lattice's own lift slope (about 1 % below 2 pi, see TWO_D_SPAN).
    slope_ratio = lift_slope(TWO_D_SPAN, n_chord, 2) / (2 * np.pi)
    return uvlm / slope_ratio, complex(heave_lift_coefficient(k, amplitude / 0.5))


def gust_2d(profile, s_end: float = 10.0, n_chord: int = 32, w0: float = 0.01):
    """2-D plate at zero incidence entering a vertical gust w0 * profile(penetration/b),
    penetration = U t - x; returns (s, CL / (2 pi w0 / U))."""
    wing = RectangularWing(1.0, TWO_D_SPAN, n_chord, 2)

    def gust(points, t):
        v = np.zeros_like(points)
        v[:, 2] = w0 * profile((t - points[:, 0]) * 2.0)
        return v

    dt = 1.0 / n_chord
    ds = prescribed(wing, lambda t: (0.0, 0.0, 0.0, 0.0), 1.0, dt, s_end / 2 + dt, free_rows=0, max_rows=None,
                    external_velocity=gust)
    slope = lift_slope(TWO_D_SPAN, n_chord, 2)
    return ds.time.values * 2.0, ds.CL.values / (slope * w0)
