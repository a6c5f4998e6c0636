"""The two-degree-of-freedom wing structure: docs/model.md, equations of motion, paper Eq. 1--4.

Plunge ``h`` (m, positive down) and pitch ``alpha`` (rad, positive nose up) about the
elastic axis, with the state ``x = [h, h_dot, alpha, alpha_dot]`` (Eq. 3)::

    [ mT        mW xa b ] [h'']   [ch  0 ] [h']   [kh(h) h    ]   [ -L ]
    [ mW xa b   I_alpha ] [a''] + [0   ca] [a'] + [ka(a) alpha] = [  M ]

with the stiffness polynomials ``kh(h) = sum_j k_hj h^j`` and
``ka(alpha) = sum_j k_alphaj alpha^j`` (the paper: ``kh = kh0``,
``ka = ka0 + ka2 alpha^2``). ``L`` is the aerodynamic lift (N, positive up) and ``M``
the aerodynamic moment about the elastic axis (N m, positive nose up).

:meth:`Structure.rhs` is Eq. 4 written out as in the paper (generalised to the
polynomials); :meth:`Structure.rhs_matrix_form` is the same thing computed as
``mass^-1 (forces)``, and a test checks they agree.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import Parameters


def _polynomial(coefficients: tuple[float, ...], value: float) -> float:
    """``sum_j c_j value^j`` by Horner's rule."""
    result = 0.0
    for c in reversed(coefficients):
        result = result * value + c
    return result


@dataclass(frozen=True)
class Modes:
    """Linear modes from the eigenvalues ``lambda = -zeta omega_n +- i omega_n sqrt(1-zeta^2)``.

    One entry per oscillatory pair (positive imaginary part), sorted by frequency, then
    one per real eigenvalue (frequency 0). ``damped_frequency`` and ``natural_frequency``
    in Hz, ``damping_ratio`` = ``-Re(lambda)/|lambda|`` (negative: growing).
    """

    eigenvalues: np.ndarray
    damped_frequency: np.ndarray
    natural_frequency: np.ndarray
    damping_ratio: np.ndarray


def modes_from_eigenvalues(eigenvalues: np.ndarray, imaginary_tol: float = 1e-9) -> Modes:
    """Group eigenvalues (1/s) into :class:`Modes` (complex pairs counted once)."""
    lam = np.asarray(eigenvalues, dtype=complex)
    oscillatory = lam[lam.imag > imaginary_tol * np.maximum(1.0, np.abs(lam))]
    oscillatory = oscillatory[np.argsort(oscillatory.imag)]
    real = lam[np.abs(lam.imag) <= imaginary_tol * np.maximum(1.0, np.abs(lam))]
    real = np.sort(real.real).astype(complex)
    kept = np.concatenate([oscillatory, real])
    magnitude = np.abs(kept)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(magnitude > 0, -kept.real / magnitude, 0.0)
    return Modes(
        eigenvalues=kept,
        damped_frequency=kept.imag / (2 * np.pi),
        natural_frequency=magnitude / (2 * np.pi),
        damping_ratio=zeta,
    )


class Structure:
    """Mass, damping and stiffness of the wing (Table 1 plus the stiffness polynomials).

    All quantities SI: masses kg, inertia kg m^2, damping kg/s and kg m^2/s, stiffness
    N/m and N m/rad (higher coefficients per power of m or rad).
    """

    def __init__(self, params: Parameters):
        self.params = params
        b = params.semi_chord
        self.m_total = params.m_total
        self.I_alpha = params.I_alpha
        #: static coupling ``mW xa b`` (kg m)
        self.coupling = params.m_wing * params.x_alpha * b
        #: ``d = mT I_alpha - (mW xa b)^2`` (Eq. 4), > 0 (checked by Parameters)
        self.determinant = self.m_total * self.I_alpha - self.coupling**2
        self.c_h = params.c_h
        self.c_alpha = params.c_alpha
        self.k_h = params.k_h
        self.k_alpha = params.k_alpha

    # -- matrices ----------------------------------------------------------------------
    @property
    def mass_matrix(self) -> np.ndarray:
        """``[[mT, mW xa b], [mW xa b, I_alpha]]`` (kg, kg m, kg m^2)."""
        return np.array([[self.m_total, self.coupling], [self.coupling, self.I_alpha]])

    @property
    def damping_matrix(self) -> np.ndarray:
        """``diag(ch, c_alpha)``."""
        return np.diag([self.c_h, self.c_alpha])

    @property
    def linear_stiffness_matrix(self) -> np.ndarray:
        """``diag(kh0, k_alpha0)``: the stiffness of Eq. 1 linearised about ``h = alpha = 0``."""
        return np.diag([self.k_h[0], self.k_alpha[0]])

    def restoring_force(self, h: float, alpha: float) -> tuple[float, float]:
        """Spring force ``kh(h) h`` (N) and moment ``k_alpha(alpha) alpha`` (N m)."""
        return _polynomial(self.k_h, h) * h, _polynomial(self.k_alpha, alpha) * alpha

    # -- Eq. 4 -------------------------------------------------------------------------
    def rhs(self, x: np.ndarray, lift: float, moment: float) -> np.ndarray:
        """``dx/dt`` for ``x = [h, h_dot, alpha, alpha_dot]`` (Eq. 4 as written in the paper).

        ``lift`` (N, up) and ``moment`` (N m about the elastic axis, nose up).
        """
        x1, x2, x3, x4 = float(x[0]), float(x[1]), float(x[2]), float(x[3])
        spring_h, spring_alpha = self.restoring_force(x1, x3)
        s, d = self.coupling, self.determinant
        plunge_force = -spring_h - self.c_h * x2 - lift  # right side of row 1 of Eq. 1
        pitch_moment = -spring_alpha - self.c_alpha * x4 + moment  # row 2
        return np.array(
            [
                x2,
                (self.I_alpha * plunge_force - s * pitch_moment) / d,
                x4,
                (-s * plunge_force + self.m_total * pitch_moment) / d,
            ]
        )

    def rhs_matrix_form(self, x: np.ndarray, lift: float, moment: float) -> np.ndarray:
        """The same as :meth:`rhs`, computed as ``mass^-1 (F - C q_dot - K(q) q)`` (Eq. 1)."""
        q_dot = np.array([x[1], x[3]])
        spring = np.array(self.restoring_force(float(x[0]), float(x[2])))
        forces = np.array([-lift, moment]) - self.damping_matrix @ q_dot - spring
        q_ddot = np.linalg.solve(self.mass_matrix, forces)
        return np.array([x[1], q_ddot[0], x[3], q_ddot[1]])

    def state_matrix(self) -> np.ndarray:
        """4x4 matrix ``A`` of ``x' = A x``: Eq. 4 linearised about zero, aerodynamics off (1/s)."""
        mass_inv = np.linalg.inv(self.mass_matrix)
        A = np.zeros((4, 4))
        A[0, 1] = A[2, 3] = 1.0
        K = mass_inv @ self.linear_stiffness_matrix
        C = mass_inv @ self.damping_matrix
        A[np.ix_([1, 3], [0, 2])] = -K
        A[np.ix_([1, 3], [1, 3])] = -C
        return A

    def modes(self) -> Modes:
        """Frequencies (Hz) and damping ratios of the linearised structure in vacuum."""
        return modes_from_eigenvalues(np.linalg.eigvals(self.state_matrix()))
