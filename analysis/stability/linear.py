"""Linear stability of equilibria from the coupled one-step map, and bifurcation speeds.

The coupled solver is a discrete dynamical system: one accepted Hamming step maps the
whole solver state (the Hamming history ``y``, ``f``, ``te``; the UVLM's wake and previous
bound circulation, or the Wagner lag states) to the next, ``x_{n+1} = Phi(x_n)``. An
equilibrium of the wing is a fixed point of ``Phi`` (structure at rest, wake of fixed
length, steady), and it is stable when every eigenvalue ``mu`` of the Jacobian
``Phi'(x*)`` has ``|mu| < 1``. The continuous-time eigenvalues are
``lambda = ln(mu) / dt`` (1/s), frequencies ``Im(lambda) / 2 pi`` (Hz). The code talks
to the system only through :class:`analysis.dynamics.protocols.Dynamics` and
:class:`analysis.dynamics.protocols.State` (``advance``, ``vector``, ``with_vector``), so the small
models of the tests and the wing go through the same lines.

Linearisation (:class:`OneStepMap`): finite differences of ``Phi^m`` (``m`` steps) in
*scaled* coordinates ``v_i = x_i / scale_i`` (:func:`state_scales`: the wing's state mixes
metres, radians, m/s, wake node coordinates and circulations; unscaled, one step size
would be too small for the plunge and too large for the pitch). Clock entries (the
UVLM's ``time``) are not state and are left out (:func:`active_mask`).

- ``method="dense"``: the full Jacobian of ``Phi`` (one column per active entry, central
  differences) and LAPACK's ``geev`` (``numpy.linalg.eigvals``). For the strip model (48
  entries) this is exact to ~1e-9.
- ``method="arnoldi"``: ARPACK's implicitly restarted Arnoldi on ``Phi^m`` with
  matrix-free directional derivatives, ``m`` of order a quarter of the shortest
  structural period. The wake is a long shift register whose eigenvalues crowd the
  disc ``|mu| ~ 0.9`` for one step; ``m`` steps push them to ``0.9^m`` while the
  structural multipliers stay near the unit circle, so the few wanted ones converge
  first. Each eigenvector's one-step Rayleigh quotient fixes the branch of
  ``ln(mu_m)`` (frequencies above ``1/(2 m dt)`` would otherwise alias).

Bifurcation speeds (:func:`locate_crossing`): a test function (the largest real part of
the real eigenvalues for the divergence/pitchfork, of the complex pairs for a Hopf) is
bracketed on a speed grid and its zero is found by Brent's method (bisection
safeguarded by secant steps) to ``tol`` (0.01 m/s by default). Hopf criticality: the
first Lyapunov coefficient of the continuous model where one exists
(:func:`first_lyapunov_coefficient`, the strip model), or the fit of time-marched LCO
amplitudes against ``sqrt(U - U_H)`` (:func:`hopf_amplitude_fit`).

The wing's equilibria as fixed points of its one-step map, their spectra and crossings are
:mod:`analysis.wing.stability`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np
import scipy.optimize
import scipy.sparse.linalg

from ..dynamics.protocols import Dynamics, State

__all__ = [
    "active_mask",
    "state_scales",
    "OneStepMap",
    "Spectrum",
    "linear_stability",
    "growth_margin",
    "locate_crossing",
    "first_lyapunov_coefficient",
    "hopf_amplitude_fit",
    "Crossing",
]

#: Blocks of a solver ``State.vector()`` that are clocks, not state.
CLOCK_KEYS = ("time",)


# --------------------------------------------------------------------------- coordinates
def _layout(state: State) -> list[tuple[str, slice, tuple[int, ...]]] | None:
    layout = getattr(state, "vector_layout", None)
    return layout() if callable(layout) else None


def active_mask(state: State) -> np.ndarray:
    """Boolean mask over ``state.vector()``: ``True`` for entries that are dynamical state.
    A solver ``State``'s clock (``aero/time``) is excluded; every entry of a plain vector
    state is kept."""
    mask = np.ones(state.vector().size, dtype=bool)
    for name, sl, _ in _layout(state) or ():
        if name.rsplit("/", 1)[-1] in CLOCK_KEYS:
            mask[sl] = False
    return mask


def state_scales(state: State, *, structural: Sequence[float] = (0.01, 0.1, 0.01, 0.1), lag: float = 0.1,
                 rate: float = 10.0, length: float = 0.003, circulation: float = 0.05) -> np.ndarray:
    """Characteristic size of every entry of ``state.vector()`` (its own unit).

    For a solver ``State`` (by its ``vector_layout()``): ``structural`` for
    ``[h (m), h_dot (m/s), alpha (rad), alpha_dot (rad/s)]`` in every Hamming row ``y`` and
    ``te``, ``lag`` (m/s) for the Wagner lag states; the rows of ``f = dy/dt`` get the
    structural scales of the rates (``f_h = h_dot``, ``f_h_dot`` = ``rate`` times the
    ``h_dot`` scale, ...) ; ``length`` (m) for wake node coordinates; ``circulation``
    (m^2/s) for ring circulations. Defaults: a 1 cm, 0.01 rad, 2 Hz motion; ~1 % of a
    chord of 0.27 m; a pitch of 0.01 rad at 20 m/s. Any other state: ones.
    """
    v = state.vector()
    layout = _layout(state)
    scales = np.ones(v.size)
    if layout is None:
        return scales
    base = np.asarray(structural, dtype=np.float64)
    if base.shape != (4,) or np.any(base <= 0):
        raise ValueError(f"structural must be four scales > 0 (m, m/s, rad, rad/s); got {structural!r}")
    for name, sl, shape in layout:
        if name in ("history.y", "history.te", "history.f"):
            n = shape[-1]
            row = np.concatenate([base, np.full(n - 4, lag)])
            if name == "history.f":
                row = np.concatenate([[base[1], base[1] * rate, base[3], base[3] * rate], np.full(n - 4, lag * rate)])
            scales[sl] = np.broadcast_to(row, shape).ravel()
        elif "nodes" in name:
            scales[sl] = length
        elif "gamma" in name:
            scales[sl] = circulation
    return scales


class OneStepMap:
    """``Phi^steps`` around a base state in scaled active coordinates.

    ``apply(v)``: the scaled active part of ``Phi^steps(x)`` where ``x`` is the base state
    with its active entries set to ``v * scale``; ``jvp(d)``: the directional derivative
    ``Phi'(x) d`` by central (default) or forward differences with step ``epsilon`` (in
    scaled units) along the unit vector ``d / |d|``. ``evaluations`` counts ``advance`` calls.
    """

    def __init__(self, dynamics: Dynamics, state: State, *, dt: float, steps: int = 1,
                 scales: np.ndarray | None = None, mask: np.ndarray | None = None,
                 epsilon: float = 1e-6, difference: str = "central"):
        if not (isinstance(steps, (int, np.integer)) and steps >= 1):
            raise ValueError(f"steps must be an integer >= 1; got {steps!r}")
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite time step > 0; got {dt!r}")
        if difference not in ("central", "forward"):
            raise ValueError(f"difference must be 'central' or 'forward'; got {difference!r}")
        if not (math.isfinite(epsilon) and epsilon > 0):
            raise ValueError(f"epsilon must be > 0; got {epsilon!r}")
        self.dynamics, self.state, self.dt, self.steps = dynamics, state, float(dt), int(steps)
        self.base = state.vector()
        self.mask = active_mask(state) if mask is None else np.asarray(mask, dtype=bool)
        self.scales = (state_scales(state) if scales is None else np.asarray(scales, dtype=np.float64))
        if self.scales.shape != self.base.shape or self.mask.shape != self.base.shape:
            raise ValueError("scales and mask must have the shape of state.vector()")
        self.epsilon, self.difference = float(epsilon), difference
        self.active_scales = self.scales[self.mask]
        self.x0 = self.base[self.mask] / self.active_scales
        self.evaluations = 0
        self._image0: np.ndarray | None = None

    @property
    def size(self) -> int:
        """Number of active (scaled) coordinates."""
        return int(self.x0.size)

    def apply(self, v: np.ndarray) -> np.ndarray:
        full = self.base.copy()
        full[self.mask] = np.asarray(v, dtype=np.float64) * self.active_scales
        out = self.dynamics.advance(self.state.with_vector(full), self.steps * self.dt).vector()
        self.evaluations += 1
        return out[self.mask] / self.active_scales

    @property
    def image0(self) -> np.ndarray:
        """``Phi^steps`` of the base state (scaled, active), computed once."""
        if self._image0 is None:
            self._image0 = self.apply(self.x0)
        return self._image0

    def fixed_point_residual(self) -> float:
        """Max-norm of ``Phi^steps(x) - x`` in scaled units (0 at an exact fixed point)."""
        return float(np.max(np.abs(self.image0 - self.x0)))

    def jvp(self, d: np.ndarray) -> np.ndarray:
        d = np.asarray(d, dtype=np.float64)
        norm = float(np.linalg.norm(d))
        if norm == 0.0:
            return np.zeros_like(d)
        e = self.epsilon / norm
        if self.difference == "forward":
            return (self.apply(self.x0 + e * d) - self.image0) / e
        return (self.apply(self.x0 + e * d) - self.apply(self.x0 - e * d)) / (2 * e)

    def jacobian(self) -> np.ndarray:
        """Dense Jacobian (size x size) of ``Phi^steps`` in scaled coordinates, column by column."""
        n = self.size
        J = np.empty((n, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = 1.0
            J[:, j] = self.jvp(e)
        return J


# --------------------------------------------------------------------------- spectra
@dataclass(frozen=True)
class Spectrum:
    """Leading eigenvalues of the linearised one-step map at a state.

    ``multipliers``: eigenvalues ``mu`` of ``Phi^steps`` (sorted by decreasing ``|mu|``);
    ``eigenvalues``: ``lambda = ln(mu) / (steps dt)`` (1/s) on the branch fixed by the
    one-step map; ``frequency``: ``|Im lambda| / 2 pi`` (Hz); ``dt`` (s), ``steps``;
    ``method`` (``dense``/``arnoldi``); ``size`` of the linearised state;
    ``fixed_point_residual`` (scaled max-norm of ``Phi^steps(x) - x``: how exactly the
    state is an equilibrium); ``evaluations`` of the map.
    """

    multipliers: np.ndarray
    eigenvalues: np.ndarray
    dt: float
    steps: int
    method: str
    size: int
    fixed_point_residual: float
    evaluations: int
    vectors: np.ndarray | None = field(default=None, repr=False)

    @property
    def frequency(self) -> np.ndarray:
        return np.abs(self.eigenvalues.imag) / (2 * math.pi)

    @property
    def spectral_radius(self) -> float:
        """``max |mu|`` of the one-step map (``|mu_m|^(1/m)``)."""
        return float(np.max(np.abs(self.multipliers)) ** (1.0 / self.steps))

    @property
    def stable(self) -> bool:
        """All multipliers strictly inside the unit circle."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def leading(self, k: int = 4, *, physical: bool = True) -> np.ndarray:
        """The ``k`` eigenvalues with the largest real part (1/s), complex pairs each once
        (the one with ``Im >= 0``). ``physical`` drops those whose frequency is above a
        quarter of the step's Nyquist frequency (parasitic roots of the multistep
        scheme sit at ``mu < 0``, i.e. at the Nyquist frequency)."""
        lam = self.eigenvalues
        keep = lam.imag >= -1e-12 * np.maximum(1.0, np.abs(lam))
        if physical:
            keep &= np.abs(lam.imag) * self.dt < 0.25 * math.pi
        lam = lam[keep]
        return lam[np.argsort(-lam.real)][:k]

    def growth(self, kind: str = "any", imag_tol: float = 1e-6) -> tuple[float, complex]:
        """Largest real part (1/s) among the physical eigenvalues of ``kind``: ``"real"``
        (divergence/pitchfork), ``"complex"`` (oscillatory: Hopf/flutter) or ``"any"``;
        with the eigenvalue. ``imag_tol`` (rad/s) separates real from complex."""
        lam = self.leading(len(self.eigenvalues))
        if kind == "real":
            lam = lam[np.abs(lam.imag) <= imag_tol]
        elif kind == "complex":
            lam = lam[np.abs(lam.imag) > imag_tol]
        elif kind != "any":
            raise ValueError(f"kind must be 'real', 'complex' or 'any'; got {kind!r}")
        if lam.size == 0:
            return -math.inf, complex(math.nan, math.nan)
        k = int(np.argmax(lam.real))
        return float(lam[k].real), complex(lam[k])

    def as_dict(self, k: int = 6) -> dict[str, Any]:
        lead = self.leading(k)
        return {
            "stable": self.stable, "spectral_radius_one_step": self.spectral_radius,
            "leading_eigenvalues_real_per_s": lead.real.tolist(),
            "leading_eigenvalues_imag_rad_per_s": lead.imag.tolist(),
            "leading_frequencies_Hz": (np.abs(lead.imag) / (2 * math.pi)).tolist(),
            "dt_s": self.dt, "steps": self.steps, "method": self.method, "size": self.size,
            "fixed_point_residual": self.fixed_point_residual, "map_evaluations": self.evaluations,
        }


