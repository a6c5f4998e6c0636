"""Lifetimes of chaotic transients: escape times, their survival curve and the escape rate.

A chaotic saddle is an aperiodic set that trajectories leave: started on it, they wander
aperiodically for a while, then settle on an attractor. Near the saddle the probability
of staying falls exponentially, ``S(t) ~ exp(-kappa t)``; ``kappa`` is the escape rate and
``tau = 1/kappa`` the mean lifetime. A run that never escapes within the horizon tells
that its lifetime exceeds the horizon; it is *censored*, never dropped (dropping it
would bias ``tau`` low).

The machinery knows nothing of wings. It takes escape times (from any source) or, for a
map, iterates the map itself:

- :func:`map_escape_times` iterates a vectorised map from many starts and records the
  first iteration at which a predicate says "escaped";
- :func:`survival_curve` is the Kaplan-Meier estimate of ``S(t)`` (right censoring);
- :func:`escape_rate_fit` is the maximum-likelihood fit of the exponential tail beyond a
  start-up time ``t0`` (the first part of ``S(t)`` depends on how the starts were
  spread, not on the saddle):

  * continuous time: ``kappa = events / exposure``, where ``events`` counts escapes after
    ``t0`` and ``exposure = sum_i max(0, T_i - t0)`` is the time at risk beyond ``t0``
    (escape or censoring time ``T_i``); the Fisher information gives
    ``SE(kappa) = kappa / sqrt(events)``;
  * discrete time (maps, ``step`` given): every iteration a surviving trajectory is
    at risk is a Bernoulli trial that escapes with probability ``p``; the likelihood
    ``p^events (1-p)^(trials-events)`` is maximal at ``p = events / trials`` (trials = the
    iterations at risk after ``n0 = t0/step``), with ``Var(p) = p (1-p) / trials``; the
    survival is geometric, ``S(n) = (1-p)^n``, so ``kappa = -ln(1-p) / step`` and by the
    delta method ``SE(kappa) = sqrt(p / ((1-p) trials)) / step``;

  ``tau = 1/kappa`` with ``SE(tau) = SE(kappa) / kappa^2``. With no escape at all the
  likelihood gives ``kappa = 0``; :attr:`LifetimeFit.lifetime_lower_bound` is then the
  one-sided 95 % bound ``exposure / 3`` ("rule of three": ``exp(-kappa exposure) = 0.05``);
- :func:`survivor_lyapunov` measures Benettin's exponent
  (:func:`analysis.response.chaos.benettin_lyapunov`) only on trajectories that stay in the
  aperiodic set through the whole measurement window: a trajectory that escapes during
  it would mix the exponent of the attractor it lands on into that of the saddle.

Verified on the open tent map (:class:`analysis.dynamics.models.TentMap`), whose escape rate is
``ln(s/2)`` and whose exponent on the saddle is ``ln s`` exactly (``tests/unit/test_lifetimes.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import xarray as xr

from ..dynamics.protocols import Dynamics, State
from .chaos import LyapunovEstimate, benettin_lyapunov

__all__ = ["LifetimeFit", "escape_rate_fit", "survival_curve", "map_escape_times", "Escaped",
           "SurvivorLyapunov", "survivor_lyapunov", "lifetime_dataset", "lifetimes_table", "lifetime_kind",
           "KINDS"]


@dataclass(frozen=True)
class LifetimeFit:
    """Exponential tail of a survival curve (module docstring for the estimators).

    ``escape_rate`` kappa and ``lifetime`` tau in the unit of the times (s, or iterations
    times ``step``), with standard errors; ``events`` escapes after ``t0`` and the
    ``exposure`` (time at risk beyond ``t0``; for maps the number of iterations at risk
    times ``step``); ``n`` trajectories of which ``censored`` never escaped;
    ``surviving_fraction`` is the Kaplan-Meier ``S`` at the ``horizon`` (the longest time
    observed).
    """

    escape_rate: float
    escape_rate_se: float
    lifetime: float
    lifetime_se: float
    lifetime_lower_bound: float
    events: int
    exposure: float
    n: int
    censored: int
    t0: float
    horizon: float
    surviving_fraction: float
    step: float | None = None

    def as_dict(self) -> dict:
        """Plain-number summary (JSON-serialisable apart from NaN/inf)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    def words(self, unit: str = "s") -> str:
        """The fit in one sentence."""
        if self.events == 0 and self.exposure == 0:
            return (f"all {self.n} trajectories ended by t0 = {self.t0:g} {unit}: no tail beyond t0 to fit "
                    f"({100 * self.surviving_fraction:.1f} % still aperiodic at {self.horizon:g} {unit})")
        if self.events == 0:
            return (f"no escape beyond t0 = {self.t0:g} {unit} among {self.n} trajectories within "
                    f"{self.horizon:g} {unit}: mean lifetime > {self.lifetime_lower_bound:.3g} {unit} (95 %)")
        return (f"mean lifetime {self.lifetime:.4g} +- {self.lifetime_se:.2g} {unit} (escape rate "
                f"{self.escape_rate:.4g} +- {self.escape_rate_se:.2g} 1/{unit}) from {self.events} escapes after "
                f"t0 = {self.t0:g} {unit}; {100 * self.surviving_fraction:.1f} % of {self.n} still aperiodic "
                f"at {self.horizon:g} {unit}")


