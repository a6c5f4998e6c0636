"""Typed, validated parameters of the wing and of a run, loaded from and dumped to YAML.

Every key is declared once, in the JSON Schema (draft 2020-12) ``solver/config.schema.yaml``,
with its type, unit, default, valid range and description. This module reads the
defaults and ranges from there, so code, schema and ``config/config.yaml`` cannot drift
apart (``config/config.yaml`` is generated: ``python -m solver.parameters
--write-defaults config/config.yaml``; a test checks they agree).

Objects
-------
:class:`Parameters`
    The physical model: Table 1, the elastic axis ``x_ea``, the span, the stiffness
    polynomials, plus the numerical settings and the pass-through sections for the
    strip model, the UVLM lattice and the UVLM wake.
:class:`RunConfig`
    A whole config file: the :class:`Parameters` plus the run settings ``U``, ``t_end``,
    ``aero``, ``initial_state`` and ``gust``.

Bad input (unknown key, wrong type, non-finite number, value out of range) raises
``ValueError`` naming the key path and its valid range, before any work is done.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Iterable, Mapping

import jsonschema
import numpy as np
import yaml

from .gust import OneMinusCosineGust
from .io import existing_file, write_text

SCHEMA_RESOURCE = "config.schema.yaml"

#: Top-level keys that describe a run rather than the wing.
RUN_KEYS = ("U", "t_end", "aero", "initial_state", "gust")


# ----------------------------------------------------------------------------- YAML
class _Loader(yaml.SafeLoader):
    """Safe loader that also reads YAML 1.2 floats such as ``1e-9`` as numbers
    (PyYAML's YAML 1.1 resolver would read them as strings)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def load_yaml(text: str) -> Any:
    """Parse YAML text with the project's loader (safe; YAML 1.2 floats)."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader


# ----------------------------------------------------------------------------- schema
@lru_cache(maxsize=1)
def config_schema() -> dict:
    """The config JSON Schema (a dict), read from the package data."""
    text = resources.files("solver").joinpath(SCHEMA_RESOURCE).read_text(encoding="utf-8")
    return load_yaml(text)


def _node(path: str) -> dict:
    """Schema node of a dotted key path (``""`` is the root)."""
    node = config_schema()
    if path:
        for part in path.split("."):
            node = node["properties"][part]
    return node


def _default(path: str) -> Any:
    return _node(path)["default"]


def default_mapping(node: dict | None = None) -> dict:
    """Nested mapping of every key's default, in schema order."""
    node = config_schema() if node is None else node
    out: dict[str, Any] = {}
    for key, sub in node["properties"].items():
        out[key] = default_mapping(sub) if sub.get("type") == "object" else sub["default"]
    return out


def _fmt_number(value: float) -> str:
    return f"{value:g}"


def valid_range(path: str) -> str:
    """Human-readable valid range of a leaf key, with its unit, e.g. ``(0, 100] m s-1``."""
    return describe_range(_node(path))


def describe_range(node: Mapping[str, Any]) -> str:
    """The valid values of a JSON-Schema node of any of the project's schemas (this one,
    ``analysis/settings.schema.yaml``, the workflow's) in words, with its ``units``
    annotation: ``(0, 100] m s-1``, ``one of uvlm, strip, none``, ``true or false``. The
    one range explainer of the project (the workflow's config messages use it too)."""
    kind = node.get("type")
    units = node.get("units", "1")
    suffix = "" if units in ("1", "") else f" {units}"
    if "enum" in node:
        return "one of " + ", ".join(str(v) for v in node["enum"])
    if kind == "boolean":
        return "true or false"
    if kind == "string":
        return f"a string matching {node['pattern']}" if "pattern" in node else "a string"
    if kind == "object":
        return "a mapping with keys " + ", ".join(node.get("properties", {}))
    if kind == "array":
        items = node.get("items", {}).get("type", "value")
        return f"a non-empty list of {items}s" if node.get("minItems", 0) >= 1 else f"a list of {items}s"
    if "minimum" in node:
        low = f"[{_fmt_number(node['minimum'])}"
    elif "exclusiveMinimum" in node:
        low = f"({_fmt_number(node['exclusiveMinimum'])}"
    else:
        low = "(-inf"
    if "maximum" in node:
        high = f"{_fmt_number(node['maximum'])}]"
    elif "exclusiveMaximum" in node:
        high = f"{_fmt_number(node['exclusiveMaximum'])})"
    else:
        high = "inf)"
    what = "an integer in " if kind == "integer" else ""
    return f"{what}{low}, {high}{suffix}"


@lru_cache(maxsize=None)
def _leaf_validator(path: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(_node(path))


def check_value(path: str, value: Any) -> Any:
    """Validate one leaf value against the schema and return it coerced to its type
    (``float`` for numbers, ``int`` for integers)."""
    return check_node_value(_node(path), value, f"config key '{path}'", _leaf_validator(path))


def check_node_value(node: Mapping, value: Any, what: str,
                     validator: jsonschema.Draft202012Validator | None = None) -> Any:
    """Validate ``value`` against the leaf ``node`` of any of the project's schemas and
    return it coerced to its type; a ``ValueError`` names it (``what``, e.g. ``config key
    'U'``) and its valid range (:func:`describe_range`)."""
    kind = node.get("type")
    validator = jsonschema.Draft202012Validator(node) if validator is None else validator

    def bad(problem: str) -> ValueError:
        return ValueError(f"{what}: {value!r} {problem}; valid: {describe_range(node)}")

    if isinstance(value, np.generic):
        value = value.item()
    if kind in ("number", "integer"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("is not a number")
        if not math.isfinite(value):
            raise bad("is not finite")
    if not validator.is_valid(value):
        if kind == "integer" and float(value) != int(value):
            raise bad("is not an integer")
        if kind == "boolean":
            raise bad("is not true/false")
        if kind == "string" and not isinstance(value, str):
            raise bad("is not a string")
        raise bad("is out of range" if kind in ("number", "integer") else "is not valid")
    if kind == "number":
        return float(value)
    if kind == "integer":
        return int(value)
    return value


def validate_mapping(mapping: Any, path: str = "") -> dict:
    """Check a (possibly partial) nested mapping against the schema node at ``path``;
    return a new mapping with coerced values. Raises ``ValueError`` on the first problem
    (unknown key, wrong type, non-finite, out of range), naming the key path."""
    node = _node(path)
    where = f"'{path}'" if path else "the config"
    if not isinstance(mapping, Mapping):
        raise ValueError(f"config key {where}: expected a mapping, got {mapping!r}; valid: {valid_range(path)}"
                         if path else f"the config must be a mapping of keys to values, got {mapping!r}")
    properties = node["properties"]
    out: dict[str, Any] = {}
    for key, value in mapping.items():
        key_path = f"{path}.{key}" if path else str(key)
        if key not in properties:
            raise ValueError(
                f"unknown config key '{key_path}'; valid keys in {where}: " + ", ".join(properties)
            )
        if properties[key].get("type") == "object":
            out[key] = validate_mapping(value, key_path)
        else:
            out[key] = check_value(key_path, value)
    return out


def merge(base: Mapping, changes: Mapping) -> dict:
    """Deep copy of ``base`` updated by ``changes`` (nested mappings merged key by key)."""
    out = {k: (merge(v, {}) if isinstance(v, Mapping) else v) for k, v in base.items()}
    for key, value in changes.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


# ----------------------------------------------------------------------------- --set parsing
_INT = re.compile(r"^[-+]?[0-9]+$")


def parse_scalar(text: str) -> Any:
    """A command-line value: integer, float (``1e-9``, ``nan`` included, so that they
    are refused with a clear message), ``true``/``false``, else the string itself."""
    text = text.strip()
    if _INT.match(text):
        return int(text)
    try:
        return float(text)
    except ValueError:
        pass
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    return text


def parse_overrides(overrides: Iterable[str] | Mapping[str, Any]) -> dict:
    """``["U=24", "gust.amplitude=0.1"]`` or ``{"gust.amplitude": 0.1}`` -> nested mapping."""
    items: list[tuple[str, Any]] = []
    if isinstance(overrides, Mapping):
        items = list(overrides.items())
    else:
        for item in overrides:
            if "=" not in item:
                raise ValueError(f"--set expects KEY=VALUE (e.g. U=24 or gust.amplitude=0.1); got {item!r}")
            key, text = item.split("=", 1)
            items.append((key.strip(), parse_scalar(text)))
    nested: dict[str, Any] = {}
    for key, value in items:
        parts = key.split(".")
        if not all(parts):
            raise ValueError(f"--set key {key!r} is not a dotted key path such as gust.amplitude")
        target = nested
        for part in parts[:-1]:
            existing = target.setdefault(part, {})
            if not isinstance(existing, dict):
                raise ValueError(f"config key '{part}' is set both as a value and as a section")
            target = existing
        target[parts[-1]] = value
    return nested


# ----------------------------------------------------------------------------- dataclasses
class _Section:
    """Mixin: validate fields against the schema node ``_path`` after construction."""

    _path: str = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if dataclasses.is_dataclass(value):
                continue
            path = f"{self._path}.{f.name}" if self._path else f.name
            object.__setattr__(self, f.name, check_value(path, value))

    def to_mapping(self) -> dict:
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            out[f.name] = value.to_mapping() if isinstance(value, _Section) else value
        return out

    def replace(self, **changes: Any):
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]


@dataclass(frozen=True, kw_only=True)
class NumericalSettings(_Section):
    """Time step and corrector settings (schema section ``numerics``)."""

    _path = "numerics"
    #: dt = dt_factor c / (n_chord U) (1)
    dt_factor: float = _default("numerics.dt_factor")
    #: absolute corrector tolerance on every state component (SI units of the component)
    corrector_tol: float = _default("numerics.corrector_tol")
    #: iterations after which the corrector counts as diverged (1)
    corrector_max_iter: int = _default("numerics.corrector_max_iter")
    #: start-up of the first three steps: "rk4" or "paper" (solver.integrator)
    startup: str = _default("numerics.startup")
    #: stop once settled onto a fixed point or periodic orbit (solver.settling)
    settle_stop: bool = _default("numerics.settle_stop")
    #: early stop: also stop a measured exponential approach to a fixed point (solver.settling)
    settle_approach: bool = _default("numerics.settle_approach")
    #: early-stop tolerance on alpha (rad) and h (m)
    settle_tolerance: float = _default("numerics.settle_tolerance")
    #: early stop: orbits that must repeat (1)
    settle_cycles: int = _default("numerics.settle_cycles")
    #: early stop: fixed-point window (s)
    settle_window: float = _default("numerics.settle_window")
    #: early stop: no stop before this time (s)
    settle_min_time: float = _default("numerics.settle_min_time")


@dataclass(frozen=True, kw_only=True)
class StripSettings(_Section):
    """Wagner strip-theory settings (schema section ``strip``)."""

    _path = "strip"
    #: sectional lift-curve slope (1/rad)
    lift_slope: float = _default("strip.lift_slope")
    #: 3-D correction factor on the circulatory lift (1)
    finite_span_factor: float = _default("strip.finite_span_factor")


@dataclass(frozen=True, kw_only=True)
class LatticeSettings(_Section):
    """UVLM lattice settings (schema section ``lattice``); passed through to the UVLM."""

    _path = "lattice"
    n_chord: int = _default("lattice.n_chord")
    n_span: int = _default("lattice.n_span")
    camber: str = _default("lattice.camber")
    spacing: str = _default("lattice.spacing")
    symmetric: bool = _default("lattice.symmetric")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.symmetric and self.n_span % 2:
            raise ValueError(
                f"config key 'lattice.n_span': {self.n_span} is odd; a symmetric lattice "
                "(lattice.symmetric = true) needs an even n_span"
            )


@dataclass(frozen=True, kw_only=True)
class WakeSettings(_Section):
    """The UVLM's wake model and far-wake policy (schema section ``wake``), the one wake
    settings type of the solver: the coupled runs take it from the config, the stand-alone
    UVLM (:class:`solver.uvlm.UnsteadyVLM`, :func:`solver.uvlm.prescribed`) from Python.

    ``free_rows`` newest rows roll up freely; older rows are convected with the free stream
    and the external field; rows beyond ``max_rows`` are dropped (``docs/studies/wake-convergence.md``).
    ``None`` for either means unlimited (all rows free, never truncate); it is for the
    stand-alone UVLM only: a config file cannot give it, and :class:`Parameters` refuses
    it, since a run's state must have a bounded size. ``core_radius_fraction`` is the
    Vatistas n = 2 core radius as a fraction of the lattice's smallest panel side;
    :meth:`core_radius` turns it into metres for the kernels. ``lump_ratio`` lumps the
    frozen rows for their induced velocity (:func:`solver.wake.far_field`; 0: exact);
    ``shed_weight`` is the current trailing-edge circulation's weight in the newest row's
    (0: Katz & Plotkin's explicit shedding; :meth:`solver.uvlm.UnsteadyVLM.solve`).
    """

    _path = "wake"
    free_rows: int | None = _default("wake.free_rows")
    max_rows: int | None = _default("wake.max_rows")
    core_radius_fraction: float = _default("wake.core_radius_fraction")
    lump_ratio: float = _default("wake.lump_ratio")
    shed_weight: float = _default("wake.shed_weight")

    def __post_init__(self) -> None:
        for name in ("free_rows", "max_rows", "core_radius_fraction", "lump_ratio", "shed_weight"):
            value = getattr(self, name)
            if value is None and name in ("free_rows", "max_rows"):
                continue  # unlimited (stand-alone UVLM only; see the class docstring)
            object.__setattr__(self, name, check_value(f"wake.{name}", value))

    def core_radius(self, smallest_panel_side: float) -> float:
        """Vatistas core radius (m) on a lattice whose smallest panel side is ``smallest_panel_side`` (m)."""
        return self.core_radius_fraction * smallest_panel_side


@dataclass(frozen=True, kw_only=True)
class LoadMethod(_Section):
    """Deliberate departures of the loads from their derivation (schema section
    ``load_method``), for the readings study alone: :meth:`RunConfig.from_mapping` refuses
    any value but the default, so only a :class:`Parameters` built in Python carries one."""

    _path = "load_method"
    #: "as_derived" or "reversed": the sign of the aerodynamic pitching moment the structure sees
    pitching_moment: str = _default("load_method.pitching_moment")
    #: "as_derived", "omitted" or "reversed": the UVLM's rho dGamma/dt pressure term
    circulation_rate_term: str = _default("load_method.circulation_rate_term")

    @property
    def moment_sign(self) -> float:
        """+1 or -1: the factor on the aerodynamic pitching moment (1)."""
        return -1.0 if self.pitching_moment == "reversed" else 1.0

    @property
    def circulation_rate_factor(self) -> float:
        """1, 0 or -1: the factor on the rho dGamma/dt pressure term (1)."""
        return {"as_derived": 1.0, "omitted": 0.0, "reversed": -1.0}[self.circulation_rate_term]

    def refuse_departures(self) -> None:
        """Raise ``ValueError`` naming the first key set away from its default: a run
        configuration may not carry a deliberate slip (the readings study sets them in Python)."""
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            default = _default(f"load_method.{f.name}")
            if value != default:
                raise ValueError(f"config key 'load_method.{f.name}': {value!r} is for the readings study only "
                                 f"(config/readings.yaml); a run configuration must keep {default!r}")


@dataclass(frozen=True, kw_only=True)
class Parameters(_Section):
    """The physical model of the wing and the numerical settings (SI units).

    Table 1 (docs/model.md, Table 1) is the default. The stiffness polynomials are
    ``kh(h) = k_h0 + k_h1 h + ... + k_h4 h^4`` and
    ``k_alpha(alpha) = k_alpha0 + ... + k_alpha4 alpha^4``; restoring force
    ``kh(h) h`` and moment ``k_alpha(alpha) alpha``.
    """

    _path = ""
    rho: float = _default("rho")  #: air density (kg m-3)
    chord: float = _default("chord")  #: chord c = 2b (m)
    span: float = _default("span")  #: full span (m)
    x_ea: float = _default("x_ea")  #: elastic axis from the leading edge (m)
    x_alpha: float = _default("x_alpha")  #: (CG - EA)/b (1)
    m_wing: float = _default("m_wing")  #: wing mass mW (kg)
    m_total: float = _default("m_total")  #: wing + supports mT (kg)
    I_alpha: float = _default("I_alpha")  #: inertia about the EA (kg m2)
    c_h: float = _default("c_h")  #: plunge damping (kg s-1)
    c_alpha: float = _default("c_alpha")  #: pitch damping (kg m2 s-1)
    k_h0: float = _default("k_h0")  #: N m-1
    k_h1: float = _default("k_h1")  #: N m-2
    k_h2: float = _default("k_h2")  #: N m-3
    k_h3: float = _default("k_h3")  #: N m-4
    k_h4: float = _default("k_h4")  #: N m-5
    k_alpha0: float = _default("k_alpha0")  #: N m rad-1
    k_alpha1: float = _default("k_alpha1")  #: N m rad-2
    k_alpha2: float = _default("k_alpha2")  #: N m rad-3
    k_alpha3: float = _default("k_alpha3")  #: N m rad-4
    k_alpha4: float = _default("k_alpha4")  #: N m rad-5
    numerics: NumericalSettings = field(default_factory=NumericalSettings)
    strip: StripSettings = field(default_factory=StripSettings)
    lattice: LatticeSettings = field(default_factory=LatticeSettings)
    wake: WakeSettings = field(default_factory=WakeSettings)
    load_method: LoadMethod = field(default_factory=LoadMethod)

    def __post_init__(self) -> None:
        super().__post_init__()
        for name, cls in _SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"config key '{name}': expected a {cls.__name__}, got {getattr(self, name)!r}")
        for name in ("free_rows", "max_rows"):  # unlimited rows are for the stand-alone UVLM only
            check_value(f"wake.{name}", getattr(self.wake, name))
        if self.x_ea > self.chord:
            raise ValueError(f"config key 'x_ea': {self.x_ea!r} is out of range; valid: [0, chord = {self.chord!r}] m")
        if self.m_total < self.m_wing:
            raise ValueError(
                f"config key 'm_total': {self.m_total!r} is out of range; valid: >= m_wing = {self.m_wing!r} kg"
            )
        coupling = self.m_wing * self.x_alpha * self.semi_chord
        if coupling**2 >= self.m_total * self.I_alpha:
            limit = math.sqrt(self.m_total * self.I_alpha) / (self.m_wing * self.semi_chord)
            raise ValueError(
                f"config key 'x_alpha': {self.x_alpha!r} makes the mass matrix singular; "
                f"valid: |x_alpha| < sqrt(m_total I_alpha)/(m_wing b) = {limit:.6g}"
            )

    # -- derived quantities ------------------------------------------------------------
    @property
    def semi_chord(self) -> float:
        """b = c/2 (m)."""
        return 0.5 * self.chord

    @property
    def area(self) -> float:
        """Planform area c x span (m2), the reference area of CL and CM."""
        return self.chord * self.span

    @property
    def elastic_axis_a(self) -> float:
        """Theodorsen's ``a``: elastic axis aft of mid-chord in semi-chords (1)."""
        return self.x_ea / self.semi_chord - 1.0

    @property
    def k_h(self) -> tuple[float, ...]:
        """Plunge stiffness coefficients ``(k_h0, ..., k_h4)``."""
        return (self.k_h0, self.k_h1, self.k_h2, self.k_h3, self.k_h4)

    @property
    def k_alpha(self) -> tuple[float, ...]:
        """Pitch stiffness coefficients ``(k_alpha0, ..., k_alpha4)``."""
        return (self.k_alpha0, self.k_alpha1, self.k_alpha2, self.k_alpha3, self.k_alpha4)

    def time_step(self, U: float) -> float:
        """dt = dt_factor c / (n_chord U) (s)."""
        U = check_value("U", U)
        return self.numerics.dt_factor * self.chord / (self.lattice.n_chord * U)

    # -- mappings ----------------------------------------------------------------------
    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any]) -> "Parameters":
        """From a (possibly partial) nested mapping of parameter keys; missing keys take
        their defaults. Run keys (U, gust, ...) are refused: use :class:`RunConfig`."""
        for key in mapping:
            if key in RUN_KEYS:
                raise ValueError(f"config key '{key}' is a run setting, not a parameter; use RunConfig")
        values = validate_mapping(mapping)
        full = merge({k: v for k, v in default_mapping().items() if k not in RUN_KEYS}, values)
        return cls._build(full)

    @classmethod
    def _build(cls, full: Mapping[str, Any]) -> "Parameters":
        kwargs = {k: (_SECTIONS[k](**v) if k in _SECTIONS else v) for k, v in full.items() if k not in RUN_KEYS}
        return cls(**kwargs)

    def updated(self, changes: Mapping[str, Any] | Iterable[str]) -> "Parameters":
        """A copy with dotted-key changes, e.g. ``{"k_alpha2": 300, "numerics.dt_factor": 0.5}``."""
        return Parameters.from_mapping(merge(self.to_mapping(), parse_overrides(changes)))


