"""``python -m analysis sensitivity-reading`` and ``sensitivity``: the readings study
(:mod:`analysis.paper.sensitivity`), one reading of one model per job, then the study's
dataset, table and figure."""

from __future__ import annotations

import argparse
import math

from solver.cli import output_path
from solver.io import write_dataset, write_text

from ..paper.sensitivity import (
    DOUBLING_TABLE_HEADING,
    DOUBLING_TOL,
    collect,
    doubling_table_markdown,
    draw,
    load_readings,
    reading_dataset,
    table_markdown,
)
from .stability import log_progress


def cmd_reading(args: argparse.Namespace) -> int:
    """``sensitivity-reading``: one reading of one model -> netCDF."""
    study = load_readings(args.readings)
    reading = study.reading(args.reading)
    if not (math.isfinite(args.tol) and args.tol > 0):
        raise ValueError(f"--tol must be a speed > 0 m/s, got {args.tol!r}")
    if args.doubling_tol is not None and not (math.isfinite(args.doubling_tol) and args.doubling_tol > 0):
        raise ValueError(f"--doubling-tol must be a speed > 0 m/s, got {args.doubling_tol!r}")
    ds = reading_dataset(reading, args.aero, study, tol=args.tol,
                         doubling_tol=None if args.no_doubling else args.doubling_tol, log=log_progress)
    write_dataset(ds, args.out)
    log_progress(f"wrote {args.out}: U_s = {float(ds.divergence_speed):.4g}, U_H = {float(ds.hopf_speed):.4g} m/s "
                 f"at {float(ds.hopf_frequency):.4g} Hz, U_R = {float(ds.restabilisation_speed):.4g} m/s, "
                 f"U_PD = {float(ds.period_doubling_speed):.4g} m/s, D = {float(ds.period_doubling_depression):.4g}")
    return 0


def cmd_study(args: argparse.Namespace) -> int:
    """``sensitivity``: stack one-reading datasets, write the study's dataset, table and figure."""
    ds = collect(args.datasets)
    write_dataset(ds, args.out)
    if args.table:
        write_text(args.table, table_markdown(ds) + "\n" + DOUBLING_TABLE_HEADING + doubling_table_markdown(ds))
    if args.figure:
        draw(ds, args.figure)
    log_progress(f"wrote {args.out}: {dict(ds.sizes)}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``sensitivity-reading`` and ``sensitivity`` to ``python -m analysis``."""
    p = sub.add_parser("sensitivity-reading", help="one reading of the paper's unstated choices: calibrated x_ea, "
                                                   "U_s, U_H, f_H, U_R, the static points, the first period "
                                                   "doubling and the orbit's depression there -> netCDF")
    p.add_argument("--readings", default="config/readings.yaml", help="readings file (default config/readings.yaml)")
    p.add_argument("--reading", required=True, help="name of the reading in the file")
    p.add_argument("--aero", choices=("uvlm", "strip"), default="uvlm")
    p.add_argument("--tol", type=float, default=0.01, help="bracket width of every located speed (m/s, default 0.01)")
    p.add_argument("--doubling-tol", dest="doubling_tol", type=float, default=DOUBLING_TOL,
                   help=f"bracket width of the first period doubling (m/s, default {DOUBLING_TOL:g})")
    p.add_argument("--no-doubling", dest="no_doubling", action="store_true",
                   help="skip the first period doubling (its outcome is then not_computed)")
    p.add_argument("--out", type=output_path, required=True, metavar="READING.nc")
    p.set_defaults(func=cmd_reading)

    p = sub.add_parser("sensitivity", help="the readings study: one-reading datasets -> sensitivity.nc, table, figure")
    p.add_argument("datasets", nargs="+", metavar="READING.nc", help="outputs of sensitivity-reading")
    p.add_argument("--out", type=output_path, default="results/analysis/sensitivity.nc", metavar="SENSITIVITY.nc")
    p.add_argument("--table", type=output_path, metavar="SENSITIVITY.md", help="also write the Markdown table here")
    p.add_argument("--figure", type=output_path, metavar="SENSITIVITY.png", help="also draw the flutter windows here (PNG + PDF)")
    p.set_defaults(func=cmd_study)
