"""Settings of the response analysis: one typed, validated object, declared in a schema.

Every threshold the classification uses is declared once, in the JSON Schema (draft
2020-12) ``analysis/settings.schema.yaml``, with its type, unit, default, valid range and
the reason for its default, as the solver's run configuration is in
``solver/config.schema.yaml``. :class:`AnalysisSettings` reads its defaults from there and
validates every value against it with the solver's one range explainer
(:func:`solver.parameters.check_node_value`); ``--set NAME=VALUE`` is parsed by the solver's
one override parser (:func:`solver.parameters.parse_overrides`). The workflow schema's
``analysis`` section is a ``$ref`` to the same file. A summary dataset records exactly how
it was made (:meth:`AnalysisSettings.as_dict` goes into its attributes).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any, Iterable, Mapping

import jsonschema

from solver.parameters import check_node_value, load_yaml, parse_overrides

__all__ = ["AnalysisSettings", "settings_schema", "SCHEMA_RESOURCE"]

#: The schema's file name in the ``analysis`` package.
SCHEMA_RESOURCE = "settings.schema.yaml"


@cache
def settings_schema() -> dict:
    """The analysis settings' JSON Schema (a dict), read from the package data."""
    return load_yaml(resources.files("analysis").joinpath(SCHEMA_RESOURCE).read_text(encoding="utf-8"))


def _node(name: str) -> dict:
    return settings_schema()["properties"][name]


@cache
def _validator(name: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(_node(name))


def _default(name: str) -> Any:
    value = _node(name)["default"]
    return tuple(value) if isinstance(value, list) else value


@dataclass(frozen=True)
class AnalysisSettings:
    """Settings of :func:`analysis.response.classify.classify_response` and
    :func:`analysis.response.response.analyse_run`: units, valid ranges and the reasons for
    the defaults are in ``analysis/settings.schema.yaml`` (docs/analysis.md tabulates them).
    Sequences (``section_state``, ``amplitude_variables``) are kept as tuples. Bad values
    raise ``ValueError`` naming the setting and its valid range."""

    transient: float = _default("transient")
    section_variable: str = _default("section_variable")
    section_direction: int = _default("section_direction")
    section_level: float = _default("section_level")
    section_state: tuple[str, ...] = _default("section_state")
    recurrence_rel_tol: float = _default("recurrence_rel_tol")
    k_max: int = _default("k_max")
    min_cycles: int = _default("min_cycles")
    min_points: int = _default("min_points")
    fixed_point_rel_tol: float = _default("fixed_point_rel_tol")
    fixed_point_window: float = _default("fixed_point_window")
    fixed_point_floor: float = _default("fixed_point_floor")
    stationarity_windows: int = _default("stationarity_windows")
    stationarity_z: float = _default("stationarity_z")
    zero_one_min_points: int = _default("zero_one_min_points")
    zero_one_threshold: float = _default("zero_one_threshold")
    zero_one_frequencies: int = _default("zero_one_frequencies")
    spectrum_variable: str = _default("spectrum_variable")
    resolution_cycles: float = _default("resolution_cycles")
    amplitude_variables: tuple[str, ...] = _default("amplitude_variables")
    max_points: int = _default("max_points")
    seed: int = _default("seed")

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            sequence = isinstance(value, (tuple, list))
            checked = check_node_value(_node(f.name), list(value) if sequence else value,
                                       f"analysis setting '{f.name}'", _validator(f.name))
            object.__setattr__(self, f.name, tuple(checked) if sequence else checked)
        if self.fixed_point_floor >= self.fixed_point_rel_tol:
            raise ValueError(f"analysis setting 'fixed_point_floor' ({self.fixed_point_floor:g}) must be below "
                             f"fixed_point_rel_tol ({self.fixed_point_rel_tol:g})")

    def as_dict(self) -> dict[str, Any]:
        """The settings as a JSON-serialisable dict (tuples become lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}

    def replace(self, **changes: Any) -> "AnalysisSettings":
        """A copy with some settings changed (validated)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_overrides(cls, overrides: Iterable[str] | Mapping[str, Any] | None) -> "AnalysisSettings":
        """Build from the CLI's ``--set name=value`` items (or a mapping), parsed by the
        solver's :func:`~solver.parameters.parse_overrides`; a sequence setting takes its
        names comma-separated (``section_state=alpha,h``)."""
        values = parse_overrides(overrides or ())
        fields = settings_schema()["properties"]
        for key, value in values.items():
            if key not in fields:
                raise ValueError(f"unknown analysis setting {key!r}; valid: {sorted(fields)}")
            if fields[key]["type"] == "array" and isinstance(value, str):
                values[key] = tuple(part.strip() for part in value.split(",") if part.strip())
        return cls(**values)
