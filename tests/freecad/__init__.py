"""Headless FreeCAD-side tests (``/usr/bin/python3 -m pytest tests/freecad``)."""
