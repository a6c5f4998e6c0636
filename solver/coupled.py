"""The strongly coupled wing: structure + aerodynamic model stepped by Hamming's method.

Public pieces
-------------
:func:`simulate`
    One run from an initial condition (or a :class:`State`, or a checkpoint) to
    ``t_end``, returned as an ``xarray.Dataset`` with the variables, coordinates and
    attributes of the run-file format (:func:`write_run`).
:class:`State`
    The complete solver state at one time: the Hamming history (y and f history,
    truncation error), the time, and the aerodynamic model's state (the UVLM wake).
    ``copy()``, ``vector()``/``with_vector(v)`` (flat float64 view of everything that
    evolves), ``perturb(component, size)``, ``save(path)``/``State.load(path)``.
:class:`CoupledDynamics`
    The dynamical system: ``initial_state(x0)`` and ``advance(state, duration)``; the
    protocol the Lyapunov/shooting code uses.

The coupling protocol (what is held in a step, what is recomputed per corrector
iteration, what is done once per accepted step) is specified in ``docs/coupling.md``.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time as _time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Iterable, Mapping

import numpy as np
import xarray as xr

from .aero import AerodynamicModel, NoAerodynamics, WagnerStrip
from .aero_uvlm import UVLMAero
from .gust import OneMinusCosineGust
from .integrator import HammingHistory, HammingIntegrator, IntegrationFailure
from .io import atomic_path, existing_file, provenance, write_dataset
from .parameters import RUN_KEYS, InitialCondition, Parameters, check_value, default_mapping
from .settling import SettleDetector
from .structure import Structure

#: Names of the structural state components, in state-vector order.
STRUCTURAL_COMPONENTS = ("h", "h_dot", "alpha", "alpha_dot")
#: The aerodynamic models by name, the one place they register (the config schema's
#: ``aero`` enum lists the same names; a test checks). Each is built as
#: ``model(params, U=U, gust=gust)``.
AERO_MODELS: Mapping[str, type[AerodynamicModel]] = {
    "uvlm": UVLMAero, "strip": WagnerStrip, "none": NoAerodynamics,
}
CHECKPOINT_FORMAT = "wingflutter-checkpoint-1"

#: (units, long_name) of the run-file variables.
VARIABLE_ATTRS = {
    "time": ("s", "time since the impulsive start of the flow"),
    "h": ("m", "plunge displacement of the elastic axis, positive down"),
    "h_dot": ("m s-1", "plunge velocity, positive down"),
    "alpha": ("rad", "pitch angle, positive nose up"),
    "alpha_dot": ("rad s-1", "pitch rate, positive nose up"),
    "lift": ("N", "aerodynamic lift on the whole span, positive up"),
    "moment": ("N m", "aerodynamic moment about the elastic axis, positive nose up"),
    "CL": ("1", "lift coefficient, lift / (0.5 rho U^2 chord span)"),
    "CM": ("1", "moment coefficient about the elastic axis, moment / (0.5 rho U^2 chord^2 span)"),
    "corrector_iterations": ("1", "Hamming corrector iterations of the step ending at this time "
                                  "(0 at the start and in the RK4 start-up steps, which have no corrector)"),
    "U": ("m s-1", "free-stream speed"),
    "gust_amplitude": ("1", "peak gust speed as a fraction of the free-stream speed"),
    "k_alpha2": ("N m rad-3", "cubic pitch-stiffness coefficient k_alpha2"),
}


# ----------------------------------------------------------------------------- the state
@dataclass
class State:
    """Complete state of the coupled solver at one time level.

    Attributes
    ----------
    history:
        The Hamming history; ``history.y[0]`` is the current full state vector
        ``[h, h_dot, alpha, alpha_dot, z...]`` (``z``: continuous aerodynamic states).
    aero:
        The aerodynamic model's state (``AerodynamicModel.get_state()``), e.g. the wake.
    aero_model:
        Name of the model that produced it (checked when the state is advanced).
    """

    history: HammingHistory
    aero: dict[str, Any]
    aero_model: str

    # -- protocol used by the analysis code -----------------------------------------------
    @property
    def time(self) -> float:
        """Time of this state (s)."""
        return self.history.time

    @property
    def step(self) -> int:
        """Accepted steps since the start of the run."""
        return self.history.step

    @property
    def dt(self) -> float:
        """Time step (s)."""
        return self.history.dt

    @property
    def structural(self) -> np.ndarray:
        """Current ``[h, h_dot, alpha, alpha_dot]`` (a copy)."""
        return self.history.y[0, :4].copy()

    def copy(self) -> "State":
        """A deep copy; changing either never changes the other."""
        return State(self.history.copy(), _copy_aero(self.aero), self.aero_model)

    def _float_aero_keys(self) -> list[str]:
        keys = []
        for key in sorted(self.aero):
            value = self.aero[key]
            if isinstance(value, float) or (isinstance(value, np.ndarray) and value.dtype.kind == "f"):
                keys.append(key)
        return keys

    def vector_layout(self) -> list[tuple[str, slice, tuple[int, ...]]]:
        """``(name, slice into vector(), shape)`` for each block of :meth:`vector`:
        ``history.y`` (4 x n, newest first), ``history.f`` (3 x n), ``history.te`` (n),
        then the float entries of ``aero`` in sorted key order (``aero/<key>``)."""
        blocks = [("history.y", self.history.y.shape), ("history.f", self.history.f.shape),
                  ("history.te", self.history.te.shape)]
        blocks += [(f"aero/{k}", np.shape(self.aero[k])) for k in self._float_aero_keys()]
        layout, start = [], 0
        for name, shape in blocks:
            size = int(np.prod(shape)) if shape else 1
            layout.append((name, slice(start, start + size), tuple(shape)))
            start += size
        return layout

    def vector(self) -> np.ndarray:
        """Everything that evolves, as one flat float64 array (a copy); layout in :meth:`vector_layout`.
        The current structural state is ``vector()[:4]``."""
        parts = [self.history.y.ravel(), self.history.f.ravel(), self.history.te.ravel()]
        parts += [np.asarray(self.aero[k], dtype=np.float64).ravel() for k in self._float_aero_keys()]
        return np.concatenate(parts).astype(np.float64, copy=True)

    def with_vector(self, v: np.ndarray) -> "State":
        """A new state with every float entry taken from ``v`` (the layout of :meth:`vector`);
        time, step and integer entries are kept."""
        v = np.asarray(v, dtype=np.float64)
        layout = self.vector_layout()
        expected = layout[-1][1].stop
        if v.shape != (expected,):
            raise ValueError(f"v must be a flat float array of length {expected}; got shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError("v must be finite")
        new = self.copy()
        for name, sl, shape in layout:
            block = v[sl].reshape(shape).copy()
            if name == "history.y":
                new.history.y = block
            elif name == "history.f":
                new.history.f = block
            elif name == "history.te":
                new.history.te = block
            else:
                key = name.split("/", 1)[1]
                new.aero[key] = float(block) if isinstance(self.aero[key], float) else block
        return new

    def perturb(self, component: str, size: float) -> "State":
        """A new state whose current value of ``component`` (one of ``h``, ``h_dot``,
        ``alpha``, ``alpha_dot``) is changed by ``size`` (in that component's SI unit).

        Only the current value ``y(i)`` changes; the older Hamming history, the stored
        ``f`` values and the wake stay, so the result is a valid state of the discrete
        system at distance ``|size|`` from this one in :meth:`vector`.
        """
        if component not in STRUCTURAL_COMPONENTS:
            raise ValueError(f"component must be one of {', '.join(STRUCTURAL_COMPONENTS)}; got {component!r}")
        if not (isinstance(size, (int, float, np.floating)) and math.isfinite(size)):
            raise ValueError(f"size must be a finite number; got {size!r}")
        new = self.copy()
        new.history.y[0, STRUCTURAL_COMPONENTS.index(component)] += float(size)
        return new

    # -- files ---------------------------------------------------------------------------
    def _arrays(self) -> dict[str, np.ndarray]:
        h = self.history
        arrays = {
            "state/t0": np.float64(h.t0), "state/dt": np.float64(h.dt), "state/step": np.int64(h.step),
            "state/y": h.y, "state/f": h.f, "state/te": h.te, "state/te_past": h.te_past,
        }
        kinds = {}
        for key, value in self.aero.items():
            if isinstance(value, float):
                kinds[key] = "float"
            elif isinstance(value, (bool, int, np.integer)):
                kinds[key] = "int"
            else:
                kinds[key] = "array"
            arrays[f"aero/{key}"] = np.asarray(value)
        arrays["state/meta"] = np.array(json.dumps({"aero_model": self.aero_model, "aero_kinds": kinds}))
        return arrays

    @classmethod
    def _from_arrays(cls, data: Mapping[str, np.ndarray]) -> "State":
        meta = json.loads(str(data["state/meta"]))
        # te_past guides the corrector's first guess only: a file without it starts from zeros
        te_past = np.array(data["state/te_past"]) if "state/te_past" in data else None
        history = HammingHistory(float(data["state/t0"]), float(data["state/dt"]), int(data["state/step"]),
                                 np.array(data["state/y"]), np.array(data["state/f"]), np.array(data["state/te"]),
                                 te_past)
        aero: dict[str, Any] = {}
        for key, kind in meta["aero_kinds"].items():
            value = np.array(data[f"aero/{key}"])
            aero[key] = float(value) if kind == "float" else int(value) if kind == "int" else value
        return cls(history, aero, meta["aero_model"])

    def save(self, path: str | os.PathLike) -> Path:
        """Write the state to ``path`` (``.npz``), atomically; floats are stored exactly."""
        return _save_npz(path, self._arrays())

    @classmethod
    def load(cls, path: str | os.PathLike) -> "State":
        """Read a state written by :meth:`save` (or the state inside a run checkpoint)."""
        with np.load(existing_file(path, "state file"), allow_pickle=False) as data:
            return cls._from_arrays(data)


def _copy_aero(aero: Mapping[str, Any]) -> dict[str, Any]:
    return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in aero.items()}


def _save_npz(path: str | os.PathLike, arrays: Mapping[str, np.ndarray]) -> Path:
    """``np.savez`` to ``path`` atomically (:func:`solver.io.atomic_path`)."""
    with atomic_path(path) as partial, open(partial, "wb") as fh:
        np.savez(fh, **arrays)
    return Path(path)


# ----------------------------------------------------------------------------- the dynamics
def aero_model_type(aero: str | AerodynamicModel) -> type[AerodynamicModel]:
    """The class of the model registered as ``aero`` in :data:`AERO_MODELS`, or ``aero``'s own class."""
    if isinstance(aero, AerodynamicModel):
        return type(aero)
    if isinstance(aero, str) and aero in AERO_MODELS:
        return AERO_MODELS[aero]
    raise ValueError(f"aero must be one of {', '.join(AERO_MODELS)} or an AerodynamicModel; got {aero!r}")


def make_aero_model(aero: str | AerodynamicModel, params: Parameters, *, U: float,
                    gust: OneMinusCosineGust | None = None) -> AerodynamicModel:
    """The model registered as ``aero`` in :data:`AERO_MODELS`, built for the wing ``params``
    at speed ``U`` (m/s) with ``gust``; or ``aero`` itself if it is a model."""
    if isinstance(aero, AerodynamicModel):
        return aero
    return aero_model_type(aero)(params, U=U, gust=gust)


def _model_name(model: AerodynamicModel) -> str:
    return str(getattr(model, "name", type(model).__name__))


class CoupledDynamics:
    """Wing structure and aerodynamic model as one dynamical system, stepped by Hamming.

    The full state vector is ``y = [h, h_dot, alpha, alpha_dot, z...]``;
    ``y' = [Eq. 4 with (L, M) from aero.loads, dz/dt]``. The time step is
    ``params.time_step(U)``; corrector settings come from ``params.numerics``.
    The object is reusable: :meth:`advance` restores the aerodynamic model from the state
    it is given, so states can be cloned, perturbed and advanced in any order.
    """

    def __init__(self, params: Parameters, *, U: float, gust: OneMinusCosineGust | None = None,
                 aero: str | AerodynamicModel = "uvlm"):
        if not isinstance(params, Parameters):
            raise ValueError(f"params must be a solver.Parameters; got {type(params).__name__}")
        self.params = params
        self.U = check_value("U", U)
        if gust is not None:
            if not isinstance(gust, OneMinusCosineGust):
                raise ValueError(f"gust must be a OneMinusCosineGust or None; got {type(gust).__name__}")
            if gust.U != self.U:
                raise ValueError(f"gust.U = {gust.U} m/s differs from U = {self.U} m/s; build the gust with the run's U")
        self.gust = gust
        self.aero = make_aero_model(aero, params, U=self.U, gust=gust)
        self.aero_name = _model_name(self.aero)
        self.structure = Structure(params)
        self.dt = params.time_step(self.U)
        self.integrator = HammingIntegrator(
            self._rhs, self.dt, tol=params.numerics.corrector_tol, max_iter=params.numerics.corrector_max_iter,
            begin_step=self.aero.begin_step, accept=self._accept, startup=params.numerics.startup,
        )
        self._pristine_aero = _copy_aero(self.aero.get_state())  # the model as built: no wake
        self._trial_loads = (math.nan, math.nan)
        #: (lift N, moment N m) of the newest accepted time level
        self.accepted_loads = (math.nan, math.nan)

    # -- right-hand side and hooks ------------------------------------------------------------
    def _rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        lift, moment, z_rate = self.aero.loads(t, y[:4], y[4:])
        self._trial_loads = (float(lift), float(moment))
        out = np.empty_like(y)
        out[:4] = self.structure.rhs(y[:4], lift, moment)
        out[4:] = z_rate
        return out

    def _accept(self, t: float, y: np.ndarray, f: np.ndarray) -> None:
        # the integrator's last evaluation was at exactly (t, y): its loads are the step's loads
        self.accepted_loads = self._trial_loads
        self.aero.accept(t, y[:4], y[4:])

    # -- the protocol ---------------------------------------------------------------------------
    def initial_state(self, x0: Iterable[float] | InitialCondition | None = None, t0: float = 0.0) -> State:
        """State at ``t0`` (s) from the structural state ``x0 = [h, h_dot, alpha, alpha_dot]``
        (default: the config's initial condition), with the aerodynamic model as built (no wake)
        and its initial states."""
        if x0 is None:
            x0 = InitialCondition()
        if not isinstance(x0, InitialCondition):
            x0 = InitialCondition.from_vector(x0)  # validates ranges
        self.aero.set_state(_copy_aero(self._pristine_aero))
        y0 = np.concatenate([x0.vector(), self.aero.initial_states()])
        history = self.integrator.start(float(t0), y0)
        return State(history, _copy_aero(self.aero.get_state()), self.aero_name)

    def state_at_rest(self, x: Iterable[float], z: Iterable[float], *, step: int,
                      loads: tuple[float, float, Iterable[float]], t0: float = 0.0) -> State:
        """The state of the wing held still at ``x = [h, h_dot, alpha, alpha_dot]`` with the
        aerodynamic states ``z`` at step ``step`` (time ``t0 + step dt``), as if it had been
        at rest for the whole Hamming history: four equal rows ``y = [x, z]``, three equal
        rows ``f`` of the right-hand side there, with ``loads`` (lift N, moment N m,
        ``dz/dt``: the model's last :meth:`~solver.aero.AerodynamicModel.loads` at ``(x, z)``),
        zero truncation error, and the model's current state (e.g. its settled wake)."""
        y = np.concatenate([np.asarray(x, dtype=np.float64), np.asarray(z, dtype=np.float64)])
        lift, moment, z_rate = loads
        f = np.concatenate([self.structure.rhs(y[:4], lift, moment), np.asarray(z_rate, dtype=np.float64)])
        if y.shape != (4 + self.aero.n_states,) or f.shape != y.shape:
            raise ValueError(f"x and z must hold 4 + {self.aero.n_states} components, and dz/dt "
                             f"{self.aero.n_states}; got {y.size} and {f.size - 4}")
        history = HammingHistory(float(t0), self.dt, int(step), np.tile(y, (4, 1)), np.tile(f, (3, 1)),
                                 np.zeros(y.size))
        return State(history, _copy_aero(self.aero.get_state()), self.aero_name)

    def _check(self, state: State) -> None:
        if not isinstance(state, State):
            raise ValueError(f"state must be a solver.State; got {type(state).__name__}")
        if state.aero_model != self.aero_name:
            raise ValueError(f"state was made by aero model {state.aero_model!r}, not {self.aero_name!r}")
        if state.dt != self.dt:
            raise ValueError(f"state has dt = {state.dt!r} s but these dynamics step with dt = {self.dt!r} s")

    def steps_for(self, duration: float) -> int:
        """Number of steps in ``duration`` (s); it must be a whole number of steps ``dt``."""
        if not (isinstance(duration, (int, float, np.floating)) and math.isfinite(duration) and duration >= 0):
            raise ValueError(f"duration must be a finite time >= 0 s; got {duration!r}")
        n = int(round(duration / self.dt))
        if abs(n * self.dt - duration) > 1e-6 * self.dt:
            raise ValueError(f"duration = {duration!r} s is not a whole number of time steps dt = {self.dt!r} s "
                             f"(nearest: {n} steps = {n * self.dt!r} s)")
        return n

    def step(self, state: State) -> tuple[State, int]:
        """One accepted step from ``state`` (not changed); returns the new state and the
        corrector iterations. Raises :class:`~solver.integrator.IntegrationFailure`."""
        self._check(state)
        self.aero.set_state(_copy_aero(state.aero))
        history, iterations = self.integrator.step(state.history)
        return State(history, _copy_aero(self.aero.get_state()), self.aero_name), iterations

    def advance(self, state: State, duration: float) -> State:
        """The state ``duration`` seconds (a whole number of steps) after ``state``; ``state``
        itself is not changed. Deterministic: the same input gives bit-identical output."""
        n = self.steps_for(duration)
        self._check(state)
        self.aero.set_state(_copy_aero(state.aero))
        history = state.history
        for _ in range(n):
            history, _ = self.integrator.step(history)
        return State(history.copy() if n == 0 else history, _copy_aero(self.aero.get_state()), self.aero_name)


# ----------------------------------------------------------------------------- records and files
class _Records:
    """Preallocated time series of one run."""

    def __init__(self, capacity: int):
        self.time = np.empty(capacity)
        self.x = np.empty((capacity, 4))
        self.loads = np.empty((capacity, 2))
        self.iterations = np.zeros(capacity, dtype=np.int32)
        self.count = 0

    def append(self, t: float, x: np.ndarray, loads: tuple[float, float], iterations: int) -> None:
        n = self.count
        self.time[n] = t
        self.x[n] = x[:4]
        self.loads[n] = loads
        self.iterations[n] = iterations
        self.count = n + 1

    def extend_from(self, arrays: Mapping[str, np.ndarray]) -> None:
        k = len(arrays["records/time"])
        self.time[:k] = arrays["records/time"]
        self.x[:k] = arrays["records/x"]
        self.loads[:k] = arrays["records/loads"]
        self.iterations[:k] = arrays["records/iterations"]
        self.count = k

    def arrays(self) -> dict[str, np.ndarray]:
        n = self.count
        return {"records/time": self.time[:n], "records/x": self.x[:n], "records/loads": self.loads[:n],
                "records/iterations": self.iterations[:n]}


def _run_mapping(params: Parameters, U: float, t_end: float, aero_name: str, x0: np.ndarray | None,
                 gust: OneMinusCosineGust | None) -> dict:
    """The run described in config-file layout (what a run file's attributes record)."""
    gust_defaults = default_mapping()["gust"]
    gust_map = ({"amplitude": gust.amplitude, "wavelength_chords": gust.wavelength / params.chord,
                 "front_time": gust.front_time} if gust is not None else {**gust_defaults, "amplitude": 0.0})
    initial = (dict(zip(STRUCTURAL_COMPONENTS, (float(v) for v in x0))) if x0 is not None
               else dict.fromkeys(STRUCTURAL_COMPONENTS, "continued from a State"))
    return {"U": U, "t_end": t_end, "aero": aero_name, "initial_state": initial, "gust": gust_map,
            **params.to_mapping()}


def _gust_exact(gust: OneMinusCosineGust | None) -> dict | None:
    """The gust's own floats (the config's ``wavelength_chords`` times the chord need not
    round-trip exactly), so a resumed run sees bit-identical gust parameters."""
    if gust is None:
        return None
    return {"amplitude": gust.amplitude, "wavelength": gust.wavelength, "front_time": gust.front_time, "U": gust.U}


def checkpoint_run(path: str | os.PathLike, aero: str | None = None) -> dict[str, Any]:
    """The run a checkpoint belongs to, as keyword arguments of :func:`simulate`:
    ``params``, ``U``, ``t_end`` (the original end time), ``gust``, ``aero`` (a name).

    ``aero`` refuses a checkpoint of another aerodynamic model (e.g. a strip-model run's
    where the UVLM wake is needed). A missing file, one that is not a checkpoint or one cut
    short raises ``ValueError`` naming it.
    """
    file = existing_file(path, "checkpoint")
    try:
        with np.load(file, allow_pickle=False) as data:
            meta = json.loads(str(data["checkpoint/meta"]))
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):  # another file, or one cut short
        raise ValueError(f"{str(path)!r} is not a run checkpoint (another kind of file, or one cut short)") from None
    if meta.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{str(path)!r} has format {meta.get('format')!r}, expected {CHECKPOINT_FORMAT}")
    config = meta["config"]
    if aero is not None and config["aero"] != aero:
        raise ValueError(f"{str(path)!r} is the checkpoint of an aero = {config['aero']} run; valid here: "
                         f"a checkpoint of an aero = {aero} run")
    params = Parameters.from_mapping({k: v for k, v in config.items() if k not in RUN_KEYS})
    gust = OneMinusCosineGust(**meta["gust"]) if meta["gust"] is not None else None
    return {"params": params, "U": float(config["U"]), "t_end": float(config["t_end"]), "gust": gust,
            "aero": config["aero"]}


