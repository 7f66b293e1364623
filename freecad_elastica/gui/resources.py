"""Paths of the add-on's icons and Qt Designer files."""

import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ICONS = os.path.join(ROOT, "resources", "icons")
UI = os.path.join(ROOT, "resources", "ui")


def icon(name):
    """Full path of ``resources/icons/<name>.svg``."""
    return os.path.join(ICONS, name + ".svg")


def ui_file(name):
    """Full path of ``resources/ui/<name>.ui``."""
    return os.path.join(UI, name + ".ui")
