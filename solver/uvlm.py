"""Unsteady vortex lattice method (UVLM) for a rigid thin wing: public API.

- :class:`RectangularWing` (from :mod:`solver.lattice`): the lattice.
- :class:`UnsteadyVLM`: the time stepper. ``solve`` gives the loads at a trial wing
  position without changing anything; ``advance`` accepts a step (sheds and convects
  the wake). This split is what the strongly coupled aeroelastic integrator needs.
- :func:`steady`: steady polar with a straight semi-infinite wake.
- :func:`prescribed`: a run with prescribed motion ``motion(t) -> (h, h_dot, alpha, alpha_dot)``.

Frames and signs (SI): inertial frame with the free stream ``U`` along +x, ``y`` along
the span, ``z`` up; origin at the root leading edge of the undeflected wing. Plunge
``h`` is positive **down** (the wing's z is ``-h``); pitch ``alpha`` is positive **nose
up**, a rotation about +y through the pivot (elastic axis) at ``x = pivot`` m from the
leading edge. Lift is positive up; moments are positive nose up (about +y).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numba
import numpy as np
import scipy.linalg
import xarray as xr

from .kernels import lattice_segments, lattice_velocity, ring_influence, ring_normal_influence
from .lattice import RectangularWing
from .loads import wing_loads
from .parameters import WakeSettings
from .wake import TARGET_LINES, Wake, far_field

__all__ = [
    "RectangularWing", "WakeSettings", "Kinematics", "UnsteadyVLM", "SolutionDiverged",
    "steady", "prescribed",
]

ExternalVelocity = Callable[[np.ndarray, float], np.ndarray]
"""``(points (n, 3) m, t s) -> velocity (n, 3) m/s`` added to the free stream (e.g. a gust)."""


class SolutionDiverged(RuntimeError):
    """The UVLM produced non-finite values; carries the step, time (s) and cause."""

    def __init__(self, step: int, time: float, cause: str):
        super().__init__(f"UVLM diverged at step {step}, t = {time:.6g} s: {cause}")
        self.step, self.time, self.cause = step, time, cause


@dataclass(frozen=True)
class Kinematics:
    """Rigid-body state of the wing: plunge ``h`` (m, down), ``h_dot`` (m/s), pitch
    ``alpha`` (rad, nose up), ``alpha_dot`` (rad/s)."""

    h: float = 0.0
    h_dot: float = 0.0
    alpha: float = 0.0
    alpha_dot: float = 0.0

    def __post_init__(self) -> None:
        # one test on the common path (two per coupled step), the name only on failure
        if not (math.isfinite(self.h) and math.isfinite(self.h_dot) and math.isfinite(self.alpha)
                and math.isfinite(self.alpha_dot)):
            for name in ("h", "h_dot", "alpha", "alpha_dot"):
                value = getattr(self, name)
                if not math.isfinite(value):
                    raise ValueError(f"{name} must be finite, got {value!r}")


def _check_finite_positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


@dataclass
class Placement:
    """Inertial positions and velocities of the lattice at one wing state (m, m/s)."""

    ring_nodes: np.ndarray       # (nc+1, ny, 3)
    control_points: np.ndarray   # (nc, nh, 3)
    normals: np.ndarray          # (nc, nh, 3)
    chord_tangent: np.ndarray
    span_tangent: np.ndarray
    force_points: np.ndarray     # bound-vortex mid-points
    body_velocity: np.ndarray    # (nc, nh, 3) velocity of the control points
    body_z: np.ndarray           # (3,) body z axis
    moment_point: np.ndarray     # (3,)

    @property
    def trailing_edge(self) -> np.ndarray:
        return self.ring_nodes[-1]


@dataclass
class Solution:
    """Result of :meth:`UnsteadyVLM.solve` at one trial wing state."""

    time: float
    kinematics: Kinematics
    placement: Placement
    gamma: np.ndarray            # (nc, nh) ring circulations (m^2/s)
    wake_velocity: np.ndarray    # (nc, nh, 3) wake-induced velocity at the control points
    pressure: np.ndarray         # (nc, nh) pressure jump (Pa)
    lift: float                  # N
    drag: float                  # N (induced, with leading-edge suction)
    normal_force: float          # N
    moment: float                # N m about the moment point, nose up


@numba.njit(cache=True, error_model="numpy")
def _moved(points, ca, sa, pivot, h):
    """``points`` (..., 3) in the body frame, rotated by the pitch (cosine ``ca``, sine
    ``sa``) about the axis ``x = pivot`` and lowered by the plunge ``h`` (m, down)."""
    flat = points.reshape(-1, 3)
    out = np.empty_like(flat)
    for n in range(flat.shape[0]):
        rx = flat[n, 0] - pivot
        out[n, 0] = ca * rx + sa * flat[n, 2] + pivot
        out[n, 1] = flat[n, 1]
        out[n, 2] = ca * flat[n, 2] - sa * rx - h
    return out.reshape(points.shape)


@numba.njit(cache=True, error_model="numpy")
def _turned(vectors, ca, sa):
    """``vectors`` (..., 3) rotated by the pitch, about +y."""
    flat = vectors.reshape(-1, 3)
    out = np.empty_like(flat)
    for n in range(flat.shape[0]):
        out[n, 0] = ca * flat[n, 0] + sa * flat[n, 2]
        out[n, 1] = flat[n, 1]
        out[n, 2] = ca * flat[n, 2] - sa * flat[n, 0]
    return out.reshape(vectors.shape)


@numba.njit(cache=True, error_model="numpy")
def _rigid_placement(ring_nodes, control_points, normals, chord_tangent, span_tangent, force_points, pivot,
                     moment_x, h, h_dot, alpha, alpha_dot):
    """The body-frame lattice placed at the wing state: the fields of :class:`Placement`,
    in its order. One compiled call: the NumPy form (seven small products and a dozen
    allocations) costs about 0.1 ms a solve."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    cps = _moved(control_points, ca, sa, pivot, h)
    # Rigid-body velocity: plunge (down is -z) plus omega x r with omega = (0, alpha_dot, 0),
    # r from the pivot (pivot, 0, -h).
    velocity = np.empty_like(cps)
    flat_cps = cps.reshape(-1, 3)
    flat_velocity = velocity.reshape(-1, 3)
    for n in range(flat_cps.shape[0]):
        flat_velocity[n, 0] = alpha_dot * (flat_cps[n, 2] + h)
        flat_velocity[n, 1] = 0.0
        flat_velocity[n, 2] = -h_dot - alpha_dot * (flat_cps[n, 0] - pivot)
    body_z = np.array([sa, 0.0, ca])
    moment_point = _moved(np.array([moment_x, 0.0, 0.0]), ca, sa, pivot, h)
    return (_moved(ring_nodes, ca, sa, pivot, h), cps, _turned(normals, ca, sa), _turned(chord_tangent, ca, sa),
            _turned(span_tangent, ca, sa), _moved(force_points, ca, sa, pivot, h), velocity, body_z, moment_point)


