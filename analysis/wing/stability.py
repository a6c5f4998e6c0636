"""The wing's linear stability: its one-step map, its equilibria as fixed points, their
spectra, bifurcation speeds, and the equilibria dataset (``python -m analysis equilibria``).

Wing equilibria as fixed points of the discrete map (:func:`wing_equilibrium_state`):
the structure is held at a trial ``(h, alpha)`` at rest while the aerodynamic model is
stepped (the UVLM sheds and convects its wake; a fixed-length wake converges
geometrically), and the structural position is corrected every few steps by a Newton
step with the steady-aeroelastic Jacobian of :mod:`analysis.wing.equilibria` (a
Newton--Picard split: Picard iteration for the wake, Newton for the structure). The
result is assembled into a :class:`solver.State` whose Hamming history is at rest.
Its spectrum is the generic one of :mod:`analysis.stability.linear`
(:func:`~analysis.stability.linear.linear_stability`), and bifurcation speeds are
located by :func:`~analysis.stability.linear.locate_crossing`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np
import xarray as xr

from solver import CoupledDynamics
from solver.coupled import aero_model_type
from solver.integrator import IntegrationFailure
from solver.io import provenance

from ..stability.equilibria import ROUND_OFF_ALLOWANCE, NewtonFailure, static_jacobian
from ..stability.linear import CLOCK_KEYS, Crossing, linear_stability, locate_crossing
from .equilibria import WING_BRANCHES, WingBranches, wing_branches, wing_static_problem

__all__ = [
    "EquilibriumNotFound",
    "EquilibriumInfo",
    "wing_dynamics",
    "structural_steps",
    "wing_equilibrium_state",
    "wing_spectrum",
    "wing_crossing",
    "wing_equilibria",
    "locate_wing_bifurcations",
]


class EquilibriumNotFound(ValueError):
    """No fixed point of the coupled one-step map was reached from the given guess.

    A ``ValueError`` so that the command-line runner (:func:`solver.cli.run`) reports it in
    one line with exit code 2: the question asked (this speed, this branch) has no answer
    the method reaches, and a traceback would not say more than the message."""


def wing_dynamics(params, U: float, aero: str = "uvlm", *, corrector_tol: float = 1e-13):
    """``solver.CoupledDynamics`` for linearisation: the configured wing at ``U`` (m/s) with
    the corrector converged to ``corrector_tol`` (a loose corrector would make the
    one-step map non-smooth at the level of its tolerance, which finite differences of
    size 1e-7 would amplify)."""
    tight = params.updated({"numerics.corrector_tol": corrector_tol})
    return CoupledDynamics(tight, U=U, aero=aero)


def structural_steps(dynamics, fraction: float = 0.25) -> int:
    """Steps in ``fraction`` of the shortest in-vacuo structural period (at least 1)."""
    modes = dynamics.structure.modes()
    f_max = float(np.max(modes.natural_frequency))
    return max(1, int(round(fraction / (f_max * dynamics.dt))))


def _aero_arrays(state: dict[str, Any]) -> dict[str, np.ndarray]:
    return {k: np.asarray(v, dtype=np.float64) for k, v in state.items()
            if k not in CLOCK_KEYS and k != "step" and isinstance(v, np.ndarray)}


@dataclass(frozen=True)
class EquilibriumInfo:
    """How a wing equilibrium state was made: ``x`` = ``[h, h_dot, alpha, alpha_dot]``,
    ``loads`` (N, N m), ``steps`` of clamped marching, ``static_residual`` (scaled, of the
    final balance), ``aero_change`` (scaled max change of the aerodynamic state in the
    last step)."""

    x: np.ndarray
    loads: tuple[float, float]
    steps: int
    static_residual: float
    aero_change: float


#: The clamped wing's relaxation onto the map's fixed point is a flow time, not a step count:
#: the default budget is this many chord lengths of flow, and never below 3000 steps. Next to
#: the pitchfork (20 m/s, 1 m/s past U_s) the corrections contract
#: slowly: with dt = c/(16U) (the dt-0.25 reading) the correction was 2.6e-4 after 3000
#: steps and 2.1e-6 after 6000, and on the 8 x 28 lattice the aerodynamic change was 1.5e-12
#: against the 1e-12 tolerance at 6000 steps; 1500 chords (12,000 steps at the default dt,
#: 24,000 at those two) let both converge. A fixed point found within 3000 steps is found at
#: the same step as with a 3000-step budget; a wing with no fixed point near
#: is refused earlier, when five corrections in a row grow.
MAX_SETTLE_CHORDS = 1500.0
MAX_SETTLE_STEPS = 3000


def wing_equilibrium_state(dynamics, x_guess: Sequence[float] = (0.0, 0.0), *, jacobian: np.ndarray | None = None,
                           update_every: int = 40, min_steps: int | None = None, max_steps: int | None = None,
                           tol: float = 1e-12, scales: Sequence[float] = (0.01, 0.1), max_correction: float = 0.1):
    """The fixed point of the coupled one-step map with the wing at rest near
    ``x_guess = (h, alpha)`` (m, rad), as a ``solver.State`` at step ``N`` (Hamming phase).

    The aerodynamic model is stepped with the structure held (``begin_step``, ``loads``,
    ``accept``, as the coupled integrator calls it); every ``update_every`` steps the
    position is corrected by ``(h, alpha) -= J^-1 R`` with the static residual
    ``R = [(k_h(h) h + L)/k_h0, (k_alpha(alpha) alpha - M)/k_alpha0]`` of the current loads,
    divided by ``scales`` (m, rad), and ``jacobian`` its (scaled) Jacobian, by default the
    steady-aeroelastic one of :func:`analysis.wing.equilibria.wing_static_problem` (the
    unsteady loads with a long steady wake differ from the steady ones by ~1 %, so the
    correction contracts fast). Stops when the correction and the change of the scaled
    aerodynamic state over a step are below ``tol``, after at least ``min_steps``
    (default: the model's :attr:`~solver.aero.AerodynamicModel.settle_steps`; for the UVLM
    the wake's ``max_rows`` plus 40, so the wake has its full fixed length).
    Each correction is bounded to ``max_correction`` in the scaled max-norm (0.1: 1 mm,
    0.01 rad; the steady guess is within ~1 % of the unsteady fixed point, a few times
    0.01 scaled on the paper's branches): next to a static bifurcation the steady
    Jacobian is near-singular and an unbounded step sends the wing to infinity. Raises
    :class:`EquilibriumNotFound` if the state becomes non-finite or the criteria are not
    met in ``max_steps`` steps (default: :data:`MAX_SETTLE_CHORDS` chord lengths of flow, at
    least :data:`MAX_SETTLE_STEPS`; in the last ``update_every`` of them the aerodynamic change
    need only be below ``ROUND_OFF_ALLOWANCE`` x ``tol``, its round-off floor on fine
    discretisations) (no fixed point of the map near the guess; e.g. the steady
    branch just past its pitchfork where the unsteady map's pitchfork is still ahead).
    Returns ``(state, info)``.
    """
    params = dynamics.params
    aero = dynamics.aero
    sc = np.asarray(scales, dtype=np.float64)
    if min_steps is None:
        min_steps = aero.settle_steps
    if max_steps is None:
        max_steps = max(MAX_SETTLE_STEPS, math.ceil(MAX_SETTLE_CHORDS * params.chord / (dynamics.U * dynamics.dt)))
    h, alpha = (float(v) for v in x_guess)
    if jacobian is None:
        if h == 0.0 and alpha == 0.0:
            jacobian = None  # the trivial branch: the loads vanish identically, no update needed
        else:
            problem = wing_static_problem(params, aero, h_scale=sc[0], alpha_scale=sc[1])
            jacobian = static_jacobian(problem, problem.to_scaled(np.array([h, alpha]), dynamics.U))[:, :2]
    x = np.array([h, 0.0, alpha, 0.0])
    first = dynamics.initial_state(x)  # resets the model, evaluates and accepts t = 0
    z = aero.states_at_rest(0.0, x)
    previous = _aero_arrays(aero.get_state())
    lengths = {"nodes": 0.01 * params.chord}
    change = math.inf
    correction = math.inf if jacobian is not None else 0.0
    residual = math.inf
    previous_correction, growing = math.inf, 0
    last_loads = None
    loads = (math.nan, math.nan)
    step = 0
    for step in range(1, max_steps + 1):
        t = first.history.t0 + step * dynamics.dt
        aero.begin_step(t)
        # loads at (t, x) before accepting, as the integrator's final evaluation of a step
        try:
            last_loads = aero.loads(t, x, z)
            lift, moment, _ = last_loads
        except IntegrationFailure as err:
            raise EquilibriumNotFound(f"no fixed point of the one-step map near (h, alpha) = ({h:.6g} m, "
                                      f"{alpha:.6g} rad) at U = {dynamics.U:g} m/s: the clamped wing's state "
                                      f"failed after {step} steps ({err})") from err
        loads = (float(lift), float(moment))
        aero.accept(t, x, z)
        current = _aero_arrays(aero.get_state())
        change = 0.0
        for key, value in current.items():
            old = previous.get(key)
            if old is None or old.shape != value.shape:
                change = math.inf
                break
            scale = lengths["nodes"] if "nodes" in key else max(1e-3, float(np.max(np.abs(value))))
            change = max(change, float(np.max(np.abs(value - old), initial=0.0)) / scale)
        previous = current
        spring_h, spring_alpha = dynamics.structure.restoring_force(x[0], x[2])
        R = np.array([(spring_h + lift) / params.k_h0, (spring_alpha - moment) / params.k_alpha0])
        residual = float(np.max(np.abs(R / sc)))
        if jacobian is not None and step % update_every == 0:
            scaled = -np.linalg.solve(jacobian, R / sc)
            correction = float(np.max(np.abs(scaled)))
            if not math.isfinite(correction):
                break
            # past the wake's fill the corrections contract geometrically; five in a row (200
            # steps) that grow or have to be bounded mean no fixed point near, not a slow one
            # (below tol they only fluctuate at round-off, which is convergence)
            stalled = correction > tol and (correction >= previous_correction or correction > max_correction)
            growing = growing + 1 if step > min_steps and stalled else 0
            previous_correction = correction
            if growing >= 5:
                break
            # bounded step; an exact zero correction (e.g. the trivial state) moves nothing
            delta = scaled * ((max_correction / correction if correction > max_correction else 1.0) * sc)
            x[0] += delta[0]
            x[2] += delta[1]
            z = aero.states_at_rest(t, x)
            continue
        # in the budget's last correction interval the aerodynamic change may stall at its
        # round-off floor (the 8 x 28 lattice and dt = c/(16U) at 20 m/s: 6.3e-12 against 1e-12
        # after 24,000 steps, position converged); the position criteria stay as they are
        aero_tol = tol if step <= max_steps - update_every else ROUND_OFF_ALLOWANCE * tol
        if step >= min_steps and change < aero_tol and (jacobian is None or (correction < tol and residual < 10 * tol)):
            break
    else:
        step = max_steps + 1
    if step > max_steps or growing >= 5 or not math.isfinite(correction) or not np.all(np.isfinite(x)):
        why = "five corrections in a row grew or were bounded" if growing >= 5 else f"not converged in {max_steps} steps"
        raise EquilibriumNotFound(
            f"no fixed point of the one-step map near (h, alpha) = ({h:.6g} m, {alpha:.6g} rad) at U = "
            f"{dynamics.U:g} m/s ({why}, step {min(step, max_steps)}): last position ({x[0]:.6g} m, {x[2]:.6g} rad), "
            f"correction {correction:.3g}, static residual {residual:.3g}, aerodynamic change {change:.3g} "
            f"(scaled; tolerance {tol:g})")
    # the last step's loads were evaluated at the final (x, z): no correction came after them
    state = dynamics.state_at_rest(x, z, step=step, loads=last_loads, t0=first.history.t0)
    return state, EquilibriumInfo(x=x.copy(), loads=(float(loads[0]), float(loads[1])), steps=step,
                                  static_residual=residual, aero_change=change)


def wing_spectrum(params, U: float, *, aero: str = "uvlm", x_guess: Sequence[float] = (0.0, 0.0),
                  method: str = "auto", steps: int | None = None, n_eigs: int = 4, ncv: int | None = 12,
                  tol: float = 1e-7):
    """Equilibrium near ``x_guess = (h, alpha)`` at speed ``U`` and its :class:`Spectrum`.
    Returns ``(spectrum, info)`` (:class:`EquilibriumInfo`). ``steps`` for Arnoldi
    default to a quarter of the shortest structural period; ``n_eigs`` and ``ncv`` (Arnoldi
    basis, at least ``2 n_eigs + 1``) go to :func:`linear_stability` (measured on the UVLM at
    22 m/s: 4 eigenvalues with a 12-vector basis converge in ~30 maps, 8 with 20 in ~110)."""
    dynamics = wing_dynamics(params, U, aero)
    state, info = wing_equilibrium_state(dynamics, x_guess)
    m = structural_steps(dynamics) if steps is None else steps
    spectrum = linear_stability(dynamics, state, steps=m, method=method, n_eigs=n_eigs, tol=tol,
                                ncv=None if ncv is None else max(ncv, 2 * n_eigs + 1))
    return spectrum, info


def wing_crossing(params, *, aero: str = "uvlm", branch: str = "trivial", kind: str = "real", low: float,
                  high: float, grid: Sequence[float] | None = None, tol: float = 0.01, direction: int = 1,
                  branches=None, n_eigs: int = 4, ncv: int = 12, log: Callable[[str], None] | None = None) -> Crossing:
    """Speed (m/s) where the equilibria on ``branch`` (``trivial``, ``upper``, ``lower``) lose
    (``direction = +1``) or regain (``-1``) stability through an eigenvalue of ``kind``
    (``real``: pitchfork/divergence, ``complex``: Hopf/flutter), located to ``tol`` m/s
    by :func:`locate_crossing` on the one-step map's spectra (ARPACK warm-started from
    the previous speed's leading eigenvector). ``branches``: a
    :class:`analysis.wing.equilibria.WingBranches` (made if not given)."""
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1; got {direction!r}")
    if branch != "trivial" and branches is None:
        branches = wing_branches(params, aero, U_min=min(5.0, low), U_max=high + 1.0)
    warm: dict[str, np.ndarray] = {}

    def margin(U: float) -> tuple[float, complex]:
        x = np.zeros(2) if branch == "trivial" else branches.equilibrium(branch, U)
        if x is None:
            raise ValueError(f"branch {branch!r} does not exist at U = {U} m/s")
        dynamics = wing_dynamics(params, U, aero)
        try:
            state, _ = wing_equilibrium_state(dynamics, x)
        except EquilibriumNotFound as err:
            raise EquilibriumNotFound(f"locating the {kind} crossing of the {branch} branch in [{low}, {high}] "
                                      f"m/s: {err}") from err
        spectrum = linear_stability(dynamics, state, steps=structural_steps(dynamics), n_eigs=n_eigs, ncv=ncv,
                                    tol=1e-6, v0=warm.get("v0"))
        if spectrum.vectors is not None and spectrum.method == "arnoldi":
            warm["v0"] = spectrum.vectors[:, 0].real.copy()
        growth, lam = spectrum.growth(kind)
        if log:
            log(f"{aero} {branch} U = {U:.6g} m/s: {kind} growth {growth:+.6g} 1/s at {lam:.6g}")
        return direction * growth, lam

    return locate_crossing(margin, low, high, tol=tol, grid=grid)


def wing_equilibria(params, aero: str = "uvlm", speeds: Sequence[float] = tuple(range(10, 35, 2)), *,
                    stability: bool = True, mirror_lower: bool | None = None, n_modes: int = 3,
                    n_eigs: int = 4, strict: bool = False, log: Callable[[str], None] | None = None,
                    command: str | None = None):
    """The equilibria dataset (``results/analysis/equilibria.nc``) on the speed grid ``speeds`` (m/s).

    Dims ``U``, ``branch`` (``trivial``, ``upper``, ``lower``) and ``mode`` (the ``n_modes``
    leading eigenvalues by real part). Variables: ``alpha`` (rad), ``h`` (m) of the steady
    equilibria (continuation); ``alpha_map``, ``h_map``: the fixed point of the coupled
    one-step map where the stability was computed (its wake is the solver's unsteady,
    fixed-length one, so it differs slightly from the steady one); ``stable``;
    ``spectral_radius`` (one step); ``eigenvalue_real`` (1/s), ``eigenvalue_imag``
    (rad/s), ``frequency`` (Hz). ``mirror_lower`` (default: the model's
    :attr:`~solver.aero.AerodynamicModel.mirror_lower_spectra`, true for the UVLM) copies
    the upper branch's spectra to the lower one instead of computing them (the flat wing
    is mirror-symmetric, ``(h, alpha) -> (-h, -alpha)``, so the spectra are equal).

    Where an equilibrium cannot be found (:class:`analysis.wing.stability.EquilibriumNotFound`:
    the steady one on the continued branch, or the one-step map's fixed point near it;
    e.g. on the steady branch just past its pitchfork when the map's own pitchfork, with
    the unsteady wake, is still ahead and the map has no such fixed point yet), the speed
    and branch are logged, left ``stable = -1`` (not computed) with NaN spectra, and named
    in the attribute ``missing_equilibria``; ``strict`` raises instead, naming them.
    """
    speeds = np.asarray(sorted(float(u) for u in speeds))
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError(f"speeds must be finite speeds > 0 m/s; got {speeds!r}")
    if mirror_lower is None:
        mirror_lower = aero_model_type(aero).mirror_lower_spectra
    found = wing_branches(params, aero, U_min=min(5.0, float(speeds[0])), U_max=float(speeds[-1]) + 1.0)
    shape = (speeds.size, len(WING_BRANCHES))
    data = {name: np.full(shape, np.nan) for name in ("alpha", "h", "alpha_map", "h_map", "spectral_radius")}
    stable = np.full(shape, -1, dtype=np.int8)
    eig = np.full(shape + (n_modes,), np.nan, dtype=complex)
    missing: list[str] = []

    def not_found(U: float, branch: str, what: str, err: Exception) -> None:
        message = f"U = {U:g} m/s, {branch} branch: {what} not found: {err}"
        if strict:
            raise EquilibriumNotFound(message) from err
        missing.append(message)
        if log:
            log(f"{aero} {message} (left not computed)")

    for i, U in enumerate(speeds):
        for j, branch in enumerate(WING_BRANCHES):
            try:
                x = found.equilibrium(branch, float(U))
            except (NewtonFailure, np.linalg.LinAlgError) as err:
                not_found(float(U), branch, "the steady equilibrium (continuation corrector)", err)
                continue
            if x is None:
                continue
            data["h"][i, j], data["alpha"][i, j] = x
            if not stability:
                continue
            if branch == "lower" and mirror_lower and np.isfinite(data["alpha"][i, 1]):
                for name in ("alpha_map", "h_map"):
                    data[name][i, j] = -data[name][i, 1]
                data["spectral_radius"][i, j] = data["spectral_radius"][i, 1]
                stable[i, j], eig[i, j] = stable[i, 1], eig[i, 1]
                continue
            try:
                spectrum, info = wing_spectrum(params, float(U), aero=aero, x_guess=x, n_eigs=n_eigs, tol=1e-6)
            except EquilibriumNotFound as err:
                not_found(float(U), branch, "the fixed point of the one-step map", err)
                continue
            lead = spectrum.leading(n_modes)
            eig[i, j, :lead.size] = lead
            data["h_map"][i, j], data["alpha_map"][i, j] = info.x[0], info.x[2]
            data["spectral_radius"][i, j] = spectrum.spectral_radius
            stable[i, j] = int(spectrum.stable)
            if log:
                log(f"{aero} U = {U:g} m/s {branch}: alpha = {x[1]:.6g} rad, stable = {spectrum.stable}, "
                    f"leading {np.round(lead[:2], 4)} 1/s ({spectrum.method}, {spectrum.evaluations} maps)")
    ds = xr.Dataset(
        {
            "alpha": (("U", "branch"), data["alpha"],
                {"units": "rad", "long_name": "pitch of the static equilibrium (steady loads), nose up"}),
            "h": (("U", "branch"), data["h"],
                {"units": "m", "long_name": "plunge of the static equilibrium (steady loads), positive down"}),
            "alpha_map": (("U", "branch"), data["alpha_map"],
                {"units": "rad",
                 "long_name": "pitch at the fixed point of the coupled one-step map (unsteady fixed-length wake)"}),
            "h_map": (("U", "branch"), data["h_map"],
                {"units": "m", "long_name": "plunge at the fixed point of the coupled one-step map"}),
            "stable": (("U", "branch"), stable,
                {"units": "1",
                 "long_name": "linear stability of the equilibrium (all one-step multipliers inside the unit circle)",
                 "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                 "flag_meanings": "not_computed unstable stable"}),
            "spectral_radius": (("U", "branch"), data["spectral_radius"],
                {"units": "1", "long_name": "largest |multiplier| of the one-step map"}),
            "eigenvalue_real": (("U", "branch", "mode"), eig.real,
                {"units": "s-1", "long_name": "real part of the leading eigenvalues lambda = ln(mu)/dt (growth rate)"}),
            "eigenvalue_imag": (("U", "branch", "mode"), eig.imag,
                {"units": "rad s-1", "long_name": "imaginary part of the leading eigenvalues (angular frequency)"}),
            "frequency": (("U", "branch", "mode"), np.abs(eig.imag) / (2 * math.pi),
                {"units": "Hz", "long_name": "frequency of the leading eigenvalues"}),
        },
        coords={
            "U": ("U", speeds, {"units": "m s-1", "long_name": "free-stream speed"}),
            "branch": ("branch", np.array(WING_BRANCHES),
                {"long_name": "equilibrium branch: trivial (alpha = 0), upper (alpha > 0), lower (alpha < 0)"}),
            "mode": ("mode", np.arange(n_modes),
                {"units": "1", "long_name": "rank of the eigenvalue by decreasing real part (complex pairs once)"}),
        },
    )
    attrs = provenance(parameters={"aero": aero, **params.to_mapping()}, command=command)
    attrs.update(title="Static equilibria of the elastically mounted wing and their linear stability",
                 aero_model=aero,
                 pitchfork_speed=float(found.pitchfork.p) if found.pitchfork else math.nan,
                 pitchfork_speed_long_name="U_s from the steady continuation (m s-1)",
                 stability_method="eigenvalues of the linearised coupled one-step map (analysis.stability)",
                 lower_branch_spectra="mirrored from the upper branch" if mirror_lower else "computed")
    if missing:
        attrs["missing_equilibria"] = "; ".join(missing)
    ds.attrs.update(attrs)
    return ds, found


def locate_wing_bifurcations(ds, params, aero: str = "uvlm", *, tol: float = 0.01, found: WingBranches | None = None,
                             log: Callable[[str], None] | None = None) -> dict[str, dict]:
    """Refine the bifurcation speeds bracketed by an equilibria dataset's ``stable`` flags
    (:func:`wing_equilibria`) to ``tol`` m/s with :func:`analysis.wing.stability.wing_crossing`,
    and store them as attributes of ``ds``: ``pitchfork_speed_map`` (the trivial branch's
    real multiplier through +1), ``trivial_flutter_speed`` (a complex pair of the trivial
    branch; NaN if none in the grid), ``hopf_speed`` and ``hopf_frequency`` (the static
    branches lose stability through a complex pair), ``restabilisation_speed`` (they regain
    it). Returns the crossings as dicts."""
    U = ds["U"].values.astype(float)
    results: dict[str, dict] = {}

    def bracket(branch: str, kind: str, direction: int) -> tuple[float, float] | None:
        stable = ds["stable"].sel(branch=branch).values.astype(int)
        growth_kind = ds["eigenvalue_imag"].sel(branch=branch).values[:, 0]
        for i in range(1, U.size):
            a, b = stable[i - 1], stable[i]
            if min(a, b) < 0:
                continue
            lost, regained = (a == 1 and b == 0), (a == 0 and b == 1)
            complex_there = abs(growth_kind[i if lost else i - 1]) > 1e-6
            if direction == 1 and lost and complex_there == (kind == "complex"):
                return float(U[i - 1]), float(U[i])
            if direction == -1 and regained and kind == "complex":
                return float(U[i - 1]), float(U[i])
        return None

    targets = {"pitchfork_speed_map": ("trivial", "real", 1), "trivial_flutter_speed": ("trivial", "complex", 1),
               "hopf_speed": ("upper", "complex", 1), "restabilisation_speed": ("upper", "complex", -1)}
    for name, (branch, kind, direction) in targets.items():
        span = bracket(branch, kind, direction)
        if span is None:
            ds.attrs[name] = math.nan
            ds.attrs[f"{name}_note"] = f"no {kind} crossing on the {branch} branch in the speed grid"
            continue
        crossing = wing_crossing(params, aero=aero, branch=branch, kind=kind, low=span[0], high=span[1], tol=tol,
                                 direction=direction, branches=found, log=log)
        results[name] = crossing.as_dict()
        ds.attrs[name] = crossing.speed
        ds.attrs[f"{name}_bracket"] = np.array([crossing.low, crossing.high])
        if kind == "complex":
            ds.attrs[name.replace("_speed", "_frequency")] = crossing.frequency
        ds.attrs[f"{name}_note"] = (f"{kind} eigenvalue of the {branch} branch's one-step map through the unit "
                                    f"circle, located to {tol} m/s (m s-1; frequency in Hz)")
    return results
