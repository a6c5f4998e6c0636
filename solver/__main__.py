"""Command-line entry point: ``python -m solver <command> ...``.

Each command lives in its own module that exposes ``register(subparsers)``; the
module registers its parser and sets ``func`` (called with the parsed namespace,
returning an exit code).
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .cli import run

# Modules that contribute sub-commands, in the order they appear in --help.
COMMAND_MODULES = ("solver.cli_uvlm", "solver.cli_simulate", "solver.cli_batch", "solver.cli_mirror",
                   "solver.cli_calibrate")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m solver",
        description="UVLM aerodynamics and the aeroelastic wing of Ghommem et al. (2012). "
        "SI units throughout: m, s, kg, rad unless an option says degrees.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    return run(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
