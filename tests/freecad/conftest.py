"""Make FreeCAD importable in /usr/bin/python3; skip this folder without it."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FREECAD_LIB = os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")
for path in (ROOT, FREECAD_LIB):
    if path not in sys.path:
        sys.path.append(path)

try:
    import FreeCAD  # noqa: F401
except ImportError:
    collect_ignore_glob = ["test_*.py"]
# the GUI suite runs inside the FreeCAD GUI (tests/freecad/gui/run.sh), not here
collect_ignore = ["gui"]
