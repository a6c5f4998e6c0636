"""Parameters, the config schema and config/config.yaml (solver.parameters)."""

from __future__ import annotations

import math
from pathlib import Path

import jsonschema
import pytest

from solver.parameters import (
    InitialCondition,
    NumericalSettings,
    Parameters,
    RunConfig,
    config_schema,
    default_config_yaml,
    default_mapping,
    load_manifest,
    load_yaml,
    parse_overrides,
    parse_scalar,
)

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config" / "config.yaml"


def _leaves(node: dict, path: str = ""):
    for key, sub in node["properties"].items():
        key_path = f"{path}.{key}" if path else key
        if sub.get("type") == "object":
            yield from _leaves(sub, key_path)
        else:
            yield key_path, sub


def test_schema_is_valid_draft_2020_12_and_every_key_is_fully_declared():
    schema = config_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)
    for path, node in _leaves(schema):
        assert {"type", "units", "default", "description"} <= set(node), path
        has_range = node["type"] in ("boolean",) or "enum" in node or "pattern" in node or (
            ({"minimum", "exclusiveMinimum"} & set(node)) and ({"maximum", "exclusiveMaximum"} & set(node)))
        assert has_range, f"{path} has no valid range"
    jsonschema.validate(default_mapping(), schema)  # defaults are themselves valid


def test_default_config_file_is_generated_from_the_schema():
    assert CONFIG.read_text(encoding="utf-8") == default_config_yaml(), (
        "config/config.yaml is stale: python -m solver.parameters --write-defaults config/config.yaml")
    assert load_yaml(CONFIG.read_text(encoding="utf-8")) == default_mapping()
    assert RunConfig.load(CONFIG).to_mapping() == default_mapping()


def test_dataclass_defaults_are_the_schema_defaults():
    assert RunConfig().to_mapping() == default_mapping()


def test_table1_values():
    """docs/model.md, Table 1, Table 1, and the paper's stiffness pair."""
    p = Parameters()
    table1 = dict(span=1.3, chord=0.27, x_alpha=0.331, rho=1.225, m_wing=2.049, m_total=12.387, I_alpha=0.0558,
                  c_alpha=0.036, c_h=27.43, k_alpha0=6.833, k_h0=2844.4, k_alpha2=500.0)
    for key, value in table1.items():
        assert getattr(p, key) == value, key
    assert p.k_h == (2844.4, 0, 0, 0, 0) and p.k_alpha == (6.833, 0, 500.0, 0, 0)
    assert 0.0 < p.x_ea < p.chord  # calibrated to U_s = 19 m/s: tests/unit/test_aero_uvlm.py


def test_round_trip_through_yaml(tmp_path):
    config = RunConfig.load(None, ["U=21.5", "k_alpha2=300", "gust.amplitude=0.13", "numerics.corrector_tol=1e-11",
                                   "lattice.camber=NACA23012", "lattice.symmetric=false", "lattice.n_span=13"])
    path = config.dump(tmp_path / "c.yaml")
    again = RunConfig.load(path)
    assert again == config
    assert again.parameters.numerics.corrector_tol == 1e-11 and isinstance(again.parameters.lattice.n_span, int)


def test_time_step_formula():
    p = Parameters().updated({"numerics.dt_factor": 0.5, "lattice.n_chord": 8})
    assert p.time_step(24.0) == pytest.approx(0.5 * 0.27 / (8 * 24.0), rel=1e-15)


@pytest.mark.parametrize(
    "override, key, valid",
    [
        ("U=0", "'U'", "(0, 100] m s-1"),
        ("U=-1", "'U'", "(0, 100] m s-1"),
        ("U=nan", "'U'", "not finite"),
        ("U=inf", "'U'", "not finite"),
        ("U=fast", "'U'", "not a number"),
        ("U=true", "'U'", "not a number"),
        ("gust.amplitude=1", "'gust.amplitude'", "[0, 1)"),
        ("gust.amplitude=-0.01", "'gust.amplitude'", "[0, 1)"),
        ("m_wing=-2", "'m_wing'", "(0, 10000] kg"),
        ("k_alpha0=0", "'k_alpha0'", "N m rad-1"),
        ("k_alpha2=-500", "'k_alpha2'", "[0, 1e+12] N m rad-3"),
        ("c_h=-1", "'c_h'", "[0, 1e+06] kg s-1"),
        ("lattice.n_chord=0", "'lattice.n_chord'", "an integer in [1, 200]"),
        ("lattice.n_chord=2.5", "'lattice.n_chord'", "not an integer"),
        ("lattice.n_span=13", "'lattice.n_span'", "even"),
        ("lattice.camber=NACA12", "'lattice.camber'", "NACA"),
        ("aero=panel", "'aero'", "one of uvlm, strip, none"),
        ("numerics.corrector_max_iter=0", "'numerics.corrector_max_iter'", "[1, 10000]"),
        ("x_ea=0.3", "'x_ea'", "chord"),
        ("m_total=1", "'m_total'", "m_wing"),
        ("I_alpha=0.0005", "'x_alpha'", "singular"),
        ("gust.amplitud=0.1", "'gust.amplitud'", "amplitude, wavelength_chords, front_time"),
        ("gust=0.1", "'gust'", "mapping"),
        ("Uinf=3", "'Uinf'", "valid keys"),
    ],
)
def test_bad_values_are_refused_naming_the_key_and_the_range(override, key, valid):
    with pytest.raises(ValueError) as info:
        RunConfig.load(None, [override])
    message = str(info.value)
    assert key in message and valid in message, message
    assert "\n" not in message


