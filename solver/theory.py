"""Classical unsteady-aerofoil and lifting-line results used to verify the UVLM.

All functions take nondimensional arguments: ``s = U t / b`` is distance travelled in
semi-chords ``b = c / 2``; ``k = omega b / U`` is the reduced frequency.
"""

from __future__ import annotations

import numpy as np
from scipy.special import hankel2

__all__ = [
    "WAGNER_TABLE", "KUSSNER_TABLE", "THEODORSEN_TABLE", "JONES_A", "JONES_B",
    "wagner_jones", "kussner", "theodorsen", "helmbold_lift_slope", "heave_lift_coefficient",
]

#: Wagner's function phi(s), tabulated (e.g. Bisplinghoff, Ashley & Halfman).
WAGNER_TABLE = {1.0: 0.601, 2.0: 0.669, 4.0: 0.758, 10.0: 0.875}
#: Kussner's function psi(s), tabulated (Bisplinghoff, Ashley & Halfman).
KUSSNER_TABLE = {1.0: 0.417, 2.0: 0.551, 4.0: 0.695, 10.0: 0.856}
#: Theodorsen's C(k) = F + iG, tabulated (Bisplinghoff, Ashley & Halfman).
THEODORSEN_TABLE = {0.1: 0.8319 - 0.1723j, 0.2: 0.7276 - 0.1886j, 0.3: 0.6650 - 0.1793j, 0.5: 0.5979 - 0.1507j}


#: Jones' approximation of Wagner's function, phi(s) = 1 - A1 e^{-b1 s} - A2 e^{-b2 s}
#: (R.T. Jones 1940): amplitudes and exponents.
JONES_A = (0.165, 0.335)
JONES_B = (0.0455, 0.3)


def wagner_jones(s):
    """Jones' approximation of Wagner's function, ``1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}``."""
    s = np.asarray(s, dtype=float)
    return 1.0 - JONES_A[0] * np.exp(-JONES_B[0] * s) - JONES_A[1] * np.exp(-JONES_B[1] * s)


def kussner(s):
    """Kussner's function, ``1 - 0.236 e^{-0.058 s} - 0.513 e^{-0.364 s} - 0.171 e^{-2.42 s}``
    for ``s >= 0`` (zero before the gust arrives)."""
    s = np.asarray(s, dtype=float)
    value = 1.0 - 0.236 * np.exp(-0.058 * s) - 0.513 * np.exp(-0.364 * s) - 0.171 * np.exp(-2.42 * s)
    return np.where(s >= 0.0, value, 0.0)


def theodorsen(k):
    """Theodorsen's function ``C(k) = H1(k) / (H1(k) + i H0(k))`` (Hankel functions of the second kind)."""
    k = np.asarray(k, dtype=float)
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def heave_lift_coefficient(k, amplitude_over_b):
    """Complex first-harmonic lift coefficient ``L / (rho U^2 b)`` of a 2-D flat plate in
    heave ``h = h0 e^{i omega t}`` (positive down, lift positive up):
    ``(h0/b) (-pi k^2 + 2 pi i k C(k))``, apparent mass plus circulatory lift."""
    k = np.asarray(k, dtype=float)
    return amplitude_over_b * (-np.pi * k**2 + 2j * np.pi * k * theodorsen(k))


def helmbold_lift_slope(aspect_ratio):
    """Helmbold's lift slope ``2 pi A / (2 + sqrt(A^2 + 4))`` (1/rad), exact for elliptic
    loading in the lifting-line limit; rectangular planforms lie a few percent below."""
    a = np.asarray(aspect_ratio, dtype=float)
    return 2 * np.pi * a / (2 + np.sqrt(a**2 + 4))