#: The parameter sections and their types (schema sections of :class:`Parameters`).
_SECTIONS = {"numerics": NumericalSettings, "strip": StripSettings, "lattice": LatticeSettings,
             "wake": WakeSettings, "load_method": LoadMethod}


@dataclass(frozen=True, kw_only=True)
class InitialCondition(_Section):
    """Initial structural state (schema section ``initial_state``)."""

    _path = "initial_state"
    h: float = _default("initial_state.h")  #: m, positive down
    h_dot: float = _default("initial_state.h_dot")  #: m s-1
    alpha: float = _default("initial_state.alpha")  #: rad, nose up
    alpha_dot: float = _default("initial_state.alpha_dot")  #: rad s-1

    def vector(self) -> np.ndarray:
        """``[h, h_dot, alpha, alpha_dot]``."""
        return np.array([self.h, self.h_dot, self.alpha, self.alpha_dot], dtype=np.float64)

    @classmethod
    def from_vector(cls, x: Iterable[float]) -> "InitialCondition":
        values = [float(v) for v in np.asarray(list(x), dtype=float).ravel()]
        if len(values) != 4:
            raise ValueError(f"initial_state must have 4 components [h, h_dot, alpha, alpha_dot]; got {len(values)}")
        return cls(h=values[0], h_dot=values[1], alpha=values[2], alpha_dot=values[3])


