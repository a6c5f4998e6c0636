# Shared definitions of the workflow: config validation, the runs of every sweep, their
# file names, batching, and the command lines of the solver and analysis entry points.
#
# Nothing here computes physics: runs are described (Run) and turned into
# `python -m solver simulate ...` command lines; results come from `python -m analysis ...`.

import dataclasses
import hashlib
import json
import math
import os
import re
import shlex
import shutil
from pathlib import Path
from urllib.parse import urlparse
from urllib.request import url2pathname

import jsonschema
import yaml
from jsonschema.exceptions import best_match
from referencing import Registry, Resource

from solver import parameters as solver_parameters
from solver.io import atomic_path, write_text

# ------------------------------------------------------------------------------ paths
ROOT = Path(workflow.basedir)
WORKFLOW_SCHEMA_FILE = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def _relative(path: Path) -> str:
    """A path relative to the working directory when it lies below it (the usual case: the
    workflow runs from the repository root), else absolute."""
    try:
        return os.path.relpath(path)
    except ValueError:  # another drive
        return str(path)


#: Solver and analysis sources: inputs of the rules that run them, so that a code change
#: reruns exactly the jobs it can affect (the solver schema holds every default).
SOLVER_SOURCES = sorted(_relative(p) for p in (ROOT / "solver").glob("*.py")) + [
    _relative(ROOT / "solver" / "config.schema.yaml")]
ANALYSIS_SOURCES = sorted(_relative(p) for p in (ROOT / "analysis").rglob("*.py"))
WARM_MARKER = "results/.cache/numba-warm.txt"


# ------------------------------------------------------------------------------ validation
class ConfigError(ValueError):
    """A bad workflow config; the message names the key path and the valid range."""


def _load_yaml(path) -> dict:
    return solver_parameters.load_yaml(Path(path).read_text(encoding="utf-8"))


def _registry() -> Registry:
    """Resolve the workflow schema's relative $refs (to solver/config.schema.yaml) from disk."""

    def retrieve(uri: str) -> Resource:
        return Resource.from_contents(_load_yaml(url2pathname(urlparse(uri).path)))

    return Registry(retrieve=retrieve)


WORKFLOW_SCHEMA = _load_yaml(WORKFLOW_SCHEMA_FILE)
WORKFLOW_SCHEMA["$id"] = WORKFLOW_SCHEMA_FILE.resolve().as_uri()
WORKFLOW_KEYS = tuple(WORKFLOW_SCHEMA["properties"])
SOLVER_KEYS = tuple(solver_parameters.config_schema()["properties"])


def _number(value) -> str:
    return f"{value:g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else repr(value)


def describe_valid(node: dict) -> str:
    """The valid values of a schema node in words, with its unit: ``(0, 100] m s-1``."""
    units = node.get("units", "1")
    suffix = "" if units in ("1", "", None) else f" {units}"
    kind = node.get("type")
    if "enum" in node:
        return "one of " + ", ".join(str(v) for v in node["enum"])
    if "oneOf" in node:
        return "a list of values or a range {start, stop, step}" + suffix
    if kind == "array":
        return "a non-empty list" + suffix
    if kind == "object":
        return "a mapping with keys " + ", ".join(node.get("properties", {}))
    if kind == "boolean":
        return "true or false"
    if kind == "string":
        return f"a string matching {node['pattern']}" if "pattern" in node else "a string"
    low = (f"[{_number(node['minimum'])}" if "minimum" in node else
           f"({_number(node['exclusiveMinimum'])}" if "exclusiveMinimum" in node else "(-inf")
    high = (f"{_number(node['maximum'])}]" if "maximum" in node else
            f"{_number(node['exclusiveMaximum'])})" if "exclusiveMaximum" in node else "inf)")
    return ("an integer in " if kind == "integer" else "") + f"{low}, {high}{suffix}"


