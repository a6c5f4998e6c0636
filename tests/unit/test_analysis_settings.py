"""The analysis settings are declared once, in analysis/settings.schema.yaml:
AnalysisSettings takes its fields' defaults and ranges from it, the workflow schema refers to
it, and the CLI's --set goes through the solver's one override parser."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from urllib.parse import urlparse
from urllib.request import url2pathname

import jsonschema
import pytest
from referencing import Registry, Resource

from analysis.settings import AnalysisSettings, settings_schema
from solver.parameters import load_yaml

REPO = Path(__file__).resolve().parents[2]
WORKFLOW_SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


def test_every_setting_is_a_schema_property_with_its_default():
    schema = settings_schema()["properties"]
    fields = dataclasses.fields(AnalysisSettings)
    assert [f.name for f in fields] == list(schema)  # same settings, same order
    defaults = AnalysisSettings().as_dict()
    assert defaults == {name: node["default"] for name, node in schema.items()}
    for name, node in schema.items():
        # what the docs and the explainer need: a unit and a reason for every setting
        assert node.get("units") and node.get("description"), name


def test_the_schema_is_a_valid_schema_whose_defaults_it_accepts():
    schema = settings_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(AnalysisSettings().as_dict())


def _workflow_validator() -> jsonschema.Draft202012Validator:
    """The workflow schema as workflow/rules/common.smk reads it: relative $refs from disk."""
    schema = load_yaml(WORKFLOW_SCHEMA.read_text(encoding="utf-8"))
    schema["$id"] = WORKFLOW_SCHEMA.resolve().as_uri()

    def retrieve(uri: str) -> Resource:
        return Resource.from_contents(load_yaml(Path(url2pathname(urlparse(uri).path)).read_text(encoding="utf-8")))

    return jsonschema.Draft202012Validator(schema["properties"]["analysis"] | {"$id": schema["$id"]},
                                           registry=Registry(retrieve=retrieve))


def test_the_workflow_schema_refers_to_the_analysis_schema():
    validator = _workflow_validator()
    assert validator.is_valid({}) and validator.is_valid({"transient": 5.0, "k_max": 32})
    # the ranges and names are the analysis schema's, not a copy's
    assert not validator.is_valid({"k_max": 0})
    assert not validator.is_valid({"transient": -1.0})
    assert not validator.is_valid({"kmax": 3})


@pytest.mark.parametrize(("overrides", "words"), [
    (["k_max=0"], ("analysis setting 'k_max'", "out of range", "an integer in [1, 1024]")),
    (["k_max=many"], ("'k_max'", "'many' is not a number", "an integer in [1, 1024]")),
    (["transient=-1"], ("'transient'", "[0, 100000] s")),
    (["zero_one_threshold=1"], ("'zero_one_threshold'", "(0, 1)")),
    (["section_direction=2"], ("'section_direction'", "one of -1, 0, 1")),
    (["section_state=,"], ("'section_state'", "a non-empty list of strings")),
    (["fixed_point_floor=0.01"], ("'fixed_point_floor'", "below fixed_point_rel_tol")),
    (["kmax=3"], ("unknown analysis setting 'kmax'", "'k_max'")),
    (["k_max"], ("KEY=VALUE",)),
])
def test_a_bad_setting_names_itself_and_its_range(overrides, words):
    with pytest.raises(ValueError) as raised:
        AnalysisSettings.from_overrides(overrides)
    for word in words:
        assert word in str(raised.value)


def test_overrides_are_typed_by_the_schema():
    s = AnalysisSettings.from_overrides(["transient=5", "k_max=32", "section_state=x, y", "section_variable=x_dot"])
    # an integer text for a number setting becomes a float, as the dataclass declares
    assert s.transient == 5.0 and isinstance(s.transient, float)
    assert s.k_max == 32 and isinstance(s.k_max, int)
    assert s.section_state == ("x", "y") and s.section_variable == "x_dot"
    assert AnalysisSettings.from_overrides(None) == AnalysisSettings() == AnalysisSettings.from_overrides({})


def test_the_docs_table_lists_every_setting():
    text = (REPO / "docs" / "analysis.md").read_text(encoding="utf-8")
    missing = [name for name in settings_schema()["properties"] if f"`{name}`" not in text]
    assert missing == []