@dataclass(frozen=True, kw_only=True)
class GustSettings(_Section):
    """One-minus-cosine gust settings (schema section ``gust``)."""

    _path = "gust"
    amplitude: float = _default("gust.amplitude")  #: fraction of U
    wavelength_chords: float = _default("gust.wavelength_chords")  #: in chords
    front_time: float = _default("gust.front_time")  #: s

    def build(self, chord: float, U: float) -> OneMinusCosineGust | None:
        """The gust field for this chord (m) and speed (m/s); ``None`` when the amplitude is 0."""
        if self.amplitude == 0.0:
            return None
        return OneMinusCosineGust(
            amplitude=self.amplitude, wavelength=self.wavelength_chords * chord, front_time=self.front_time, U=U
        )


@dataclass(frozen=True, kw_only=True)
class RunConfig(_Section):
    """A whole config file: the run settings and the :class:`Parameters`."""

    _path = ""
    U: float = _default("U")  #: free-stream speed (m s-1)
    t_end: float = _default("t_end")  #: end time (s)
    aero: str = _default("aero")  #: uvlm | strip | none
    initial_state: InitialCondition = field(default_factory=InitialCondition)
    gust: GustSettings = field(default_factory=GustSettings)
    parameters: Parameters = field(default_factory=Parameters)

    def to_mapping(self) -> dict:
        """The nested mapping in config-file layout (run keys and parameters side by side)."""
        run = {"U": self.U, "t_end": self.t_end, "aero": self.aero,
               "initial_state": self.initial_state.to_mapping(), "gust": self.gust.to_mapping()}
        params = self.parameters.to_mapping()
        ordered = {}
        for key in config_schema()["properties"]:
            ordered[key] = run[key] if key in run else params[key]
        return ordered

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any]) -> "RunConfig":
        """From a (possibly partial) config mapping; missing keys take their defaults.
        Refuses a ``load_method`` away from its defaults (:meth:`LoadMethod.refuse_departures`):
        config files, run manifests and ``--set`` all come through here."""
        full = merge(default_mapping(), validate_mapping(mapping))
        parameters = Parameters._build(full)
        parameters.load_method.refuse_departures()
        return cls(
            U=full["U"], t_end=full["t_end"], aero=full["aero"],
            initial_state=InitialCondition(**full["initial_state"]),
            gust=GustSettings(**full["gust"]),
            parameters=parameters,
        )

    @classmethod
    def load(cls, path: str | Path | None = None,
             overrides: Iterable[str] | Mapping[str, Any] = ()) -> "RunConfig":
        """Read a YAML config (``None``: the schema defaults) and apply ``--set``-style overrides."""
        mapping: Any = {}
        if path is not None:
            path = existing_file(path, "config file", "a YAML file")
            try:
                mapping = load_yaml(path.read_text(encoding="utf-8"))
            except yaml.YAMLError as err:
                raise ValueError(f"config file {str(path)!r} is not valid YAML: {err}".splitlines()[0]) from None
            except (OSError, UnicodeDecodeError) as err:
                reason = err.strerror if isinstance(err, OSError) else "not UTF-8 text"
                raise ValueError(f"config file {str(path)!r} cannot be read ({reason}); valid: a YAML file") from None
            if mapping is None:
                mapping = {}
            if not isinstance(mapping, Mapping):
                raise ValueError(f"config file {str(path)!r} must hold a mapping of keys to values")
        # validate the file first so that its errors name its own keys, then the overrides
        validate_mapping(mapping)
        return cls.from_mapping(merge(mapping, parse_overrides(overrides)))

    def dump(self, path: str | Path) -> Path:
        """Write this config as YAML, with the schema's descriptions as comments."""
        return write_text(path, render_yaml(self.to_mapping()))