def key_path(parts) -> str:
    """``["sweeps", "gust", "cases", 0, "U"]`` -> ``sweeps.gust.cases[0].U``."""
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _explain(error: jsonschema.ValidationError) -> str:
    where = key_path(error.absolute_path) or "the workflow config"
    value, node, kind = error.instance, error.schema, error.validator
    if kind == "additionalProperties":
        extra = sorted(set(value) - set(node.get("properties", {})))
        return (f"unknown config key '{key_path(list(error.absolute_path) + [extra[0]])}'; valid keys in "
                f"'{where}': " + ", ".join(node.get("properties", {})))
    if kind == "required":
        return f"config key '{where}': {error.message}; valid: {describe_valid(node)}"
    if kind == "type":
        wanted = node.get("type")
        what = {"number": "a number", "integer": "an integer", "array": "a list", "object": "a mapping",
                "string": "a string", "boolean": "true or false"}.get(wanted, str(wanted))
        return f"config key '{where}': {value!r} is not {what}; valid: {describe_valid(node)}"
    if kind == "minItems" and not value:
        return f"config key '{where}': the grid is empty; valid: {describe_valid(node)}"
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"config key '{where}': {value!r} is out of range; valid: {describe_valid(node)}"
    return f"config key '{where}': {error.message}; valid: {describe_valid(node)}"


def validate_workflow_part(part: dict) -> None:
    """Check the workflow keys against workflow/schemas/config.schema.yaml (draft 2020-12)."""
    validator = jsonschema.Draft202012Validator(WORKFLOW_SCHEMA, registry=_registry())
    error = best_match(validator.iter_errors(part))
    if error is not None:
        raise ConfigError(_explain(error))


def grid_values(spec, path: str) -> list[float]:
    """A list, or an inclusive range ``{start, stop, step}`` computed as ``start + i*step``
    (never accumulated) and rounded to 10 significant digits, as sorted unique floats."""
    if isinstance(spec, dict):
        start, stop, step = (float(spec[k]) for k in ("start", "stop", "step"))
        if stop < start:
            raise ConfigError(f"config key '{path}': start {start:g} > stop {stop:g} gives an empty grid; "
                              "valid: start <= stop")
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        # start + i*step may miss 0 by round-off (-0.3 + 5 * 0.06 = 5.6e-17): snap it
        values = [start + i * step for i in range(count)]
        values = [0.0 if abs(v) < 1e-9 * step else v for v in values]
    else:
        values = [float(v) for v in spec]
    return sorted({canonical(v) for v in values})


def canonical(value: float) -> float:
    """``value`` rounded to 10 significant digits (so 15 + 7 * 0.1 is 15.7, not
    15.700000000000001); -0.0 becomes 0.0. File names and command lines both use it."""
    value = float(f"{float(value):.10g}")
    return 0.0 if value == 0 else value


def number_text(value: float) -> str:
    """The text of a canonical float in file names and ``--set`` values (``24.5``, ``1e-06``)."""
    return repr(canonical(value))


