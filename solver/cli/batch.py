"""``python -m solver simulate-batch``: every run of a run manifest, one after the other in
one process.

Usage (what the workflow's ``simulate_batch`` rule runs)::

    python -m solver simulate-batch --manifest results/configs/strip/batch~ID.yaml \\
        --out-dir results/runs/strip/batch~ID

The manifest (:func:`solver.parameters.dump_manifest`) holds one full run configuration
per run, keyed by the run's name; run NAME is written to ``DIR/NAME.nc``, and each mirror image
the manifest asks for (its ``mirrors``, image name -> run name: the lower bifurcation branch) to
``DIR/IMAGE.nc`` just after its run, as ``python -m solver mirror`` makes it. Each run goes
through the same function as ``python -m solver simulate`` (:func:`~solver.cli.simulate.
simulate_to_file`), so a batch computes exactly what the same runs would one per process,
without paying Python's and the solver's import (about 1.5 s) per run. The whole manifest
is read and validated before the first run starts. Exit codes follow the solver's: a run
that fails (the file is written, marked failed) does not stop the batch; bad input (exit 2)
or an exception stops it, and Snakemake then discards the batch folder.
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

from ..parameters import read_manifest
from ..symmetry import asymmetry
from .mirror import write_mirror_image
from .simulate import run_settings, simulate_to_file


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate-batch", help="every run of a run manifest, one after the other in one process",
        description=" ".join(__doc__.split("\n\n")[2].split()))
    parser.add_argument("--manifest", required=True, type=Path, metavar="PATH",
                        help="run manifest: YAML, run name -> full run configuration (solver/config.schema.yaml)")
    parser.add_argument("--out-dir", required=True, type=Path, help="folder of the batch's run files (created)")
    parser.add_argument("--quiet", action="store_true", help="no progress of each run on stderr")
    parser.add_argument("--threads", metavar="N", type=int, default=1,
                        help="numba threads for the Biot-Savart kernels (default 1, as `simulate`)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    runs, mirrors = read_manifest(args.manifest)  # every ValueError before the first run: exit 2, nothing written
    settings = {name: run_settings(config) for name, config in runs.items()}
    for image, source in mirrors.items():
        config = runs[source]
        reason = asymmetry(config.parameters, config.aero, config.gust.amplitude)
        if reason is not None:
            raise ValueError(f"--manifest {str(args.manifest)!r}: mirror image {image!r} of run {source!r} cannot "
                             f"be made: {reason}")
    images_of = {name: [image for image, source in mirrors.items() if source == name] for name in runs}
    if args.out_dir.exists() and not args.out_dir.is_dir():
        raise ValueError(f"--out-dir {str(args.out_dir)!r} is a file; valid: a folder (made if missing)")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    batch = "python -m solver " + shlex.join(["simulate-batch", "--manifest", str(args.manifest), "--out-dir",
                                             str(args.out_dir)])
    for number, (name, kwargs) in enumerate(settings.items(), start=1):
        start = time.monotonic()
        out = args.out_dir / f"{name}.nc"
        # the run's `command` attribute: how to compute this one run again by hand
        command = "python -m solver " + shlex.join(["simulate", "--manifest", str(args.manifest), "--run", name,
                                                    "--out", str(out)])
        code = simulate_to_file(kwargs, out, command=command, quiet=args.quiet)
        for image in images_of[name]:
            write_mirror_image(out, args.out_dir / f"{image}.nc")
        print(f"simulate-batch: run {number}/{len(settings)} {name} exit {code} in "
              f"{time.monotonic() - start:.1f} s ({batch})", file=sys.stderr, flush=True)
    return 0
