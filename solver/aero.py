"""Aerodynamic models behind one interface, and the Wagner strip-theory model.

The coupled run (:mod:`solver.coupled`) sees the flow only through
:class:`AerodynamicModel`. Per time level it calls, in this order (see
``docs/coupling.md``)::

    begin_step(t_new)                 once, before any evaluation at t_new
    loads(t_new, x_trial, z_trial)    once per corrector iteration (trial states),
                                      then once more at the final value
    accept(t_new, x_final, z_final)   once, with the same (t, x, z) as the last loads call

The initial time ``t0`` gets the same sequence (one ``loads`` call). In the three
start-up steps of the default Runge--Kutta start-up (``numerics.startup = rk4``) the
``loads`` calls of a step are its stages instead: two at the midpoint ``t_new - dt/2``,
then two at ``t_new`` (the last at the final value), all between the step's
``begin_step`` and ``accept``. ``loads`` must not
change the model; ``accept`` advances it (the UVLM sheds and convects its wake there).
Models with continuous states (the Wagner lag states) declare ``n_states > 0``; those
states ``z`` are integrated by Hamming together with the structure, so they are part of
the integrator history rather than of the model.

What the equilibria and stability code need from a model, without asking its name:

- :meth:`AerodynamicModel.steady_loads` (a class method, from the wing alone): the loads
  on the wing held at ``(h, alpha)`` in a steady flow ``U``;
- :meth:`AerodynamicModel.states_at_rest`: the continuous states ``z`` at rest for a
  structural state (``dz/dt = 0``);
- :attr:`AerodynamicModel.settle_steps`: the steps of the wing held still after which
  the model's own (discrete) state is at rest too (the UVLM's wake has its full length);
- :attr:`AerodynamicModel.mirror_lower_spectra`: whether the equilibria may copy the
  upper static branch's spectra to the lower branch.

The models register by name in one place, :data:`solver.coupled.AERO_MODELS`.

Models here
-----------
:class:`WagnerStrip`
    2-D thin-airfoil strip theory over the span with Jones' two-state approximation of
    Wagner's function, apparent-mass terms, aerodynamic centre at the quarter chord.
:class:`NoAerodynamics`
    Zero loads (free vibration in vacuum).
The UVLM adapter lives in :mod:`solver.aero_uvlm`.

Linear stability of the strip model: :meth:`WagnerStrip.state_matrix`,
:func:`strip_eigenvalues`, :func:`strip_stability_boundary`.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .gust import OneMinusCosineGust, gust_speed, gust_speed_rate
from .parameters import Parameters, check_value
from .structure import Structure
from .theory import JONES_A, JONES_B, wagner_jones  # noqa: F401  (wagner_jones re-exported)

#: ``(h m, alpha rad, U m/s) -> (lift N positive up, moment N m about the elastic axis, nose up)``
SteadyLoads = Callable[[float, float, float], tuple[float, float]]


class AerodynamicModel(abc.ABC):
    """Loads on the wing for a given structural state; see the module docstring for the call order.

    Attributes
    ----------
    n_states:
        Number of continuous aerodynamic states ``z`` integrated with the structure by
        Hamming (Wagner lag states); 0 for the UVLM, whose wake is discrete.
    name:
        Short name written to run files (``aero_model`` attribute), the model's key in
        :data:`solver.coupled.AERO_MODELS`.
    mirror_lower_spectra:
        ``True``: the equilibria (``analysis.wing.stability.wing_equilibria``) copy the upper
        static branch's spectra to the lower branch, its mirror image
        ``(h, alpha) -> (-h, -alpha)``, instead of computing them. Set where the spectra
        are costly (the UVLM); the cheap strip model computes both, which checks the
        symmetry. (It assumes a mirror-symmetric wing, as the flat default lattice is.)
    """

    n_states: int = 0
    name: str = "custom"
    mirror_lower_spectra: bool = False
    #: the model's own config sections (besides the wing's), e.g. ``("lattice", "wake")``
    config_sections: tuple[str, ...] = ()

    @classmethod
    def steady_loads(cls, params: Parameters) -> SteadyLoads:
        """The steady loads of this model on the wing ``params``: a function
        ``(h, alpha, U) -> (lift, moment)`` (m, rad, m/s -> N, N m about the elastic axis)
        of the wing held at ``(h, alpha)`` in a steady flow of speed ``U`` (no gust), the
        model's states at rest. Built once per wing, so it may cache what does not depend
        on ``U``. Raises ``NotImplementedError`` for a model without a steady problem."""
        raise NotImplementedError(f"aero model {cls.name!r} ({cls.__name__}) has no steady loads")

    @property
    def settle_steps(self) -> int:
        """Steps of the wing held still after which the model's own state (beyond ``z``) is
        at rest: the four rows of the Hamming history, for a model whose state is ``z`` alone."""
        return 4

    def states_at_rest(self, t: float, x: np.ndarray) -> np.ndarray:
        """The aerodynamic states ``z`` at rest (``dz/dt = 0``) with the structure at
        ``x = [h, h_dot, alpha, alpha_dot]`` at time ``t`` (s): Newton's method on
        ``dz/dt`` from :meth:`loads` (finite-difference Jacobian, steps 1e-6 relative),
        from ``z = 0``, to ``|dz/dt| < 1e-14 max(1, |z|)``; empty for ``n_states == 0``."""
        n = int(self.n_states)
        if n == 0:
            return np.zeros(0)
        z = np.zeros(n)
        for _ in range(20):
            rate = np.asarray(self.loads(t, x, z)[2], dtype=np.float64)
            if np.max(np.abs(rate)) < 1e-14 * max(1.0, np.max(np.abs(z))):
                break
            J = np.empty((n, n))
            for j in range(n):
                e = np.zeros(n)
                e[j] = 1e-6 * max(1.0, abs(z[j]))
                J[:, j] = (np.asarray(self.loads(t, x, z + e)[2]) - rate) / e[j]
            z = z - np.linalg.solve(J, rate)
        return z

    def initial_states(self) -> np.ndarray:
        """Aerodynamic states at the start of a run (impulsive start: zeros)."""
        return np.zeros(self.n_states)

    def begin_step(self, t_new: float) -> None:  # noqa: B027 (a hook: most models keep no step state)
        """Called once per time level before its first :meth:`loads` call.

        Work that depends only on the accepted past (the wake) and the time, not on the
        trial state, belongs here, e.g. the wake-induced velocity at the control points.
        Default: nothing.
        """

    @abc.abstractmethod
    def loads(self, t: float, x: np.ndarray, z: np.ndarray) -> tuple[float, float, np.ndarray]:
        """Trial evaluation; must not change the model.

        ``x = [h, h_dot, alpha, alpha_dot]`` (m, m/s, rad, rad/s), ``z`` the aerodynamic
        states. Returns lift ``L`` (N, positive up), moment ``M`` (N m about the elastic
        axis, positive nose up) and ``dz/dt`` (shape ``(n_states,)``).
        """

    @abc.abstractmethod
    def accept(self, t: float, x: np.ndarray, z: np.ndarray) -> None:
        """Called once per accepted time level with its final state (UVLM: shed and convect the wake)."""

    def get_state(self) -> dict[str, Any]:
        """Everything needed to restore the model bit-identically: numpy arrays, floats, ints."""
        return {}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`get_state` returned."""
        if state:
            raise ValueError(f"{type(self).__name__} has no state to restore; got keys {sorted(state)}")


