"""Command-line entry points: ``python -m analysis <command> ...``.

Commands (``--help`` on each lists its options with units):

- ``summarise --runs A.nc B.nc ... --out S.nc``  many runs -> one summary over the sweep dims
- ``basins --runs A.nc B.nc ... --out B.nc``     basin-sweep runs -> attractor map over U x alpha0 x h0
- ``basins-table --basins B.nc --csv --md``      R2 and R8 in the light of the basin map
- ``classify RUN.nc``                             regime and numbers of one run, as JSON
- ``poincare RUN.nc --out P.nc``                  Poincare section points of one run
- ``spectrum RUN.nc --out F.nc``                  power spectrum of one run, lines in the attributes
- ``separation REF.nc TWIN.nc --out D.nc``        twin-run separation d(t) and its fitted exponent
- ``lyapunov --model lorenz|wing [--spectrum 3]`` Benettin's exponent (or the leading N) of a reference system or wing (JSON)
- ``lyapunov --system PKG.MODULE:FACTORY --interval T [--param NAME=VALUE] [--spectrum N]``: the same for a user's system
- ``lifetimes --U 22 --aero strip --out L.nc``    lifetimes of the wing's chaotic transients (analysis.wing.lifetimes)
- ``figure KIND --out FIG.png ...``               one workflow figure, PNG and PDF (analysis.cli.figures)
- ``figures --jobs JOBS.json``                    several figures in one process (the workflow's figure groups)
- ``plan-refinement``, ``lyapunov-table``, ``reproduce``   the workflow's sweep refinement, twin-separation
  table and reproduction table R1-R14 (analysis.cli.paper)
- ``equilibria``, ``stability``, ``floquet``       static branches and their stability, bifurcation
  speeds, periodic orbits and Floquet multipliers (analysis.cli.stability)

Analysis settings are changed with ``--set name=value`` (see ``analysis.settings``),
e.g. ``--set transient=5 --set k_max=32``. Bad input gives a one-line error and exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Sequence

import numpy as np

from solver.cli import output_path, run
from solver.io import json_safe, provenance, read_run, write_dataset, write_text

from ..dynamics.models import HenonMap, LogisticMap, LorenzFlow, VectorState
from ..dynamics.systems import build_system, load_factory
from ..figures.lifetimes import read_survival, survival
from ..figures.style import check_output, house_style, save_figure
from ..paper.basins import basin_rows
from ..paper.table import write_table
from ..response.chaos import (
    benettin_lyapunov,
    lyapunov_dataset,
    lyapunov_spectrum,
    run_separation,
    separation_exponent,
)
from ..response.poincare import poincare_section
from ..response.response import analyse_run
from ..response.summary import SWEEP_DIMS, summarise_runs
from ..response.transients import cut_transient
from ..settings import AnalysisSettings
from ..wing.basins import IC_AXES, basin_map, read_basin_map
from ..wing.chaos import ALIGNMENT as BENETTIN_ALIGNMENT
from ..wing.chaos import SPECTRUM_PERTURBATION, STRUCTURAL_DIMENSIONS, wing_lyapunov, wing_lyapunov_spectrum
from ..wing.lifetimes import wing_escape, wing_lifetimes
from . import continuation, curves, figures, paper, sensitivity, stability
from .continuation import parse_parameters
from .stability import wing_parameters


def _settings(pairs: Sequence[str] | None) -> AnalysisSettings:
    return AnalysisSettings.from_overrides(pairs)


def _attrs(settings: AnalysisSettings, **extra: Any) -> dict:
    return provenance(parameters={"analysis": settings.as_dict(), **extra})


def cmd_summarise(args: argparse.Namespace) -> int:
    settings = _settings(args.set)
    summary = summarise_runs(args.runs, settings, dims=args.dims, parallel=args.parallel)  # provenance included
    write_dataset(summary, args.out)
    print(f"wrote {args.out}: {dict(summary.sizes)}", file=sys.stderr)
    return 0


def cmd_basins(args: argparse.Namespace) -> int:
    axes = [next((k for k, v in IC_AXES.items() if v[0] == name), name) for name in args.axes]
    basins = basin_map(args.runs, _settings(args.set), axes=axes, match_tol=args.match_tol)
    write_dataset(basins, args.out)
    counts = {float(U): int((basins["attractor_label"].sel(U=U) != "").sum()) for U in basins["U"].values}
    print(f"wrote {args.out}: {dict(basins.sizes)}; attractors per speed {counts}", file=sys.stderr)
    return 0


def cmd_basins_table(args: argparse.Namespace) -> int:
    basins = read_basin_map(args.basins)
    rows = basin_rows(basins)
    header = ("R2 and R8 of Ghommem et al. (2012) in the light of the basin maps "
              f"({args.basins}; `python -m analysis basins-table`, the workflow's `basins` target).")
    write_table(rows, args.csv, args.md, header=header)
    print(f"wrote {args.csv} and {args.md}: {len(rows)} rows", file=sys.stderr)
    return 0


def cmd_classify(args: argparse.Namespace) -> int:
    settings = _settings(args.set)
    result = analyse_run(read_run(args.run), settings)
    text = json.dumps(json_safe({"run": args.run, **result.as_dict()}), indent=2, ensure_ascii=False)
    if args.json:
        write_text(args.json, text + "\n")
    print(text)
    return 0


def cmd_poincare(args: argparse.Namespace) -> int:
    settings = _settings(args.set)
    record = cut_transient(read_run(args.run), settings.transient)
    section = poincare_section(record, variable=settings.section_variable, direction=settings.section_direction,
                               level=settings.section_level, state=settings.section_state)
    section.attrs.update(_attrs(settings, run=args.run))
    write_dataset(section, args.out)
    print(f"wrote {args.out}: {section.sizes['crossing']} crossings", file=sys.stderr)
    return 0


def cmd_spectrum(args: argparse.Namespace) -> int:
    settings = _settings(args.set)
    result = analyse_run(read_run(args.run), settings)
    if result.spectrum is None:
        raise ValueError(f"no spectrum for a run whose regime is {result.classification.regime!r} "
                         f"({result.classification.reason})")
    spectrum = result.spectrum.copy()
    lines = result.spectral
    spectrum.attrs.update(_attrs(settings, run=args.run))
    spectrum.attrs.update({
        "regime": result.classification.regime,
        "dominant_frequency": lines.dominant_frequency,
        "dominant_amplitude": lines.dominant_amplitude,
        "resolved": int(lines.resolved),
        "resolution_message": lines.message,
        **{f"level_{k.replace('/', '_over_')}_dB": v for k, v in lines.levels.items()},
    })
    write_dataset(spectrum, args.out)
    print(f"wrote {args.out}: f0 = {lines.dominant_frequency:.6g} Hz; {lines.message}", file=sys.stderr)
    return 0


def cmd_separation(args: argparse.Namespace) -> int:
    reference = read_run(args.reference)
    twin = read_run(args.twin, aero=reference.attrs.get("aero_model"))  # a twin differs in its initial state only
    distance = run_separation(reference, twin, args.variables, args.weights)
    fit = separation_exponent(distance)
    out = distance.to_dataset()
    out.attrs.update(provenance(parameters={"reference": args.reference, "twin": args.twin,
                                            "variables": list(args.variables)}))
    out.attrs.update({"exponent": fit.exponent, "exponent_uncertainty": fit.uncertainty,
                      "fit_t_start": fit.t_start, "fit_t_end": fit.t_end, "fit_r_squared": fit.r_squared,
                      "fit_note": fit.reason or "least-squares slope of ln d over the automatic linear region"})
    write_dataset(out, args.out)
    print(f"wrote {args.out}: exponent {fit.exponent:.4g} +- {fit.uncertainty:.2g} 1/s "
          f"over [{fit.t_start:.4g}, {fit.t_end:.4g}] s {fit.reason}", file=sys.stderr)
    return 0


#: Reference systems: constructor, start, Benettin's interval, transient, and the spectrum's
#: interval (shorter: the weakest tangent column must stay above round-off, which
#: lyapunov_spectrum checks; Lorenz allows at most ~0.65, Henon ~4).
_MODELS = {
    "lorenz": (lambda: LorenzFlow(), (1.0, 1.0, 1.0), 1.0, 20.0, 0.1),
    "henon": (lambda: HenonMap(), (0.1, 0.1), 10, 100, 1),
    "logistic": (lambda: LogisticMap(), (0.3,), 1, 100, 1),
}


def _check_lyapunov_counts(args: argparse.Namespace) -> None:
    """--n, --interval and --perturbation: a given 0 is refused, not read as "the default"."""
    if args.segments < 2:
        raise ValueError(f"--segments must be an integer >= 2, got {args.segments}")
    if args.n is not None and args.n < args.segments:
        raise ValueError(f"--n must be an integer >= --segments ({args.segments}), got {args.n}")
    for option, value in (("--interval", args.interval), ("--perturbation", args.perturbation)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValueError(f"{option} must be a finite number > 0, got {value}")
    if args.spectrum is None or args.system is not None:
        return
    if args.model == "wing" and args.out:
        raise ValueError("--out is for the wing's Benettin exponent; --spectrum writes JSON only")
    dimensions = STRUCTURAL_DIMENSIONS if args.model == "wing" else len(_MODELS[args.model][1])
    if not 1 <= args.spectrum <= dimensions:
        raise ValueError(f"--spectrum must be an integer in [1, {dimensions}] (the dimensions of the "
                         f"{args.model} state{' the structural norm sees' if args.model == 'wing' else ''}), "
                         f"got {args.spectrum}")


def cmd_lyapunov(args: argparse.Namespace) -> int:
    if (args.model is None) == (args.system is None):
        raise ValueError("give one of --model (a built-in system) and --system PKG.MODULE:FACTORY")
    _check_lyapunov_counts(args)
    if args.system is not None:
        return _lyapunov_system(args)
    if args.model == "wing":
        return _lyapunov_wing(args)
    if args.U is not None or args.out or args.param or args.transient is not None or args.initial_state:
        raise ValueError("--U, --out, --param, --transient and --initial-state are for --model wing only")
    make, initial, interval, transient, spectrum_interval = _MODELS[args.model]
    if args.interval is not None:
        interval = spectrum_interval = args.interval
    return _print_lyapunov(make(), VectorState(0.0, initial), args, {"model": args.model},
                           interval=spectrum_interval if args.spectrum is not None else interval, transient=transient)


def _lyapunov_system(args: argparse.Namespace) -> int:
    """Benettin's exponent (or the --spectrum N leading ones) of a user's system: the factory
    of --system called with the --param NAME=VALUE floats, as the continue command calls it.
    A user's system has no known time scale, so --interval is required."""
    if args.U is not None or args.out or args.initial_state:
        raise ValueError("--U, --out and --initial-state are for --model wing; give a user's system its "
                         "parameters with --param NAME=VALUE")
    if args.interval is None:
        raise ValueError("--system needs --interval: the time (or iterations) between renormalisations, "
                         "a fraction of the system's shortest oscillation period")
    transient = 0.0 if args.transient is None else args.transient
    if not (math.isfinite(transient) and transient >= 0):
        raise ValueError(f"--transient must be a finite time >= 0, got {transient}")
    dynamics, state = build_system(load_factory(args.system), parse_parameters(args.param), args.system)
    if args.spectrum is not None:
        dimensions = state.vector().size
        if not 1 <= args.spectrum <= dimensions:
            raise ValueError(f"--spectrum must be an integer in [1, {dimensions}] (the dimensions of "
                             f"{args.system}'s state), got {args.spectrum}")
    return _print_lyapunov(dynamics, state, args, {"system": args.system}, interval=args.interval,
                           transient=transient)


