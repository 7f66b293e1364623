"""Paths of the add-on's icons and Qt Designer files, and the loader of the latter.

Forms are loaded with PySide's own ``QUiLoader``, not ``Gui.PySideUic.loadUi``.
FreeCAD 0.20's loader wraps the form it returns with ``Shiboken::Object::newObject``
and keeps that wrapper registered (and referenced, by its WrapperManager) until a
*deferred* delete after the task dialog has destroyed the form.  Until then the
address of the dead form still maps to its ``QWidget`` wrapper, and a widget that
the allocator later places at that address comes back to Python as that stale
``QWidget``: ``form.endAngleBox.setValue`` then fails with "'QWidget' object has
no attribute 'setValue'" (tests/freecad/gui/gui_panels.py repeats it: 24 of 400
loads of the design panel went wrong).  PySide's loader tags every wrapper it
makes so that it is released the moment its widget is destroyed.
"""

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


def load_ui(name):
    """The form of ``resources/ui/<name>.ui``, its named widgets as attributes.

    Plain Qt widgets only: PySide's loader does not know FreeCAD's custom ones.
    """
    from PySide import QtCore, QtUiTools
    device = QtCore.QFile(ui_file(name))
    if not device.open(QtCore.QFile.ReadOnly):
        raise OSError("cannot read %s" % ui_file(name))
    try:
        form = QtUiTools.QUiLoader().load(device)
    finally:
        device.close()
    if form is None:
        raise OSError("cannot load %s" % ui_file(name))
    fit_narrow(form)
    return form


#: characters a combo box needs at least (longer entries are elided, shown in full when open)
COMBO_CHARS = 10


def fit_narrow(form):
    """Let ``form`` shrink to the Combo View's default width (about 270 px): form
    rows put a field under its label when both do not fit, and combo boxes do not
    ask for the width of their longest entry."""
    from PySide import QtGui
    for layout in form.findChildren(QtGui.QFormLayout):
        layout.setRowWrapPolicy(QtGui.QFormLayout.WrapLongRows)
    for box in form.findChildren(QtGui.QComboBox):
        box.setSizeAdjustPolicy(QtGui.QComboBox.AdjustToMinimumContentsLengthWithIcon)
        box.setMinimumContentsLength(COMBO_CHARS)