class NoAerodynamics(AerodynamicModel):
    """Aerodynamics off: zero lift and moment (free vibration in vacuum)."""

    name = "none"

    def __init__(self, params: Parameters | None = None, *, U: float | None = None,
                 gust: OneMinusCosineGust | None = None):
        # the registry's factory signature; nothing here depends on the wing or the flow
        pass

    @classmethod
    def steady_loads(cls, params: Parameters) -> SteadyLoads:
        return lambda h, alpha, U: (0.0, 0.0)

    def loads(self, t: float, x: np.ndarray, z: np.ndarray) -> tuple[float, float, np.ndarray]:
        return 0.0, 0.0, np.zeros(0)

    def accept(self, t: float, x: np.ndarray, z: np.ndarray) -> None:
        return None


class WagnerStrip(AerodynamicModel):
    """2-D strip theory with Jones' Wagner approximation in state-space form (2 lag states).

    Per unit span, with ``b = c/2``, Theodorsen's ``a = x_ea/b - 1``, the free-stream
    speed seen by the wing ``V(t) = U + U_G(x = c/4, t)`` and ``V' = dU_G/dt`` there:

    * downwash at the three-quarter chord ``Q = h' + V alpha + b (1/2 - a) alpha'``;
    * Wagner lag states ``z_j' = (V/b) (Q - beta_j z_j)`` (``j = 1, 2``) and the effective
      downwash ``Q_eff = (1 - A1 - A2) Q + A1 beta1 z1 + A2 beta2 z2``, which is Duhamel's
      integral of Jones' ``phi(s) = 1 - A1 e^{-beta1 s} - A2 e^{-beta2 s}``, ``s = int V dt / b``
      (``z = 0``: impulsive start, matching a UVLM that starts with no wake);
    * circulatory lift at the quarter chord ``L_c = rho V b a0 e Q_eff``, with the
      lift-curve slope ``a0`` (``strip.lift_slope``, 2 pi) and the optional 3-D factor
      ``e`` (``strip.finite_span_factor``, 1), and its moment about the elastic axis
      ``M_c = (x_ea - c/4) L_c``;
    * apparent mass (Theodorsen's non-circulatory terms, with ``d(V alpha)/dt`` for
      ``U alpha'`` so a streamwise gust adds ``V' alpha``)::

          L_nc = pi rho b^2 (h'' + V alpha' + V' alpha - b a alpha'')
          M_nc = pi rho b^2 (b a h'' - V b (1/2 - a) alpha' + b a V' alpha - b^2 (1/8 + a^2) alpha'')

    Totals are the sectional values times the full span (``span``). The gust is
    evaluated at the quarter chord at zero deflection, ``x = c/4``: a strip model has
    one reference point, and the quarter chord is where its lift acts; the gust's
    chordwise variation (its wavelength 0.4 c is shorter than the chord) is what the
    UVLM resolves and this model does not.

    The apparent-mass terms depend on the accelerations, which the interface does not
    carry. ``loads`` therefore solves Eq. 1 with the apparent-mass matrix moved to the
    left, ``(M_s + M_a) q'' = F``, and returns ``L`` and ``M`` evaluated at those
    accelerations; Eq. 4 fed with them gives exactly the same ``q''``. This is why the
    model is built from the full :class:`~solver.parameters.Parameters`.

    ``load_method.pitching_moment = reversed`` (the readings study) reverses the whole
    moment the structure sees, its apparent-mass terms included; the model refuses a
    ``load_method.circulation_rate_term`` other than ``as_derived``, a UVLM term it lacks.
    """

    n_states = 2
    name = "strip"
    config_sections = ("strip",)

    def __init__(self, params: Parameters, *, U: float, gust: OneMinusCosineGust | None = None):
        if not isinstance(params, Parameters):
            raise ValueError(f"params must be a solver.Parameters; got {type(params).__name__}")
        self.params = params
        self.U = check_value("U", U)
        if gust is not None and not isinstance(gust, OneMinusCosineGust):
            raise ValueError(f"gust must be a OneMinusCosineGust or None; got {type(gust).__name__}")
        self.gust = gust
        self._gust_args = gust.kernel_parameters() if gust is not None else None
        if params.load_method.circulation_rate_term != "as_derived":
            raise ValueError(f"config key 'load_method.circulation_rate_term': "
                             f"{params.load_method.circulation_rate_term!r} is for the UVLM only; the strip "
                             "model has no dGamma/dt pressure term (valid here: 'as_derived')")
        self.structure = Structure(params)
        b = params.semi_chord
        a = params.elastic_axis_a
        self.b, self.a = b, a
        self.rho = params.rho
        self.span = params.span
        self.lift_slope = params.strip.lift_slope * params.strip.finite_span_factor
        self.ac_arm = params.x_ea - 0.25 * params.chord  # EA aft of the aerodynamic centre (m)
        self.gust_point = 0.25 * params.chord
        self.phi0 = 1.0 - JONES_A[0] - JONES_A[1]
        #: +1, or -1 where load_method.pitching_moment reverses the moment the structure sees
        self.moment_sign = params.load_method.moment_sign
        # apparent-mass matrix (whole span): [-L_acc, M_acc] = -M_a q''
        m = math.pi * self.rho * b * b * self.span
        self.apparent_mass = m * np.array([[1.0, -b * a], [-b * a, b * b * (0.125 + a * a)]])
        self._m_nc = m
        # A reversed moment reverses its acceleration terms too: the structure sees
        # [-L, s M] = [-L_rest, s M_rest] - diag(1, s) M_a q'', so diag(1, s) M_a joins M_s.
        self._augmented_inverse = np.linalg.inv(
            self.structure.mass_matrix + np.diag([1.0, self.moment_sign]) @ self.apparent_mass)

    def _flow(self, t: float) -> tuple[float, float]:
        """``(V, dV/dt)`` at the gust point (m/s, m/s^2)."""
        if self._gust_args is None:
            return self.U, 0.0
        return (self.U + gust_speed(self.gust_point, t, *self._gust_args),
                gust_speed_rate(self.gust_point, t, *self._gust_args))

    def _circulatory(self, V: float, x: np.ndarray, z: np.ndarray) -> tuple[float, np.ndarray]:
        b, a = self.b, self.a
        downwash = float(x[1]) + V * float(x[2]) + b * (0.5 - a) * float(x[3])
        z1, z2 = float(z[0]), float(z[1])
        effective = self.phi0 * downwash + JONES_A[0] * JONES_B[0] * z1 + JONES_A[1] * JONES_B[1] * z2
        z_rate = np.array([(V / b) * (downwash - JONES_B[0] * z1), (V / b) * (downwash - JONES_B[1] * z2)])
        return self.rho * V * b * self.lift_slope * effective * self.span, z_rate

    def circulatory_lift(self, t: float, x: np.ndarray, z: np.ndarray) -> float:
        """The circulatory (Wagner) part ``L_c`` of the lift (N) at time ``t`` (s)."""
        return self._circulatory(self._flow(t)[0], x, z)[0]

    def loads(self, t: float, x: np.ndarray, z: np.ndarray) -> tuple[float, float, np.ndarray]:
        h, h_dot, alpha, alpha_dot = float(x[0]), float(x[1]), float(x[2]), float(x[3])
        b, a = self.b, self.a
        V, V_rate = self._flow(t)
        lift_c, z_rate = self._circulatory(V, x, z)
        moment_c = self.ac_arm * lift_c
        m = self._m_nc
        lift_rest = lift_c + m * (V * alpha_dot + V_rate * alpha)
        moment_rest = self.moment_sign * (moment_c + m * (-V * b * (0.5 - a) * alpha_dot + b * a * V_rate * alpha))
        # accelerations from Eq. 1 with the apparent mass on the left
        spring_h, spring_alpha = self.structure.restoring_force(h, alpha)
        force_h = -lift_rest - self.structure.c_h * h_dot - spring_h
        force_alpha = moment_rest - self.structure.c_alpha * alpha_dot - spring_alpha
        inv = self._augmented_inverse
        h_ddot = inv[0, 0] * force_h + inv[0, 1] * force_alpha
        alpha_ddot = inv[1, 0] * force_h + inv[1, 1] * force_alpha
        lift = lift_rest + m * (h_ddot - b * a * alpha_ddot)
        moment = moment_rest + self.moment_sign * m * (b * a * h_ddot - b * b * (0.125 + a * a) * alpha_ddot)
        return lift, moment, z_rate

    def accept(self, t: float, x: np.ndarray, z: np.ndarray) -> None:
        return None  # no state beyond z, which the integrator carries

    @classmethod
    def steady_loads(cls, params: Parameters) -> SteadyLoads:
        """Circulatory lift of the wing at rest, at the quarter chord: the downwash is
        ``Q = U alpha`` and the lag states sit at ``z_j = Q / beta_j``, so ``Q_eff = Q`` and
        ``L = rho U^2 b a0 e alpha span``, ``M = (x_ea - c/4) L`` (times -1 where
        ``load_method.pitching_moment`` reverses it); independent of ``h``."""
        models: dict[float, WagnerStrip] = {}

        def loads(h: float, alpha: float, U: float) -> tuple[float, float]:
            model = models.get(U)
            if model is None:
                if len(models) > 64:  # a bounded cache: continuation visits many speeds
                    models.clear()
                model = models[U] = cls(params, U=U)
            downwash = U * alpha
            z = np.array([downwash / JONES_B[0], downwash / JONES_B[1]])
            lift = model.circulatory_lift(0.0, np.array([0.0, 0.0, alpha, 0.0]), z)
            return lift, model.moment_sign * model.ac_arm * lift

        return loads

    # -- linear stability ---------------------------------------------------------------
    def state_matrix(self, U: float | None = None) -> np.ndarray:
        """6x6 matrix of the linearised coupled system (structure + strip model, no gust),
        state ``[h, h_dot, alpha, alpha_dot, z1, z2]``, at speed ``U`` (default: the model's)."""
        U = self.U if U is None else check_value("U", U)
        b, a = self.b, self.a
        A1, A2 = JONES_A
        B1, B2 = JONES_B
        m = self._m_nc
        # downwash Q = w . [h, h', alpha, alpha', z1, z2]
        w = np.array([0.0, 1.0, U, b * (0.5 - a), 0.0, 0.0])
        lift_c = self.rho * U * b * self.lift_slope * self.span * (
            self.phi0 * w + np.array([0, 0, 0, 0, A1 * B1, A2 * B2]))
        lift_rest = lift_c + m * np.array([0, 0, 0, U, 0, 0])
        moment_rest = self.moment_sign * (self.ac_arm * lift_c + m * np.array([0, 0, 0, -U * b * (0.5 - a), 0, 0]))
        s = self.structure
        spring = s.linear_stiffness_matrix
        force_h = -lift_rest - np.array([spring[0, 0], s.c_h, 0, 0, 0, 0])
        force_alpha = moment_rest - np.array([0, 0, spring[1, 1], s.c_alpha, 0, 0])
        accelerations = self._augmented_inverse @ np.vstack([force_h, force_alpha])
        A = np.zeros((6, 6))
        A[0, 1] = A[2, 3] = 1.0
        A[1], A[3] = accelerations
        A[4] = (U / b) * (w - np.array([0, 0, 0, 0, B1, 0]))
        A[5] = (U / b) * (w - np.array([0, 0, 0, 0, 0, B2]))
        return A


