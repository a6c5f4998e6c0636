"""What every ``python -m solver`` / ``python -m analysis`` command line shares."""

from __future__ import annotations

import argparse
import sys
from typing import Sequence


def run(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and call the chosen command's ``func``; returns its exit code.

    Bad input (a ``ValueError``, raised before any work) becomes a one-line message
    naming the argument and exit code 2, with no traceback.
    """
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
