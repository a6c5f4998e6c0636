"""The UVLM behind the :class:`~solver.aero.AerodynamicModel` interface (strong coupling).

Per time level the coupled integrator calls ``begin_step``, then ``loads`` at every
trial state of the corrector, then ``accept`` with the final state (``docs/coupling.md``).

What is held within a step, and why it may be:

- the wake (geometry and circulations): it is shed and convected once per accepted
  step, in ``accept``, with the converged state (docs/model.md, the coupling);
- the velocity that the wake's *older* rows (all but the newest) induce at the control
  points: computed at the first trial state of the step and reused by every
  corrector iteration. Those rows do not move within a step; only the control points
  do, by the corrector's tiny updates, and the induced field is smooth there.
  ``tests/unit/test_aero_uvlm.py`` shows the reuse changes the converged loads by
  less than the corrector tolerance.

What is recomputed per trial state: the wing's placement and body velocity, the
newest wake row (its front edge is the trailing edge, which moves with the trial
state), the bound circulation (one LU back-substitution; the wing's own influence
matrix is factored once) and the loads.
"""

from __future__ import annotations

import numpy as np

from .aero import AerodynamicModel, SteadyLoads
from .integrator import NonFiniteState
from .parameters import Parameters
from .uvlm import (
    Kinematics,
    RectangularWing,
    Solution,
    SolutionDiverged,
    UnsteadyVLM,
    steady,
)


def wing_from(params: Parameters) -> RectangularWing:
    """The lattice of the configured wing."""
    lat = params.lattice
    return RectangularWing(params.chord, params.span, lat.n_chord, lat.n_span, camber=lat.camber,
                           spacing=lat.spacing, symmetric=lat.symmetric)