# ----------------------------------------------------------------------------- run manifests
MANIFEST_HEADER = (
    "# Run manifest: one full run configuration (solver/config.schema.yaml) per run, keyed by\n"
    "# the run's name, and the mirror images to make of them. Read by `python -m solver\n"
    "# simulate-batch --manifest FILE --out-dir DIR` (every run, DIR/NAME.nc, then each mirror\n"
    "# image, DIR/IMAGE.nc) and `python -m solver simulate --manifest FILE --run NAME`.\n"
)


def dump_manifest(path: str | Path, runs: Mapping[str, RunConfig], mirrors: Mapping[str, str] | None = None) -> Path:
    """Write ``{name: config}`` as a run manifest (YAML, atomically); floats are written by
    ``repr``, so :func:`load_manifest` gives back the same configs bit for bit. ``mirrors``
    (``{image name: run name}``) names the runs whose mirror images (:mod:`solver.symmetry`)
    a batch writes beside them."""
    mapping = {"runs": {name: config.to_mapping() for name, config in runs.items()}}
    if mirrors:
        mapping["mirrors"] = dict(mirrors)
    _check_manifest(str(path), runs, mapping.get("mirrors", {}))
    body = yaml.safe_dump(mapping, sort_keys=False, default_flow_style=False)
    return write_text(path, MANIFEST_HEADER + body)


