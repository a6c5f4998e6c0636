"""Run several ``python -m solver simulate`` command lines in one process (the workflow's batching).

Usage (what the ``simulate_batch`` rule runs)::

    python workflow/scripts/simulate_batch.py --out-dir DIR --job "simulate --aero strip ... --out DIR/A.nc" \\
        --job "simulate ... --out DIR/B.nc"

Each ``--job`` is one shell-quoted argument list of the solver's command line; it is run
by the solver's own entry point (:func:`solver.__main__.main`), so a batch computes exactly
what the same runs would one per process, without paying Python's and the solver's import
(about 1.5 s) per run. No physics here. Exit codes follow the solver's: a run that fails
(exit 1: the file is written, marked failed) does not stop the batch; bad input (exit 2)
or an exception stops it with that exit code, and Snakemake then discards the batch folder.
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python workflow/scripts/simulate_batch.py", description=__doc__)
    parser.add_argument("--out-dir", required=True, type=Path, help="folder of the batch's run files (created)")
    parser.add_argument("--job", action="append", required=True, metavar="ARGUMENTS",
                        help="one `python -m solver` argument list, shell-quoted; repeatable")
    args = parser.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)

    from solver.__main__ import main as solver_main

    for number, job in enumerate(args.job, start=1):
        job_argv = shlex.split(job)
        # the solver records sys.argv as the run's `command` attribute: make it this run's
        sys.argv = ["python -m solver", *job_argv]
        start = time.monotonic()
        code = solver_main(job_argv)
        print(f"simulate_batch: job {number}/{len(args.job)} exit {code} in {time.monotonic() - start:.1f} s: "
              f"python -m solver {job}", file=sys.stderr, flush=True)
        if code not in (0, 1):
            return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
