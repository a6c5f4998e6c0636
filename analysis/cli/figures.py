"""``python -m analysis figure KIND ...`` and ``python -m analysis figures --jobs JOBS.json``:
the command line of the figures. It reads the files, builds each figure's typed options,
calls the figure function and writes the PNG and PDF (:func:`analysis.figures.style.save_figure`).

Kinds (paper figure in brackets): ``wake`` [3], ``polar`` [4], ``heave`` [5],
``time_histories`` [6], ``bifurcation`` [7], ``lco_amplitudes`` [8], ``dynamics`` [9],
``separation`` [10], ``decay`` [11], ``gust_response`` [13-16], ``stiffness_histories``
[17], ``stiffness_means`` [18], ``stiffness_amplitudes`` [19], and beyond the paper
``orbit_diagram``, ``lyapunov``, ``gust_jump_map``, the basin maps ``basins`` (one
speed) and ``basin_fractions``, ``lifetimes``, the survival of chaotic
transients, ``curves`` and ``bifurcation_diagram``, one model's static branches,
continued orbits and sweep in one diagram.

A jobs file (the workflow writes one per group of figures, so that a group pays for
importing the stack once) is a JSON list with one object per figure. Its keys are the
options of ``figure`` with ``-`` written ``_`` (``kind``, ``out``, ``runs``, ``U_range``,
``period_doubling``, ``label``, ``dpi``, ...), with JSON values of the option's type (a
file name, a list of file names, a number, a pair of numbers), and ``settings``, an object
of analysis settings (``{"transient": 5.0}``, :class:`analysis.settings.AnalysisSettings`).
Every job is checked before the first is drawn; an error names the file, the job and the key.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from solver.cli import output_path
from solver.io import existing_file, read_run

from ..figures import basins, bifurcation, chaos, curves, diagram, histories, lifetimes, stiffness, uvlm
from ..figures.style import FigureOptions, check_output, house_style, save_figure
from ..paper.evidence import (
    read_equilibria,
    read_lifetimes_table,
    read_lyapunov_table,
    read_period_doublings,
)
from ..response.summary import read_summary
from ..settings import AnalysisSettings
from ..wing.basins import read_basin_map

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["FIGURE_KINDS", "OPTIONS", "draw", "load_jobs", "register"]


# ----------------------------------------------------------------------------- options
@dataclass(frozen=True)
class Option:
    """One option of ``figure`` (``--`` + ``dest`` with ``_`` as ``-``) and key of a jobs file.
    ``value``: ``path``, ``paths`` (one or more), ``speed`` (m/s), ``speed_range`` (two, m/s),
    ``text`` or ``integer``."""

    dest: str
    value: str
    metavar: str | tuple[str, str]
    help: str

    @property
    def flag(self) -> str:
        return "--" + self.dest.replace("_", "-")


OPTIONS = (
    Option("runs", "paths", "RUN.nc", "run files (time histories, Fig. 9, gusts, ...)"),
    Option("pairs", "paths", "RUN.nc", "REFERENCE TWIN pairs of run files (Fig. 10)"),
    Option("states", "paths", "STATE.npz", "solver state files of UVLM runs (Fig. 3)"),
    Option("polar", "path", "POLAR.nc", "python -m solver polar output (Fig. 4)"),
    Option("bifurcation", "path", "BIFURCATION.nc", "summary over U and branch"),
    Option("dynamics", "path", "DYNAMICS.nc", "summary of the long runs (orbit diagram)"),
    Option("equilibria", "path", "EQUILIBRIA.nc", "equilibrium branches with stability"),
    Option("gust", "path", "GUST.nc", "summary over U and gust amplitude"),
    Option("stiffness", "path", "STIFFNESS.nc", "summary over U and k_alpha2"),
    Option("lyapunov", "path", "LYAPUNOV.nc", "python -m analysis lyapunov-table output"),
    Option("basins", "path", "BASINS.nc", "python -m analysis basins output (basin figures)"),
    Option("lifetimes", "path", "LIFETIMES.nc", "python -m analysis lifetimes output"),
    Option("lifetimes_table", "path", "LIFETIMES.nc",
           "python -m analysis lifetimes-table output: each speed's kind (orbit diagram, lyapunov)"),
    Option("period_doubling", "paths", "PD.json",
           "period-doubling speeds (python -m analysis floquet --system wing --pd) to mark"),
    Option("curves", "paths", "CURVE.nc", "python -m analysis curve outputs of one parameter (curves)"),
    Option("continued", "paths", "BRANCH.nc",
           "python -m analysis continue branches of the wing in U (bifurcation_diagram)"),
    Option("model", "text", "MODEL", "the aerodynamic model, uvlm or strip (bifurcation_diagram)"),
    Option("U", "speed", "U", "the speed in m/s (basins)"),
    Option("U_range", "speed_range", ("LOW", "HIGH"), "speed range in m/s (Fig. 8)"),
    Option("label", "text", "LABEL", "title prefix (default the paper's figure number)"),
    Option("dpi", "integer", "DPI", "PNG resolution (default 150)"),
)
#: ``--dpi``'s default (dots per inch).
DEFAULT_DPI = 150
_ARGPARSE = {"path": {}, "paths": {"nargs": "+"}, "speed": {"type": float}, "speed_range": {"nargs": 2, "type": float},
             "text": {}, "integer": {"type": int}}


def _figure_options(p: argparse.ArgumentParser, set_help: str) -> None:
    """The options of ``figure``."""
    p.add_argument("kind", choices=sorted(FIGURE_KINDS), help="which figure")
    p.add_argument("--out", type=output_path, required=True, metavar="FIG.png", help="PNG to write; the PDF goes beside it")
    for option in OPTIONS:
        p.add_argument(option.flag, dest=option.dest, metavar=option.metavar, help=option.help,
                       default=DEFAULT_DPI if option.dest == "dpi" else None, **_ARGPARSE[option.value])
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)


# ----------------------------------------------------------------------------- kinds
def _need(value, option: str, kind: str):
    if not value:
        raise ValueError(f"figure {kind!r} needs {option}")
    return value


def _label(a: argparse.Namespace) -> FigureOptions:
    return FigureOptions(label=a.label)


def _runs(a: argparse.Namespace, kind: str) -> list:
    return [read_run(p) for p in _need(a.runs, "--runs RUN.nc ...", kind)]


def _period_doublings(a: argparse.Namespace) -> list[dict]:
    return read_period_doublings(a.period_doubling)


def _lifetimes_table(a: argparse.Namespace):
    return read_lifetimes_table(a.lifetimes_table) if a.lifetimes_table else None


def _separation(a: argparse.Namespace, settings: AnalysisSettings) -> Figure:
    paths = _need(a.pairs, "--pairs REFERENCE TWIN [...]", "separation")
    if len(paths) % 2:
        raise ValueError(f"--pairs needs REFERENCE TWIN pairs; got {len(paths)} files")
    pairs = []
    for reference_path, twin_path in zip(paths[0::2], paths[1::2]):
        reference = read_run(reference_path)
        pairs.append((reference, read_run(twin_path, aero=reference.attrs.get("aero_model"))))
    return chaos.separation(pairs, _label(a))


def _summary(a: argparse.Namespace, kind: str):
    return read_summary(_need(a.bifurcation, "--bifurcation BIFURCATION.nc", kind))


#: Figure kind -> how the command draws it from the parsed options and the analysis settings.
FIGURE_KINDS: dict[str, Callable[[argparse.Namespace, AnalysisSettings], Figure]] = {
    "wake": lambda a, s: uvlm.wake(
        [uvlm.read_wake_snapshot(p) for p in _need(a.states, "--states STATE.npz ...", "wake")], _label(a)),
    "polar": lambda a, s: uvlm.polar(uvlm.read_polar(_need(a.polar, "--polar POLAR.nc", "polar")), _label(a)),
    "heave": lambda a, s: uvlm.heave(
        [uvlm.read_heave(p) for p in _need(a.runs, "--runs HEAVE.nc ...", "heave")], _label(a)),
    "time_histories": lambda a, s: histories.time_histories(_runs(a, "time_histories"), _label(a)),
    "bifurcation": lambda a, s: bifurcation.bifurcation(
        _summary(a, "bifurcation"), _label(a), equilibria=read_equilibria(a.equilibria) if a.equilibria else None,
        period_doublings=_period_doublings(a)),
    "lco_amplitudes": lambda a, s: bifurcation.lco_amplitudes(
        _summary(a, "lco_amplitudes"), bifurcation.LcoAmplitudeOptions(label=a.label, U_range=a.U_range),
        period_doublings=_period_doublings(a)),
    "dynamics": lambda a, s: chaos.dynamics(_runs(a, "dynamics"), chaos.DynamicsOptions(label=a.label, settings=s)),
    "separation": _separation,
    "decay": lambda a, s: histories.decay(_runs(a, "decay"), _label(a)),
    "gust_response": lambda a, s: histories.gust_response(_runs(a, "gust_response"), _label(a)),
    "stiffness_histories": lambda a, s: histories.stiffness_histories(_runs(a, "stiffness_histories"), _label(a)),
    "stiffness_means": lambda a, s: stiffness.stiffness_means(
        read_summary(_need(a.stiffness, "--stiffness STIFFNESS.nc", "stiffness_means"), "k_alpha2"), _label(a)),
    "stiffness_amplitudes": lambda a, s: stiffness.stiffness_amplitudes(
        read_summary(_need(a.stiffness, "--stiffness STIFFNESS.nc", "stiffness_amplitudes"), "k_alpha2"), _label(a)),
    "orbit_diagram": lambda a, s: bifurcation.orbit_diagram(
        _summary(a, "orbit_diagram"), _label(a), dynamics=read_summary(a.dynamics) if a.dynamics else None,
        period_doublings=_period_doublings(a), lifetimes=_lifetimes_table(a)),
    "lyapunov": lambda a, s: chaos.lyapunov(
        read_lyapunov_table(_need(a.lyapunov, "--lyapunov LYAPUNOV.nc", "lyapunov")), _label(a),
        lifetimes=_lifetimes_table(a)),
    "gust_jump_map": lambda a, s: bifurcation.gust_jump_map(
        read_summary(_need(a.gust, "--gust GUST.nc", "gust_jump_map"), "gust_amplitude"), _label(a)),
    "basins": lambda a, s: basins.basins(
        read_basin_map(_need(a.basins, "--basins BASINS.nc", "basins")), basins.BasinOptions(label=a.label, U=a.U)),
    "basin_fractions": lambda a, s: basins.basin_fractions(
        read_basin_map(_need(a.basins, "--basins BASINS.nc", "basin_fractions")), _label(a)),
    "lifetimes": lambda a, s: lifetimes.survival(
        lifetimes.read_survival(_need(a.lifetimes, "--lifetimes LIFETIMES.nc", "lifetimes")), _label(a)),
    "bifurcation_diagram": lambda a, s: diagram.bifurcation_diagram(
        _need(a.model, "--model uvlm|strip", "bifurcation_diagram"), _label(a),
        continued=[diagram.read_branch(p) for p in a.continued or ()],
        equilibria=read_equilibria(a.equilibria) if a.equilibria else None,
        summary=read_summary(a.bifurcation) if a.bifurcation else None, period_doublings=_period_doublings(a)),
    "curves": lambda a, s: curves.curves(curves.read_curves(_need(a.curves, "--curves CURVE.nc ...", "curves")),
                                         _label(a)),
}


def draw(args: argparse.Namespace, settings: AnalysisSettings) -> list[Path]:
    """Draw the figure ``args.kind`` from the options of ``figure`` (``args``) in the house
    style and write it; returns the PNG and PDF paths. ``--out`` and ``--dpi`` are checked
    before any file is read."""
    check_output(args.out, args.dpi)
    with house_style():
        return save_figure(FIGURE_KINDS[args.kind](args, settings), args.out, args.dpi)


# ----------------------------------------------------------------------------- jobs files
def _real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_VALID = {
    "path": (lambda v: isinstance(v, str) and v != "", "a file name (text)"),
    "paths": (lambda v: isinstance(v, list) and v != [] and all(isinstance(p, str) and p for p in v),
              "a non-empty list of file names"),
    "speed": (_real, "a number (m/s)"),
    "speed_range": (lambda v: isinstance(v, list) and len(v) == 2 and all(_real(x) for x in v),
                    "a list of two numbers [LOW, HIGH] (m/s)"),
    "text": (lambda v: isinstance(v, str), "text"),
    "integer": (lambda v: isinstance(v, int) and not isinstance(v, bool), "an integer"),
}


def _refuse(where: str, key: str, words: str, value: Any) -> None:
    """Bad input in a jobs file: a ``ValueError`` (the command's exit 2) naming the job and the key."""
    raise ValueError(f"{where}, key {key!r}: must be {words}, got {value!r}")


def _job(path: Path, i: int, job: Any) -> tuple[argparse.Namespace, AnalysisSettings]:
    """One job of a jobs file as the parsed options of ``figure`` and its settings."""
    where = f"jobs file {str(path)!r}, job {i}"
    if not isinstance(job, dict):
        _refuse(where, "(the job)", "an object of figure options", job)
    options = {o.dest: o for o in OPTIONS}
    valid = ["kind", "out", "settings", *options]
    unknown = sorted(set(job) - set(valid))
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r}; valid: {', '.join(valid)}")
    kind = job.get("kind")
    if kind not in FIGURE_KINDS:
        _refuse(where, "kind", "a figure kind, one of " + ", ".join(sorted(FIGURE_KINDS)), kind)
    where = f"{where} ({kind})"
    if not _VALID["path"][0](job.get("out")):
        _refuse(where, "out", "the PNG to write (a file name)", job.get("out"))
    try:
        out = output_path(job["out"])
    except argparse.ArgumentTypeError as err:
        raise ValueError(f"{where}, key 'out': {err}") from None
    values = {dest: None for dest in options} | {"dpi": DEFAULT_DPI, "kind": kind, "out": out, "set": None}
    for key, option in options.items():
        if key in job:
            check, words = _VALID[option.value]
            if not check(job[key]):
                _refuse(where, key, words, job[key])
            values[key] = job[key]
    settings = job.get("settings", {})
    if not isinstance(settings, dict):
        _refuse(where, "settings", "an object of analysis settings", settings)
    defaults = {f.name: f.default for f in dataclasses.fields(AnalysisSettings)}
    unknown = sorted(set(settings) - set(defaults))
    if unknown:
        raise ValueError(f"{where}, key 'settings.{unknown[0]}': not an analysis setting; valid: {', '.join(defaults)}")
    # a config may say `transient: 5`: a whole number for a real-valued setting is that real, as `--set` reads it
    settings = {k: float(v) if isinstance(defaults[k], float) and _real(v) else v for k, v in settings.items()}
    try:
        check_output(out, values["dpi"])
        return argparse.Namespace(**values), AnalysisSettings(**settings)
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None