def _flat(mapping: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def load_workflow_config(config: dict) -> tuple[solver_parameters.RunConfig, dict]:
    """Split Snakemake's merged config into the run configuration (validated by
    solver.parameters, whose messages name the key path and range) and the workflow part
    (validated against the workflow schema); refuse unknown top-level keys."""
    unknown = [k for k in config if k not in SOLVER_KEYS and k not in WORKFLOW_KEYS]
    if unknown:
        raise ConfigError(f"unknown config key '{unknown[0]}'; valid keys: run configuration "
                          f"{', '.join(SOLVER_KEYS)}; workflow {', '.join(WORKFLOW_KEYS)}")
    missing = [k for k in WORKFLOW_KEYS if k not in config]
    if missing:
        raise ConfigError(f"config key '{missing[0]}' is missing (config/workflow.yaml declares it)")
    part = {k: config[k] for k in WORKFLOW_KEYS}
    validate_workflow_part(part)
    try:
        base = solver_parameters.RunConfig.from_mapping({k: v for k, v in config.items() if k in SOLVER_KEYS})
    except ValueError as err:
        raise ConfigError(str(err)) from None
    return base, part


def _typed(value):
    """A value of a nested `--config` entry with its scalars read as YAML (typed)."""
    if isinstance(value, dict):
        return {key: _typed(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_typed(item) for item in value]
    if isinstance(value, str) and value:
        try:
            return yaml.safe_load(value)
        except yaml.YAMLError:
            return value
    return value


def retype_command_line_config(config: dict, given) -> None:
    """Snakemake reads a nested `--config KEY={...}` or `KEY=[...]` value with YAML's
    BaseLoader, which keeps every scalar a string ('8', not 8): without this, no nested
    number could be set on the command line (`--config 'lattice={n_chord: 8}'` was refused
    as "'8' is not a number"). Re-read those scalars of ``config`` in place; Snakemake
    types top-level values itself, and config files are read typed."""

    def apply(target: dict, entries: dict) -> None:  # every scalar below a top-level key is a string
        for key, value in entries.items():
            if isinstance(value, dict) and isinstance(target.get(key), dict):
                apply(target[key], value)
            else:
                target[key] = _typed(value)

    for key, value in given.items():
        if isinstance(value, dict) and isinstance(config.get(key), dict):
            apply(config[key], value)
        elif isinstance(value, (dict, list)):
            config[key] = _typed(value)


retype_command_line_config(config, workflow.config_settings.config)
BASE, WF = load_workflow_config(config)
BASE_FLAT = _flat(BASE.to_mapping())
DEFAULT_FLAT = _flat(solver_parameters.default_mapping())

#: Keys every run sets itself (they are in its file name or its own options).
PER_RUN_KEYS = ("U", "t_end", "aero", "initial_state.alpha", "initial_state.h", "gust.amplitude", "k_alpha2",
                "numerics.settle_stop")
PITCH0 = abs(BASE.initial_state.alpha)
PLUNGE0 = BASE.initial_state.h
if PITCH0 == 0:
    raise ConfigError("config key 'initial_state.alpha': 0 gives no branch; the sweeps start from "
                      "+-|initial_state.alpha|; valid: nonzero, [-1.5708, 1.5708] rad")


# ------------------------------------------------------------------------------ runs
@dataclasses.dataclass(frozen=True, order=True)
class Run:
    """One coupled-wing run: what varies between runs; the rest is the run configuration.

    Units: U m/s, alpha0 rad (its sign is the branch), h0 m, gust (fraction of U),
    k_alpha2 N m/rad^3, t_end s. Floats are canonical (10 significant digits). ``settle``
    runs stop early once settled (numerics.settle_stop; the basin sweep), and their names
    end in ``_settle``.
    """

    aero: str
    U: float
    alpha0: float
    h0: float
    gust: float
    k_alpha2: float
    t_end: float
    settle: bool = False

    def __post_init__(self):
        for f in dataclasses.fields(self)[1:-1]:
            object.__setattr__(self, f.name, canonical(getattr(self, f.name)))
        object.__setattr__(self, "settle", bool(self.settle))

    @property
    def name(self) -> str:
        return (f"U~{number_text(self.U)}_a0~{number_text(self.alpha0)}_h0~{number_text(self.h0)}"
                f"_g~{number_text(self.gust)}_k2~{number_text(self.k_alpha2)}_T~{number_text(self.t_end)}"
                + ("_settle" if self.settle else ""))

    @property
    def branch(self) -> int:
        return 1 if self.alpha0 > 0 else -1

    @classmethod
    def parse(cls, aero: str, name: str) -> "Run":
        match = RUN_NAME_RE.fullmatch(name)
        if match is None:
            raise ValueError(f"not a run name: {name!r}")
        return cls(aero, *(float(match.group(k)) for k in ("U", "a0", "h0", "g", "k2", "T")),
                   settle=bool(match.group("settle")))

    def with_(self, **changes) -> "Run":
        return dataclasses.replace(self, **changes)


_FLOAT = r"[-+0-9.eE]+"
RUN_NAME_PATTERN = (f"U~{_FLOAT}_a0~{_FLOAT}_h0~{_FLOAT}_g~{_FLOAT}_k2~{_FLOAT}_T~{_FLOAT}(?:_settle)?")
RUN_NAME_RE = re.compile(
    rf"U~(?P<U>{_FLOAT})_a0~(?P<a0>{_FLOAT})_h0~(?P<h0>{_FLOAT})_g~(?P<g>{_FLOAT})"
    rf"_k2~(?P<k2>{_FLOAT})_T~(?P<T>{_FLOAT})(?P<settle>_settle)?")


def _value_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def base_overrides(aero: str, gust: float) -> dict:
    """Run-configuration keys that differ from the schema defaults and matter to this run
    (lattice and wake only for the UVLM, strip only for the strip model, the gust section
    only with a gust), as ``{dotted key: value}``."""
    out = {}
    for key, value in BASE_FLAT.items():
        if key in PER_RUN_KEYS or value == DEFAULT_FLAT.get(key):
            continue
        section = key.split(".")[0]
        if (section in ("lattice", "wake") and aero != "uvlm") or (section == "strip" and aero != "strip"):
            continue
        if section == "gust" and gust == 0:
            continue
        out[key] = value
    return out


def simulate_arguments(run: Run, out: str, extra: tuple = ()) -> list[str]:
    """Arguments of ``python -m solver simulate`` for ``run`` writing ``out``."""
    settings = base_overrides(run.aero, run.gust)
    settings.update({"U": run.U, "initial_state.alpha": run.alpha0, "initial_state.h": run.h0,
                     "gust.amplitude": run.gust, "k_alpha2": run.k_alpha2})
    if run.settle:
        settings["numerics.settle_stop"] = True
    argv = ["simulate", "--quiet", "--aero", run.aero, "--t-end", number_text(run.t_end)]
    for key in sorted(settings):
        argv += ["--set", f"{key}={_value_text(settings[key])}"]
    return argv + list(extra) + ["--out", out]


def run_steps(run: Run) -> int:
    """Time steps of a run: t_end / dt, dt = dt_factor c / (n_chord U)."""
    params = BASE.parameters
    return int(run.t_end / params.time_step(run.U))


#: Wall seconds per time step, measured on the 2-core machine (docs/performance.md):
#: UVLM on the default 4 x 14 lattice, strip model; with a factor 3 of margin below.
SECONDS_PER_STEP = {"uvlm": 7.0e-3, "strip": 1.0e-4, "none": 5.0e-5}


def runtime_minutes(runs) -> int:
    """Scheduler runtime (min) for a job simulating ``runs``: 3 x the measured cost + 5 min."""
    seconds = sum(run_steps(r) * SECONDS_PER_STEP[r.aero] for r in runs)
    return int(math.ceil(3 * seconds / 60.0)) + 5


# ------------------------------------------------------------------------------ the sweeps
SWEEPS = WF["sweeps"]
BRANCHES = [int(b) for b in SWEEPS["bifurcation"]["branches"]]
GUST0 = BASE.gust.amplitude
K2_0 = BASE.parameters.k_alpha2


def _aero(sweep: str) -> str:
    return SWEEPS[sweep].get("aero", BASE.aero)


def upper(aero: str, U: float, t_end: float, *, gust: float = GUST0, k_alpha2: float = K2_0,
          h0: float = PLUNGE0) -> Run:
    """A run on the upper branch (initial pitch +|initial_state.alpha|)."""
    return Run(aero, U, PITCH0, h0, gust, k_alpha2, t_end)


BIF = SWEEPS["bifurcation"]
BIF_U = grid_values(BIF["U"], "sweeps.bifurcation.U")
BIF_T = float(BIF["t_end"])
BIF_T_EXTENDED = float(BIF["extended_t_end"])
if BIF_T_EXTENDED < BIF_T:
    raise ConfigError(f"config key 'sweeps.bifurcation.extended_t_end': {BIF_T_EXTENDED:g} is out of range; "
                      f"valid: >= sweeps.bifurcation.t_end = {BIF_T:g} s")
BIF_COARSE = [Run(_aero("bifurcation"), U, b * PITCH0, PLUNGE0, GUST0, K2_0, BIF_T) for U in BIF_U for b in BRANCHES]

DYNAMICS = [upper(_aero("dynamics"), U, SWEEPS["dynamics"]["t_end"])
            for U in grid_values(SWEEPS["dynamics"]["U"], "sweeps.dynamics.U")]

TWIN_U = grid_values(SWEEPS["twins"]["U"], "sweeps.twins.U")
LYAPUNOV_U = sorted(set(grid_values(SWEEPS["lyapunov"]["U"], "sweeps.lyapunov.U")) | set(TWIN_U))
TWIN_OFFSET = float(SWEEPS["twins"]["plunge_offset"])


def twin_pair(U: float) -> tuple[Run, Run]:
    """(reference, twin) at U: the twin starts with its plunge larger by plunge_offset."""
    reference = upper(_aero("twins"), U, SWEEPS["twins"]["t_end"])
    return reference, reference.with_(h0=PLUNGE0 + TWIN_OFFSET)


TWINS = {U: twin_pair(U) for U in LYAPUNOV_U}

BENETTIN = SWEEPS["lyapunov"]["benettin"]
if BENETTIN["renormalisations"] < BENETTIN["segments"]:
    raise ConfigError(f"config key 'sweeps.lyapunov.benettin.renormalisations': {BENETTIN['renormalisations']} "
                      f"is below sweeps.lyapunov.benettin.segments = {BENETTIN['segments']}; valid: >= segments")
#: One Benettin estimate per speed of the Lyapunov sweep (upper branch, the twins' model).
BENETTIN_FILES = [f"results/analysis/lyapunov/benettin_U~{number_text(U)}.nc" for U in LYAPUNOV_U]

GUST = SWEEPS["gust"]
GUST_CASES = {}  # U -> amplitudes of the paper's cases (without the 0 reference)
for i, case in enumerate(GUST["cases"]):
    U = canonical(case["U"])
    GUST_CASES.setdefault(U, set()).update(canonical(a) for a in case["amplitudes"])
GUST_MAP_U = grid_values(GUST["jump_map"]["U"], "sweeps.gust.jump_map.U")
GUST_MAP_AMPLITUDES = sorted({canonical(a) for a in GUST["jump_map"]["amplitudes"]})
_gust_points = {(U, a) for U, amps in GUST_CASES.items() for a in amps}
_gust_points |= {(U, a) for U in GUST_MAP_U for a in GUST_MAP_AMPLITUDES}
_gust_points |= {(U, 0.0) for U, _ in list(_gust_points)}
GUST_RUNS = [upper(_aero("gust"), U, GUST["t_end"], gust=a) for U, a in sorted(_gust_points)]

STIFF = SWEEPS["stiffness"]
STIFF_U = grid_values(STIFF["U"], "sweeps.stiffness.U")
STIFF_K = grid_values(STIFF["k_alpha2"], "sweeps.stiffness.k_alpha2")
STIFFNESS = [upper(_aero("stiffness"), U, STIFF["t_end"], k_alpha2=k) for U in STIFF_U for k in STIFF_K]

EQUILIBRIA_U = grid_values(SWEEPS["equilibria"]["U"], "sweeps.equilibria.U")
PD = SWEEPS["period_doubling"]
for _i, _entry in enumerate(PD["orbits"]):
    if not _entry["low"] < _entry["high"]:
        raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{_i}]': low {_entry['low']:g} >= high "
                          f"{_entry['high']:g}; valid: low < high (m s-1)")
    if not all(_entry["low"] < g < _entry["high"] for g in _entry.get("grid", [])):
        raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{_i}].grid': {_entry['grid']} leaves "
                          f"(low, high); valid: speeds strictly between {_entry['low']:g} and {_entry['high']:g} m s-1")
    if "switch_at" in _entry and int(_entry.get("returns", 1)) != 1:
        raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{_i}].returns': {_entry['returns']} with "
                          f"switch_at; valid: 1 (branch switching starts from the period-1 orbit)")