def _print_lyapunov(dynamics, state, args: argparse.Namespace, label: dict, *, interval: float,
                    transient: float) -> int:
    """Benettin's exponent, or with --spectrum N the N leading exponents, of a reference or a
    user's system, printed as JSON under ``label``."""
    n = 2000 if args.n is None else args.n
    if args.spectrum is None:
        result = benettin_lyapunov(dynamics, state, renormalisation_interval=interval, n_renormalisations=n,
                                   perturbation=1e-8 if args.perturbation is None else args.perturbation,
                                   transient=transient, n_segments=args.segments)
    else:
        try:
            result = lyapunov_spectrum(dynamics, state, args.spectrum, renormalisation_interval=interval,
                                       n_renormalisations=n, perturbation=args.perturbation,
                                       transient=transient, n_segments=args.segments)
        except ValueError as err:  # the message names the function's arguments: name the options instead
            message = str(err).replace("renormalisation_interval", "--interval")
            raise ValueError(message.replace("perturbation", "--perturbation")) from err
    print(json.dumps(json_safe({**label, **result.as_dict()}), indent=2))
    return 0


def _lyapunov_wing(args: argparse.Namespace) -> int:
    """Benettin's exponent of the coupled wing at --U, as JSON and (--out) a one-speed netCDF
    that ``lyapunov-table --benettin`` gathers."""
    if args.U is None:
        raise ValueError("--model wing needs --U (m/s)")
    params = wing_parameters(args.param)
    transient = 5.0 if args.transient is None else args.transient
    interval = 0.1 if args.interval is None else args.interval
    if args.spectrum is not None:
        try:
            spectrum = wing_lyapunov_spectrum(
                params, args.U, args.spectrum, aero=args.aero, initial_state=args.initial_state, transient=transient,
                interval=interval, n_renormalisations=150 if args.n is None else args.n,
                perturbation=SPECTRUM_PERTURBATION if args.perturbation is None else args.perturbation,
                n_segments=args.segments)
        except ValueError as err:  # the message names the function's arguments: name the options instead
            message = str(err).replace("n_exponents", "--spectrum").replace("interval =", "--interval =")
            raise ValueError(message.replace("perturbation", "--perturbation")) from err
        print(json.dumps(json_safe({"model": "wing", "aero": args.aero, "U": args.U, **spectrum.as_dict()}),
                         indent=2))
        return 0
    offset = 1e-6 if args.perturbation is None else args.perturbation
    estimate = wing_lyapunov(params, args.U, aero=args.aero, initial_state=args.initial_state,
                             transient=transient, interval=interval,
                             n_renormalisations=150 if args.n is None else args.n, plunge_offset=offset,
                             n_segments=args.segments, alignment=BENETTIN_ALIGNMENT)
    # Was the reference still aperiodic through the window? The same start, run with the
    # early stop to the window's end: an exponent of a transient says so.
    window_end = transient + (BENETTIN_ALIGNMENT + estimate.n_renormalisations) * estimate.renormalisation_interval
    escape = wing_escape(params, args.U, aero=args.aero, initial_state=args.initial_state, t_end=window_end)
    survived = {"window": [transient, window_end], "aperiodic_through_window": not escape.escaped,
                "note": (f"measured on a trajectory still aperiodic through [{transient:g}, {window_end:g}] s"
                         if not escape.escaped else
                         f"the trajectory settled inside the window ({escape.words()}): the exponent is not "
                         "that of an aperiodic set alone")}
    if args.out:
        ds = lyapunov_dataset([(args.U, estimate)], transient=transient, plunge_offset=offset)
        # a variable over U, so that lyapunov-table's concatenation keeps it per speed
        ds["benettin_aperiodic_through_window"] = ("U", np.array([int(survived["aperiodic_through_window"])], np.int8), {
            "units": "1", "long_name": "1: the trajectory was still aperiodic through the measurement window; 0: it "
                                       "settled on a fixed point or periodic orbit inside it",
            "window_end": window_end})
        ds.attrs.update(aero_model=args.aero, benettin_window_note=survived["note"],
                        **provenance(parameters={"aero": args.aero, "U": args.U, **params.to_mapping(),
                                                 "initial_state": args.initial_state, "benettin": estimate.as_dict()}))
        write_dataset(ds, args.out)
    print(json.dumps(json_safe({"model": "wing", "aero": args.aero, "U": args.U, **estimate.as_dict(), **survived}),
                     indent=2))
    return 0