def load_jobs(path: str | Path) -> list[tuple[argparse.Namespace, AnalysisSettings]]:
    """Read and check a jobs file (module docstring): every job's options and settings, as
    ``figure`` would parse them, before any figure is drawn."""
    path = existing_file(path, "jobs file", "a JSON list of figure jobs (python -m analysis figures)")
    try:
        jobs = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as err:
        raise ValueError(f"jobs file {str(path)!r} is not JSON: {err}") from None
    if not isinstance(jobs, list) or not jobs:
        raise ValueError(f"jobs file {str(path)!r} must hold a non-empty JSON list of figure jobs")
    return [_job(path, i, job) for i, job in enumerate(jobs)]


# ----------------------------------------------------------------------------- commands
def _wrote(paths: Sequence[Path]) -> None:
    print("wrote " + ", ".join(str(p) for p in paths), file=sys.stderr)


def register(sub, set_help: str, read_settings: Callable[[Sequence[str] | None], AnalysisSettings]) -> None:
    """Add ``figure`` and ``figures`` to ``python -m analysis``; ``read_settings`` turns the
    ``--set NAME=VALUE`` list into the analysis settings (the command line's one parser)."""

    def cmd_figure(args: argparse.Namespace) -> int:
        _wrote(draw(args, read_settings(args.set)))
        return 0

    def cmd_figures(args: argparse.Namespace) -> int:
        for options, settings in load_jobs(args.jobs):
            _wrote(draw(options, settings))
        return 0

    p = sub.add_parser("figure", help="draw one figure (PNG and PDF) from run files or aggregates",
                       description="Draw one figure of the workflow. " + __doc__.split("\n\n")[1].replace("\n", " "))
    _figure_options(p, set_help)
    p.set_defaults(func=cmd_figure)
    p = sub.add_parser("figures", help="draw several figures in one process (a JSON list of figure jobs)",
                       description="Draw several figures in one process. " + __doc__.split("\n\n")[2].replace("\n", " "))
    p.add_argument("--jobs", required=True, metavar="JOBS.json",
                   help="the figures: a JSON list of objects whose keys are figure's options, e.g. "
                        '[{"kind": "bifurcation", "bifurcation": "B.nc", "out": "F.png"}]')
    p.set_defaults(func=cmd_figures)