def load_manifest(path: str | Path) -> dict[str, RunConfig]:
    """Read a run manifest (:func:`dump_manifest`): ``{name: RunConfig}`` in file order.
    Every problem (unreadable file, no ``runs`` mapping, a bad name, a bad config, a bad
    mirror) is a ``ValueError`` naming the file and the run, raised before any run starts."""
    return read_manifest(path)[0]


def read_manifest(path: str | Path) -> tuple[dict[str, RunConfig], dict[str, str]]:
    """A run manifest's runs (as :func:`load_manifest`) and the mirror images it asks for,
    ``{image name: run name}`` (empty when none), checked alike before any run starts."""
    path = existing_file(path, "run manifest", "a run manifest (YAML, written by the workflow)")
    try:
        mapping = load_yaml(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as err:
        raise ValueError(f"run manifest {str(path)!r} is not valid YAML: {err}".splitlines()[0]) from None
    if not isinstance(mapping, Mapping) or not isinstance(mapping.get("runs"), Mapping) or not mapping["runs"]:
        raise ValueError(f"run manifest {str(path)!r} must hold a non-empty mapping 'runs' of run name -> config")
    runs = {}
    for name, config in mapping["runs"].items():
        try:
            runs[_check_run_name(name)] = RunConfig.from_mapping(config)
        except ValueError as err:
            raise ValueError(f"run manifest {str(path)!r}, run {name!r}: {err}") from None
    mirrors = mapping.get("mirrors") or {}
    if not isinstance(mirrors, Mapping):
        raise ValueError(f"run manifest {str(path)!r}: 'mirrors' must be a mapping of image name -> run name")
    _check_manifest(str(path), runs, mirrors)
    return runs, dict(mirrors)


def _check_manifest(path: str, runs: Mapping[str, RunConfig], mirrors: Mapping[str, str]) -> None:
    """Every run name valid; every mirror image a new valid name, of a run of the manifest.
    Whether that run can be mirrored (:func:`solver.symmetry.asymmetry`) is
    ``simulate-batch``'s check."""
    for name in runs:
        _check_run_name(name)
    for image, source in mirrors.items():
        _check_run_name(image)
        if image in runs:
            raise ValueError(f"run manifest {path!r}: mirror image {image!r} is also a run of the manifest; "
                             "valid: a name of its own")
        if source not in runs:
            raise ValueError(f"run manifest {path!r}: mirror image {image!r} names {source!r}, which is not a run "
                             f"of the manifest; valid: one of {sorted(runs)}")


_RUN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.~+-]*$")


