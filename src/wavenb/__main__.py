"""``python -m wavenb`` — the command line of :mod:`wavenb.cli`."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