#: ``_control_point_flow``'s external velocity where there is none (an empty array: one type)
_NO_EXTERNAL_VELOCITY = np.zeros((0, 0, 3))


@numba.njit(cache=True, error_model="numpy")
def _control_point_flow(external, U, body_velocity, wake_velocity, normals):
    """At the control points (nc, nh): the kinematic velocity (free stream ``U`` along +x
    plus ``external``, less the body's velocity; ``external`` of size 0 is none), the total
    velocity ``q`` (kinematic plus ``wake_velocity``) and the no-penetration right-hand side
    ``-(q . n)`` (nc * nh,), row-major: the NumPy form's operations in its order, in one
    compiled call (the same bits)."""
    n_chord, n_half = body_velocity.shape[0], body_velocity.shape[1]
    kinematic = np.empty((n_chord, n_half, 3))
    q = np.empty((n_chord, n_half, 3))
    rhs = np.empty(n_chord * n_half)
    for i in range(n_chord):
        for j in range(n_half):
            for c in range(3):
                stream = external[i, j, c] if external.size else 0.0
                if c == 0:
                    stream += U
                kinematic[i, j, c] = stream - body_velocity[i, j, c]
                q[i, j, c] = kinematic[i, j, c] + wake_velocity[i, j, c]
            rhs[i * n_half + j] = -(q[i, j, 0] * normals[i, j, 0] + q[i, j, 1] * normals[i, j, 1]
                                    + q[i, j, 2] * normals[i, j, 2])
    return kinematic, q, rhs