def _save_checkpoint(path: Path, state: State, records: _Records, meta: dict) -> None:
    arrays = {**state._arrays(), **records.arrays(), "checkpoint/meta": np.array(json.dumps(meta, sort_keys=True))}
    _save_npz(path, arrays)


def _comparable(mapping: Mapping[str, Any]) -> dict:
    return {k: v for k, v in mapping.items() if k != "t_end"}


def _first_difference(a: Any, b: Any, prefix: str = "") -> str:
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                return _first_difference(a.get(key), b.get(key), f"{prefix}{key}.")
    return f"'{prefix.rstrip('.')}': {a!r} in the checkpoint, {b!r} now"


class _Progress:
    """Progress line on stderr about once a second: simulated time, percent, ETA."""

    def __init__(self, t_start: float, t_end: float, stream: IO[str], interval: float = 1.0):
        self.t_start, self.t_end, self.stream, self.interval = t_start, t_end, stream, interval
        self.wall_start = _time.monotonic()
        self.last = self.wall_start

    def update(self, t: float, force: bool = False) -> None:
        now = _time.monotonic()
        if not force and now - self.last < self.interval:
            return
        self.last = now
        span = max(self.t_end - self.t_start, 1e-300)
        fraction = min(max((t - self.t_start) / span, 0.0), 1.0)
        elapsed = now - self.wall_start
        eta = elapsed * (1.0 - fraction) / fraction if fraction > 0 else math.inf
        eta_text = f"{eta:.0f} s" if math.isfinite(eta) else "?"
        print(f"simulate: t = {t:.3f} s of {self.t_end:g} s ({100 * fraction:.1f} %), "
              f"elapsed {elapsed:.0f} s, ETA {eta_text}", file=self.stream, flush=True)


