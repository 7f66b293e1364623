"""What the GUI test scripts share: checks, settling the event loop, finding panels.

Each script records named checks and writes them as JSON; run.sh reads
``"passed"``.  Helpers here touch only Qt and FreeCADGui, no add-on code.
"""

import json
import os
import sys
import time
import traceback

import FreeCAD as App
import FreeCADGui as Gui

ROOT = os.environ["ELASTICA_ROOT"]
OUT = os.environ.get("ELASTICA_TEST_OUTPUT") or os.path.join(ROOT, "test-output", "gui")
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)
checks = []


def check(name, ok, detail=""):
    checks.append({"check": name, "ok": bool(ok), "detail": str(detail)})
    App.Console.PrintMessage("GUI-TEST %s %s %s\n" % ("PASS" if ok else "FAIL", name, detail))
    return ok


#: scripts that drive fits through the panels set this: ``settle`` then also waits while
#: a panel shows its busy bar (the fit runs in the background)
WAIT_FOR_FITS = False


def settle(n=5):
    for _ in range(n):
        Gui.updateGui()
    if WAIT_FOR_FITS:
        from PySide import QtGui
        end = time.monotonic() + 300
        while time.monotonic() < end and any(
                b.isVisible()
                for b in Gui.getMainWindow().findChildren(QtGui.QProgressBar, "progressBar")):
            Gui.updateGui()
            time.sleep(0.01)


def wait_until(predicate, timeout, step=0.02):
    """Run the event loop until ``predicate()`` or ``timeout`` seconds; True if it held."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        Gui.updateGui()
        if predicate():
            return True
        time.sleep(step)
    return bool(predicate())


def visible(cls, name=None):
    from PySide import QtGui
    found = Gui.getMainWindow().findChildren(getattr(QtGui, cls), name) if name else \
        Gui.getMainWindow().findChildren(getattr(QtGui, cls))
    return [w for w in found if w.isVisible()]


def panel(name):
    """(visible form named ``name``, the task dialog's OK/Cancel box) or Nones."""
    from PySide import QtGui
    forms = visible("QWidget", name)
    boxes = [b for b in visible("QDialogButtonBox") if b.button(QtGui.QDialogButtonBox.Ok)]
    return (forms[0] if forms else None), (boxes[0] if boxes else None)


def press(box, which):
    from PySide import QtGui
    box.button(getattr(QtGui.QDialogButtonBox, which)).click()
    settle()


def select(*picks):
    Gui.Selection.clearSelection()
    for obj, *sub in picks:
        Gui.Selection.addSelection(obj, *sub)
    settle()


def drawn_pixels(path, step=2):
    """Pixels of the image at ``path`` (every ``step``-th row and column) that differ from
    their row's most common colour.  The 3D view's background is a vertical gradient, one
    colour per row, so these are what was drawn: a blank or black view gives ~0 whatever
    the PNG's size, which depends on how much overlaps."""
    import collections
    from PySide import QtGui
    image = QtGui.QImage(path)
    count = 0
    for y in range(0, image.height(), step):
        row = [image.pixel(x, y) for x in range(0, image.width(), step)]
        background = collections.Counter(row).most_common(1)[0][0] if row else None
        count += sum(1 for p in row if p != background)
    return count


def shot(name):
    os.makedirs(OUT, exist_ok=True)
    Gui.getMainWindow().grab().save(os.path.join(OUT, name))


def run(main, result_name):
    """Run ``main()``, write ``result_name`` and leave FreeCAD with 0 only if every check passed."""
    code = 1
    try:
        main()
        code = 0 if checks and all(c["ok"] for c in checks) else 1
    except Exception:
        check("no exception", False, traceback.format_exc())
    finally:
        os.makedirs(OUT, exist_ok=True)
        with open(os.path.join(OUT, result_name), "w") as f:
            json.dump({"passed": code == 0, "checks": checks}, f, indent=1)
        for d in list(App.listDocuments()):
            App.closeDocument(d)
        sys.stdout.flush()
        os._exit(code)


class Number:
    """A panel's number field by name: a plain spin box, or FreeCAD's Gui::QuantitySpinBox
    (its value in its own unit, mm or degrees, through the rawValue property)."""

    def __init__(self, widget):
        self.widget = widget
        self.quantity = widget.metaObject().className() == "Gui::QuantitySpinBox"

    def value(self):
        return float(self.widget.property("rawValue")) if self.quantity else self.widget.value()

    def setValue(self, value):
        if self.quantity:
            self.widget.setProperty("rawValue", float(value))
        else:
            self.widget.setValue(value)

    def text(self):
        from PySide import QtGui
        edit = self.widget.findChild(QtGui.QLineEdit)
        return edit.text() if edit is not None else ""


def number(parent, name):
    """``Number`` of the spin box ``name`` under ``parent`` (None if there is none)."""
    from PySide import QtGui
    found = [w for w in parent.findChildren(QtGui.QAbstractSpinBox, name)]
    found.sort(key=lambda w: not w.isVisible())      # the shown page's first
    return Number(found[0]) if found else None


def visible_number(name):
    """``Number`` of the visible spin box ``name`` (None if none is shown)."""
    found = visible("QAbstractSpinBox", name)
    return Number(found[0]) if found else None


_HELD_AREAS = []


def scroll_area(form):
    """The task view's scroll area around ``form``, kept alive for the rest of the run:
    freeing its wrapper would also invalidate the form's (Shiboken drops the wrappers it
    sees as its children)."""
    from PySide import QtGui
    area = form.parentWidget()
    while area is not None and not isinstance(area, QtGui.QScrollArea):
        area = area.parentWidget()
    _HELD_AREAS.append(area)
    return area