#: One JSON per period-doubling entry (empty when the list is).
PD_FILES = [f"results/analysis/period_doubling/pd{i}.json" for i in range(len(PD["orbits"]))]

WAKE_RUNS = [upper("uvlm", U, SWEEPS["wake"]["t_end"])
             for U in grid_values(SWEEPS["wake"]["U"], "sweeps.wake.U")]

BASINS = SWEEPS["basins"]
BASIN_U = grid_values(BASINS["U"], "sweeps.basins.U")
BASIN_ALPHA0 = grid_values(BASINS["alpha0"], "sweeps.basins.alpha0")
BASIN_H0 = grid_values(BASINS["h0"], "sweeps.basins.h0")
#: The basin sweep (`basins` target only): every speed x initial pitch x initial plunge,
#: rates zero, stopped early once settled.
BASIN_RUNS = [Run(_aero("basins"), U, a0, h0, GUST0, K2_0, float(BASINS["t_end"]), settle=True)
              for U in BASIN_U for a0 in BASIN_ALPHA0 for h0 in BASIN_H0]

LIFE = SWEEPS["lifetimes"]
if not LIFE["t0"] < LIFE["horizon"]:
    raise ConfigError(f"config key 'sweeps.lifetimes.t0': {LIFE['t0']:g} s is out of range; "
                      f"valid: [0, sweeps.lifetimes.horizon = {LIFE['horizon']:g}) s")
