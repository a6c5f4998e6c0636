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
from pathlib import Path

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
    write_mirror_image(args.run, args.out)
    return 0


def write_mirror_image(run_path: str | Path, out: str | Path) -> Path:
    """Write the mirror image of run file ``run_path`` to ``out`` (atomically), with the
    ``mirror`` command that makes it as its ``command`` attribute; what ``mirror`` and
    ``simulate-batch`` (a manifest's ``mirrors``) run."""
    try:
        ds = read_run(run_path)  # the one reader of run files: what it is, if not a run
    except ValueError as err:
        raise ValueError(f"--run: {err}") from None
    with ds:
        image = mirrored_run(ds.load(), source=str(run_path),
                             command="python -m solver " + shlex.join(["mirror", "--run", str(run_path),
                                                                       "--out", str(out)]))
    return write_dataset(image, out)
