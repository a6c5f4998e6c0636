"""``python -m analysis <command> ...``: the command line lives in :mod:`analysis.cli`."""

import sys

from analysis.cli import main

if __name__ == "__main__":
    sys.exit(main())
