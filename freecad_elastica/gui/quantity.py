"""FreeCAD's unit-aware fields in the panels: lengths in mm, angles in degrees, shown with units.

The .ui files hold plain ``QDoubleSpinBox`` es (PySide's loader knows no FreeCAD
widget, see ``resources``); ``unit_fields`` puts a ``Gui::QuantitySpinBox`` in
each one's place in its layout (same object name, range, step, value and
tooltip) and the form attribute of that name becomes a ``Field``: ``value()``
and ``setValue()`` in the unit given (the field's raw value: mm, degrees),
``valueChanged`` its double overload.  The user may type any unit ("1 in",
"0.5 cm"); the panels read millimetres.  Where FreeCAD cannot make the widget
the plain box stays (with the unit as its suffix).
"""

import FreeCADGui as Gui
from PySide import QtCore, QtGui


class _Signal:
    """``valueChanged`` of a QuantitySpinBox, the overload with the raw value."""

    def __init__(self, widget):
        self.widget = widget

    def connect(self, slot):
        try:
            self.widget.valueChanged[float].connect(slot)
        except (KeyError, TypeError, IndexError, AttributeError):
            QtCore.QObject.connect(self.widget, QtCore.SIGNAL("valueChanged(double)"), slot)


class Field:
    """A QuantitySpinBox seen through the QDoubleSpinBox calls the panels make."""

    def __init__(self, widget):
        self.widget = widget
        self.valueChanged = _Signal(widget)

    def value(self):
        return float(self.widget.property("rawValue"))

    def setValue(self, value):
        self.widget.setProperty("rawValue", float(value))

    def __getattr__(self, name):           # setEnabled, setToolTip, isVisible, ...
        return getattr(self.widget, name)


def _replace(form, box, widget):
    parent = box.parentWidget()
    layout = parent.layout() if parent is not None else None
    if layout is None or layout.replaceWidget(box, widget) is None:
        return False
    box.hide()
    box.setParent(None)
    box.deleteLater()
    return True


#: tries at making one field: FreeCAD 0.20's UiLoader can hand back a stale wrapper (a widget
#: deleted earlier at the same address, see ``resources``); a new one lands elsewhere
TRIES = 4


def _shiboken():
    for name in ("shiboken2", "shiboken6"):
        try:
            return __import__(name)
        except ImportError:
            continue
    return None


def _forget_when_destroyed(widget):
    """Drop the field's Python wrapper from Shiboken's map when Qt deletes the widget (with
    its form).  FreeCAD's UiLoader does not: the wrapper would stay registered, and a widget
    later made at the same address would come back to Python as this dead QuantitySpinBox
    (the stale-wrapper trouble ``resources`` describes for loadUi)."""
    shiboken = _shiboken()
    if shiboken is not None:
        widget.destroyed.connect(lambda *args, w=widget: shiboken.invalidate(w))


def _new_field(loader):
    """A new Gui::QuantitySpinBox (no parent until it takes the box's place: one handed back
    stale is a hidden top-level widget, never shown), or None."""
    for _ in range(TRIES):
        widget = loader.createWidget("Gui::QuantitySpinBox")
        try:
            widget.objectName()          # a stale wrapper raises "already deleted" here
        except RuntimeError:
            continue
        _forget_when_destroyed(widget)
        return widget
    return None


def unit_fields(form, units):
    """Replace the QDoubleSpinBox es named in ``units`` ({name: "mm" or "deg"}) of ``form``."""
    try:
        loader = Gui.UiLoader()
    except Exception:  # noqa: BLE001 - no FreeCAD GUI widgets: keep the plain boxes
        loader = None
    for name, unit in units.items():
        box = form.findChild(QtGui.QDoubleSpinBox, name)
        if box is None:
            continue
        widget = _new_field(loader) if loader is not None else None
        if widget is None:
            box.setSuffix(" mm" if unit == "mm" else "°")
            continue
        widget.setObjectName(name)
        widget.setToolTip(box.toolTip())
        widget.setProperty("unit", unit)
        widget.setProperty("minimum", box.minimum())
        widget.setProperty("maximum", box.maximum())
        widget.setProperty("singleStep", box.singleStep())
        widget.setProperty("decimals", box.decimals())
        widget.setProperty("rawValue", box.value())
        widget.setKeyboardTracking(False)  # a typed value counts when it is complete
        if _replace(form, box, widget):
            setattr(form, name, Field(widget))
