"""The workflow's logic in plain Python: config validation, the runs of every sweep, their
file names, batching and each run's full configuration. Importable and tested without
Snakemake (tests/unit/test_sweeps.py); the Snakefile builds one :class:`Sweeps` from its
merged config and the rule files only name inputs and outputs.

Objects
-------
:class:`Run`
    What varies between the coupled-wing runs of the sweeps (speed, initial pitch and
    plunge, gust amplitude, cubic pitch stiffness, end time, early stop).
:class:`Sweeps`
    Every sweep of a validated config: its runs, batches, file names, and
    :meth:`Sweeps.run_config`, the full :class:`solver.parameters.RunConfig` a run is
    computed with. Run file names are readable (``U~18.0_a0~0.1_...``) but never parsed
    back: :meth:`Sweeps.run_named` looks a name up.
:func:`split_config`
    Snakemake's merged config -> (run configuration, workflow part), both validated: the
    run configuration by :mod:`solver.parameters`, the workflow part against the one
    workflow schema, workflow/schemas/config.schema.yaml (whose $refs give a solver
    quantity the solver's range), its errors explained with the solver's range explainer
    (:func:`solver.parameters.describe_range`).

Bad input raises :class:`ConfigError`, whose message names the key path and the valid range.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable, Mapping
from urllib.parse import urlparse
from urllib.request import url2pathname

import jsonschema
import yaml
from jsonschema.exceptions import ValidationError, best_match
from referencing import Registry, Resource

from solver import parameters as solver_parameters
from solver.coupled import AERO_MODELS
from solver.symmetry import asymmetry

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW_SCHEMA_FILE = ROOT / "workflow" / "schemas" / "config.schema.yaml"


# ------------------------------------------------------------------------------ validation
class ConfigError(ValueError):
    """A bad workflow config; the message names the key path and the valid range."""


def _load_yaml(path) -> Any:
    return solver_parameters.load_yaml(Path(path).read_text(encoding="utf-8"))


WORKFLOW_SCHEMA = _load_yaml(WORKFLOW_SCHEMA_FILE)
#: Config sections that belong to one aerodynamic model (lattice and wake: the UVLM's; strip:
#: the strip model's): a run of another model leaves them at their defaults.
MODEL_SECTIONS = frozenset(section for model in AERO_MODELS.values() for section in model.config_sections)
#: The analysis settings' one declaration (the workflow schema's ``analysis`` is a $ref to it).
ANALYSIS_SCHEMA_FILE = ROOT / "analysis" / "settings.schema.yaml"
WORKFLOW_KEYS = tuple(WORKFLOW_SCHEMA["properties"])
SOLVER_KEYS = tuple(solver_parameters.config_schema()["properties"])


def describe_valid(node: dict) -> str:
    """The valid values of a workflow schema node in words: the solver's explainer, plus the
    two shapes only the workflow has (a grid, a list)."""
    units = node.get("units", "1")
    suffix = "" if units in ("1", "") else f" {units}"
    if "oneOf" in node:
        return "a list of values or a range {start, stop, step}" + suffix
    if node.get("type") == "array":
        return "a non-empty list" + suffix
    return solver_parameters.describe_range(node)


def key_path(parts: Iterable) -> str:
    """``["sweeps", "gust", "cases", 0, "U"]`` -> ``sweeps.gust.cases[0].U``."""
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def explain(error: ValidationError) -> str:
    """One line for a schema violation: the key path, what is wrong, the valid range."""
    where = key_path(error.absolute_path) or "the workflow config"
    value, node, kind = error.instance, error.schema, error.validator
    if kind == "additionalProperties":
        extra = sorted(set(value) - set(node.get("properties", {})))
        return (f"unknown config key '{key_path(list(error.absolute_path) + [extra[0]])}'; valid keys in "
                f"'{where}': " + ", ".join(node.get("properties", {})))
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


@lru_cache(maxsize=None)
def _schema_resource(uri: str) -> Resource:
    """A schema file the workflow schema's $refs name (solver/config.schema.yaml), read once."""
    return Resource.from_contents(_load_yaml(url2pathname(urlparse(uri).path)))


@lru_cache(maxsize=1)
def _validator() -> jsonschema.Draft202012Validator:
    schema = {**WORKFLOW_SCHEMA, "$id": WORKFLOW_SCHEMA_FILE.resolve().as_uri()}
    return jsonschema.Draft202012Validator(schema, registry=Registry(retrieve=_schema_resource))


def validate_workflow_part(part: dict) -> None:
    """Check the workflow keys against workflow/schemas/config.schema.yaml (draft 2020-12),
    its relative $refs into solver/config.schema.yaml resolved from disk; nothing is filled in.

    Not Snakemake's ``validate``: it reads a referenced schema file again at every $ref
    (99 reads of the solver schema for this config, about 10 s of every parse).
    """
    error = best_match(_validator().iter_errors(part))
    if error is not None:
        raise ConfigError(explain(error))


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


def retype_command_line_config(config: dict, given: Mapping) -> None:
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


def split_config(config: Mapping) -> tuple[solver_parameters.RunConfig, dict]:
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


def load_config_files(paths: Iterable[str | Path]) -> dict:
    """The config Snakemake makes of ``--configfile`` files (later ones update earlier ones
    key by key, nested mappings merged): for tools and tests that plan without Snakemake."""
    config: dict = {}
    for path in paths:
        config = solver_parameters.merge(config, _load_yaml(path) or {})
    return config