def strip_eigenvalues(params: Parameters, U: float) -> np.ndarray:
    """Eigenvalues (1/s) of the linearised wing + Wagner strip model at speed ``U`` (m/s)."""
    return np.linalg.eigvals(WagnerStrip(params, U=U).state_matrix())


@dataclass(frozen=True)
class StabilityBoundary:
    """First loss of stability of the zero solution as ``U`` grows.

    ``speed`` (m/s); ``kind`` is ``"flutter"`` (a complex pair crosses, Hopf) or
    ``"divergence"`` (a real eigenvalue crosses, static); ``frequency`` (Hz) of the
    crossing pair (0 for divergence).
    """

    speed: float
    kind: str
    frequency: float


def _max_growth(params: Parameters, U: float) -> tuple[float, complex]:
    lam = strip_eigenvalues(params, U)
    k = int(np.argmax(lam.real))
    return float(lam[k].real), complex(lam[k])


def strip_stability_boundary(params: Parameters, *, U_min: float = 0.5, U_max: float = 100.0,
                             U_step: float = 0.25, rtol: float = 1e-12) -> StabilityBoundary:
    """Lowest speed in ``[U_min, U_max]`` (m/s) at which the strip model's largest
    eigenvalue real part crosses zero: a scan with ``U_step`` (m/s), then bisection to
    relative width ``rtol``. Raises ``ValueError`` if the zero solution is unstable at
    ``U_min`` or stable up to ``U_max``."""
    for name, value in (("U_min", U_min), ("U_max", U_max), ("U_step", U_step)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite speed > 0 m/s; got {value!r}")
    if U_max <= U_min:
        raise ValueError(f"U_max must exceed U_min; got U_min={U_min}, U_max={U_max}")
    if _max_growth(params, U_min)[0] >= 0:
        raise ValueError(f"the zero solution is already unstable at U_min = {U_min} m/s")
    low = U_min
    high = None
    U = U_min
    while U < U_max:
        U = min(U + U_step, U_max)
        if _max_growth(params, U)[0] >= 0:
            high = U
            break
        low = U
    if high is None:
        raise ValueError(f"no loss of stability found for U in [{U_min}, {U_max}] m/s")
    while high - low > rtol * high:
        mid = 0.5 * (low + high)
        if _max_growth(params, mid)[0] >= 0:
            high = mid
        else:
            low = mid
    speed = 0.5 * (low + high)
    lam = _max_growth(params, speed)[1]
    oscillatory = abs(lam.imag) > 1e-6
    return StabilityBoundary(speed=speed, kind="flutter" if oscillatory else "divergence",
                             frequency=abs(lam.imag) / (2 * math.pi) if oscillatory else 0.0)
