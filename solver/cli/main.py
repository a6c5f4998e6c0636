"""The parser of ``python -m solver`` and what every ``python -m solver`` / ``python -m
analysis`` command line shares: the runner, ``--threads`` and the output-path check.

Each command lives in its own module of :mod:`solver.cli` that exposes
``register(subparsers)``; the module registers its parser and sets ``func`` (called with
the parsed namespace, returning an exit code).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path
from typing import Sequence

import numba

#: Each sub-command and the module that registers it, in the order they appear in --help.
COMMANDS = {"polar": "solver.cli.uvlm", "prescribed": "solver.cli.uvlm", "simulate": "solver.cli.simulate",
            "simulate-batch": "solver.cli.batch", "mirror": "solver.cli.mirror", "calibrate": "solver.cli.calibrate"}


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of ``python -m solver``. With ``argv`` whose first word is a command, only
    that command's module is imported and registered: ``calibrate``'s module brings in
    scipy.optimize and the calibration (about 0.14 CPU s), which no ``simulate`` job uses.
    Otherwise (``--help``, no or an unknown command) every command is, so that the help and
    the error list them all."""
    parser = argparse.ArgumentParser(
        prog="python -m solver",
        description="UVLM aerodynamics and the aeroelastic wing of Ghommem et al. (2012). "
        "SI units throughout: m, s, kg, rad unless an option says degrees.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    chosen = COMMANDS.get(argv[0]) if argv else None
    for name in dict.fromkeys(COMMANDS.values()) if chosen is None else (chosen,):
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """The entry point of ``python -m solver``; returns the exit code."""
    argv = sys.argv[1:] if argv is None else argv
    return run(build_parser(argv), argv)


def run(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and call the chosen command's ``func``; returns its exit code.

    Bad input (a ``ValueError``, raised before any work) becomes a one-line message
    naming the argument and exit code 2, with no traceback.
    """
    args = parser.parse_args(argv)
    try:
        if getattr(args, "threads", None) is not None:
            set_threads(args.threads)  # before any kernel runs: a command's --threads
        return int(args.func(args) or 0)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def set_threads(threads: int) -> None:
    """Numba threads of the Biot-Savart kernels (at most what numba was started with): a
    command's ``--threads``, default 1 everywhere, because a sweep runs one job per core and
    oversubscribed parallel kernels are slower than serial ones (docs/performance.md)."""
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"--threads must be an integer >= 1; got {threads}")
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))


def output_path(text: str) -> str:
    """``type`` of every option that names a file to write: refuse, while the command line is
    parsed (before any work), a path that cannot become that file.

    A missing folder is fine (the writers make it); a path that is a folder, a folder on the
    way that is a file, or a folder that is not writable is refused with the reason
    (argparse prints it after the option's name; exit code 2).
    """
    if not text:
        raise argparse.ArgumentTypeError("an empty path; give the file to write")
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is a folder; give the file to write in it")
    folder = path.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} cannot be written: {str(folder)!r} is a file, not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"{text!r} cannot be written: folder {str(folder)!r} is not writable")
    return text