# ------------------------------------------------------------------------------ numbers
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
    15.700000000000001); -0.0 becomes 0.0. File names and configs both use it."""
    value = float(f"{float(value):.10g}")
    return 0.0 if value == 0 else value


def number_text(value: float) -> str:
    """The text of a canonical float in file names and command lines (``24.5``, ``1e-06``)."""
    return repr(canonical(value))


def value_text(value) -> str:
    """A config value as a command-line ``KEY=VALUE`` value (``true``, ``0.1``, ``uvlm``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _flat(mapping: Mapping, prefix: str = "") -> dict:
    out = {}
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


# ------------------------------------------------------------------------------ runs
@dataclasses.dataclass(frozen=True, order=True)
class Run:
    """One coupled-wing run: what varies between runs; the rest is the run configuration.

    Units: U m/s, alpha0 rad (its sign is the branch), h0 m, gust (fraction of U),
    k_alpha2 N m/rad^3, t_end s. Floats are canonical (10 significant digits). ``settle``
    runs stop early once settled (numerics.settle_stop: the basin sweep, and the bifurcation,
    refinement, gust and stiffness runs that no figure draws as a time history),
    and their names end in ``_settle``.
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
        """The readable file name (no suffix); never parsed back (:meth:`Sweeps.run_named`)."""
        return (f"U~{number_text(self.U)}_a0~{number_text(self.alpha0)}_h0~{number_text(self.h0)}"
                f"_g~{number_text(self.gust)}_k2~{number_text(self.k_alpha2)}_T~{number_text(self.t_end)}"
                + ("_settle" if self.settle else ""))

    @property
    def branch(self) -> int:
        return 1 if self.alpha0 > 0 else -1

    def with_(self, **changes) -> "Run":
        return dataclasses.replace(self, **changes)


#: A float as it appears in names, for wildcard constraints: which file a rule makes.
FLOAT_PATTERN = r"[-+0-9.eE]+"
#: The shape of a run name, for wildcard constraints only (the values come from the lookup).
RUN_NAME_PATTERN = "_".join(f"{key}~{FLOAT_PATTERN}" for key in ("U", "a0", "h0", "g", "k2", "T")) + "(?:_settle)?"

#: Keys every run sets itself (they are in its name), not taken from the base configuration.
PER_RUN_KEYS = ("U", "t_end", "aero", "initial_state.alpha", "initial_state.h", "gust.amplitude", "k_alpha2",
                "numerics.settle_stop")

#: CPU seconds per time step of a run job on the 2-core machine with both cores busy, the
#: price of a run (:meth:`Sweeps.run_seconds`): UVLM on the default 4 x 14 lattice 1 ms (the
#: median of the 50 full-length UVLM runs of a full default is 0.79 ms, from 0.53 to 1.08,
#: their benchmark files' CPU time less 1.5 s of start-up over their steps), the strip model
#: and no aerodynamics (docs/performance.md).
SECONDS_PER_STEP = {"uvlm": 1.0e-3, "strip": 1.0e-4, "none": 5.0e-5}
#: A job's scheduler runtime is this many times its price, plus 5 min: a margin over the slowest
#: machine measured (1.45 ms per UVLM step) sharing its cores with other work.
RUNTIME_MARGIN = 20

#: The folder of the refinement plans, one per bisection round (:meth:`Sweeps.plan_file`).
PLAN_DIR = "results/analysis/bifurcation_plan"


#: Scheduling priorities (Snakemake's ``priority``; 0 for every other job). The coarse
#: bifurcation sweep feeds the summary that starts both the refinement rounds (a chain of
#: checkpoints, one round after the other) and the lifetimes (the longest analysis jobs); run
#: before the other sweeps, that chain overlaps them instead of trailing them on one slot.
BIFURCATION_PRIORITY = 2
LIFETIMES_PRIORITY = 1


def refinement_rounds(coarse_U: Iterable[float], step: float) -> int:
    """Checkpoint rounds of the bifurcation refinement for a coarse grid and ``step`` (m/s).

    Round 1 lengthens the coarse runs not settled by t_end and bisects between neighbouring
    coarse speeds whose responses differ; each later round bisects again, on the grid
    ``U0 + j step`` of the coarse interval (:func:`analysis.paper.speeds.refinement_grid`).
    An interval of m grid gaps needs ceil(log2 m) bisections, and one next to a lengthened run
    starts a round late, so: 1 + max over the coarse intervals of ceil(log2 m). 1 when ``step``
    is 0 (no refinement) or no interval holds a grid point.
    """
    speeds = sorted(canonical(u) for u in coarse_U)
    if step <= 0:
        return 1
    deepest = 0
    for low, high in zip(speeds, speeds[1:]):
        gaps = int(math.floor((high - low) / step - 0.5)) + 1  # interior grid points + 1
        if gaps >= 2:
            deepest = max(deepest, math.ceil(math.log2(gaps)))
    return 1 + deepest


#: Where the workflow writes what each run is computed with: one run configuration per
#: single run (RunConfig.dump), one manifest per batch (solver.parameters.dump_manifest).
CONFIG_DIR = "results/configs"


def _digest(text: str) -> str:
    return hashlib.sha1(text.encode()).hexdigest()


class Sweeps:
    """Every sweep of one merged workflow config (see the module docstring).

    Attributes hold the runs of each sweep (lists of :class:`Run`, sorted as the sweeps
    define them), their grids and settings; :attr:`batches` maps ``(aero, id)`` to the runs
    of a batch when runs share jobs (``batching``: runs_per_job > 1 or min_job_seconds > 0).
    """

    def __init__(self, config: Mapping, *, plan_dir: str | Path | None = None):
        self.base, self.wf = split_config(config)
        base = self.base
        self.base_flat = _flat(base.to_mapping())
        self.default_flat = _flat(solver_parameters.default_mapping())
        self.pitch0 = abs(base.initial_state.alpha)
        self.plunge0 = base.initial_state.h
        if self.pitch0 == 0:
            raise ConfigError("config key 'initial_state.alpha': 0 gives no branch; the sweeps start from "
                              "+-|initial_state.alpha|; valid: nonzero, [-1.5708, 1.5708] rad")
        self.gust0 = base.gust.amplitude
        self.k2_0 = base.parameters.k_alpha2
        sweeps = self.sweeps = self.wf["sweeps"]
        self._sweep_runs()
        self._checks()
        self.runs_per_job = int(self.wf["batching"]["runs_per_job"])
        self.min_job_seconds = float(self.wf["batching"]["min_job_seconds"])
        #: Whether runs share jobs (by count or by price, :meth:`_make_batches`).
        self.batching = self.runs_per_job > 1 or self.min_job_seconds > 0
        self.batch_of: dict[Run, str] = {}
        self.batches: dict[tuple[str, str], list[Run]] = {}
        self._named: dict[tuple[str, str], Run] = {}
        #: Lower-branch bifurcation runs made as the mirror image of their upper twin -> that twin
        #: (:meth:`mirror_source`; empty when sweeps.bifurcation.mirror_lower_branch is off or the
        #: runs are not symmetric, :attr:`mirror_off`).
        self.mirrored: dict[Run, Run] = {}
        #: The runs the refinement rounds add (:meth:`bifurcation_runs`), as the plans are read.
        self.refined: set[Run] = set()
        self.mirror_off = self._mirror_off()
        self._mirror(self.bifurcation_coarse)
        for run in self.static_runs:
            self._register(run)
        for run in self.mirrored.values():
            self._register(run)
        for run in self.wake_runs:
            self._named[("wake", run.name)] = run
        if self.batching:
            self._make_batches(self.simulated(dict.fromkeys(self.static_runs + list(self.mirrored.values()))))
        #: Every analysis setting the commands use: the schema's defaults, then the config's.
        self.analysis_effective = {**{key: node["default"] for key, node in
                                      _load_yaml(ANALYSIS_SCHEMA_FILE)["properties"].items()},
                                   **self.wf["analysis"]}
        self.sensitivity = sweeps.get("sensitivity", {"readings": "config/readings.yaml", "models": ["strip", "uvlm"]})
        if plan_dir is not None:
            # A job started on its own (a cluster job re-reads the Snakefile) finds the plans' runs
            # too: those of the rounds already planned, in order.
            plans = []
            for round_ in range(1, self.refine_rounds + 1):
                path = Path(plan_dir) / Path(self.plan_file(round_)).name
                if not path.is_file():
                    break
                plans.append(path)
            try:
                self.bifurcation_runs(plans)
            except (ValueError, KeyError, TypeError):  # an unreadable plan: its checkpoint reruns and rewrites it
                pass

    # -------------------------------------------------------------------------- the sweeps
    def aero(self, sweep: str) -> str:
        """The aerodynamic model of a sweep (its own `aero`, else the run configuration's)."""
        return self.sweeps[sweep].get("aero", self.base.aero)

    def upper(self, aero: str, U: float, t_end: float, *, gust: float | None = None,
              k_alpha2: float | None = None) -> Run:
        """A run on the upper branch (initial pitch +|initial_state.alpha|)."""
        return Run(aero, U, self.pitch0, self.plunge0, self.gust0 if gust is None else gust,
                   self.k2_0 if k_alpha2 is None else k_alpha2, t_end)

    def _sweep_runs(self) -> None:
        sweeps, upper = self.sweeps, self.upper
        bif = self.bifurcation = sweeps["bifurcation"]
        self.branches = [int(b) for b in bif["branches"]]
        self.bifurcation_U = grid_values(bif["U"], "sweeps.bifurcation.U")
        self.bifurcation_t_end = float(bif["t_end"])
        self.bifurcation_extended_t_end = float(bif["extended_t_end"])
        self.bifurcation_coarse = [Run(self.aero("bifurcation"), U, b * self.pitch0, self.plunge0, self.gust0,
                                       self.k2_0, self.bifurcation_t_end)
                                   for U in self.bifurcation_U for b in self.branches]
        #: Bisection rounds of the refinement (checkpoints plan_bifurcation round 1..N; see
        #: :func:`refinement_rounds`).
        self.refine_rounds = refinement_rounds(self.bifurcation_U, float(bif["refine_step"]))
        self.dynamics = [upper(self.aero("dynamics"), U, sweeps["dynamics"]["t_end"])
                         for U in grid_values(sweeps["dynamics"]["U"], "sweeps.dynamics.U")]
        self.twin_U = grid_values(sweeps["twins"]["U"], "sweeps.twins.U")
        self.lyapunov_U = sorted(set(grid_values(sweeps["lyapunov"]["U"], "sweeps.lyapunov.U")) | set(self.twin_U))
        self.twin_offset = float(sweeps["twins"]["plunge_offset"])
        self.twins = {U: self._twin_pair(U) for U in self.lyapunov_U}
        self.benettin = sweeps["lyapunov"]["benettin"]
        #: One Benettin estimate per speed of the Lyapunov sweep (upper branch, the twins' model).
        self.benettin_files = [f"results/analysis/lyapunov/benettin_U~{number_text(U)}.nc" for U in self.lyapunov_U]

        gust = self.gust = sweeps["gust"]
        self.gust_cases: dict[float, set] = {}  # U -> amplitudes of the paper's cases (without the 0 reference)
        for case in gust["cases"]:
            self.gust_cases.setdefault(canonical(case["U"]), set()).update(canonical(a) for a in case["amplitudes"])
        self.gust_map_U = grid_values(gust["jump_map"]["U"], "sweeps.gust.jump_map.U")
        self.gust_map_amplitudes = sorted({canonical(a) for a in gust["jump_map"]["amplitudes"]})
        points = {(U, a) for U, amps in self.gust_cases.items() for a in amps}
        points |= {(U, a) for U in self.gust_map_U for a in self.gust_map_amplitudes}
        points |= {(U, 0.0) for U, _ in list(points)}
        long_runs = gust["long_runs"]
        #: Speeds next to a bifurcation whose gust outcome runs go on to long_runs.t_end (R9, R10).
        self.gust_long_U = grid_values(long_runs["U"], "sweeps.gust.long_runs.U") if long_runs["U"] else []
        self.gust_long_t_end = float(long_runs["t_end"])

        def outcome_t_end(U: float) -> float:
            return self.gust_long_t_end if U in self.gust_long_U else float(gust["t_end"])

        #: The gust sweep's outcome runs (results/analysis/gust.nc): one per (U, amplitude).
        self.gust_runs = [upper(self.aero("gust"), U, outcome_t_end(U), gust=a) for U, a in sorted(points)]
        #: The runs Figs. 13-16 draw: each case and its reference, gust.t_end long. The same
        #: runs as the outcome runs except at the long-run speeds, where they are shorter ones.
        self.gust_case_runs = [upper(self.aero("gust"), U, gust["t_end"], gust=a) for U, a in sorted(points)
                               if U in self.gust_cases and (a == 0.0 or a in self.gust_cases[U])]

        stiff = self.stiffness = sweeps["stiffness"]
        self.stiffness_U = grid_values(stiff["U"], "sweeps.stiffness.U")
        self.stiffness_k = grid_values(stiff["k_alpha2"], "sweeps.stiffness.k_alpha2")
        self.stiffness_runs = [upper(self.aero("stiffness"), U, stiff["t_end"], k_alpha2=k)
                               for U in self.stiffness_U for k in self.stiffness_k]
        self._settle_stop_runs()

        self.equilibria_U = grid_values(sweeps["equilibria"]["U"], "sweeps.equilibria.U")
        self.period_doubling = sweeps["period_doubling"]
        #: One JSON per period-doubling entry (empty when the list is).
        self.period_doubling_files = [f"results/analysis/period_doubling/pd{i}.json"
                                      for i in range(len(self.period_doubling["orbits"]))]
        self.wake_runs = [upper("uvlm", U, sweeps["wake"]["t_end"])
                          for U in grid_values(sweeps["wake"]["U"], "sweeps.wake.U")]

        basins = self.basins = sweeps["basins"]
        self.basin_U = grid_values(basins["U"], "sweeps.basins.U")
        self.basin_alpha0 = grid_values(basins["alpha0"], "sweeps.basins.alpha0")
        self.basin_h0 = grid_values(basins["h0"], "sweeps.basins.h0")
        #: The basin sweep (`basins` target only): every speed x initial pitch x initial plunge,
        #: rates zero, stopped early once settled.
        self.basin_runs = [Run(self.aero("basins"), U, a0, h0, self.gust0, self.k2_0, float(basins["t_end"]),
                               settle=True)
                           for U in self.basin_U for a0 in self.basin_alpha0 for h0 in self.basin_h0]

        self.lifetimes = sweeps["lifetimes"]
        #: Speeds measured whatever the sweep found; the checkpoint plan_lifetimes adds the sweep's.
        self.lifetimes_also = grid_values(self.lifetimes["U"], "sweeps.lifetimes.U")

        #: Every run known before any job, each with the first sweep that needs it (batches
        #: are made per sweep, so that a change of one sweep does not regroup another's
        #: runs). The bifurcation refinement adds more runs after its checkpoint.
        self.sweep_of: dict[Run, str] = {}
        twins = [r for pair in self.twins.values() for r in pair]
        for sweep, runs in (("bifurcation", self.bifurcation_coarse), ("dynamics", self.dynamics),
                            ("twins", twins), ("gust", self.gust_runs + self.gust_case_runs),
                            ("stiffness", self.stiffness_runs), ("basins", self.basin_runs)):
            for run in runs:
                self.sweep_of.setdefault(run, sweep)
        self.static_runs = sorted(self.sweep_of)

    def _settle_stop_runs(self) -> None:
        """Mark the runs of the bifurcation, gust and stiffness sweeps that stop once settled
        (``sweeps.SWEEP.settle_stop``), all but :attr:`full_length_runs`: those a figure draws
        as a time history (Fig. 6: the upper coarse runs at figures.time_history_U; Fig. 11: the
        upper run at figures.decay_U; Figs. 13-16: the gust cases and their references; Fig. 17:
        the stiffness runs at figures.stiffness_history_U), the twins (their separation is the
        measurement) and the dynamics runs (Fig. 9). A run shared by two sweeps (a gust
        reference or a twin reference is a coarse bifurcation run) is one run, full length
        when any of them needs it. The refined runs follow the bifurcation sweep's setting
        (:meth:`bifurcation_runs`)."""
        figures = self.wf["figures"]
        history_U = {canonical(U) for U in figures["time_history_U"]} | {canonical(figures["decay_U"])}
        drawn = [r for r in self.bifurcation_coarse if r.U in history_U and r.branch == 1]
        drawn += self.gust_case_runs
        drawn += [r for r in self.stiffness_runs if r.U == canonical(figures["stiffness_history_U"])]
        #: Runs kept at their full length whatever the sweeps' settle_stop (as non-stopping runs).
        self.full_length_runs = frozenset(drawn)
        twins = [r for pair in self.twins.values() for r in pair]
        # One run per identity: it stops early only if every sweep that holds it lets it.
        stops: dict[Run, bool] = {}
        for sweep, runs in (("bifurcation", self.bifurcation_coarse), ("gust", self.gust_runs + self.gust_case_runs),
                            ("stiffness", self.stiffness_runs), ("twins", twins), ("dynamics", self.dynamics)):
            allowed = bool(self.sweeps[sweep].get("settle_stop", False))  # twins and dynamics: never
            for run in runs:
                stops[run] = stops.get(run, True) and allowed and run not in self.full_length_runs
        self.bifurcation_settle = bool(self.sweeps["bifurcation"]["settle_stop"])

        def marked(runs: list[Run]) -> list[Run]:
            return [r.with_(settle=True) if stops[r] else r for r in runs]

        self.bifurcation_coarse = marked(self.bifurcation_coarse)
        self.gust_runs = marked(self.gust_runs)
        self.gust_case_runs = marked(self.gust_case_runs)
        self.stiffness_runs = marked(self.stiffness_runs)

    def _mirror_off(self) -> str | None:
        """Why the lower branch is simulated rather than mirrored (None: it is mirrored)."""
        bif = self.sweeps["bifurcation"]
        if not bif.get("mirror_lower_branch", True):
            return "sweeps.bifurcation.mirror_lower_branch is false"
        state = self.base.initial_state
        if state.h != 0 or state.h_dot != 0 or state.alpha_dot != 0:
            return ("the branches start from (h, h_dot, +-alpha, alpha_dot) with a nonzero h, h_dot or alpha_dot "
                    "(initial_state), which are not each other's mirror image")
        aero = self.aero("bifurcation")
        return asymmetry(self.run_config(self.bifurcation_coarse[0]).parameters, aero, self.gust0)

    def _mirror(self, runs: Iterable[Run]) -> None:
        """Record the lower-branch runs among ``runs`` (one sweep's, or one refinement round's)
        as mirror images of their upper twins: the upper run among ``runs`` with the same speed,
        model, length and stiffness (whether or not it stops once settled: a full-length twin,
        one a figure draws, serves a settle-stopped lower run too), else that run made for it."""
        if self.mirror_off is not None:
            return
        runs = list(runs)
        upper = {(r.aero, r.U, r.t_end, r.k_alpha2, r.gust, r.alpha0, r.h0): r for r in runs if r.branch == 1}
        for run in runs:
            if self.is_mirror_image(run):
                image = run.with_(alpha0=-run.alpha0, h0=-run.h0)
                key = (image.aero, image.U, image.t_end, image.k_alpha2, image.gust, image.alpha0, image.h0)
                self.mirrored[run] = upper.get(key, image)

    def _both_branches(self, points: Iterable) -> list[tuple[float, int]]:
        """A plan's ``[U, branch]`` points, each on every swept branch when the lower branch is
        the mirror image of the upper: a point on either branch then costs one simulated run
        either way (the upper run, or the upper run the lower one mirrors), and the two branches
        keep the same speeds. Otherwise the points as planned. (The branches' regimes can be
        read differently from the same motion: the section is at pitch maxima, which a mirror
        image turns into minima; a record that has not settled can then be `period≥k` on one
        branch and `unsettled` on the other, so their plans differ.)"""
        points = [(float(U), int(branch)) for U, branch in points]
        if self.mirror_off is not None:
            return points
        return list(dict.fromkeys((U, b * sign) for U, b in points for sign in (1, -1) if b * sign in self.branches))

    def is_mirror_image(self, run: Run) -> bool:
        """Whether a run of the bifurcation sweep (coarse or refined) is made as a mirror image
        under this config: a lower-branch run without a gust, where mirroring is on."""
        return self.mirror_off is None and run.branch == -1 and run.gust == 0

    def mirror_source(self, run: Run) -> Run:
        """The upper-branch run whose mirror image ``run`` is (``ValueError`` if it is simulated)."""
        try:
            return self.mirrored[run]
        except KeyError:
            raise ValueError(f"{run.aero}/{run.name} is simulated, not a mirror image") from None

    def simulated(self, runs: Iterable[Run]) -> list[Run]:
        """``runs`` without the mirror images (the runs a simulation job makes)."""
        return [r for r in runs if r not in self.mirrored]

    def _twin_pair(self, U: float) -> tuple[Run, Run]:
        """(reference, twin) at U: the twin starts with its plunge larger by plunge_offset."""
        reference = self.upper(self.aero("twins"), U, self.sweeps["twins"]["t_end"])
        return reference, reference.with_(h0=self.plunge0 + self.twin_offset)

    def _checks(self) -> None:
        """What the schema cannot say: relations between keys."""
        if self.bifurcation_extended_t_end < self.bifurcation_t_end:
            raise ConfigError(f"config key 'sweeps.bifurcation.extended_t_end': {self.bifurcation_extended_t_end:g} "
                              f"is out of range; valid: >= sweeps.bifurcation.t_end = {self.bifurcation_t_end:g} s")
        gust_speeds = set(self.gust_cases) | set(self.gust_map_U)
        for U in self.gust_long_U:
            if U not in gust_speeds:
                raise ConfigError(f"config key 'sweeps.gust.long_runs.U': {U:g} m/s is not a speed of the gust "
                                  f"cases or the jump map; valid: one of {sorted(gust_speeds)} m s-1")
        if self.gust_long_t_end < float(self.gust["t_end"]):
            raise ConfigError(f"config key 'sweeps.gust.long_runs.t_end': {self.gust_long_t_end:g} is out of range; "
                              f"valid: >= sweeps.gust.t_end = {float(self.gust['t_end']):g} s")
        benettin = self.benettin
        if benettin["renormalisations"] < benettin["segments"]:
            raise ConfigError(f"config key 'sweeps.lyapunov.benettin.renormalisations': "
                              f"{benettin['renormalisations']} is below sweeps.lyapunov.benettin.segments = "
                              f"{benettin['segments']}; valid: >= segments")
        life = self.lifetimes
        if life["survivors"] > life["n_runs"]:
            raise ConfigError(f"config key 'sweeps.lifetimes.survivors': {life['survivors']} is above "
                              f"sweeps.lifetimes.n_runs = {life['n_runs']}; valid: 0 to n_runs")
        for i, entry in enumerate(self.period_doubling["orbits"]):
            if not entry["low"] < entry["high"]:
                raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{i}]': low {entry['low']:g} >= high "
                                  f"{entry['high']:g}; valid: low < high (m s-1)")
            if not all(entry["low"] < g < entry["high"] for g in entry.get("grid", [])):
                raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{i}].grid': {entry['grid']} leaves "
                                  f"(low, high); valid: speeds strictly between {entry['low']:g} and "
                                  f"{entry['high']:g} m s-1")
            if "continue_to" in entry and ("switch_at" in entry or int(entry.get("returns", 1)) != 1):
                raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{i}].continue_to': with "
                                  f"{'switch_at' if 'switch_at' in entry else 'returns ' + str(entry['returns'])}; "
                                  f"valid: only on a period-1 entry (returns 1, no switch_at)")
            if "switch_at" in entry and int(entry.get("returns", 1)) != 1:
                raise ConfigError(f"config key 'sweeps.period_doubling.orbits[{i}].returns': {entry['returns']} "
                                  f"with switch_at; valid: 1 (branch switching starts from the period-1 orbit)")
        life = self.lifetimes
        if not life["t0"] < life["horizon"]:
            raise ConfigError(f"config key 'sweeps.lifetimes.t0': {life['t0']:g} s is out of range; "
                              f"valid: [0, sweeps.lifetimes.horizon = {life['horizon']:g}) s")
        figures = self.wf["figures"]
        self._require(figures["time_history_U"], self.bifurcation_U, "figures.time_history_U", "sweeps.bifurcation.U")
        self._require([figures["decay_U"]], self.bifurcation_U, "figures.decay_U", "sweeps.bifurcation.U")
        self._require([figures["stiffness_history_U"]], self.stiffness_U, "figures.stiffness_history_U",
                      "sweeps.stiffness.U")
        if not figures["lco_U"][0] < figures["lco_U"][1]:
            raise ConfigError(f"config key 'figures.lco_U': {figures['lco_U']} must be [low, high] with low < high")

    @staticmethod
    def _require(values, grid, key: str, sweep: str) -> None:
        for v in values:
            if canonical(v) not in grid:
                raise ConfigError(f"config key '{key}': {v:g} m/s is not a point of {sweep}; valid: one of "
                                  + ", ".join(f"{u:g}" for u in grid))

    # -------------------------------------------------------------------------- configs
    def base_overrides(self, aero: str, gust: float) -> dict:
        """Run-configuration keys that differ from the schema defaults and matter to this run
        (lattice and wake only for the UVLM, strip only for the strip model, the gust section
        only with a gust), as ``{dotted key: value}``. A run file records its whole config,
        so a strip run stays the same file whatever the lattice settings."""
        out = {}
        for key, value in self.base_flat.items():
            if key in PER_RUN_KEYS or value == self.default_flat.get(key):
                continue
            section = key.split(".")[0]
            if section in MODEL_SECTIONS and section not in AERO_MODELS[aero].config_sections:
                continue
            if section == "gust" and gust == 0:
                continue
            out[key] = value
        return out

    def parameter_changes(self, aero: str) -> dict:
        """The run configuration's changes that matter to ``aero``, parameters only (no run keys)."""
        return {k: v for k, v in self.base_overrides(aero, 0.0).items()
                if k.split(".")[0] not in solver_parameters.RUN_KEYS}

    def run_config(self, run: Run) -> solver_parameters.RunConfig:
        """The full run configuration ``run`` is computed with: the schema defaults, the base
        configuration's changes that matter to it (:meth:`base_overrides`), and its own keys."""
        settings = self.base_overrides(run.aero, run.gust)
        settings.update({"U": run.U, "t_end": run.t_end, "aero": run.aero, "initial_state.alpha": run.alpha0,
                         "initial_state.h": run.h0, "gust.amplitude": run.gust, "k_alpha2": run.k_alpha2})
        if run.settle:
            settings["numerics.settle_stop"] = True
            if run.gust > 0:  # no stop before the gust has passed: settle_min_time after it, as after the start
                settings["numerics.settle_min_time"] = self.gust_settle_min_time(run.U)
        return solver_parameters.RunConfig.from_mapping(solver_parameters.parse_overrides(settings))

    def gust_settle_min_time(self, U: float) -> float:
        """Earliest early stop (s) of a gust run at ``U`` (m/s): the gust's front reaches the
        leading edge at gust.front_time and has passed the trailing edge (1 + wavelength_chords)
        chords later; the run may stop numerics.settle_min_time after that, as an ungusted run
        may after its start."""
        base = self.base
        passage = (1.0 + base.gust.wavelength_chords) * base.parameters.chord / U
        return canonical(base.gust.front_time + passage + base.parameters.numerics.settle_min_time)

    def config_mapping(self, runs: Iterable[Run]) -> dict:
        """``{name: full config mapping}`` of ``runs``: what a config file or manifest holds (and
        the rule's params, so that a changed configuration reruns the run)."""
        return {run.name: self.run_config(run).to_mapping() for run in runs}

    def run_steps(self, run: Run) -> int:
        """Time steps of a run: t_end / dt, dt = dt_factor c / (n_chord U)."""
        return int(run.t_end / self.base.parameters.time_step(run.U))

    def run_seconds(self, run: Run) -> float:
        """The price of a run (CPU s): its steps x :data:`SECONDS_PER_STEP` of its model. A run
        that stops once settled is priced at its full length, an upper bound."""
        return self.run_steps(run) * SECONDS_PER_STEP[run.aero]

    def runtime_minutes(self, runs: Iterable[Run]) -> int:
        """Scheduler runtime (min) for a job simulating ``runs``: :data:`RUNTIME_MARGIN` x their
        price + 5 min."""
        return int(math.ceil(RUNTIME_MARGIN * sum(self.run_seconds(r) for r in runs) / 60.0)) + 5

    def job_priority(self, runs: Iterable[Run]) -> int:
        """The scheduling priority of a job that simulates ``runs`` (or writes their
        configuration): :data:`BIFURCATION_PRIORITY` for the bifurcation sweep's runs, coarse or
        refined, else 0."""
        chain = any(self.sweep_of.get(r) == "bifurcation" or r in self.refined for r in runs)
        return BIFURCATION_PRIORITY if chain else 0

    def lifetimes_cost_run(self, U: float) -> Run:
        """A run as long as one speed's lifetimes at most (seed + n_runs x horizon + the survivors'
        Benettin), for the
        scheduler's runtime (:meth:`runtime_minutes`)."""
        life, benettin = self.lifetimes, self.benettin
        # each measured survivor: reference and twin through the Benettin window (10 alignment renormalisations)
        survivors = 2 * life["survivors"] * (10 + benettin["renormalisations"]) * benettin["interval"]
        return self.upper(self.aero("lifetimes"), U, life["seed_time"] + life["n_runs"] * life["horizon"] + survivors)

    # -------------------------------------------------------------------------- names and batches
    def _register(self, run: Run) -> None:
        self._named[(run.aero, run.name)] = run

    def run_named(self, folder: str, name: str) -> Run:
        """The run of the file ``results/runs/FOLDER/NAME.nc`` (``folder``: a model, or
        ``wake``), looked up, not parsed."""
        try:
            return self._named[(folder, name)]
        except KeyError:
            raise ValueError(f"{folder}/{name} is not a run of this workflow config") from None

    def batch(self, aero: str, ident: str) -> list[Run]:
        """The runs of batch ``ident`` of model ``aero``."""
        try:
            return self.batches[(aero, ident)]
        except KeyError:
            raise ValueError(f"{aero}/batch~{ident} is not a batch of this workflow config") from None

    def _make_batches(self, runs: Iterable[Run]) -> None:
        """Group runs of the same sweep, model and end time into batches, by count
        (``batching.runs_per_job`` > 1, :meth:`_cut_by_count`) or by price
        (``batching.min_job_seconds``, :meth:`_cut_by_price`). A batch's id is a hash of its
        members' names; a run in no batch is a job of its own."""
        groups: dict = {}
        for run in sorted(runs):
            groups.setdefault((self.sweep_of.get(run, "refinement"), run.aero, run.t_end), []).append(run)
        cut = self._cut_by_count if self.runs_per_job > 1 else self._cut_by_price
        for (_, aero, _), members in sorted(groups.items()):
            for batch in cut(members):
                ident = _digest("\n".join(r.name for r in batch))[:10]
                self.batches[(aero, ident)] = batch
                for r in batch:
                    self.batch_of[r] = ident

    def _cut_by_count(self, members: list[Run]) -> list[list[Run]]:
        """Batches of about runs_per_job runs: in sorted order, a batch ends after a run whose
        name's hash is 0 modulo runs_per_job (or at twice that size), so that adding or removing
        a grid point changes only the batch it falls in, not every batch after it."""
        batches, batch = [], []
        for i, run in enumerate(members):
            batch.append(run)
            if (i == len(members) - 1 or int(_digest(run.name), 16) % self.runs_per_job == 0
                    or len(batch) >= 2 * self.runs_per_job):
                batches.append(batch)
                batch = []
        return batches

    def _cut_by_price(self, members: list[Run]) -> list[list[Run]]:
        """Batches priced (:meth:`run_seconds`) at min_job_seconds or more; a run priced at that
        or more is no batch's (a job of its own).

        The cuts are content-defined and local. A run is a cut candidate when its name's hash,
        read as a fraction in [0, 1), is below its price over min_job_seconds, so candidates
        come about once per min_job_seconds of price whatever the runs' lengths. A chunk is the
        runs after one candidate up to the next; a batch ends after a chunk priced at
        min_job_seconds or more, so every batch is, and whether a batch ends there depends on
        that chunk alone. Runs after the last cut join the batch before them. A grid point added
        or removed therefore changes its own batch (its chunk's price, or two chunks made one
        or one made two): the batch keeps its cuts, splits in two, or, where a cut goes, merges
        with the next; the other batches keep their runs and ids.
        """
        floor = self.min_job_seconds
        batches: list[list[Run]] = []
        batch: list[Run] = []
        chunk_price = 0.0
        for run in members:
            price = self.run_seconds(run)
            if price >= floor:
                continue  # long enough to pay its own start-up
            batch.append(run)
            chunk_price += price
            if int(_digest(run.name), 16) / 16 ** 40 < price / floor:  # a candidate
                if chunk_price >= floor:
                    batches.append(batch)
                    batch = []
                chunk_price = 0.0
        if batch:
            if batches:
                batches[-1].extend(batch)
            else:
                batches.append(batch)  # the group's short runs together price below the floor
        return batches

    def _made_in_batch(self, run: Run) -> str | None:
        """The batch whose job writes ``run``'s file: its own, or for a mirror image its
        source's (the batch writes the image just after the source); None for a job of its own."""
        if run in self.mirrored:
            return self.batch_of.get(self.mirrored[run])
        return self.batch_of.get(run)

    def batch_mirrors(self, aero: str, ident: str) -> dict[str, str]:
        """``{image name: source name}``: the mirror images batch ``ident`` of model ``aero``
        writes (its manifest's ``mirrors``, :func:`solver.parameters.dump_manifest`)."""
        members = set(self.batch(aero, ident))
        return {image.name: source.name for image, source in sorted(self.mirrored.items()) if source in members}

    def run_file(self, run: Run) -> str:
        """The netCDF file of a run: in its batch's folder (a mirror image in its source's),
        else ``results/runs/AERO/`` (a mirror image of a run alone in ``AERO/mirror/``)."""
        batch = self._made_in_batch(run)
        if batch is not None:
            return f"results/runs/{run.aero}/batch~{batch}/{run.name}.nc"
        if run in self.mirrored:
            return f"results/runs/{run.aero}/mirror/{run.name}.nc"
        return f"results/runs/{run.aero}/{run.name}.nc"

    def run_target(self, run: Run) -> str:
        """What a consumer of the run depends on: its file, or the folder of the batch that
        writes it."""
        batch = self._made_in_batch(run)
        if batch is not None:
            return f"results/runs/{run.aero}/batch~{batch}"
        return self.run_file(run)

    @staticmethod
    def wake_file(run: Run, suffix: str = ".nc") -> str:
        return f"results/runs/wake/{run.name}{suffix}"

    # -------------------------------------------------------------------------- checkpoints
    def plan_file(self, round_: int) -> str:
        """The refinement plan of bisection round ``round_`` (1 .. :attr:`refine_rounds`)."""
        return f"{PLAN_DIR}/round~{round_}.json"

    def bifurcation_runs(self, plan_paths: Iterable[str | Path]) -> list[Run]:
        """The bifurcation sweep after the refinement rounds whose plans ``plan_paths`` name (in
        round order; :func:`analysis.paper.speeds.refinement_plan`): the coarse runs, those
        a plan extends replaced by their runs to extended_t_end, and each plan's refined points
        ``[U, branch]`` (at extended_t_end, stopped once settled when the sweep's settle_stop)."""
        runs = {(r.U, r.branch): r for r in self.bifurcation_coarse}
        aero = self.aero("bifurcation")
        for path in plan_paths:
            plan = json.loads(Path(path).read_text(encoding="utf-8"))
            for U, branch in self._both_branches(plan["extend"]):
                key = (canonical(U), int(branch))
                if key in runs:
                    runs[key] = runs[key].with_(t_end=self.bifurcation_extended_t_end)
            for U, branch in self._both_branches(plan["refine"]):
                runs.setdefault((canonical(U), int(branch)),
                                Run(aero, U, int(branch) * self.pitch0, self.plunge0, self.gust0, self.k2_0,
                                    self.bifurcation_extended_t_end, settle=self.bifurcation_settle))
            self._mirror(runs.values())
            for run in list(runs.values()) + list(self.mirrored.values()):
                self._register(run)
                if run not in self.sweep_of:
                    self.refined.add(run)
            if self.batching:
                # Each round's new runs are batched among themselves, whatever rounds this call
                # reads: the batches (and their ids) do not depend on the order of the calls.
                self._make_batches([r for r in self.simulated(dict.fromkeys([*runs.values(), *self.mirrored.values()]))
                                    if r not in self.batch_of])
        return [runs[k] for k in sorted(runs)]

    # -------------------------------------------------------------------------- the readings study
    def sensitivity_parts(self) -> list[str]:
        """One file per (reading, model) of the readings study. Only the names and models are
        read here, by a plain YAML read: importing analysis.paper.sensitivity (load_readings, which
        the jobs use to validate the file whole) costs about 2.3 s, at every parse."""
        readings = _load_yaml(self.sensitivity["readings"]) or {}
        return [f"results/analysis/sensitivity/{model}/{reading['name']}.nc"
                for reading in readings.get("readings", [])
                for model in reading.get("models", ["strip", "uvlm"])
                if model in self.sensitivity["models"]]