def _log_branch(mu_m: np.ndarray, mu_1: np.ndarray, steps: int, dt: float) -> np.ndarray:
    """``ln(mu_m) / (steps dt)`` with the 2 pi k branch closest to ``steps * arg(mu_1)``."""
    angle = np.angle(mu_m)
    target = steps * np.angle(mu_1)
    k = np.round((target - angle) / (2 * math.pi))
    return (np.log(np.abs(mu_m)) + 1j * (angle + 2 * math.pi * k)) / (steps * dt)


def linear_stability(dynamics: Dynamics, state: State, *, dt: float | None = None, steps: int = 1,
                     method: str = "auto", n_eigs: int = 10, dense_limit: int = 400,
                     scales: np.ndarray | None = None, epsilon: float | None = None, tol: float = 1e-7,
                     seed: int = 0, ncv: int | None = None, v0: np.ndarray | None = None) -> Spectrum:
    """Eigenvalues of the linearised one-step map of ``dynamics`` at ``state``.

    ``dt``: the map's time step (default ``dynamics.dt``). ``method``: ``"dense"``
    (full Jacobian of one step, LAPACK), ``"arnoldi"`` (ARPACK on ``Phi^steps``, the
    ``n_eigs`` largest in modulus, tolerance ``tol``), ``"auto"`` (dense when the active
    state has at most ``dense_limit`` entries). ``epsilon``: finite-difference step in
    scaled units (default 1e-6 central for dense, 1e-7 forward for Arnoldi: the
    truncation error of a smooth map is ``epsilon * |Phi''|`` either way well below
    ``tol``). ``seed`` fixes ARPACK's start vector (deterministic results); ``v0`` (active
    scaled coordinates) replaces it, e.g. a leading eigenvector of a nearby speed to
    warm-start a bisection; ``ncv``: Arnoldi basis size (default ``max(2 n_eigs + 1, 20)``).
    """
    dt = float(getattr(dynamics, "dt", math.nan) if dt is None else dt)
    if method not in ("auto", "dense", "arnoldi"):
        raise ValueError(f"method must be 'auto', 'dense' or 'arnoldi'; got {method!r}")
    mask = active_mask(state)
    n = int(mask.sum())
    if method == "auto":
        method = "dense" if n <= dense_limit else "arnoldi"
    if method == "dense":
        one = OneStepMap(dynamics, state, dt=dt, steps=1, scales=scales, mask=mask,
                         epsilon=1e-6 if epsilon is None else epsilon)
        J = one.jacobian()
        mu, vectors = np.linalg.eig(J)
        order = np.argsort(-np.abs(mu))
        mu, vectors = mu[order], vectors[:, order]
        with np.errstate(divide="ignore", invalid="ignore"):  # mu = 0: the nilpotent history rows
            lam = np.log(mu.astype(complex)) / dt
        return Spectrum(multipliers=mu, eigenvalues=lam, dt=dt, steps=1, method="dense", size=n,
                        fixed_point_residual=one.fixed_point_residual(), evaluations=one.evaluations,
                        vectors=vectors)
    if not (isinstance(n_eigs, (int, np.integer)) and 1 <= n_eigs <= n - 2):
        raise ValueError(f"n_eigs must be an integer in [1, {n - 2}]; got {n_eigs!r}")
    many = OneStepMap(dynamics, state, dt=dt, steps=steps, scales=scales, mask=mask,
                      epsilon=1e-7 if epsilon is None else epsilon, difference="forward")
    one = OneStepMap(dynamics, state, dt=dt, steps=1, scales=scales, mask=mask,
                     epsilon=1e-7 if epsilon is None else epsilon, difference="forward")
    operator = scipy.sparse.linalg.LinearOperator((n, n), matvec=many.jvp, dtype=np.float64)
    if v0 is None or np.shape(v0) != (n,):
        v0 = np.random.default_rng(seed).standard_normal(n)
    ncv = min(n - 1, max(2 * n_eigs + 1, 20) if ncv is None else int(ncv))
    mu_m, vectors = scipy.sparse.linalg.eigs(operator, k=n_eigs, which="LM", ncv=ncv, tol=tol, v0=v0)
    order = np.argsort(-np.abs(mu_m))
    mu_m, vectors = mu_m[order], vectors[:, order]
    mu_1 = np.empty_like(mu_m)
    for k in range(mu_m.size):
        v = vectors[:, k]
        image = one.jvp(v.real) + 1j * one.jvp(v.imag)  # jvp is linear in its argument
        mu_1[k] = np.vdot(v, image) / np.vdot(v, v)
    lam = _log_branch(mu_m, mu_1, steps, dt)
    return Spectrum(multipliers=mu_m, eigenvalues=lam, dt=dt, steps=steps, method="arnoldi", size=n,
                    fixed_point_residual=many.fixed_point_residual(),
                    evaluations=many.evaluations + one.evaluations, vectors=vectors)