def _check_times(times: Sequence[float], escaped: Sequence[bool]) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(times, dtype=np.float64).ravel()
    e = np.asarray(escaped, dtype=bool).ravel()
    if t.size == 0 or t.shape != e.shape:
        raise ValueError(f"times and escaped must be non-empty and of equal length, got {t.size} and {e.size}")
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("times must be finite and >= 0")
    return t, e


def survival_curve(times: Sequence[float], escaped: Sequence[bool]) -> tuple[np.ndarray, np.ndarray]:
    """Kaplan-Meier survival ``S(t)``: the times ``t`` (0, then each distinct escape time) and
    ``S`` just after each. ``escaped[i]`` False marks ``times[i]`` as a censoring time."""
    t, e = _check_times(times, escaped)
    order = np.argsort(t, kind="stable")
    t, e = t[order], e[order]
    at_risk = t.size
    out_t, out_s, s = [0.0], [1.0], 1.0
    i = 0
    while i < t.size:
        j = i
        while j < t.size and t[j] == t[i]:
            j += 1
        d = int(e[i:j].sum())
        if d:
            s *= 1.0 - d / at_risk
            out_t.append(float(t[i]))
            out_s.append(s)
        at_risk -= j - i
        i = j
    return np.asarray(out_t), np.asarray(out_s)