def _dataset(records: _Records, params: Parameters, U: float, gust_amplitude: float, status: str,
             attrs: dict) -> xr.Dataset:
    n = records.count
    q_area = 0.5 * params.rho * U * U * params.area
    lift = records.loads[:n, 0].copy()
    moment = records.loads[:n, 1].copy()
    data = {
        "h": records.x[:n, 0].copy(), "h_dot": records.x[:n, 1].copy(),
        "alpha": records.x[:n, 2].copy(), "alpha_dot": records.x[:n, 3].copy(),
        "lift": lift, "moment": moment, "CL": lift / q_area, "CM": moment / (q_area * params.chord),
        "corrector_iterations": records.iterations[:n].copy(),
    }
    ds = xr.Dataset(
        {name: ("time", values) for name, values in data.items()},
        coords={"time": ("time", records.time[:n].copy()), "U": U, "gust_amplitude": gust_amplitude,
                "k_alpha2": params.k_alpha2},
    )
    for name in list(ds.variables):
        units, long_name = VARIABLE_ATTRS[name]
        ds[name].attrs.update(units=units, long_name=long_name)
    ds.attrs.update(attrs)
    ds.attrs["status"] = status
    return ds


def _read_matching_checkpoint(resume: str | os.PathLike, run_map: dict, gust: OneMinusCosineGust | None,
                              ) -> dict[str, np.ndarray]:
    """The arrays of the checkpoint ``resume``, refused (``ValueError``) unless it is a run
    checkpoint of this format written for the run ``run_map`` with ``gust``. The checkpoint's
    initial state replaces ``run_map``'s (in place): a resumed run records where it began."""
    with np.load(existing_file(resume, "checkpoint"), allow_pickle=False) as data:
        if "checkpoint/meta" not in data:
            raise ValueError(f"resume: {str(resume)!r} is not a run checkpoint")
        resumed = {k: np.array(data[k]) for k in data.files}
    meta = json.loads(str(resumed["checkpoint/meta"]))
    if meta.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"resume: {str(resume)!r} has format {meta.get('format')!r}, expected {CHECKPOINT_FORMAT}")
    saved = meta["config"]
    run_map["initial_state"] = saved["initial_state"]
    saved_cmp = {**_comparable(saved), "gust (exact)": meta["gust"]}
    now_cmp = {**_comparable(json.loads(json.dumps(run_map))), "gust (exact)": _gust_exact(gust)}
    if saved_cmp != now_cmp:
        raise ValueError("resume: the checkpoint was written for a different run ("
                         + _first_difference(saved_cmp, now_cmp) + ")")
    return resumed