def growth_margin(spectrum: Spectrum, kind: str) -> float:
    """Test function of a bifurcation: the largest real part (1/s) of the eigenvalues of
    ``kind`` (``real``: divergence/pitchfork; ``complex``: Hopf/flutter)."""
    return spectrum.growth(kind)[0]


# --------------------------------------------------------------------------- crossings
@dataclass(frozen=True)
class Crossing:
    """Where a test function changes sign: ``speed`` (units of the parameter), the bracket
    ``(low, high)`` after refinement, the eigenvalue there (1/s) and its frequency (Hz)."""

    speed: float
    low: float
    high: float
    eigenvalue: complex
    frequency: float
    evaluations: int

    def as_dict(self) -> dict[str, float]:
        return {"speed": self.speed, "bracket_low": self.low, "bracket_high": self.high,
                "eigenvalue_real": self.eigenvalue.real, "eigenvalue_imag": self.eigenvalue.imag,
                "frequency_Hz": self.frequency, "evaluations": self.evaluations}


def locate_crossing(margin: Callable[[float], tuple[float, complex]], low: float, high: float, *,
                    tol: float = 0.01, grid: Sequence[float] | None = None) -> Crossing:
    """Zero of ``margin(p)[0]`` (growth rate, 1/s) where it goes from < 0 to >= 0 in
    ``[low, high]``: bracketed on ``grid`` (default: just the end points), refined by
    Brent's method until the bracket is narrower than ``tol``. ``margin`` returns
    ``(growth, eigenvalue)``. Raises ``ValueError`` without a sign change."""
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"need finite low < high; got {low!r}, {high!r}")
    if not (math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be > 0; got {tol!r}")
    points = sorted(set([low, high, *([] if grid is None else [float(g) for g in grid])]))
    cache: dict[float, tuple[float, complex]] = {}

    def value(p: float) -> float:
        if p not in cache:
            cache[p] = margin(p)
        v = cache[p][0]
        # no eigenvalue of the wanted kind among those computed: far from the crossing, a
        # finite stand-in keeps Brent's interpolation defined (it then bisects)
        return v if math.isfinite(v) else math.copysign(1e6, v)

    a = points[0]
    fa = value(a)
    if fa >= 0:
        raise ValueError(f"already unstable at the low end p = {a} (growth {fa:.4g} 1/s)")
    for b in points[1:]:
        fb = value(b)
        if fb >= 0:
            break
        a, fa = b, fb
    else:
        raise ValueError(f"no loss of stability in [{low}, {high}] (growth {fa:.4g} 1/s at the high end)")
    root = scipy.optimize.brentq(value, a, b, xtol=tol / 4, rtol=1e-12)
    lam = cache[min(cache, key=lambda p: abs(p - root))][1]
    below = max(p for p in cache if cache[p][0] < 0 and p <= root)
    above = min(p for p in cache if cache[p][0] >= 0 and p >= root)
    return Crossing(speed=root, low=below, high=above, eigenvalue=lam, frequency=abs(lam.imag) / (2 * math.pi),
                    evaluations=len(cache))


# --------------------------------------------------------------------------- Hopf criticality
def first_lyapunov_coefficient(rhs: Callable[[np.ndarray], np.ndarray], x0: np.ndarray, *,
                               scales: np.ndarray | None = None, step: float = 1e-3) -> tuple[float, complex]:
    """First Lyapunov coefficient ``l1`` of ``x' = rhs(x)`` at an equilibrium ``x0`` with a
    pair ``+- i omega`` on the imaginary axis (Kuznetsov's formula, Elements of Applied
    Bifurcation Theory, 3rd ed., Eq. 3.20)::

        l1 = Re[ <p, C(q,q,qb)> - 2 <p, B(q, A^-1 B(q,qb))> + <p, B(qb, (2 i w - A)^-1 B(q,q))> ] / (2 w)

    ``A q = i w q``, ``A^T p = -i w p``, ``<p, q> = 1``; ``B``, ``C`` by central differences
    (step ``step`` in the coordinates scaled by ``scales``). ``l1 < 0``: supercritical
    (stable LCO born), ``> 0``: subcritical. Returns ``(l1, i w)``; ``l1`` is in the
    scaled coordinates' units (its sign is what matters)."""
    x0 = np.asarray(x0, dtype=np.float64)
    S = np.ones_like(x0) if scales is None else np.asarray(scales, dtype=np.float64)

    def f(u: np.ndarray) -> np.ndarray:
        return np.asarray(rhs(x0 + S * u), dtype=np.float64) / S

    n = x0.size
    A = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = step
        A[:, j] = (f(e) - f(-e)) / (2 * step)
    lam, right = np.linalg.eig(A)
    k = int(np.argmin(np.abs(lam.real) + 1e9 * (lam.imag <= 0)))
    omega = float(lam[k].imag)
    q = right[:, k] / np.linalg.norm(right[:, k])  # <q, q> = 1 (Kuznetsov's normalisation)
    lam_t, left = np.linalg.eig(A.T)
    p = left[:, int(np.argmin(np.abs(lam_t - np.conj(lam[k]))))]
    p = p / np.conj(np.vdot(p, q))  # so that <p, q> = p^H q = 1

    def B(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return _multilinear(f, [a, b], step)

    def C(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        return _multilinear(f, [a, b, c], step)

    qb = np.conj(q)
    term1 = np.vdot(p, C(q, q, qb))
    term2 = np.vdot(p, B(q, np.linalg.solve(A, B(q, qb))))
    term3 = np.vdot(p, B(qb, np.linalg.solve(2j * omega * np.eye(n) - A, B(q, q))))
    l1 = float((term1 - 2 * term2 + term3).real / (2 * omega))
    return l1, complex(lam[k])


def _directional(f: Callable[[np.ndarray], np.ndarray], v: np.ndarray, order: int, h: float) -> np.ndarray:
    """``d^order/ds^order f(s v)`` at ``s = 0`` for real ``v`` by central differences."""
    if order == 2:
        return (f(h * v) - 2 * f(0 * v) + f(-h * v)) / h**2
    if order == 3:
        return (f(2 * h * v) - 2 * f(h * v) + 2 * f(-h * v) - f(-2 * h * v)) / (2 * h**3)
    raise ValueError("order must be 2 or 3")


def _multilinear(f: Callable[[np.ndarray], np.ndarray], vectors: list[np.ndarray], h: float) -> np.ndarray:
    """The symmetric multilinear form ``D^k f(0)[v1, ..., vk]`` (k = 2, 3) for complex
    vectors, by multilinearity over real and imaginary parts and polarisation."""
    k = len(vectors)
    total = np.zeros(vectors[0].size, dtype=complex)

    def real_form(reals: list[np.ndarray]) -> np.ndarray:
        # polarisation: D^k f[v1..vk] = 1/(2^k k!) sum_{eps} eps1..epsk D^k f[(sum eps_i v_i)^k]
        acc = np.zeros(reals[0].size)
        for signs in np.ndindex(*(2,) * k):
            eps = [1.0 if s == 0 else -1.0 for s in signs]
            w = sum(e * r for e, r in zip(eps, reals))
            acc += math.prod(eps) * _directional(f, w, k, h)
        return acc / (2**k * math.factorial(k))

    for choice in np.ndindex(*(2,) * k):
        reals = [[vectors[i].real, vectors[i].imag][c] for i, c in enumerate(choice)]
        factor = math.prod([1.0, 1j][c] for c in choice)
        if all(np.any(r) for r in reals):
            total += factor * real_form(reals)
    return total


@dataclass(frozen=True)
class HopfFit:
    """LCO amplitude against ``sqrt(U - U_H)``: ``amplitude ~ slope sqrt(U - U_H)``.

    ``slope`` (amplitude units per sqrt(m/s)), ``intercept`` (the amplitude extrapolated
    to ``U_H``), ``residual`` (rms of the fit), ``criticality``: ``supercritical`` when
    the amplitudes vanish at ``U_H`` (intercept small against the amplitudes), else
    ``subcritical (finite amplitude at U_H)``."""

    slope: float
    intercept: float
    residual: float
    criticality: str


def hopf_amplitude_fit(speeds: Sequence[float], amplitudes: Sequence[float], U_H: float,
                       relative_intercept: float = 0.25) -> HopfFit:
    """Fit ``A = a + s sqrt(U - U_H)`` to time-marched LCO amplitudes just above ``U_H``.
    A supercritical Hopf has ``a ~ 0``; a finite jump (``|a|`` above ``relative_intercept``
    of the largest amplitude) marks a subcritical Hopf (or a different attractor)."""
    U = np.asarray(speeds, dtype=np.float64)
    A = np.asarray(amplitudes, dtype=np.float64)
    if U.size < 2 or U.shape != A.shape or np.any(U <= U_H):
        raise ValueError("need at least two speeds, all above U_H, with one amplitude each")
    X = np.vstack([np.ones_like(U), np.sqrt(U - U_H)]).T
    coef, *_ = np.linalg.lstsq(X, A, rcond=None)
    residual = float(np.sqrt(np.mean((X @ coef - A) ** 2)))
    kind = "supercritical" if abs(coef[0]) <= relative_intercept * np.max(np.abs(A)) else \
        "subcritical (finite amplitude at U_H)"
    return HopfFit(slope=float(coef[1]), intercept=float(coef[0]), residual=residual, criticality=kind)