def escape_rate_fit(times: Sequence[float], escaped: Sequence[bool], *, t0: float = 0.0,
                    step: float | None = None, horizon: float | None = None) -> LifetimeFit:
    """Maximum-likelihood escape rate of the survival tail beyond ``t0`` (module docstring).

    ``times`` are escape times where ``escaped`` is True, else censoring times (the end of
    an observation that had not escaped). For a map give ``step`` (the time of one
    iteration, e.g. 1): times must then be whole multiples of it (an escape at iteration
    ``n`` means ``n`` iterations were at risk) and ``t0`` too. ``horizon`` is where the
    observation ended (default the longest time given; no time may exceed it): the
    surviving fraction is read there. In continuous time, when every observation ended by
    ``t0`` there is no tail: the rate, lifetime and bound are NaN, ``events`` and
    ``exposure`` 0 (a map raises instead).
    """
    t, e = _check_times(times, escaped)
    if not (math.isfinite(t0) and t0 >= 0):
        raise ValueError(f"t0 must be a finite time >= 0, got {t0!r}")
    if horizon is None:
        horizon = float(t.max())
    elif not (math.isfinite(horizon) and horizon >= t.max()):
        raise ValueError(f"horizon must be finite and at least the longest time {t.max():g}; got {horizon!r}")
    km_t, km_s = survival_curve(t, e)
    surviving = float(km_s[np.searchsorted(km_t, horizon, side="right") - 1])
    events = int(np.sum(e & (t > t0)))
    if step is not None:
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"step must be a finite time > 0, got {step!r}")
        n = np.rint(t / step)
        n0 = round(t0 / step)
        if np.any(np.abs(n - t / step) > 1e-9) or abs(n0 - t0 / step) > 1e-9:
            raise ValueError(f"with step = {step:g}, times and t0 must be whole multiples of it")
        trials = float(np.sum(np.maximum(n - n0, 0.0)))
        exposure = trials * step
        if trials == 0:
            raise ValueError(f"no trajectory was observed beyond t0 = {t0:g}")
        p = events / trials
        if p >= 1.0:
            raise ValueError("every trajectory at risk beyond t0 escaped at its first iteration: "
                             "the escape rate is infinite in this sampling")
        kappa = -math.log1p(-p) / step
        kappa_se = math.sqrt(p / ((1.0 - p) * trials)) / step
    else:
        exposure = float(np.sum(np.maximum(t - t0, 0.0)))
        if exposure == 0:
            # every run ended (escaped) by t0: no tail to fit, and no bound either (a wing
            # speed whose runs all settled at once; lifetime_kind calls it regular)
            return LifetimeFit(math.nan, math.nan, math.nan, math.nan, math.nan, 0, 0.0, int(t.size),
                               int((~e).sum()), float(t0), horizon, surviving, None)
        kappa = events / exposure
        kappa_se = kappa / math.sqrt(events) if events else math.nan
    if events:
        tau, tau_se, bound = 1.0 / kappa, kappa_se / kappa**2, math.nan
    else:
        tau, tau_se, bound = math.inf, math.nan, exposure / 3.0
    return LifetimeFit(kappa, kappa_se, tau, tau_se, bound, events, exposure, int(t.size), int((~e).sum()),
                       float(t0), horizon, surviving, None if step is None else float(step))


def map_escape_times(step: Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                     escaped: Callable[[np.ndarray], np.ndarray], horizon: int) -> tuple[np.ndarray, np.ndarray]:
    """Iterate a vectorised map from the rows of ``x0`` (shape (N,) or (N, d)) for at most
    ``horizon`` iterations; return the first iteration ``n >= 1`` at which ``escaped(x_n)``
    holds (``horizon`` where it never did) and whether it did. ``step`` maps an array of
    states to the next; ``escaped`` returns a boolean per state."""
    if int(horizon) != horizon or horizon < 1:
        raise ValueError(f"horizon must be a whole number of iterations >= 1, got {horizon!r}")
    x = np.array(x0, dtype=np.float64)
    n = x.shape[0]
    times = np.full(n, int(horizon), dtype=np.int64)
    out = np.zeros(n, dtype=bool)
    alive = np.arange(n)
    for k in range(1, int(horizon) + 1):
        x = step(x)
        gone = np.asarray(escaped(x), dtype=bool)
        times[alive[gone]] = k
        out[alive[gone]] = True
        alive, x = alive[~gone], x[~gone]
        if alive.size == 0:
            break
    return times, out


class Escaped(Exception):
    """Raised by :class:`_Guarded` when a trajectory leaves the aperiodic set."""


class _Guarded:
    """A :class:`~analysis.dynamics.protocols.Dynamics` that raises :class:`Escaped` when the advanced
    state satisfies ``escaped`` (the reference and the twin alike: they stay within the
    renormalisation distance of each other)."""

    def __init__(self, dynamics: Dynamics, escaped: Callable[[State], bool]):
        self.dynamics, self.escaped = dynamics, escaped

    def advance(self, state, duration):
        new = self.dynamics.advance(state, duration)
        if self.escaped(new):
            raise Escaped(f"left the aperiodic set by time {new.time!r}")
        return new