class UVLMAero(AerodynamicModel):
    """3-D UVLM loads on the elastically mounted wing.

    Parameters
    ----------
    params : Parameters
        Wing, lattice, wake and time-step settings; the pivot and moment reference is
        the elastic axis ``params.x_ea`` (m from the leading edge). ``params.load_method``
        (the readings study) may reverse the moment the structure sees and scale the
        pressure's dG/dt term (:class:`~solver.uvlm.UnsteadyVLM`'s ``circulation_rate_factor``).
    U : float
        Free-stream speed (m/s).
    gust : object with ``velocity(points, t)``, optional
        External velocity field (e.g. :class:`~solver.gust.OneMinusCosineGust`) seen by
        the control points and the wake nodes.
    reuse_wake_velocity : bool
        Hold the older wake rows' induced velocity within a step (default). ``False``
        recomputes it at every trial state (used to verify the shortcut).
    """

    n_states = 0
    name = "uvlm"
    mirror_lower_spectra = True  # a spectrum costs hundreds of UVLM steps
    config_sections = ("lattice", "wake")

    def __init__(self, params: Parameters, *, U: float, gust=None, reuse_wake_velocity: bool = True):
        self.params = params
        self.wing = wing_from(params)
        self.vlm = UnsteadyVLM(self.wing, U=U, dt=params.time_step(U), rho=params.rho, pivot=params.x_ea,
                               moment_point=params.x_ea, wake=params.wake,
                               external_velocity=None if gust is None else gust.velocity,
                               circulation_rate_factor=params.load_method.circulation_rate_factor)
        self.moment_sign = params.load_method.moment_sign
        self.reuse_wake_velocity = reuse_wake_velocity
        self._older_rows_velocity: np.ndarray | None = None
        self._last: Solution | None = None
        #: the time level being solved for (s), set by begin_step; None outside a step
        self._step_time: float | None = None

    @property
    def dt(self) -> float:
        return self.vlm.dt

    @property
    def settle_steps(self) -> int:
        """``wake.max_rows`` plus 40: the wing held still, the wake reaches its full, fixed
        length, and 40 more steps (10 c of wake at the default step) let its newest, free
        rows settle."""
        return int(self.params.wake.max_rows) + 40

    @classmethod
    def steady_loads(cls, params: Parameters) -> SteadyLoads:
        """The steady UVLM (:func:`solver.uvlm.steady`: a straight wake to 10^3 spans) on the
        configured lattice; independent of ``h`` (a rigid translation). The steady solve
        keeps :func:`~solver.uvlm.steady`'s own vortex core (the schema's default fraction),
        not ``params.wake.core_radius_fraction``, as the equilibria always have. The moment
        is reversed where ``load_method.pitching_moment`` says so; the dG/dt term is zero
        in steady flow, whatever ``load_method.circulation_rate_term`` says."""
        wing = wing_from(params)
        moment_sign = params.load_method.moment_sign
        cache: dict[float, tuple[float, float]] = {}

        def coefficients(alpha: float) -> tuple[float, float]:
            # CL, CM of the steady potential flow do not depend on U: cache them by alpha,
            # the finite differences in U then cost nothing.
            if alpha not in cache:
                if len(cache) > 4096:
                    cache.clear()
                ds = steady(wing, [alpha], U=1.0, rho=params.rho, x_ref=params.x_ea)
                cache[alpha] = (float(ds.CL[0]), float(ds.CM[0]))
            return cache[alpha]

        def loads(h: float, alpha: float, U: float) -> tuple[float, float]:
            CL, CM = coefficients(float(alpha))
            q_area = 0.5 * params.rho * U * U * wing.area
            return CL * q_area, moment_sign * CM * q_area * wing.chord

        return loads

    def begin_step(self, t_new: float) -> None:
        self._older_rows_velocity = None
        self._step_time = float(t_new)

    def solve(self, t: float, x: np.ndarray) -> Solution:
        """Full UVLM solution at a trial state (does not change the wake)."""
        kin = Kinematics(float(x[0]), float(x[1]), float(x[2]), float(x[3]))
        placement = self.vlm.placement(kin)
        if self._older_rows_velocity is None or not self.reuse_wake_velocity:
            self._older_rows_velocity = self.vlm.wake_velocity(placement, rows="older")
        velocity = self._older_rows_velocity + self.vlm.wake_velocity(placement, rows="newest")
        # dG/dt over the time since the last accepted state: dt at the step's own time
        # (exactly: t == _step_time), less at a Runge-Kutta start-up midpoint stage. The
        # wake seen there is the step's (convected to its end), an O(dt) inconsistency of
        # the size of the wake's own first-order time discretisation (docs/studies/first-look.md).
        interval = None
        if self._step_time is not None and t != self._step_time:
            interval = self.dt - (self._step_time - t)
        return self.vlm.solve(t, kin, wake_velocity=velocity, placement=placement, rate_interval=interval)

    def loads(self, t: float, x: np.ndarray, z: np.ndarray) -> tuple[float, float, np.ndarray]:
        try:
            self._last = self.solve(t, x)
        except (SolutionDiverged, ValueError) as err:
            # A non-finite trial state (ValueError from Kinematics) or non-finite loads:
            # the coupled run stops and marks its output failed at this time.
            raise NonFiniteState(t, str(err)) from err
        return self._last.lift, self.moment_sign * self._last.moment, np.zeros(0)

    def accept(self, t: float, x: np.ndarray, z: np.ndarray) -> None:
        last = self._last
        same = last is not None and last.time == t and np.array_equal(
            [last.kinematics.h, last.kinematics.h_dot, last.kinematics.alpha, last.kinematics.alpha_dot], x)
        try:
            self.vlm.advance(last if same else self.solve(t, x))
        except SolutionDiverged as err:
            raise NonFiniteState(t, str(err)) from err
        self._older_rows_velocity = None
        self._step_time = None

    def get_state(self) -> dict:
        return self.vlm.get_state()

    def set_state(self, state: dict) -> None:
        self.vlm.set_state(state)
        self._older_rows_velocity = None
        self._last = None
        self._step_time = None
