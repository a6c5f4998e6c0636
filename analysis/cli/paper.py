"""``python -m analysis`` commands of the comparison with the paper: ``plan-refinement``,
``plan-lifetimes``, ``lifetimes-table``, ``lyapunov-table`` and ``reproduce``.

Each handler reads its files, calls :mod:`analysis.paper` (the sweep refinement in
:mod:`~analysis.paper.speeds`, the evidence tables in :mod:`~analysis.paper.evidence`, the
table of rows in :mod:`~analysis.paper.reproduction`) and writes its output atomically.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import xarray as xr

from solver.cli import output_path
from solver.io import canonical, provenance, write_dataset, write_text

from ..paper.evidence import (
    lyapunov_table,
    read_equilibria,
    read_lifetimes,
    read_lifetimes_table,
    read_lyapunov_table,
    read_period_doublings,
)
from ..paper.reproduction import reproduction_table
from ..paper.speeds import lifetimes_plan, plan_to_json, refinement_plan
from ..paper.table import TABLE_MARKERS, paste_table, read_table, write_table
from ..response.lifetimes import lifetimes_table
from ..response.summary import read_summary

__all__ = ["register"]


def _optional(read, path: str | None, *dims: str) -> xr.Dataset | None:
    return None if path is None else read(path, *dims)


def cmd_plan_refinement(args) -> int:
    """``plan-refinement``: the refinement plan of a coarse bifurcation summary, as JSON."""
    summary = _optional(read_summary, args.summary)
    coarse = read_summary(args.coarse) if args.coarse else summary
    plan = refinement_plan(summary, coarse["U"].values, args.step, args.round)
    write_text(args.out, plan_to_json(plan) + "\n")
    located = sum(b["located"] for b in plan["boundaries"])
    print(f"wrote {args.out}: round {args.round}, {len(plan['refine'])} points to add, {len(plan['extend'])} runs "
          f"to lengthen, {located} of {len(plan['boundaries'])} boundaries located to {args.step:g} m/s",
          file=sys.stderr)
    return 0


def cmd_plan_lifetimes(args) -> int:
    """``plan-lifetimes``: the speeds of the lifetimes measurement, as JSON."""
    summary = _optional(read_summary, args.summary)
    plan = (lifetimes_plan(summary, args.also or []) if summary is not None else
            {"U": sorted({canonical(U) for U in args.also or []}), "from_sweep": [],
             "also": sorted({canonical(U) for U in args.also or []}), "branch": 1.0})
    write_text(args.out, plan_to_json(plan) + "\n")
    print(f"wrote {args.out}: {len(plan['U'])} speeds ({len(plan['from_sweep'])} irregular in the sweep)",
          file=sys.stderr)
    return 0


def cmd_lifetimes_table(args) -> int:
    """``lifetimes-table``: the lifetimes of many speeds over U (none: a table of zero speeds)."""
    table = lifetimes_table([read_lifetimes(path) for path in args.lifetimes or []])
    table.attrs.update(provenance(parameters={"lifetimes": list(args.lifetimes or [])}))
    write_dataset(table, args.out)
    print(f"wrote {args.out}: {table.sizes['U']} speeds", file=sys.stderr)
    return 0



def cmd_lyapunov_table(args) -> int:
    """``lyapunov-table``: twin-separation and Benettin exponents over U."""
    pairs_files = args.pairs or []
    if len(pairs_files) % 2:
        raise ValueError(f"--pairs needs REFERENCE TWIN pairs; got {len(pairs_files)} files")
    pairs = list(zip(pairs_files[0::2], pairs_files[1::2]))
    table = lyapunov_table(pairs, args.benettin or [])
    table.attrs.update(provenance(parameters={"pairs": [list(p) for p in pairs], "benettin": list(args.benettin or [])}))
    write_dataset(table, args.out)
    print(f"wrote {args.out}: {table.sizes['U']} speeds", file=sys.stderr)
    return 0


def cmd_reproduce(args) -> int:
    """``reproduce``: results/reproduction.csv and .md from the aggregates."""
    # the other readings first: a bad --compare is refused before any work
    sources: dict[str, str] = {}
    for entry in args.compare or []:
        name, sep, path = entry.partition("=")
        if not sep or not name or not path:
            raise ValueError(f"--compare takes LABEL=PATH (a reproduction CSV); got {entry!r}")
        if name == args.label or name in sources:
            raise ValueError(f"--compare label {name!r} repeats a column's label; give each reading its own")
        sources[name] = path
    compare = {name: read_table(path) for name, path in sources.items()}
    bifurcation = _optional(read_summary, args.bifurcation)
    doublings = read_period_doublings(args.period_doubling)
    rows = reproduction_table(bifurcation, _optional(read_summary, args.dynamics),
                              _optional(read_summary, args.gust, "gust_amplitude"),
                              _optional(read_summary, args.stiffness, "k_alpha2"),
                              _optional(read_lyapunov_table, args.lyapunov),
                              _optional(read_equilibria, args.equilibria), twin_U=args.twin_U, period_doubling=doublings,
                              lifetimes=_optional(read_lifetimes_table, args.lifetimes))
    readings = "".join(f"; beside it, {name}: {path}" for name, path in sources.items())
    header = ("Reproduction of Ghommem et al. (2012), results R1-R14 (docs/model.md). "
              f"Aerodynamic model of the sweep: {bifurcation.attrs.get('aero_model', _aero_of(bifurcation))}. "
              f"This run's reading: {args.label}{readings}. "
              "Each row's verdict follows the rule at the head of its note (analysis/paper/paper.yaml, key rows). "
              "Made by `python -m analysis reproduce` (the workflow's `reproduction` rule).")
    write_table(rows, args.csv, args.md, header=header, label=args.label, compare=compare)
    print(f"wrote {args.csv} and {args.md}: {len(rows)} rows", file=sys.stderr)
    return 0


def cmd_paste_table(args) -> int:
    """``paste-table``: the reproduction table's Markdown into a documentation page, between its markers."""
    paste_table(args.table, args.page)
    print(f"pasted {args.table} into {args.page}", file=sys.stderr)
    return 0