class UnsteadyVLM:
    """Time-stepping UVLM on a rigid wing with a free wake.

    Parameters
    ----------
    wing : RectangularWing
    U : float
        Free-stream speed (m/s), along +x.
    dt : float
        Time step (s); the wake rows are ``U dt`` long.
    rho : float
        Air density (kg/m^3).
    pivot : float
        Pitch axis, m from the leading edge (the elastic axis). Default: quarter chord.
    moment_point : float
        Moment reference, m from the leading edge, moving with the wing. Default: ``pivot``.
    wake : WakeSettings
        Far-wake policy and vortex core fraction (:class:`solver.parameters.WakeSettings`,
        see :mod:`solver.wake`). Default: the config schema's defaults.
    core_radius : float, optional
        Vatistas core radius (m, > 0), in place of the settings' fraction of the smallest
        panel side: for the stand-alone commands, whose option is a length.
    external_velocity : callable, optional
        ``(points, t) -> velocity`` added to the free stream at control points and wake
        nodes (a gust).
    circulation_rate_factor : float
        Factor on the ``rho dG/dt`` term of the pressure difference and the induced drag
        (:mod:`solver.loads`): 1 as derived (default), 0 left out, -1 reversed.
    """

    def __init__(self, wing: RectangularWing, *, U: float, dt: float, rho: float = 1.225,
                 pivot: float | None = None, moment_point: float | None = None,
                 wake: WakeSettings | None = None, core_radius: float | None = None,
                 external_velocity: ExternalVelocity | None = None, circulation_rate_factor: float = 1.0):
        if not isinstance(wing, RectangularWing):
            raise ValueError(f"wing must be a RectangularWing, got {type(wing).__name__}")
        self.wing = wing
        self.U = _check_finite_positive("U", U)
        self.dt = _check_finite_positive("dt", dt)
        self.rho = _check_finite_positive("rho", rho)
        self.pivot = 0.25 * wing.chord if pivot is None else float(pivot)
        self.moment_point = self.pivot if moment_point is None else float(moment_point)
        for name, value in (("pivot", self.pivot), ("moment_point", self.moment_point)):
            if not math.isfinite(value):
                raise ValueError(f"{name} must be finite (m from the leading edge), got {value!r}")
        self.settings = wake if wake is not None else WakeSettings()
        if not isinstance(self.settings, WakeSettings):
            raise ValueError(f"wake must be a WakeSettings, got {type(self.settings).__name__}")
        if core_radius is not None and not (math.isfinite(core_radius) and core_radius > 0):
            raise ValueError(f"core_radius must be a finite length > 0 m or None, got {core_radius!r}")
        self.core_radius = (self.settings.core_radius(wing.smallest_panel_side) if core_radius is None
                            else float(core_radius))
        self.external_velocity = external_velocity
        if circulation_rate_factor not in (1.0, 0.0, -1.0):
            raise ValueError(f"circulation_rate_factor must be 1 (as derived), 0 (left out) or -1 (reversed), "
                             f"got {circulation_rate_factor!r}")
        self.circulation_rate_factor = float(circulation_rate_factor)
        self.symmetric = wing.symmetric

        # Body-frame geometry that the rigid motion only rotates and translates.
        panel = wing.panel_nodes
        ring = wing.ring_nodes
        chord_vec = 0.5 * ((panel[1:, :-1] - panel[:-1, :-1]) + (panel[1:, 1:] - panel[:-1, 1:]))
        span_vec = 0.5 * ((panel[:-1, 1:] - panel[:-1, :-1]) + (panel[1:, 1:] - panel[1:, :-1]))
        self._chord_length = np.linalg.norm(chord_vec, axis=-1)
        self._span_length = np.linalg.norm(span_vec, axis=-1)
        self._chord_tangent = np.ascontiguousarray(chord_vec / self._chord_length[..., None])
        self._span_tangent = np.ascontiguousarray(span_vec / self._span_length[..., None])
        self._force_points = np.ascontiguousarray(0.5 * (ring[:-1, :-1] + ring[:-1, 1:]))
        self._body_ring_nodes = np.ascontiguousarray(ring, dtype=np.float64)
        self._body_control_points = np.ascontiguousarray(wing.control_points, dtype=np.float64)
        self._body_normals = np.ascontiguousarray(wing.normals, dtype=np.float64)

        # The wing's own influence is invariant under rigid motion: factor it once.
        cps, normals = wing.control_points, wing.normals
        self._influence = ring_influence(cps, normals, ring, self.core_radius, self.symmetric)
        self._lu = scipy.linalg.lu_factor(self._influence)
        # LAPACK's getrs on those factors, as scipy.linalg.lu_solve calls it (the same bits),
        # without lu_solve's checks, which cost 60 us a solve against the solve's 5 us.
        self._getrs = scipy.linalg.get_lapack_funcs("getrs", (self._lu[0],))
        self._inverse: np.ndarray | None = None  # A^-1, built on first use (wake.shed_weight > 0)
        self._trailing_wash = ring_influence(cps, normals, ring, self.core_radius, self.symmetric,
                                             legs="trailing")

        self.wake = Wake(ring.shape[1])
        self._lumped_rows: tuple | None = None  # _inducing_rows's, for the wake's arrays it names
        self.gamma_previous = np.zeros((wing.n_chord, wing.n_half))
        self.time = 0.0
        self.step = 0

    # ------------------------------------------------------------------ geometry
    def placement(self, kin: Kinematics) -> Placement:
        """Inertial lattice at wing state ``kin``."""
        return Placement(*_rigid_placement(self._body_ring_nodes, self._body_control_points, self._body_normals,
                                           self._chord_tangent, self._span_tangent, self._force_points, self.pivot,
                                           self.moment_point, kin.h, kin.h_dot, kin.alpha, kin.alpha_dot))

    def _external(self, points: np.ndarray, t: float) -> np.ndarray:
        if self.external_velocity is None:
            return np.zeros_like(points)
        flat = points.reshape(-1, 3)
        v = np.asarray(self.external_velocity(flat, t), dtype=float)
        if v.shape != flat.shape:
            raise ValueError(f"external_velocity must return shape {flat.shape}, got {v.shape}")
        return v.reshape(points.shape)

    def _free_stream(self, points: np.ndarray, t: float) -> np.ndarray:
        v = self._external(points, t)
        v[..., 0] += self.U
        return v

    def _wake_lattice(self, placement: Placement) -> tuple[np.ndarray, np.ndarray]:
        return self.wake.lattice(placement.trailing_edge)

    def _target_blocks(self, n_nodes: int) -> list[tuple[int, int]]:
        """The free node lines ``(first, last)`` of each block of points that shares one
        inducing lattice (:data:`solver.wake.TARGET_LINES` lines a block)."""
        n_free = n_nodes if self.settings.free_rows is None else min(n_nodes, self.settings.free_rows + 1)
        if self.settings.lump_ratio == 0.0 or n_free <= TARGET_LINES:
            return [(0, n_free - 1)] if n_free else []
        return [(i, min(i + TARGET_LINES, n_free) - 1) for i in range(0, n_free, TARGET_LINES)]

    def _inducing_rows(self, nodes: np.ndarray, gamma: np.ndarray, block: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """The wake lattice ``(nodes, gamma)`` (this wake's, :meth:`_wake_lattice`) as it
        induces velocity at the node lines ``block`` = ``(first, last)`` and near them, the
        other rows lumped by the settings' ``lump_ratio`` (:func:`solver.wake.far_field`;
        unchanged at 0), without its line 0: the node lines behind the trailing edge and
        every row's circulation.

        Line 0 is the trailing edge, which far_field never groups, so the rest depends on
        the wake alone: it is kept for the wake's arrays (replaced, never changed in place,
        when the wake changes) and this block, and a step's first solve and its advance
        lump the same rows once. The same arrays, bit for bit, as lumping twice."""
        cached = self._lumped_rows
        if cached is None or cached[0] is not self.wake.nodes or cached[1] is not self.wake.gamma \
                or cached[2] != block:
            coarse_nodes, coarse_gamma = far_field(nodes, gamma, block[0], block[1], self.settings.lump_ratio)
            cached = self._lumped_rows = (self.wake.nodes, self.wake.gamma, block, coarse_nodes[1:], coarse_gamma)
        return cached[3], cached[4]

    def wake_velocity(self, placement: Placement, rows: str = "all") -> np.ndarray:
        """Velocity (m/s) the wake induces at the control points of ``placement``.

        ``rows``: ``"all"``, ``"newest"`` (the row attached to the trailing edge, which
        moves with the wing) or ``"older"`` (every other row; fixed within a step). The
        rows induce as the settings' ``lump_ratio`` lumps them for the first block of free
        node lines (the frozen rows behind it, at the defaults).
        """
        if rows == "newest":
            # Lines 0 and 1 are never lumped (solver.wake.far_field keeps line 0, the first
            # block's lines and groups of one unchanged, bit for bit): skip the lumping,
            # and the copy of the whole wake, which this per-solve call would pay for.
            nodes, gamma = self.wake.lattice(placement.trailing_edge, rows=1)
            return self._lattice_velocity(placement.control_points, nodes, gamma)
        if rows not in ("all", "older"):
            raise ValueError(f"rows must be 'all', 'newest' or 'older', got {rows!r}")
        nodes, gamma = self._wake_lattice(placement)
        blocks = self._target_blocks(nodes.shape[0])
        behind, gamma = self._inducing_rows(nodes, gamma, blocks[0] if blocks else (0, 0))
        if rows == "older":
            return self._lattice_velocity(placement.control_points, behind, gamma[1:])
        return self._lattice_velocity(placement.control_points, np.concatenate((nodes[:1], behind), axis=0), gamma)

    def _lattice_velocity(self, points: np.ndarray, nodes: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        if gamma.size == 0 or points.size == 0:
            return np.zeros_like(points)
        return lattice_velocity(points, nodes, gamma, self.core_radius, self.symmetric)

    # ------------------------------------------------------------------ solve
    def solve(self, t: float, kin: Kinematics, *, wake_velocity: np.ndarray | None = None,
              placement: Placement | None = None, rate_interval: float | None = None,
              _influence_lu=None, _steady_wake: tuple | None = None) -> Solution:
        """Bound circulation and loads at time ``t`` (s) with the wing at ``kin``.

        Does not change the solver. ``wake_velocity`` (nc, nh, 3), if given, is used
        instead of recomputing the wake-induced velocity at the control points (the
        coupled integrator reuses part of it within a step); ``placement``, if given,
        must be ``self.placement(kin)``. ``rate_interval`` (s, > 0; default ``dt``) is the
        time since the last accepted state, over which ``dG/dt`` is differenced: ``dt`` at
        a step's own time, ``dt/2`` at a Runge--Kutta midpoint stage (the start-up,
        :mod:`solver.integrator`).
        """
        pl = self.placement(kin) if placement is None else placement
        if _steady_wake is not None:
            # The steady wake's influence is in the (augmented) matrix, not the RHS.
            wake_velocity = np.zeros_like(pl.control_points)
        elif wake_velocity is None:
            wake_velocity = self.wake_velocity(pl)
        external = (self._external(pl.control_points, t) if self.external_velocity is not None
                    else _NO_EXTERNAL_VELOCITY)
        kinematic, q, rhs = _control_point_flow(external, self.U, pl.body_velocity, wake_velocity, pl.normals)
        shed = self.settings.shed_weight if (_steady_wake is None and self.wake.n_rows) else 0.0
        if shed:
            gamma, wake_velocity = self._solve_with_newest_row(pl, rhs, wake_velocity, shed)
        else:
            gamma = self._solve_influence(rhs, _influence_lu).reshape(self.gamma_previous.shape)
        gamma_previous = gamma if _steady_wake is not None else self.gamma_previous
        if _steady_wake is not None:
            # A steady wake carries the trailing-edge circulation to infinity.
            nodes, _ = _steady_wake
            gamma_w = gamma[-1:].copy()
            wake_velocity = self._lattice_velocity(pl.control_points, nodes, gamma_w)
            q = kinematic + wake_velocity
        interval = self.dt if rate_interval is None else float(rate_interval)
        if not (math.isfinite(interval) and interval > 0):
            raise ValueError(f"rate_interval must be a finite time > 0 s (since the last accepted state); "
                             f"got {rate_interval!r}")
        trailing_wash = (self._trailing_wash @ gamma.ravel()).reshape(gamma.shape)  # BLAS, as it always was
        dp, totals, finite = wing_loads(gamma, gamma_previous, interval, q, trailing_wash, wake_velocity, pl.normals,
                                        pl.chord_tangent, pl.span_tangent, self._chord_length, self._span_length,
                                        self.wing.areas, pl.body_z, pl.force_points, pl.moment_point, self.rho,
                                        self.symmetric, self.circulation_rate_factor)
        if not finite:
            raise SolutionDiverged(self.step, t, "non-finite circulation or loads "
                                   f"(max |velocity| at the control points = {np.max(np.abs(q)):.3g} m/s)")
        return Solution(time=t, kinematics=kin, placement=pl, gamma=gamma, wake_velocity=wake_velocity,
                        pressure=dp, **totals)

    def _solve_influence(self, rhs: np.ndarray, factors=None) -> np.ndarray:
        """``A^-1 rhs`` from the LU factors of the wing's matrix (or ``factors``, another
        matrix's ``scipy.linalg.lu_factor``)."""
        lu, piv = self._lu if factors is None else factors
        x, info = self._getrs(lu, piv, rhs)
        if info != 0:
            raise ValueError(f"LAPACK getrs: illegal value in argument {-info}")
        return x

    def _solve_with_newest_row(self, pl: Placement, rhs: np.ndarray, wake_velocity: np.ndarray,
                               shed: float) -> tuple[np.ndarray, np.ndarray]:
        """Bound circulation with the newest wake row carrying ``(1 - w) G_prev + w G_TE``
        (``w = wake.shed_weight``), where ``G_prev`` is its stored circulation (the previous
        step's trailing-edge value, already in ``rhs`` and ``wake_velocity``) and ``G_TE``
        the unknown trailing-edge row of this solve.

        The system ``(A + w B S) G = rhs + w B G_prev`` (``B``: the newest row's normal
        influence per unit ring circulation, ``S``: the selection of the trailing-edge
        panels) is solved by the Woodbury identity on the rigid wing's own matrix ``A``
        (its factors and inverse), a rank-``n_span`` update. Returns the circulation and the wake velocity at the
        control points with the newest row's final circulation."""
        nodes, gamma_w = self._wake_lattice(pl)
        newest = nodes[:2]
        g_prev = gamma_w[0]
        n_te = g_prev.size
        te = slice(self.gamma_previous.size - n_te, None)  # the trailing-edge row, row-major last
        update = shed * ring_normal_influence(pl.control_points, pl.normals, newest, self.core_radius, self.symmetric)
        base = self._solve_influence(rhs + update @ g_prev)
        if self._inverse is None:
            # A^-1 B by one small product: LAPACK's solve with a matrix right-hand side costs
            # milliseconds here (measured 4 ms against 20 us for the product, 28 x 7).
            self._inverse = np.linalg.inv(self._influence)
        z = self._inverse @ update
        capacitance = np.eye(n_te) + z[te]
        gamma = base - z @ np.linalg.solve(capacitance, base[te])
        change = (shed * (gamma[te] - g_prev))[None]
        wake_velocity = wake_velocity + self._lattice_velocity(pl.control_points, newest, change)
        return gamma.reshape(self.gamma_previous.shape), wake_velocity

    def newest_row_circulation(self, solution: Solution) -> np.ndarray:
        """The newest wake row's circulation (m^2/s) in ``solution``: the stored previous
        trailing-edge value, moved by ``wake.shed_weight`` towards the solution's own."""
        g_prev = self.wake.gamma[0]
        return g_prev + self.settings.shed_weight * (solution.gamma[-1] - g_prev)

    # ------------------------------------------------------------------ advance
    def advance(self, solution: Solution) -> None:
        """Accept ``solution`` as the state at its time: convect the wake over one step
        and shed the trailing-edge circulation into a new row."""
        t = solution.time
        pl = solution.placement
        if self.settings.shed_weight and self.wake.n_rows:
            # the newest row keeps the circulation it had in the accepted solution
            self.wake.gamma = self.wake.gamma.copy()
            self.wake.gamma[0] = self.newest_row_circulation(solution)
        wake_nodes, wake_gamma = self._wake_lattice(pl)          # TE line first
        n_nodes = wake_nodes.shape[0]
        velocity = self._free_stream(wake_nodes, t)
        for first, last in self._target_blocks(n_nodes):
            # Everything induces: the wing rings and the wake rows (lumped far from this
            # block of free node lines as the settings say), merged into one lattice.
            behind, inducing_gamma = self._inducing_rows(wake_nodes, wake_gamma, (first, last))
            all_nodes = np.concatenate((pl.ring_nodes, behind), axis=0)
            all_gamma = np.concatenate((solution.gamma, inducing_gamma), axis=0)
            velocity[first:last + 1] += self._lattice_velocity(wake_nodes[first:last + 1], all_nodes, all_gamma)
        moved = wake_nodes + self.dt * velocity
        if not np.all(np.isfinite(moved)):
            raise SolutionDiverged(self.step, t, "non-finite wake node positions")
        if self.symmetric:
            moved[:, 0, 1] = 0.0  # root nodes stay on the mirror plane
        self.wake.shed(moved, solution.gamma[-1].copy(), self.settings)
        self.gamma_previous = solution.gamma.copy()
        self.time = t + self.dt
        self.step += 1

    # ------------------------------------------------------------------ checks / state
    def circulation_budget(self, solution: Solution) -> tuple[np.ndarray, np.ndarray]:
        """Per spanwise strip: (bound circulation, wake circulation), m^2/s.

        Bound: the spanwise bound vortices on the wing (K&P rings, all but the
        trailing-edge line). Wake: every spanwise vortex from the trailing-edge line
        back, i.e. the vorticity shed so far plus the starting vortex. Kelvin's theorem
        says they sum to zero.
        """
        nodes, gamma_w = self._wake_lattice(solution.placement)
        if gamma_w.shape[0]:
            gamma_w = gamma_w.copy()
            gamma_w[0] = self.newest_row_circulation(solution)
        wing_nodes = solution.placement.ring_nodes
        all_nodes = np.concatenate((wing_nodes, nodes[1:]), axis=0)
        all_gamma = np.concatenate((solution.gamma, gamma_w), axis=0)
        n_y = wing_nodes.shape[1]
        n_span_segments = (all_gamma.shape[0] + 1) * (n_y - 1)
        _, _, g = lattice_segments(all_nodes, all_gamma, self.symmetric)
        span = g[:n_span_segments].reshape(all_gamma.shape[0] + 1, n_y - 1)
        nc = self.wing.n_chord
        return span[:nc].sum(axis=0), span[nc:].sum(axis=0)

    def get_state(self) -> dict:
        """Everything that changes in time, for a bit-identical restore."""
        return {"time": self.time, "step": self.step, "gamma_previous": self.gamma_previous.copy(),
                **{f"wake_{k}": v for k, v in self.wake.get_state().items()}}

    def set_state(self, state: dict) -> None:
        self.time = float(state["time"])
        self.step = int(state["step"])
        self.gamma_previous = np.array(state["gamma_previous"], dtype=float)
        self.wake.set_state({k[5:]: v for k, v in state.items() if k.startswith("wake_")})


# ---------------------------------------------------------------------------
# Steady polar
# ---------------------------------------------------------------------------

def _as_angles(name: str, alpha) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(alpha, dtype=float))
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite scalar or 1-D array of angles in rad, got {alpha!r}")
    if np.any(np.abs(arr) >= math.pi / 2):
        raise ValueError(f"{name} must lie in (-pi/2, pi/2) rad, got {alpha!r}")
    return arr


def _coefficient_attrs(ds: xr.Dataset, wing: RectangularWing, U: float, rho: float) -> None:
    ds["CL"].attrs.update(units="1", long_name="lift coefficient L / (q c b)")
    ds["CDi"].attrs.update(units="1", long_name="induced drag coefficient, with leading-edge suction")
    ds["CM"].attrs.update(units="1", long_name="pitching moment coefficient M / (q c^2 b), nose up")
    ds["CN"].attrs.update(units="1", long_name="normal force coefficient N / (q c b)")
    ds.attrs.update(chord=wing.chord, span=wing.span, n_chord=wing.n_chord, n_span=wing.n_span,
                    camber=wing.camber, spacing=str(wing.spacing), symmetric=int(wing.symmetric),
                    aspect_ratio=wing.aspect_ratio, U=U, rho=rho, Conventions="CF-1.10")


def steady(wing: RectangularWing, alpha, U: float = 1.0, rho: float = 1.225, x_ref: float | None = None,
           core_radius: float | None = None) -> xr.Dataset:
    """Steady loads at angles ``alpha`` (rad, scalar or 1-D array).

    The wake is one straight row of rings per spanwise strip from the trailing edge
    along the free stream to 10^3 spans downstream, carrying the trailing-edge
    circulation (the steady Kutta condition), solved together with the wing.
    ``x_ref``: moment reference, m from the leading edge (default quarter chord).

    Returns a Dataset over ``alpha`` (rad) with ``CL``, ``CDi``, ``CM``, ``CN``.
    """
    angles = _as_angles("alpha", alpha)
    U = _check_finite_positive("U", U)
    x_ref = 0.25 * wing.chord if x_ref is None else float(x_ref)
    stepper = UnsteadyVLM(wing, U=U, dt=1.0, rho=rho, pivot=x_ref, moment_point=x_ref,
                          core_radius=core_radius)
    q_area = 0.5 * rho * U**2 * wing.area
    out = {k: np.empty(angles.size) for k in ("CL", "CDi", "CM", "CN")}
    far = 1e3 * wing.span
    for n, a in enumerate(angles):
        kin = Kinematics(alpha=float(a))
        pl = stepper.placement(kin)
        te = pl.trailing_edge
        nodes = np.stack((te, te + np.array([far, 0.0, 0.0])))
        # The wake row of strip j carries G_TE,j: add its influence to the TE rings' columns.
        wake_matrix = ring_influence(pl.control_points, pl.normals, nodes, stepper.core_radius, wing.symmetric)
        matrix = stepper._influence.copy()
        matrix[:, -wing.n_half:] += wake_matrix
        sol = stepper.solve(0.0, kin, _influence_lu=scipy.linalg.lu_factor(matrix),
                            _steady_wake=(nodes, None))
        out["CL"][n] = sol.lift / q_area
        out["CDi"][n] = sol.drag / q_area
        out["CM"][n] = sol.moment / (q_area * wing.chord)
        out["CN"][n] = sol.normal_force / q_area
    ds = xr.Dataset({k: ("alpha", v) for k, v in out.items()}, coords={"alpha": angles})
    ds["alpha"].attrs.update(units="rad", long_name="angle of attack")
    _coefficient_attrs(ds, wing, U, rho)
    ds.attrs["x_ref"] = x_ref
    return ds


# ---------------------------------------------------------------------------
# Prescribed motion
# ---------------------------------------------------------------------------

Motion = Callable[[float], Sequence[float]]


def prescribed(wing: RectangularWing, motion: Motion, U: float, dt: float, t_end: float, *,
               rho: float = 1.225, pivot: float | None = None, x_ref: float | None = None,
               free_rows: int | None = WakeSettings.free_rows, max_rows: int | None = WakeSettings.max_rows,
               lump_ratio: float = WakeSettings.lump_ratio, shed_weight: float = WakeSettings.shed_weight,
               core_radius: float | None = None, external_velocity: ExternalVelocity | None = None,
               progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
    """Run the UVLM with prescribed rigid motion.

    ``motion(t)`` returns ``(h, h_dot, alpha, alpha_dot)`` in m, m/s, rad, rad/s at time
    ``t`` (s). Loads are computed at ``t = 0, dt, ..., t_end``; the wing starts
    impulsively at ``t = 0`` with no wake. ``pivot``: pitch axis, ``x_ref``: moment
    reference, both m from the leading edge (defaults: quarter chord). The wake
    settings (``free_rows``, ``max_rows``, ``lump_ratio``, ``shed_weight``, ``core_radius``) default to the values of the
    convergence study (``docs/studies/wake-convergence.md``) and of the cost measurements
    (``docs/performance.md``); ``free_rows=None, max_rows=None`` is an untruncated free
    wake, and ``lump_ratio=0`` makes every row induce exactly (:func:`solver.wake.far_field`).

    Returns a Dataset over ``time`` (s) with ``CL``, ``CDi``, ``CM``, ``CN``, ``lift`` (N),
    ``moment`` (N m), ``h`` (m), ``alpha`` (rad), ``wake_rows``.
    """
    dt = _check_finite_positive("dt", dt)
    t_end = _check_finite_positive("t_end", t_end)
    if not callable(motion):
        raise ValueError("motion must be a callable t -> (h, h_dot, alpha, alpha_dot)")
    n_steps = int(round(t_end / dt))
    if n_steps < 1:
        raise ValueError(f"t_end must be at least one time step dt = {dt} s, got {t_end}")
    stepper = UnsteadyVLM(wing, U=U, dt=dt, rho=rho, pivot=pivot, moment_point=x_ref,
                          wake=WakeSettings(free_rows=free_rows, max_rows=max_rows, lump_ratio=lump_ratio,
                                            shed_weight=shed_weight),
                          core_radius=core_radius, external_velocity=external_velocity)
    n = n_steps + 1
    record = {k: np.empty(n) for k in ("CL", "CDi", "CM", "CN", "lift", "moment", "h", "alpha", "wake_rows")}
    q_area = 0.5 * stepper.rho * stepper.U**2 * wing.area
    times = np.arange(n) * dt
    for step, t in enumerate(times):
        values = tuple(float(v) for v in motion(float(t)))
        if len(values) != 4:
            raise ValueError("motion(t) must return four numbers (h, h_dot, alpha, alpha_dot)")
        kin = Kinematics(*values)
        sol = stepper.solve(float(t), kin)
        record["CL"][step] = sol.lift / q_area
        record["CDi"][step] = sol.drag / q_area
        record["CM"][step] = sol.moment / (q_area * wing.chord)
        record["CN"][step] = sol.normal_force / q_area
        record["lift"][step] = sol.lift
        record["moment"][step] = sol.moment
        record["h"][step] = kin.h
        record["alpha"][step] = kin.alpha
        record["wake_rows"][step] = stepper.wake.n_rows
        if step < n - 1:
            stepper.advance(sol)
        if progress is not None:
            progress(step + 1, n)
    ds = xr.Dataset({k: ("time", v) for k, v in record.items()}, coords={"time": times})
    ds["time"].attrs.update(units="s", long_name="time", standard_name="time")
    ds["lift"].attrs.update(units="N", long_name="lift, positive up")
    ds["moment"].attrs.update(units="N m", long_name="pitching moment about x_ref, nose up")
    ds["h"].attrs.update(units="m", long_name="plunge displacement, positive down")
    ds["alpha"].attrs.update(units="rad", long_name="pitch angle, nose up")
    ds["wake_rows"].attrs.update(units="1", long_name="wake rows present during the solve")
    _coefficient_attrs(ds, wing, stepper.U, stepper.rho)
    ds.attrs.update(dt=dt, t_end=t_end, pivot=stepper.pivot, x_ref=stepper.moment_point,
                    free_rows=-1 if free_rows is None else free_rows,
                    max_rows=-1 if max_rows is None else max_rows, lump_ratio=stepper.settings.lump_ratio,
                    core_radius=stepper.core_radius)
    return ds