#: Speeds measured whatever the sweep found; the checkpoint plan_lifetimes adds the sweep's.
LIFETIMES_ALSO = grid_values(LIFE["U"], "sweeps.lifetimes.U")
LIFETIMES_PLAN = "results/analysis/lifetimes_plan.json"
LIFETIMES_TABLE = "results/analysis/lifetimes.nc"


def lifetimes_file(U: float) -> str:
    return f"results/analysis/lifetimes/lifetimes_U~{number_text(U)}.nc"


def lifetimes_cost_run(U: float) -> Run:
    """A run as long as one speed's lifetimes at most (seed + n_runs x horizon), for the
    scheduler's runtime (runtime_minutes)."""
    return upper(_aero("lifetimes"), U, LIFE["seed_time"] + LIFE["n_runs"] * LIFE["horizon"])


#: Every run known before any job, each with the first sweep that needs it (batches are made
#: per sweep, so that a change of one sweep does not regroup another's runs). The bifurcation
#: refinement adds more runs after its checkpoint.
SWEEP_OF: dict = {}
for _sweep, _runs in (("bifurcation", BIF_COARSE), ("dynamics", DYNAMICS),
                      ("twins", [r for pair in TWINS.values() for r in pair]), ("gust", GUST_RUNS),
                      ("stiffness", STIFFNESS), ("basins", BASIN_RUNS)):
    for _run in _runs:
        SWEEP_OF.setdefault(_run, _sweep)
