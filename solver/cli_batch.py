"""``python -m solver simulate-batch``: several ``simulate`` command lines in one process.

Usage (what the workflow's ``simulate_batch`` rule runs)::

    python -m solver simulate-batch --out-dir DIR --job "simulate --aero strip ... --out DIR/A.nc" \\
        --job "simulate ... --out DIR/B.nc"

Each ``--job`` is one shell-quoted argument list of ``python -m solver``, run by the same
entry point (:func:`solver.__main__.main`), so a batch computes exactly what the same runs
would one per process, without paying Python's and the solver's import (about 1.5 s) per
run. Exit codes follow the solver's: a run that fails (exit 1: the file is written, marked
failed) does not stop the batch; bad input (exit 2) or an exception stops it with that
exit code, and Snakemake then discards the batch folder.
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate-batch", help="several `simulate` command lines one after the other in one process",
        description=__doc__.split("\n\n")[0] + " " + __doc__.split("\n\n")[2].replace("\n", " "))
    parser.add_argument("--out-dir", required=True, type=Path, help="folder of the batch's run files (created)")
    parser.add_argument("--job", action="append", required=True, metavar="ARGUMENTS",
                        help="one `python -m solver` argument list, shell-quoted; repeatable")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    jobs = [shlex.split(job) for job in args.job]
    for job in jobs:
        if not job or job[0] != "simulate":
            raise ValueError(f"--job must be a `simulate ...` argument list; got {shlex.join(job)!r}")
    if args.out_dir.exists() and not args.out_dir.is_dir():
        raise ValueError(f"--out-dir {str(args.out_dir)!r} is a file; valid: a folder (made if missing)")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    from .__main__ import main as solver_main

    for number, job_argv in enumerate(jobs, start=1):
        # the solver records sys.argv as the run's `command` attribute: make it this run's
        sys.argv = ["python -m solver", *job_argv]
        start = time.monotonic()
        code = solver_main(job_argv)
        print(f"simulate-batch: job {number}/{len(jobs)} exit {code} in {time.monotonic() - start:.1f} s: "
              f"python -m solver {shlex.join(job_argv)}", file=sys.stderr, flush=True)
        if code not in (0, 1):
            return code
    return 0