def _check_run_name(name: Any) -> str:
    """A run name becomes a file name (DIR/NAME.nc): letters, digits and ``_ . ~ + -`` only."""
    if not isinstance(name, str) or not _RUN_NAME.match(name):
        raise ValueError(f"run name {name!r} is not a plain file name; valid: letters, digits and _ . ~ + -, "
                         "starting with a letter or digit")
    return name


# ----------------------------------------------------------------------------- YAML output
def _yaml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)
        if "e" in text and "." not in text.split("e")[0]:  # 1e-09 -> 1.0e-09 (readable by YAML 1.1 too)
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(value, int):
        return str(value)
    return yaml.safe_dump(value, default_style=None).strip().removesuffix("...").strip()


def render_yaml(mapping: Mapping[str, Any]) -> str:
    """Config YAML with one comment line per key: unit, valid range, description."""
    lines = [
        "# Run configuration of the elastically mounted wing (Ghommem et al. 2012).",
        "# Generated from solver/config.schema.yaml (python -m solver.parameters --write-defaults).",
        "# Every key: unit, valid range and meaning in the comment above it. SI units.",
    ]

    def emit(node: dict, values: Mapping[str, Any], path: str, indent: str) -> None:
        for key, sub in node["properties"].items():
            key_path = f"{path}.{key}" if path else key
            description = " ".join(str(sub.get("description", "")).split())
            if sub.get("type") == "object":
                lines.append("")
                lines.append(f"{indent}# {key}: {description}")
                lines.append(f"{indent}{key}:")
                emit(sub, values[key], key_path, indent + "  ")
            else:
                lines.append(f"{indent}# {description} Valid: {valid_range(key_path)}.")
                lines.append(f"{indent}{key}: {_yaml_scalar(values[key])}")

    emit(config_schema(), mapping, "", "")
    return "\n".join(lines) + "\n"


def default_config_yaml() -> str:
    """The text of ``config/config.yaml``: every key at its schema default."""
    return render_yaml(default_mapping())


def main(argv: list[str] | None = None) -> int:
    """``python -m solver.parameters --write-defaults PATH``: (re)generate the default config."""
    parser = argparse.ArgumentParser(prog="python -m solver.parameters", description=main.__doc__)
    parser.add_argument("--write-defaults", metavar="PATH", required=True,
                        help="write the schema defaults as YAML to PATH (e.g. config/config.yaml)")
    args = parser.parse_args(argv)
    write_text(args.write_defaults, default_config_yaml())
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