#: Resolution (dots per inch) of the lifetimes command's figure.
_LIFETIMES_DPI = 150


def cmd_lifetimes(args: argparse.Namespace) -> int:
    if args.figure:
        check_output(args.figure, _LIFETIMES_DPI)  # before the runs
    ds = wing_lifetimes(wing_parameters(args.param), args.U, aero=args.aero, n_runs=args.n, horizon=args.horizon, t0=args.t0,
                        seed_time=args.seed_time, spread=args.spread, initial_state=args.initial_state,
                        seed=args.seed, settings=_settings(args.set), survivors=args.survivors,
                        interval=args.interval, renormalisations=args.renormalisations, segments=args.segments,
                        plunge_offset=args.plunge_offset,
                        log=None if args.quiet else lambda line: print(line, file=sys.stderr))
    write_dataset(ds, args.out)
    print(f"wrote {args.out}: {ds.attrs['fit']}", file=sys.stderr)
    if args.figure:
        with house_style():
            save_figure(survival(read_survival(args.out)), args.figure, _LIFETIMES_DPI)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``python -m analysis`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="python -m analysis",
        description="Response analysis of coupled-wing runs: regimes, LCO peaks, spectra, Poincare sections, "
        "chaos diagnostics. SI units: s, m, rad, Hz.")
    parser.add_argument("--threads", metavar="N", type=int, default=1,
                        help="numba threads of the solver's kernels in the commands that run it (floquet, lyapunov, "
                        "lifetimes, equilibria, stability, basins; default 1, as python -m solver simulate: the "
                        "workflow runs one job per core, and oversubscribed parallel kernels are slower)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    set_help = "change an analysis setting, e.g. transient=5 (s), k_max=32; repeatable"

    _register_run_commands(sub, set_help)
    _register_chaos_commands(sub, set_help)

    # The workflow's figures (figure, figures; matplotlib is imported only when one is drawn)
    # and reproduction table: plan-refinement, lyapunov-table, reproduce.
    figures.register(sub, set_help, _settings)
    paper.register(sub, set_help)

    # Equilibria, stability and periodic orbits: equilibria, stability, floquet.
    stability.register(sub)
    continuation.register(sub)
    curves.register(sub)  # two-parameter curves: curve, curve-points

    # The readings study: sensitivity-reading, sensitivity.
    sensitivity.register(sub)
    return parser


def _register_run_commands(sub: argparse._SubParsersAction, set_help: str) -> None:
    """The commands on run files: summarise, basins, basins-table, classify, poincare, spectrum."""
    p = sub.add_parser("summarise", aliases=["summarize"], help="many run files -> one summary dataset")
    p.add_argument("--runs", nargs="+", required=True, metavar="RUN.nc", help="run files (netCDF)")
    p.add_argument("--out", type=output_path, required=True, metavar="SUMMARY.nc", help="summary file to write (atomic)")
    p.add_argument("--dims", nargs="+", choices=SWEEP_DIMS, default=None,
                   help="sweep dimensions (default U plus those that vary)")
    p.add_argument("--parallel", action="store_true", help="open and reduce the runs in parallel (dask)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_summarise)

    p = sub.add_parser("basins", help="basin-sweep run files -> attractor labels over U and the initial conditions")
    p.add_argument("--runs", nargs="+", required=True, metavar="RUN.nc", help="run files (netCDF)")
    p.add_argument("--out", type=output_path, required=True, metavar="BASINS.nc", help="basin map to write (atomic)")
    p.add_argument("--axes", nargs="+", default=["alpha0", "h0"],
                   choices=["alpha0", "h0", "alpha_dot0", "h_dot0"],
                   help="initial-condition dims of the grid (default alpha0 h0)")
    p.add_argument("--match-tol", type=float, default=0.02,
                   help="same attractor when section points agree within this fraction of the range (default 0.02)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_basins)

    p = sub.add_parser("basins-table", help="rows R2 and R8 of the reproduction table from a basin map (CSV, Markdown)")
    p.add_argument("--basins", required=True, metavar="BASINS.nc")
    p.add_argument("--csv", type=output_path, required=True, metavar="TABLE.csv")
    p.add_argument("--md", type=output_path, required=True, metavar="TABLE.md")
    p.set_defaults(func=cmd_basins_table)

    p = sub.add_parser("classify", help="regime and numbers of one run, printed as JSON")
    p.add_argument("run", metavar="RUN.nc")
    p.add_argument("--json", type=output_path, metavar="OUT.json", help="also write the JSON here")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_classify)

    p = sub.add_parser("poincare", help="Poincare section points of one run (after the transient cut)")
    p.add_argument("run", metavar="RUN.nc")
    p.add_argument("--out", type=output_path, required=True, metavar="SECTION.nc")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_poincare)

    p = sub.add_parser("spectrum", help="power spectrum of one run's pitch; lines (Hz, dB) in the attributes")
    p.add_argument("run", metavar="RUN.nc")
    p.add_argument("--out", type=output_path, required=True, metavar="SPECTRUM.nc")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_spectrum)


def _register_chaos_commands(sub: argparse._SubParsersAction, set_help: str) -> None:
    """The chaos diagnostics: separation, lyapunov (Benettin), lifetimes of chaotic transients."""
    p = sub.add_parser("separation", help="separation d(t) of two runs from nearby initial states, fitted exponent (1/s)")
    p.add_argument("reference", metavar="REF.nc")
    p.add_argument("twin", metavar="TWIN.nc")
    p.add_argument("--out", type=output_path, required=True, metavar="SEPARATION.nc")
    p.add_argument("--variables", nargs="+", default=["h", "h_dot", "alpha", "alpha_dot"],
                   help="state variables in the distance (default h h_dot alpha alpha_dot)")
    p.add_argument("--weights", nargs="+", type=float, default=None,
                   help="one weight per variable, 1/unit (default 1)")
    p.set_defaults(func=cmd_separation)

    p = sub.add_parser("lyapunov", help="Benettin's largest Lyapunov exponent of a reference system or of the wing (JSON)")
    p.add_argument("--model", choices=sorted(_MODELS) + ["wing"], default=None, help="a built-in system")
    p.add_argument("--system", default=None, metavar="PKG.MODULE:FACTORY",
                   help="a user's system, as for the continue command: FACTORY(dict of --param NAME=VALUE floats) "
                        "returns (dynamics, initial_state); needs --interval")
    p.add_argument("--n", type=int, default=None, help="renormalisations averaged (default 2000; the wing 150)")
    p.add_argument("--interval", type=float, default=None,
                   help="time (or iterations) between renormalisations (default: 1 Lorenz, 10 Henon, 1 logistic, "
                        "0.1 s the wing)")
    p.add_argument("--perturbation", type=float, default=None,
                   help="initial separation (default 1e-8; the wing: plunge offset in m, default 1e-6)")
    p.add_argument("--segments", type=int, default=10, help="segments for the s.d. (default 10)")
    p.add_argument("--spectrum", type=int, default=None, metavar="N",
                   help="the N leading exponents by QR of finite-difference tangent vectors, their sum and the "
                        "Kaplan-Yorke dimension, instead of Benettin's one (default interval 0.1 Lorenz, 1 Henon "
                        "and logistic, 0.1 s the wing; --perturbation default sqrt(eps) x the state's size, the "
                        "wing 1e-6 in the structural norm; the wing: N <= 4, the structural components)")
    p.add_argument("--U", type=float, default=None, help="the wing: speed (m/s)")
    p.add_argument("--aero", choices=["uvlm", "strip"], default="uvlm", help="the wing: aerodynamic model")
    p.add_argument("--transient", type=float, default=None, help="the wing: time marched first (s, default 5)")
    p.add_argument("--initial-state", type=float, nargs=4, default=None, metavar=("H", "H_DOT", "ALPHA", "ALPHA_DOT"),
                   help="the wing: initial state in m, m/s, rad, rad/s (default: the config's default)")
    p.add_argument("--param", action="append", metavar="KEY=VALUE",
                   help="the wing: parameter change (dotted config keys); --system: a named float parameter; "
                        "repeatable")
    p.add_argument("--out", type=output_path, metavar="LYAPUNOV_U.nc", help="the wing: also write a one-speed netCDF (atomic)")
    p.set_defaults(func=cmd_lyapunov)

    p = sub.add_parser("lifetimes", help="lifetimes of the wing's chaotic transients: N runs from the aperiodic "
                       "set, escape times, survival and its exponential fit (netCDF, figure)")
    p.add_argument("--U", type=float, required=True, help="speed (m/s)")
    p.add_argument("--aero", choices=["uvlm", "strip"], default="strip", help="aerodynamic model (default strip)")
    p.add_argument("--n", type=int, default=32, help="runs (default 32)")
    p.add_argument("--horizon", type=float, default=100.0, help="longest run after the start (s, default 100)")
    p.add_argument("--t0", type=float, default=5.0, help="escapes before this time are not fitted (s, default 5)")
    p.add_argument("--seed-time", type=float, default=10.0,
                   help="time the seed run marches onto the aperiodic set (s, default 10)")
    p.add_argument("--spread", type=float, default=1e-3, help="largest plunge offset of a start (m, default 1e-3)")
    p.add_argument("--seed", type=int, default=0, help="seed of the offsets (default 0)")
    p.add_argument("--initial-state", type=float, nargs=4, default=None, metavar=("H", "H_DOT", "ALPHA", "ALPHA_DOT"),
                   help="the seed run's initial state in m, m/s, rad, rad/s (default: the config's)")
    p.add_argument("--survivors", type=int, default=0,
                   help="also measure Benettin's exponent on the first K runs still aperiodic through its window "
                        "(default 0: off)")
    p.add_argument("--interval", type=float, default=0.1, help="the survivors' Benettin: s between renormalisations "
                   "(default 0.1)")
    p.add_argument("--renormalisations", type=int, default=100,
                   help="the survivors' Benettin: renormalisations averaged (default 100; the window is "
                        f"({BENETTIN_ALIGNMENT} + this) x interval)")
    p.add_argument("--segments", type=int, default=10, help="the survivors' Benettin: segments for the s.d. (default 10)")
    p.add_argument("--plunge-offset", type=float, default=1e-6,
                   help="the survivors' Benettin: the twin's plunge offset (m, default 1e-6)")
    p.add_argument("--param", action="append", metavar="KEY=VALUE", help="parameter change (dotted config keys)")
    p.add_argument("--out", type=output_path, required=True, metavar="LIFETIMES.nc", help="dataset to write (atomic)")
    p.add_argument("--figure", type=output_path, metavar="FIG.png", help="also draw survival against time (PNG and PDF)")
    p.add_argument("--quiet", action="store_true", help="no line per run on stderr")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help)
    p.set_defaults(func=cmd_lifetimes)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (2 for bad input)."""
    return run(build_parser(), argv)