@dataclass(frozen=True)
class SurvivorLyapunov:
    """Benettin's exponent averaged over the trajectories that survived the window.

    ``exponent`` is the mean of the survivors' exponents and ``standard_error`` the
    standard error of that mean (the spread between survivors; NaN with one survivor);
    ``window`` is the measurement window (start, end) in the system's time; ``note`` says
    on how many of how many it was measured.
    """

    exponent: float
    standard_error: float
    n_survivors: int
    n_started: int
    window: tuple[float, float]
    note: str
    estimates: list[LyapunovEstimate] = field(repr=False, default_factory=list)

    def as_dict(self) -> dict:
        return {"exponent": self.exponent, "standard_error": self.standard_error, "n_survivors": self.n_survivors,
                "n_started": self.n_started, "window": list(self.window), "note": self.note}


def survivor_lyapunov(dynamics: Dynamics, states: Sequence[State], escaped: Callable[[State], bool] | None, *,
                      renormalisation_interval: float, n_renormalisations: int, transient: float = 0.0,
                      alignment: int = 10, **benettin) -> SurvivorLyapunov:
    """Benettin's exponent on the trajectories still in the aperiodic set through the window.

    Each state is run through :func:`analysis.response.chaos.benettin_lyapunov` (``transient``,
    ``alignment``, ``renormalisation_interval``, ``n_renormalisations`` and the other
    keywords as there) with the dynamics guarded by ``escaped``: a trajectory for which
    ``escaped(state)`` holds after any advance (the transient included) is discarded.
    ``ValueError`` when none survives. ``escaped`` None: the caller has selected states
    that it knows survive the window (from their own records), and none is discarded. The window is
    ``[transient, transient + (alignment + n_renormalisations) * interval]`` after each
    state's own time.
    """
    guarded = dynamics if escaped is None else _Guarded(dynamics, escaped)
    estimates = []
    for state in states:
        try:
            estimates.append(benettin_lyapunov(guarded, state, renormalisation_interval=renormalisation_interval,
                                               n_renormalisations=n_renormalisations, transient=transient,
                                               alignment=alignment, **benettin))
        except Escaped:
            continue
    span = transient + (alignment + n_renormalisations) * renormalisation_interval
    window = (float(transient), float(span))
    if not estimates:
        raise ValueError(f"none of the {len(states)} trajectories stayed in the aperiodic set through "
                         f"[{window[0]:g}, {window[1]:g}]: no exponent of the saddle can be measured")
    values = np.array([e.exponent for e in estimates])
    se = float(np.std(values, ddof=1) / math.sqrt(values.size)) if values.size > 1 else math.nan
    note = (f"measured on the {values.size} of {len(states)} trajectories still aperiodic through "
            f"[{window[0]:g}, {window[1]:g}] after their start")
    return SurvivorLyapunov(float(values.mean()), se, int(values.size), len(states), window, note, estimates)


def lifetime_dataset(times: Sequence[float], escaped: Sequence[bool], fit: LifetimeFit, *,
                     time_units: str = "s", regimes: Sequence[str] | None = None) -> xr.Dataset:
    """Escape times over ``run`` and the Kaplan-Meier survival over ``event``, with the fit
    in the attributes (CF units; provenance is the caller's)."""
    t, e = _check_times(times, escaped)
    km_t, km_s = survival_curve(t, e)
    data = {
        "escape_time": ("run", t, {"units": time_units, "long_name": "escape time, or censoring time where "
                                   "escaped is 0 (the run was still aperiodic at its end)"}),
        "escaped": ("run", e.astype(np.int8), {"units": "1", "long_name": "1 escaped, 0 censored (never escaped)",
                                                "flag_values": np.array([0, 1], dtype=np.int8),
                                                "flag_meanings": "censored escaped"}),
        "survival_time": ("event", km_t, {"units": time_units, "long_name": "time of the survival curve's steps"}),
        "survival": ("event", km_s, {"units": "1", "long_name": "fraction still aperiodic (Kaplan-Meier)"}),
    }
    if regimes is not None:
        data["final_regime"] = ("run", np.asarray(list(regimes), dtype=str),
                                {"units": "1", "long_name": "regime the run ended in"})
    coords = {"run": ("run", np.arange(t.size, dtype=np.int32), {"units": "1", "long_name": "run index"}),
              "event": ("event", np.arange(km_t.size, dtype=np.int32), {"units": "1", "long_name": "step index"})}
    ds = xr.Dataset(data, coords=coords)
    for key, value in fit.as_dict().items():
        ds.attrs[f"fit_{key}"] = np.nan if value is None else (float(value) if isinstance(value, float) else value)
    ds.attrs["fit"] = fit.words(time_units)
    return ds