STATIC_RUNS = sorted(SWEEP_OF)

# ------------------------------------------------------------------------------ figure choices
FIG = WF["figures"]


def _require(values, grid, key: str, sweep: str) -> None:
    for v in values:
        if canonical(v) not in grid:
            raise ConfigError(f"config key '{key}': {v:g} m/s is not a point of {sweep}; valid: one of "
                              + ", ".join(f"{u:g}" for u in grid))


_require(FIG["time_history_U"], BIF_U, "figures.time_history_U", "sweeps.bifurcation.U")
_require([FIG["decay_U"]], BIF_U, "figures.decay_U", "sweeps.bifurcation.U")
_require([FIG["stiffness_history_U"]], STIFF_U, "figures.stiffness_history_U", "sweeps.stiffness.U")
if not FIG["lco_U"][0] < FIG["lco_U"][1]:
    raise ConfigError(f"config key 'figures.lco_U': {FIG['lco_U']} must be [low, high] with low < high")

# ------------------------------------------------------------------------------ batching
RUNS_PER_JOB = int(WF["batching"]["runs_per_job"])
BATCH_OF: dict = {}   # Run -> batch id (only when runs_per_job > 1)
BATCHES: dict = {}    # (aero, batch id) -> [Run]


def _digest(text: str) -> str:
    return hashlib.sha1(text.encode()).hexdigest()