def test_bad_config_files(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        RunConfig.load(tmp_path / "missing.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="mapping"):
        RunConfig.load(tmp_path / "list.yaml")
    (tmp_path / "typo.yaml").write_text("U: 20\nnumerics:\n  dt_factr: 0.5\n")
    with pytest.raises(ValueError, match="'numerics.dt_factr'"):
        RunConfig.load(tmp_path / "typo.yaml")
    (tmp_path / "ok.yaml").write_text("U: 20\nnumerics:\n  corrector_tol: 1e-9\n")  # YAML 1.2 float
    assert RunConfig.load(tmp_path / "ok.yaml").parameters.numerics.corrector_tol == 1e-9


def test_direct_construction_is_validated_too():
    with pytest.raises(ValueError, match="'rho'"):
        Parameters(rho=-1.0)
    with pytest.raises(ValueError, match="'numerics.dt_factor'"):
        NumericalSettings(dt_factor=math.nan)
    with pytest.raises(ValueError, match="'initial_state.alpha'"):
        InitialCondition(alpha=3.0)
    with pytest.raises(ValueError, match="run setting"):
        Parameters.from_mapping({"U": 3.0})


def test_parse_helpers():
    assert parse_scalar("24") == 24 and isinstance(parse_scalar("24"), int)
    assert parse_scalar("1e-9") == 1e-9
    assert parse_scalar("false") is False
    assert parse_scalar("NACA0012") == "NACA0012"
    assert parse_overrides(["gust.amplitude=0.1", "U=3"]) == {"gust": {"amplitude": 0.1}, "U": 3}
    with pytest.raises(ValueError, match="KEY=VALUE"):
        parse_overrides(["U"])


def test_one_wake_settings_type_with_the_schema_defaults():
    """solver.parameters.WakeSettings is the one type (the UVLM's too); its defaults are the
    schema's; unlimited rows (None) are for the stand-alone UVLM only; the core in metres."""
    from solver.parameters import WakeSettings
    from solver.uvlm import RectangularWing, UnsteadyVLM
    from solver.uvlm import WakeSettings as UVLMWakeSettings

    assert UVLMWakeSettings is WakeSettings and Parameters().wake == WakeSettings()
    assert WakeSettings().to_mapping() == default_mapping()["wake"]
    unlimited = WakeSettings(free_rows=None, max_rows=None)
    assert unlimited.max_rows is None
    with pytest.raises(ValueError, match="wake.max_rows.*valid: an integer in \\[1, 1e\\+06\\]"):
        Parameters(wake=WakeSettings(max_rows=None))
    with pytest.raises(ValueError, match="wake.free_rows"):
        WakeSettings(free_rows=-1)
    wing = RectangularWing(0.27, 1.3, 4, 14)
    settings = WakeSettings(core_radius_fraction=0.1)
    assert settings.core_radius(wing.smallest_panel_side) == 0.1 * wing.smallest_panel_side
    vlm = UnsteadyVLM(wing, U=20.0, dt=0.001, wake=settings)
    assert vlm.core_radius == 0.1 * wing.smallest_panel_side
    assert UnsteadyVLM(wing, U=20.0, dt=0.001, wake=settings, core_radius=0.002).core_radius == 0.002


@pytest.mark.parametrize("key, value", [("load_method.pitching_moment", "reversed"),
                                        ("load_method.circulation_rate_term", "omitted"),
                                        ("load_method.circulation_rate_term", "reversed")])
def test_a_run_configuration_refuses_a_load_slip_naming_the_key(tmp_path, capsys, key, value):
    """The load slips are the readings study's alone: a config file, --set, a run manifest
    and `python -m solver simulate` refuse them, naming the key, before any run starts;
    Parameters built in Python (the study's way) carry them."""
    section, name = key.split(".")
    with pytest.raises(ValueError, match=f"'{key}'.*readings study"):
        RunConfig.load(None, [f"{key}={value}"])
    config = tmp_path / "slip.yaml"
    config.write_text(f"{section}:\n  {name}: {value}\n", encoding="utf-8")
    with pytest.raises(ValueError, match=f"'{key}'"):
        RunConfig.load(config)
    manifest = tmp_path / "manifest.yaml"
    manifest.write_text(f"runs:\n  a:\n    {section}:\n      {name}: {value}\n", encoding="utf-8")
    with pytest.raises(ValueError, match=f"run 'a'.*'{key}'"):
        load_manifest(manifest)
    from solver.__main__ import main
    out = tmp_path / "run.nc"
    assert main(["simulate", "--config", str(config), "--aero", "strip", "--t-end", "0.01", "--out", str(out)]) != 0
    assert key in capsys.readouterr().err and not out.exists()
    assert getattr(Parameters().updated({key: value}).load_method, name) == value


def test_the_load_slips_default_to_the_derived_loads_and_their_factors():
    method = Parameters().load_method
    assert (method.pitching_moment, method.circulation_rate_term) == ("as_derived", "as_derived")
    assert (method.moment_sign, method.circulation_rate_factor) == (1.0, 1.0)
    slipped = Parameters().updated({"load_method.pitching_moment": "reversed",
                                    "load_method.circulation_rate_term": "omitted"}).load_method
    assert (slipped.moment_sign, slipped.circulation_rate_factor) == (-1.0, 0.0)
    with pytest.raises(ValueError, match="'load_method.circulation_rate_term'.*as_derived, omitted, reversed"):
        Parameters().updated({"load_method.circulation_rate_term": "halved"})