#: The three verdicts of a speed's lifetimes, in the order the figures list them.
KINDS = ("chaotic attractor", "transient chaos", "regular")


def lifetime_kind(escapes: int, events: int, n: int, horizon: float, t0: float, lifetime: float,
                  lifetime_se: float, lower_bound: float) -> tuple[str, str]:
    """``(kind, words)`` of one speed's lifetimes (:data:`KINDS`):

    - no run escaped within the horizon: a *chaotic attractor* as far as ``n`` runs of
      ``horizon`` s tell (with the 95 % lower bound of the lifetime);
    - escapes after the start-up time ``t0``: *transient chaos*, with the fitted ``tau +- SE``;
    - every run escaped, all before ``t0``: *regular*: the motion settled as soon as the
      starts had spread, so there is no exponential tail of a saddle to measure;
    - some escaped before ``t0`` and the rest never: a *chaotic attractor* beside another
      attractor (the survivors did not escape within the horizon).
    """
    if escapes == 0:
        return KINDS[0], (f"chaotic attractor (no escape of {n} runs within {horizon:.3g} s; "
                          f"tau > {lower_bound:.3g} s)")
    if events > 0:
        return KINDS[1], (f"transient chaos (tau = {lifetime:.3g} +- {lifetime_se:.2g} s, {events} escapes of "
                          f"{n} after t0 = {t0:.3g} s)")
    if escapes == n:
        return KINDS[2], f"regular (all {n} runs settled within t0 = {t0:.3g} s)"
    return KINDS[0], (f"chaotic attractor ({n - escapes} of {n} runs never escaped within {horizon:.3g} s; the "
                      f"other {escapes} settled within t0 = {t0:.3g} s)")