def _make_batches(runs) -> None:
    """Group runs of the same sweep, model and end time into batches of about runs_per_job.

    The cuts are content-defined: in sorted order, a batch ends after a run whose name's
    hash is 0 modulo runs_per_job (or at twice that size). Adding or removing a grid point
    therefore changes only the batch it falls in, not every batch after it, so a config
    change reruns only the batches it touches. A batch's id is a hash of its members' names.
    """
    groups: dict = {}
    for run in sorted(runs):
        groups.setdefault((SWEEP_OF.get(run, "refinement"), run.aero, run.t_end), []).append(run)
    for (_, aero, _), members in sorted(groups.items()):
        batch: list = []
        for i, run in enumerate(members):
            batch.append(run)
            last = i == len(members) - 1
            if last or int(_digest(run.name), 16) % RUNS_PER_JOB == 0 or len(batch) >= 2 * RUNS_PER_JOB:
                ident = _digest("\n".join(r.name for r in batch))[:10]
                BATCHES[(aero, ident)] = batch
                for r in batch:
                    BATCH_OF[r] = ident
                batch = []


if RUNS_PER_JOB > 1:
    _make_batches(STATIC_RUNS)


def run_file(run: Run) -> str:
    """The netCDF file of a run."""
    if run in BATCH_OF:
        return f"results/runs/{run.aero}/batch~{BATCH_OF[run]}/{run.name}.nc"
    return f"results/runs/{run.aero}/{run.name}.nc"


def run_target(run: Run) -> str:
    """What a consumer of the run depends on: its file, or its batch's folder."""
    if run in BATCH_OF:
        return f"results/runs/{run.aero}/batch~{BATCH_OF[run]}"
    return run_file(run)


def wake_file(run: Run, suffix: str = ".nc") -> str:
    return f"results/runs/wake/{run.name}{suffix}"


# ------------------------------------------------------------------------------ commands
ANALYSIS_SETTINGS = " ".join(f"--set {k}={_value_text(v)}" for k, v in sorted(WF["analysis"].items()))


def quoted(argv) -> str:
    return shlex.join(str(a) for a in argv)


def files(runs) -> str:
    """Run files as one shell-quoted argument list."""
    return quoted(run_file(r) for r in runs)


# ------------------------------------------------------------------------------ the bifurcation plan
def bifurcation_runs(plan_path: str) -> list[Run]:
    """The final bifurcation sweep: the coarse runs, the unsettled ones replaced by their
    extended runs, and the refined points on every branch (at the extended end time)."""
    plan = json.loads(Path(plan_path).read_text(encoding="utf-8"))
    runs = {(r.U, r.branch): r for r in BIF_COARSE}
    for U, branch in plan["extend"]:
        key = (canonical(U), int(branch))
        if key in runs:
            runs[key] = runs[key].with_(t_end=BIF_T_EXTENDED)
    aero = _aero("bifurcation")
    for U in plan["refine_U"]:
        for b in BRANCHES:
            runs.setdefault((canonical(U), b), Run(aero, U, b * PITCH0, PLUNGE0, GUST0, K2_0, BIF_T_EXTENDED))
    final = [runs[k] for k in sorted(runs)]
    if RUNS_PER_JOB > 1:  # the plan's new runs are batched among themselves
        _make_batches([r for r in final if r not in BATCH_OF])
    return final


PLAN_FILE = "results/analysis/bifurcation_plan.json"
if RUNS_PER_JOB > 1 and Path(PLAN_FILE).is_file():
    # A job started on its own (a cluster job re-reads this file) finds the plan's batches too.
    try:
        bifurcation_runs(PLAN_FILE)
    except (ValueError, KeyError):  # an unreadable plan: the checkpoint reruns and rewrites it
        pass


def equilibria_available() -> bool:
    """Whether `python -m analysis equilibria` exists (issue 5's stability machinery): some
    module of the analysis package registers that sub-command (read, not imported, so that
    parsing the workflow stays cheap)."""
    pattern = re.compile(r"add_parser\(\s*[\"']equilibria[\"']")
    return any(pattern.search(p.read_text(encoding="utf-8")) for p in (ROOT / "analysis").rglob("*.py"))


EQUILIBRIA = equilibria_available()
