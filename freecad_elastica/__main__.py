"""``python -m freecad_elastica``: the command-line interface (see cli/)."""

import sys

from .cli.main import main

if __name__ == "__main__":
    sys.exit(main())
