"""``python -m solver mirror``: the mirror image of a coupled-wing run file.

Usage (what the workflow's ``mirror_run`` rule runs for the bifurcation sweep's lower
branch)::

    python -m solver mirror --run results/runs/uvlm/U~24.0_a0~0.01_....nc \\
        --out results/runs/uvlm/mirror/U~24.0_a0~-0.01_....nc

The output is the run from the negated initial state: h, h_dot, alpha, alpha_dot, lift,
moment, CL and CM negated, everything else as in the source, and the attributes
``mirrored_from`` and ``mirror`` saying so (:mod:`solver.symmetry`). A run whose parameters
break the symmetry (odd-index stiffness coefficients, a gust, a cambered UVLM lattice) is
refused with the reason, before anything is written.
"""

from __future__ import annotations

import argparse
import shlex

from ..io import read_run, write_dataset
from ..symmetry import mirrored_run
from .main import output_path


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "mirror", help="the mirror image (h, alpha) -> (-h, -alpha) of a coupled-wing run file",
        description=" ".join(__doc__.split("\n\n")[2].split()))
    parser.add_argument("--run", required=True, metavar="RUN.nc", help="a coupled-wing run file (python -m solver simulate)")
    parser.add_argument("--out", required=True, type=output_path, metavar="OUT.nc", help="the mirrored run file")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    try:
        ds = read_run(args.run)  # the one reader of run files: what it is, if not a run
    except ValueError as err:
        raise ValueError(f"--run: {err}") from None
    with ds:
        image = mirrored_run(ds.load(), source=str(args.run),
                             command="python -m solver " + shlex.join(["mirror", "--run", str(args.run),
                                                                       "--out", str(args.out)]))
    write_dataset(image, args.out)
    return 0