def lifetimes_table(datasets: Sequence[xr.Dataset]) -> xr.Dataset:
    """One row per speed of :func:`lifetime_dataset` outputs that carry a ``U`` coordinate
    (``python -m analysis lifetimes``): the fit (``lifetime``, ``lifetime_se``,
    ``lifetime_lower_bound`` in s, ``escape_rate`` in 1/s, ``events``, ``escapes``,
    ``n_runs``, ``horizon``, ``t0``, ``surviving_fraction``), the verdict
    (:func:`lifetime_kind`: ``kind``, ``verdict``) and, where measured, the exponent on the
    survivors (``survivor_exponent`` +- ``survivor_exponent_se`` in 1/s, ``survivor_n`` of
    ``survivor_candidates``, ``survivor_note``) over ``U`` (m/s), sorted. Where that exponent is
    not positive by two standard errors, the verdict says so: the motion stayed aperiodic
    through the window but is not shown chaotic. No datasets
    give a table with zero speeds (the workflow's plan may name none)."""
    rows = []
    for ds in datasets:
        if "U" not in ds.coords:
            raise ValueError("a lifetimes dataset without its speed U (made by `python -m analysis lifetimes`?)")
        a = ds.attrs
        escapes = int(np.asarray(ds["escaped"].values).sum())
        kind, words = lifetime_kind(escapes, int(a["fit_events"]), int(a["fit_n"]), float(a["fit_horizon"]),
                                    float(a["fit_t0"]), float(a["fit_lifetime"]), float(a["fit_lifetime_se"]),
                                    float(a["fit_lifetime_lower_bound"]))
        lam, se = float(a.get("survivor_exponent", math.nan)), float(a.get("survivor_exponent_se", math.nan))
        if kind != KINDS[2] and math.isfinite(lam) and lam - 2 * (se if math.isfinite(se) else 0.0) <= 0:
            # aperiodic for the whole window, but not measurably chaotic: a slow regular transient
            # (or quasi-periodic motion) reads the same to the escape test
            value = f"{lam:.3g} +- {se:.2g} 1/s" if math.isfinite(se) else f"{lam:.3g} 1/s, one run"
            words += f"; but the exponent on its survivors is not positive ({value}): aperiodic, not shown chaotic"
        rows.append((float(ds["U"]), escapes, kind, words, a))
    rows.sort(key=lambda r: r[0])
    U = np.array([r[0] for r in rows], dtype=np.float64)
    if np.unique(U).size != U.size:
        raise ValueError(f"lifetimes datasets repeat a speed: {U.tolist()}")

    def column(key, dtype=np.float64):
        return np.array([r[4][f"fit_{key}"] for r in rows], dtype=dtype)

    def survivor(key, missing, dtype=np.float64):
        return np.array([r[4].get(f"survivor_{key}", missing) for r in rows], dtype=dtype)

    data = {
        "lifetime": ("U", column("lifetime"), {"units": "s", "long_name": "mean lifetime tau of the transient "
                                               "(NaN: no escape after t0)"}),
        "lifetime_se": ("U", column("lifetime_se"), {"units": "s", "long_name": "standard error of tau"}),
        "lifetime_lower_bound": ("U", column("lifetime_lower_bound"),
                                 {"units": "s", "long_name": "95 % lower bound of tau where no run escaped after t0"}),
        "escape_rate": ("U", column("escape_rate"), {"units": "s-1", "long_name": "escape rate kappa = 1/tau"}),
        "events": ("U", column("events", np.int32), {"units": "1", "long_name": "escapes after t0 (fitted)"}),
        "escapes": ("U", np.array([r[1] for r in rows], dtype=np.int32),
                    {"units": "1", "long_name": "runs that escaped at any time"}),
        "n_runs": ("U", column("n", np.int32), {"units": "1", "long_name": "runs started on the aperiodic set"}),
        "horizon": ("U", column("horizon"), {"units": "s", "long_name": "longest run after the start"}),
        "t0": ("U", column("t0"), {"units": "s", "long_name": "start-up time: escapes before it are not fitted"}),
        "surviving_fraction": ("U", column("surviving_fraction"),
                               {"units": "1", "long_name": "fraction still aperiodic at the horizon (Kaplan-Meier)"}),
        "kind": ("U", np.array([r[2] for r in rows], dtype=str),
                 {"units": "1", "long_name": "chaotic attractor / transient chaos / regular (lifetime_kind)"}),
        "verdict": ("U", np.array([r[3] for r in rows], dtype=str), {"units": "1", "long_name": "the kind in words"}),
        # the exponent on survivors (analysis.wing.lifetimes); absent from a dataset: not measured
        "survivor_exponent": ("U", survivor("exponent", math.nan), {
            "units": "s-1", "long_name": "Benettin's exponent on the runs still aperiodic through its window (mean)"}),
        "survivor_exponent_se": ("U", survivor("exponent_se", math.nan), {
            "units": "s-1", "long_name": "standard error of the survivors' mean exponent (NaN with one survivor)"}),
        "survivor_n": ("U", survivor("n", 0, np.int32), {"units": "1", "long_name": "survivors measured"}),
        "survivor_candidates": ("U", survivor("candidates", 0, np.int32), {
            "units": "1", "long_name": "runs still aperiodic through the Benettin window (the survivors to choose from)"}),
        "survivor_note": ("U", np.array([r[4].get("survivor_note", "not measured") for r in rows], dtype=str),
                          {"units": "1", "long_name": "the survivors' exponent in words"}),
    }
    table = xr.Dataset(data, coords={"U": ("U", U, {"units": "m s-1", "long_name": "free-stream speed"})})
    table.attrs["title"] = "Lifetimes of chaotic transients against the free-stream speed"
    return table
