"""``python -m solver <command> ...``: the command line lives in :mod:`solver.cli`."""

import sys

from solver.cli import main

if __name__ == "__main__":
    sys.exit(main())