def _aero_of(summary: xr.Dataset) -> str:
    """The aerodynamic model of the runs of a summary (from their stored parameters)."""
    try:
        parameters = np.asarray(summary["parameters"].values).reshape(-1)
        models = {json.loads(str(p)).get("aero", "?") for p in parameters if str(p)}
        return ", ".join(sorted(models)) or "unknown"
    except (KeyError, ValueError):
        return "unknown"


def register(sub, set_help: str) -> None:
    """Add ``plan-refinement``, ``plan-lifetimes``, ``lifetimes-table``, ``lyapunov-table`` and ``reproduce``
    to ``python -m analysis``."""
    p = sub.add_parser("plan-refinement", help="one bisection round of the refinement of a speed sweep: points to "
                       "add between neighbours whose responses differ, runs to lengthen (JSON)")
    p.add_argument("--summary", required=True, metavar="SWEEP.nc", help="summary of the sweep so far, dims U, branch")
    p.add_argument("--coarse", metavar="COARSE.nc", help="summary of the coarse sweep, whose U is the coarse grid "
                   "(default: --summary)")
    p.add_argument("--step", type=float, required=True, help="tolerance of the located boundaries in m/s: the "
                   "spacing of the refinement grid (0: no refinement)")
    p.add_argument("--round", type=int, default=1, help="bisection round, from 1 (round 1 also lengthens the "
                   "unsettled coarse runs)")
    p.add_argument("--out", type=output_path, required=True, metavar="PLAN.json")
    p.set_defaults(func=cmd_plan_refinement)

    p = sub.add_parser("plan-lifetimes", help="speeds at which to measure the lifetimes of chaotic transients: the "
                       "coarse sweep's irregular upper-branch speeds and any named (JSON)")
    p.add_argument("--summary", metavar="COARSE.nc", help="summary with dims U (and branch); omit for --also only")
    p.add_argument("--also", nargs="*", type=float, metavar="U", help="speeds (m/s) to add whatever the sweep found")
    p.add_argument("--out", type=output_path, required=True, metavar="PLAN.json")
    p.set_defaults(func=cmd_plan_lifetimes)

    p = sub.add_parser("lifetimes-table", help="the lifetimes of many speeds (`lifetimes --out` files) over U, with "
                       "each speed's kind: chaotic attractor / transient chaos / regular")
    p.add_argument("--lifetimes", nargs="*", metavar="LIFETIMES_U.nc", help="one file per speed (none: zero speeds)")
    p.add_argument("--out", type=output_path, required=True, metavar="LIFETIMES.nc")
    p.set_defaults(func=cmd_lifetimes_table)

    p = sub.add_parser("lyapunov-table", help="largest Lyapunov exponent (1/s) against U: twin-separation slopes of run "
                       "pairs and Benettin estimates")
    p.add_argument("--pairs", nargs="+", metavar="RUN.nc", help="REFERENCE TWIN [REFERENCE TWIN ...]")
    p.add_argument("--benettin", nargs="+", metavar="LYAPUNOV_U.nc",
                   help="`python -m analysis lyapunov --model wing --out` files, one speed each")
    p.add_argument("--out", type=output_path, required=True, metavar="LYAPUNOV.nc")
    p.set_defaults(func=cmd_lyapunov_table)

    p = sub.add_parser("reproduce", help="the table R1-R14: the paper's values against ours (CSV and Markdown)")
    p.add_argument("--bifurcation", required=True, metavar="BIFURCATION.nc")
    p.add_argument("--dynamics", metavar="DYNAMICS.nc")
    p.add_argument("--gust", metavar="GUST.nc")
    p.add_argument("--stiffness", metavar="STIFFNESS.nc")
    p.add_argument("--lyapunov", metavar="LYAPUNOV.nc")
    p.add_argument("--equilibria", metavar="EQUILIBRIA.nc",
                   help="`python -m analysis equilibria` output: the stability column (optional)")
    p.add_argument("--twin-U", type=float, default=27.0, help="speed of the twin runs of R7 in m/s (default 27)")
    p.add_argument("--lifetimes", metavar="LIFETIMES.nc",
                   help="`lifetimes-table` output: R7 names each speed's kind from its lifetimes (optional)")
    p.add_argument("--period-doubling", nargs="+", metavar="PD.json",
                   help="period-doubling speeds from `python -m analysis floquet --system wing --pd` (optional)")
    p.add_argument("--label", default="ours", help="this run's reading, in the column titles (default ours)")
    p.add_argument("--compare", action="append", metavar="LABEL=TABLE.csv",
                   help="another reading's reproduction CSV (its own full run), shown beside this one; repeatable")
    p.add_argument("--csv", type=output_path, required=True, metavar="TABLE.csv")
    p.add_argument("--md", type=output_path, required=True, metavar="TABLE.md")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=set_help + " (recorded only)")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("paste-table", help="put the reproduction table's Markdown into a page, between the lines "
                       f"{TABLE_MARKERS[0]} and {TABLE_MARKERS[1]}")
    p.add_argument("--table", required=True, metavar="TABLE.md", help="`reproduce --md` output")
    p.add_argument("--page", required=True, metavar="PAGE.md", help="the page to update in place (docs/results.md)")
    p.set_defaults(func=cmd_paste_table)
