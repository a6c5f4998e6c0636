"""The wing adapter of :mod:`analysis.response.lifetimes`: lifetimes of the wing's chaotic transients.

:func:`wing_lifetimes` (``python -m analysis lifetimes``):

1. **Starts on the aperiodic set.** A reference run from ``initial_state`` (default the
   config's) is marched ``seed_time`` seconds onto the aperiodic motion; ``n_runs`` starts
   are that state with the plunge changed by offsets drawn uniformly from
   ``[-spread, spread]`` (m; seeded, so deterministic). Chaos spreads them over the set
   within a few e-folding times ``1/lambda`` (about 0.5 s at lambda ~ 2 1/s and 1e-3 m);
   the fit ignores escapes before ``t0`` for that reason.
2. **Each run stops once it has settled on another attractor**: the coupled solver's
   early stop (``numerics.settle_stop``, :mod:`solver.settling`), forced on, with
   ``t_end = seed_time + horizon``.
3. **Escape time.** Each record is classified (:func:`analysis.response.response.analyse_run`). A
   run that ends on a fixed point or a period-k orbit escaped at its settling time (the
   first settled section point), measured from the start; any other ending (aperiodic,
   period>=k, unsettled, failed) is censored at the run's end: it had not settled on an
   attractor within the horizon. The label of where it ended
   (:func:`analysis.wing.basins.attractor_label`) is kept.
4. **Fit** (:func:`analysis.response.lifetimes.escape_rate_fit`, continuous time): the mean
   lifetime with its standard error and the fraction still aperiodic at the horizon.
5. **The exponent on survivors** (``survivors`` > 0): Benettin's exponent
   (:func:`analysis.wing.chaos.wing_survivor_lyapunov`) on the first ``survivors`` runs, in run
   order, whose escape or censoring time is at least the Benettin window
   ``(alignment + renormalisations) * interval`` after the start. Those runs were still
   aperiodic through the whole window by their own record, and Benettin's reference is that
   very trajectory (the same start, the same dynamics), so the exponent is the aperiodic
   set's and not a mixture with the attractor it escapes to. The dataset says how many
   qualified and how many were measured.

Cost: ``n_runs`` runs of at most ``horizon`` seconds each (plus the seed run), at the
model's cost per step (docs/performance.md), and ``2 * window`` seconds of simulated time
(reference and twin) per measured survivor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import xarray as xr

from solver import CoupledDynamics, Parameters, simulate
from solver.io import provenance

from ..response.lifetimes import escape_rate_fit, lifetime_dataset
from ..response.response import analyse_run
from ..settings import AnalysisSettings
from .basins import attractor_label
from .chaos import ALIGNMENT, renormalisation_interval, wing_survivor_lyapunov

__all__ = ["wing_lifetimes", "wing_escape", "start_offsets", "survivor_attributes", "Escape", "ESCAPED_REGIMES"]


def _escaped(regime: str) -> bool:
    """Whether a final regime is an attractor other than the aperiodic set (fixed point, period-k)."""
    return regime == "fixed point" or regime.startswith("period-")


#: The final regimes that count as an escape (:func:`_escaped`); the rest are censored.
ESCAPED_REGIMES = ("fixed point", "period-k")


def start_offsets(n_runs: int, spread: float, seed: int) -> np.ndarray:
    """The plunge offsets (m) of the runs' starts from the seed state, uniform in
    ``[-spread, spread]`` and seeded. They are drawn in sequence, so the first ``n`` of ``n_runs
    > n`` are those of ``n_runs = n``: a plan with fewer runs repeats the first runs of a larger
    one exactly (the runs are deterministic), which is how a smaller plan is checked against
    runs already made (benchmarks/lifetimes_plan.py)."""
    return np.random.default_rng(seed).uniform(-spread, spread, int(n_runs))


@dataclass(frozen=True)
class Escape:
    """Where one run went: ``escaped`` at ``time`` (s, its settling time) to ``label``, or not
    (``time`` is then the run's end); ``verdict`` as :attr:`Classification.verdict`."""

    escaped: bool
    time: float
    label: str
    verdict: str

    def words(self, start: float = 0.0) -> str:
        if self.escaped:
            return f"escaped at {self.time - start:.4g} s to {self.label}"
        return f"censored at {self.time - start:.4g} s ({self.verdict})"


def wing_escape(params: Parameters, U: float, *, aero: str, initial_state, t_end: float,
                settings: AnalysisSettings | None = None) -> Escape:
    """Run the wing to ``t_end`` (s) with the early stop on and say whether, and when, it
    settled on a fixed point or a period-k orbit (step 3 of the module docstring).
    ``initial_state`` is anything :func:`solver.simulate` takes (a ``State`` to continue)."""
    run = simulate(params.updated(["numerics.settle_stop=true"]), U=U, t_end=t_end, initial_state=initial_state,
                   aero=aero, command="")
    result = analyse_run(run, settings)
    c = result.classification
    gone = _escaped(c.regime) and c.settling.settled
    label = attractor_label(result) if c.regime != "failed" else "failed"
    return Escape(gone, float(c.settling.time) if gone else float(run["time"].values[-1]), label, c.verdict)


def wing_lifetimes(params: Parameters, U: float, *, aero: str = "strip", n_runs: int = 32, horizon: float = 100.0,
                   t0: float = 5.0, seed_time: float = 10.0, spread: float = 1e-3,
                   initial_state: Sequence[float] | None = None, seed: int = 0,
                   settings: AnalysisSettings | None = None, survivors: int = 0, interval: float = 0.1,
                   renormalisations: int = 100, segments: int = 10, plunge_offset: float = 1e-6,
                   log: Callable[[str], None] | None = None) -> xr.Dataset:
    """Escape times of ``n_runs`` runs started on the aperiodic set at ``U`` (m/s), and their
    fit (module docstring). Times in s (``seed_time`` rounded to whole steps), ``spread`` in m. Returns the dataset of
    :func:`analysis.response.lifetimes.lifetime_dataset` with ``U``, ``start_offset`` (m) per run and
    provenance. With ``survivors`` > 0 (step 5 of the module docstring; ``interval`` in s,
    ``renormalisations``, ``segments`` and ``plunge_offset`` (m) as
    :func:`analysis.wing.chaos.wing_lyapunov`) it also
    carries the exponent on the survivors: the attributes ``survivor_exponent`` and
    ``survivor_exponent_se`` (1/s; NaN where none qualified), ``survivor_n``,
    ``survivor_candidates``, ``survivor_window_end`` (s) and ``survivor_note``, and the
    per-run flag ``benettin_survivor``."""
    for name, value, low in (("horizon", horizon, 0.0), ("seed_time", seed_time, 0.0), ("spread", spread, 0.0)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > low):
            raise ValueError(f"{name} must be a finite number > {low:g}; got {value!r}")
    if not (isinstance(t0, (int, float)) and math.isfinite(t0) and 0 <= t0 < horizon):
        raise ValueError(f"t0 must lie in [0, horizon = {horizon:g}) s; got {t0!r}")
    if int(n_runs) != n_runs or n_runs < 2:
        raise ValueError(f"n_runs must be a whole number >= 2; got {n_runs!r}")
    if int(survivors) != survivors or not 0 <= survivors <= n_runs:
        raise ValueError(f"survivors must be a whole number in [0, n_runs = {n_runs}]; got {survivors!r}")
    for name, value in (("interval", interval), ("plunge_offset", plunge_offset)):  # before any run
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0; got {value!r}")
    for name, value, low in (("renormalisations", renormalisations, 1), ("segments", segments, 2)):
        if int(value) != value or value < low:
            raise ValueError(f"{name} must be a whole number >= {low}; got {value!r}")
    s = settings if settings is not None else AnalysisSettings()
    params = params.updated(["numerics.settle_stop=true"])
    dynamics = CoupledDynamics(params, U=U, aero=aero)
    from_state = dynamics.advance(dynamics.initial_state(None if initial_state is None else list(initial_state)),
                                  round(seed_time / dynamics.dt) * dynamics.dt)
    offsets = start_offsets(n_runs, spread, seed)
    times, escaped, labels = [], [], []
    start = from_state.time
    for i, offset in enumerate(offsets):
        escape = wing_escape(params, U, aero=aero, initial_state=from_state.perturb("h", float(offset)),
                             t_end=start + horizon, settings=s)
        times.append(escape.time - start)
        escaped.append(escape.escaped)
        labels.append(escape.label)
        if log:
            log(f"run {i + 1}/{n_runs}: plunge offset {offset:+.3e} m: {escape.words(start)}")
    # a run stops on its last whole step, up to dt short of the horizon
    fit = escape_rate_fit(times, escaped, t0=t0, horizon=max(float(horizon), max(times)))
    ds = lifetime_dataset(times, escaped, fit, regimes=labels)
    ds["start_offset"] = ("run", offsets, {"units": "m", "long_name": "plunge offset of the start from the seed state"})
    if survivors:
        _survivor_exponent(ds, dynamics, from_state, offsets, times, int(survivors), interval,
                           int(renormalisations), int(segments), plunge_offset, log)
    ds = ds.assign_coords(U=((), float(U), {"units": "m s-1", "long_name": "free-stream speed"}))
    ds.attrs.update(provenance(parameters={
        "aero": aero, "U": U, "n_runs": int(n_runs), "horizon": horizon, "t0": t0, "seed_time": seed_time,
        "spread": spread, "seed": seed, "initial_state": None if initial_state is None else list(initial_state),
        "survivors": int(survivors), "interval": interval, "renormalisations": int(renormalisations),
        "segments": int(segments), "plunge_offset": plunge_offset, "analysis": s.as_dict(), **params.to_mapping()}, command=None))
    ds.attrs.update(title=f"Lifetimes of chaotic transients of the wing at U = {U:g} m/s ({aero})",
                    aero_model=aero, escape_rule="escaped: the run ended on a fixed point or a period-k orbit "
                    "(escape time = its settling time); otherwise censored at the run's end")
    return ds


def _survivor_exponent(ds: xr.Dataset, dynamics: CoupledDynamics, from_state, offsets: np.ndarray,
                       times: list[float], survivors: int, interval: float, renormalisations: int, segments: int,
                       plunge_offset: float, log: Callable[[str], None] | None) -> None:
    """Step 5 of the module docstring, into ``ds``: the first ``survivors`` runs (started at
    ``from_state`` with the plunge offset by ``offsets``) that stayed aperiodic through the
    Benettin window, and their exponent."""
    window_end = (ALIGNMENT + renormalisations) * renormalisation_interval(dynamics, interval, plunge_offset)
    # a run's escape or censoring time is measured from its start, as the window is
    candidates = [i for i, t in enumerate(times) if t >= window_end]
    chosen = candidates[:survivors]
    flag = np.zeros(len(times), dtype=np.int8)
    flag[chosen] = 1
    ds["benettin_survivor"] = ("run", flag, {
        "units": "1", "long_name": "1: Benettin's exponent was measured on this run (still aperiodic through "
                                   "the window by its own record)", "flag_values": np.array([0, 1], dtype=np.int8),
        "flag_meanings": "not_measured measured"})
    if chosen:
        result = wing_survivor_lyapunov(dynamics, [from_state.perturb("h", float(offsets[i])) for i in chosen],
                                        interval=interval,
                                        n_renormalisations=renormalisations, n_segments=segments,
                                        plunge_offset=plunge_offset)
        exponent, se = result.exponent, result.standard_error
    else:
        exponent = se = math.nan
    attrs = survivor_attributes(len(chosen), len(candidates), len(times), window_end, exponent, se)
    if log:
        log(attrs["survivor_note"])
    ds.attrs.update(attrs)


def survivor_attributes(measured: int, candidates: int, started: int, window_end: float, exponent: float,
                        standard_error: float) -> dict:
    """The lifetimes dataset's ``survivor_*`` attributes: the exponent (1/s) on ``measured`` of
    the ``candidates`` runs (of ``started``) still aperiodic through the Benettin window
    ``[0, window_end]`` s, with its standard error and a note in words."""
    if measured:
        value = (f"{exponent:.3g} +- {standard_error:.2g} 1/s" if math.isfinite(standard_error)
                 else f"{exponent:.3g} 1/s (one run, no SE)")
        note = (f"Benettin on {measured} of the {candidates} runs (of {started} started) still aperiodic "
                f"through [0, {window_end:.4g}] s after their start, by their own records: {value}")
    else:
        exponent = standard_error = math.nan
        note = (f"no run of {started} stayed aperiodic through the Benettin window [0, {window_end:.4g}] s: "
                "no exponent of the aperiodic set")
    return {"survivor_exponent": exponent, "survivor_exponent_se": standard_error, "survivor_n": measured,
            "survivor_candidates": candidates, "survivor_window_end": window_end, "survivor_note": note}