def simulate(
    params: Parameters,
    *,
    U: float,
    t_end: float,
    initial_state: Iterable[float] | InitialCondition | State | None = None,
    gust: OneMinusCosineGust | None = None,
    aero: str | AerodynamicModel = "uvlm",
    checkpoint: str | os.PathLike | None = None,
    checkpoint_every: float = 60.0,
    resume: str | os.PathLike | None = None,
    progress: bool = False,
    progress_stream: IO[str] | None = None,
    command: str | None = None,
) -> xr.Dataset:
    """Run the coupled wing from ``t = 0`` (or a state, or a checkpoint) to ``t_end``.

    Parameters
    ----------
    params:
        The wing and the numerical settings.
    U:
        Free-stream speed (m/s).
    t_end:
        End time (s). The run takes whole steps ``dt = params.time_step(U)``; its last
        sample is the last step time not after ``t_end``.
    initial_state:
        ``[h, h_dot, alpha, alpha_dot]`` (m, m/s, rad, rad/s) or an
        :class:`~solver.parameters.InitialCondition` for a run from ``t = 0``, the
        impulsive start of the flow (default: the config's initial condition); or a
        :class:`State` to continue from (its samples after ``state.time`` only).
    gust:
        Optional :class:`~solver.gust.OneMinusCosineGust` (with ``gust.U == U``).
    aero:
        ``"uvlm"`` (default), ``"strip"``, ``"none"`` or an :class:`~solver.aero.AerodynamicModel`.
    checkpoint:
        Path of a checkpoint file (``.npz``) written every ``checkpoint_every`` seconds of
        wall time, at the end and on failure or interruption: the :class:`State`, the
        samples so far and the run's configuration.
    resume:
        A checkpoint to continue from. Its configuration must equal this call's
        (``t_end`` may differ); the result is bit-identical to an uninterrupted run.
    progress:
        Print progress (simulated time, percent, ETA) about once a second to
        ``progress_stream`` (default stderr).
    command:
        Command line recorded in the ``command`` attribute (default ``sys.argv``).

    Returns
    -------
    xarray.Dataset
        Over ``time`` (s): ``h``, ``h_dot``, ``alpha``, ``alpha_dot``, ``lift``, ``moment``,
        ``CL``, ``CM``, ``corrector_iterations``; scalar coordinates ``U``,
        ``gust_amplitude``, ``k_alpha2``; attributes: every parameter and setting
        (flattened, and whole as JSON in ``parameters``), ``dt``, ``aero_model``,
        provenance, and ``status`` (``ok`` or ``failed: <reason> at t=<time> s``). A
        failed run returns the samples up to the last accepted step.
    """
    # ---- validate everything before any work
    if not isinstance(params, Parameters):
        raise ValueError(f"params must be a solver.Parameters; got {type(params).__name__}")
    U = check_value("U", U)
    t_end = check_value("t_end", t_end)
    if not (isinstance(checkpoint_every, (int, float)) and checkpoint_every > 0 and math.isfinite(checkpoint_every)):
        raise ValueError(f"checkpoint_every must be a finite wall time > 0 s; got {checkpoint_every!r}")
    if resume is not None and initial_state is not None:
        raise ValueError("give either initial_state or resume, not both")
    dynamics = CoupledDynamics(params, U=U, gust=gust, aero=aero)
    start_state: State | None = initial_state if isinstance(initial_state, State) else None
    x0: np.ndarray | None = None
    if start_state is None and resume is None:
        ic = initial_state if isinstance(initial_state, InitialCondition) else (
            InitialCondition() if initial_state is None else InitialCondition.from_vector(initial_state))
        x0 = ic.vector()
    run_map = _run_mapping(params, U, t_end, dynamics.aero_name, x0, gust)

    resumed: dict[str, np.ndarray] | None = None
    if resume is not None:
        resumed = _read_matching_checkpoint(resume, run_map, gust)
        start_state = State._from_arrays(resumed)
    if start_state is not None:
        dynamics._check(start_state)
        if start_state.time > t_end + 1e-9 * dynamics.dt:
            raise ValueError(f"t_end = {t_end} s is before the state's time {start_state.time} s")

    # ---- the run
    t0 = 0.0 if start_state is None else start_state.history.t0
    n_total = int(math.floor((t_end - t0) / dynamics.dt + 1e-9))
    records = _Records(n_total + 1)
    reporter = _Progress(t0 if start_state is None else start_state.time, t_end,
                         progress_stream or sys.stderr) if progress else None
    checkpoint_path = Path(checkpoint) if checkpoint is not None else None
    meta = {"format": CHECKPOINT_FORMAT, "config": json.loads(json.dumps(run_map)), "gust": _gust_exact(gust)}
    status = "ok"
    wall_last_checkpoint = _time.monotonic()
    numerics = params.numerics
    settle = (SettleDetector(numerics.settle_tolerance, numerics.settle_cycles, numerics.settle_window,
                             numerics.settle_min_time, dynamics.dt, approach=numerics.settle_approach)
              if numerics.settle_stop else None)

    if start_state is None:
        state = dynamics.initial_state(x0, t0=0.0)
        records.append(state.time, state.history.y[0], dynamics.accepted_loads, 0)
    else:
        state = start_state
        if resumed is not None:
            records.extend_from(resumed)
        dynamics.aero.set_state(_copy_aero(state.aero))

    history = state.history
    try:
        if reporter:
            reporter.update(history.time, force=True)
        while history.step < n_total:
            try:
                history, iterations = dynamics.integrator.step(history)
            except IntegrationFailure as failure:
                status = failure.status
                break
            records.append(history.time, history.y[0], dynamics.accepted_loads, iterations)
            if reporter:
                reporter.update(history.time)
            if settle is not None and settle.update(records.time, records.x, records.count):
                break
            if checkpoint_path is not None and _time.monotonic() - wall_last_checkpoint >= checkpoint_every:
                _save_checkpoint(checkpoint_path, State(history, _copy_aero(dynamics.aero.get_state()),
                                                        dynamics.aero_name), records, meta)
                wall_last_checkpoint = _time.monotonic()
    except KeyboardInterrupt:
        if checkpoint_path is not None:
            _save_checkpoint(checkpoint_path, State(history, _copy_aero(dynamics.aero.get_state()),
                                                    dynamics.aero_name), records, meta)
        raise
    if reporter:
        reporter.update(history.time, force=True)
    if checkpoint_path is not None:
        _save_checkpoint(checkpoint_path, State(history, _copy_aero(dynamics.aero.get_state()),
                                                dynamics.aero_name), records, meta)

    attrs = provenance(parameters=run_map, command=command)
    attrs.update(
        title="Aeroelastic response of the elastically mounted wing (Ghommem et al. 2012)",
        aero_model=dynamics.aero_name, dt=dynamics.dt, steps=int(history.step),
        initial_time=float(t0 if start_state is None or resumed is not None else start_state.time),
    )
    if settle is not None:
        attrs["settle_stop"] = settle.reason or f"not settled by t_end={t_end:g} s"
        attrs.update(settle.attributes())
    return _dataset(records, params, U, gust.amplitude if gust is not None else 0.0, status, attrs)


def write_run(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write a run dataset atomically (``solver.io.write_dataset``)."""
    return write_dataset(ds, path)
