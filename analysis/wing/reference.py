"""Reference wings with known answers, as ``solver.Parameters``.

- :func:`lee_price_wong_parameters`: the classic 2-DOF airfoil of Lee, Price & Wong for the
  Wagner strip model, linear flutter speed ``U* = 6.2851`` (the linear-stability tests).
"""

from __future__ import annotations

import math

from solver import Parameters

__all__ = ["lee_price_wong_parameters"]


def lee_price_wong_parameters(*, semi_chord: float = 0.5, pitch_frequency: float = 20.0, rho: float = 1.225,
                              mass_ratio: float = 100.0, a_h: float = -0.5, x_alpha: float = 0.25,
                              r_alpha: float = 0.5, frequency_ratio: float = 0.2):
    """``solver.Parameters`` of the classic 2-DOF airfoil of Lee, Price & Wong (Prog. Aerosp.
    Sci. 35, 1999) for the Wagner strip model: ``mu = m / (pi rho b^2)``, elastic axis at
    ``a_h`` semichords aft of mid-chord, ``x_alpha`` (CG aft of the EA, semichords),
    radius of gyration ``r_alpha`` (semichords), ``omega_xi / omega_alpha``, no structural
    damping, linear springs, a 1 m strip (so span totals are per-metre values).
    Dimensional choices (any give the same reduced speed): ``semi_chord`` (m),
    ``pitch_frequency`` ``omega_alpha`` (rad/s), ``rho`` (kg/m^3). Their linear flutter
    speed is ``U* = U / (b omega_alpha) = 6.2851``."""
    b = float(semi_chord)
    mass = mass_ratio * math.pi * rho * b * b
    inertia = mass * (r_alpha * b) ** 2
    return Parameters.from_mapping({
        "rho": rho, "chord": 2 * b, "span": 1.0, "x_ea": b * (1.0 + a_h), "x_alpha": x_alpha,
        "m_wing": mass, "m_total": mass, "I_alpha": inertia, "c_h": 0.0, "c_alpha": 0.0,
        "k_h0": mass * (frequency_ratio * pitch_frequency) ** 2, "k_alpha0": inertia * pitch_frequency ** 2,
        "k_alpha2": 0.0, "strip": {"lift_slope": 2 * math.pi, "finite_span_factor": 1.0},
    })
