"""GUI test of the task panels as widgets (run by run.sh).

Forms come back with the widget types their .ui files declare, however
often panels open and close (the stale-wrapper flake of design_panel's
endAngleBox); a feature that cannot recompute shows FreeCAD's error state
and says why in the status bar.  Writes result_panels.json.
"""

import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.environ["ELASTICA_ROOT"])
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import check, settle, wait_until  # noqa: E402

import FreeCAD as App  # noqa: E402
import FreeCADGui as Gui  # noqa: E402

FORMS = ("design_panel", "fit_panel", "piecewise_panel", "fit_mode_panel")


def declared(name):
    """{objectName: class} of the named widgets of a .ui file."""
    from freecad_elastica.gui import resources
    form = ET.parse(resources.ui_file(name)).getroot().find("widget")
    return {w.get("name"): w.get("class") for w in form.iter("widget") if w is not form}


class _Shown:
    """The least a task dialog needs: a form and buttons that close it."""

    def __init__(self, form):
        self.form = form

    def accept(self):
        Gui.Control.closeDialog()
        return True

    reject = accept


def wrapper_types(cycles=40):
    """Open and close each form in the task dialog many times, keeping the forms
    alive as panels do; every load must give each named widget its declared class."""
    from freecad_elastica.gui import quantity, resources
    kept, wrong = [], []
    for i in range(cycles):
        for name in FORMS:
            form = resources.load_ui(name)
            for child, cls in declared(name).items():
                got = type(getattr(form, child, None)).__name__
                if got != cls:
                    wrong.append((i, name, child, got))
            # unit fields as the panels make them (FreeCAD's UiLoader): deleted with a form
            # closed before, they must not come back as the widgets of a later one
            quantity.unit_fields(form, {c: "mm" for c, k in declared(name).items()
                                        if k == "QDoubleSpinBox"})
            Gui.Control.showDialog(_Shown(form))
            settle(2)
            Gui.Control.closeDialog()
            settle(2)
            kept.append(form)
    check("forms: every widget of %d loads has its declared type" % (cycles * len(FORMS)),
          not wrong, wrong[:5])


def failure_shown(doc):
    """A feature that cannot recompute: error state, Status, and the status bar say why."""
    import freecad_elastica
    from tests.freecad import support
    sk = support.bezier_sketch(doc)
    feat = freecad_elastica.make_fit(sk)
    doc.recompute()
    settle()
    check("failure: fit ok first", feat.isValid() and feat.Status.startswith("ok"), feat.Status)
    sk.delGeometry(0)
    doc.recompute()
    settle()
    bar = Gui.getMainWindow().statusBar().currentMessage()
    check("failure: error state", "Invalid" in feat.State and not feat.isValid(), feat.State)
    check("failure: Status says why", "no edges" in feat.Status, feat.Status)
    check("failure: the status bar says why", feat.Label in bar and "no edges" in bar, bar)
    guikit.shot("failed_feature.png")


#: the Combo View's default width in FreeCAD 0.20 (px)
COMBO_WIDTH = 270
INPUTS = ("QAbstractButton", "QAbstractSpinBox", "QComboBox", "QAbstractItemView")


def narrow_combo_view():
    from PySide import QtCore, QtGui
    mw = Gui.getMainWindow()
    dock = mw.findChild(QtGui.QDockWidget, "Combo View")
    mw.resizeDocks([dock], [COMBO_WIDTH], QtCore.Qt.Horizontal)
    settle()
    return dock


def fits_and_explains(name, form):
    """The form shown in the task view of a 270 px Combo View: nothing clipped, no
    horizontal scrolling, a tooltip on every input."""
    from PySide import QtGui
    settle(5)
    area = guikit.scroll_area(form)
    room = area.viewport().width()
    check("%s: Combo View about %d px wide" % (name, COMBO_WIDTH), room <= COMBO_WIDTH, room)
    need = form.minimumSizeHint().width()
    check("%s: the form's minimum width fits" % name, need <= room, (need, room))
    check("%s: no horizontal scroll bar" % name, not area.horizontalScrollBar().isVisible())
    clipped = []
    for w in form.findChildren(QtGui.QWidget):
        if w.isVisible() and w.objectName() and not w.objectName().startswith("qt_"):
            right = w.mapTo(area.viewport(), w.rect().topRight()).x()
            if right > room or w.width() < min(w.minimumSizeHint().width(), room):
                clipped.append((w.objectName(), right, w.width(), w.minimumSizeHint().width()))
    check("%s: no widget clipped or squeezed" % name, not clipped, clipped[:6])
    bare = [w.objectName() for cls in INPUTS for w in form.findChildren(getattr(QtGui, cls))
            if w.isVisible() and w.objectName() and not w.objectName().startswith("qt_")
            and not w.toolTip().strip()]
    check("%s: every input has a tooltip" % name, not bare, bare)
    guikit.shot("panel_%s_270px.png" % name)


#: what a length field may end with: FreeCAD shows the unit its schema prefers for the value
#: (0.001 mm reads "1.00 µm")
LENGTH_UNITS = ("mm", "µm", "nm", "cm", "m", "in", "\"", "ft", "'")


def unit_fields(name, form, units):
    """Lengths and angles in FreeCAD's unit-aware fields, showing their unit; a value typed
    in another unit is read in mm."""
    for field, unit in units.items():
        box = guikit.number(form, field)
        text = box.text().strip() if box is not None else ""
        shown = text.endswith(LENGTH_UNITS) if unit == "mm" else text.endswith(unit)
        check("%s: %s is a Gui::QuantitySpinBox showing its unit" % (name, field),
              box is not None and box.quantity and shown,
              box and (box.widget.metaObject().className(), text))


def panels_at_default_width(doc):
    from PySide import QtGui
    from tests.freecad import support
    from tests.freecad.test_design import two_edge_sketch
    from tests.freecad.test_piecewise import s_arcs_sketch
    narrow_combo_view()
    sk = support.bezier_sketch(doc, name="Narrow")
    doc.recompute()
    guikit.select((sk,))
    Gui.runCommand("Elastica_FitElastica")
    bars = [b for b in Gui.getMainWindow().findChildren(QtGui.QProgressBar, "progressBar")
            if not b.isHidden()]  # shown when the fit started, before any event ran
    check("fit: fitting in the background", len(bars) == 1, len(bars))
    check("fit: the fit ends", wait_until(lambda: not guikit.visible("QProgressBar", "progressBar"),
                                          120))
    form, buttons = guikit.panel("ElasticaTaskPanel")
    fits_and_explains("fit", form)
    unit_fields("fit", form, {"toleranceBox": "mm"})
    results = guikit.visible("QLabel", "resultsLabel")[0]  # the shown page's
    text, tip = results.text(), results.toolTip()
    check("fit: results in words, with units", "largest distance to your curve" in text
          and " mm" in text and "°" in text, text[:100])
    check("fit: R1-R4 explained", all(r in tip for r in ("R1", "R2", "R3", "R4")), tip[:60])
    guikit.press(buttons, "Cancel")
    arcs = s_arcs_sketch(doc)
    guikit.select((arcs,))
    Gui.runCommand("Elastica_FitPiecewise")
    settle()
    form, buttons = guikit.panel("ElasticaTaskPanel")
    page, _ = guikit.panel("ElasticaPiecewisePanel")
    page.findChild(QtGui.QPushButton, "fitButton").click()
    bar = page.findChild(QtGui.QProgressBar, "progressBar")
    wait_until(lambda: not bar.isVisible(), 300)
    fits_and_explains("piecewise", form)
    unit_fields("piecewise", page, {"toleranceBox": "mm", "maxLengthBox": "mm"})
    table = page.findChild(QtGui.QTableWidget, "segmentTable")
    heads = [table.horizontalHeaderItem(j).text() for j in range(table.columnCount())]
    check("piecewise: table headers with units", "length (mm)" in heads
          and "min bend radius (mm)" in heads and "start (°)" in heads, heads)
    check("piecewise: header tooltips", all(table.horizontalHeaderItem(j).toolTip()
                                            for j in range(table.columnCount())))
    guikit.press(buttons, "Cancel")
    ends = two_edge_sketch(doc)
    guikit.select((ends, "Edge1"), (ends, "Edge2"))
    Gui.runCommand("Elastica_BetweenEnds")
    settle()
    form, buttons = guikit.panel("ElasticaDesignPanel")
    fits_and_explains("design", form)
    unit_fields("design", form, {"startAngleBox": "°", "endAngleBox": "°"})
    guikit.press(buttons, "Cancel")


def editor_rows():
    """(name, value) text of every row of the visible property editors."""
    rows = []
    for view in guikit.visible("QTreeView"):
        model = view.model()
        if model is None or model.columnCount() < 2:
            continue

        def walk(parent):
            for r in range(model.rowCount(parent)):
                name, value = model.index(r, 0, parent), model.index(r, 1, parent)
                rows.append((str(model.data(name) or ""), str(model.data(value) or "")))
                walk(name)
        walk(view.rootIndex())
    return rows


def property_editor_units(doc):
    """The property editor shows lengths with their unit, in groups, and hides what
    does not apply (a single fit: no piecewise options)."""
    import freecad_elastica
    from tests.freecad import support
    feat = freecad_elastica.make_fit(support.bezier_sketch(doc, name="Units"))
    doc.recompute()
    tabs = [t for t in guikit.visible("QTabWidget") if t.count() >= 2]
    for t in tabs:
        for i in range(t.count()):
            if t.tabText(i) == "Model":
                t.setCurrentIndex(i)
    guikit.select((feat,))
    # the property editor fills its rows from the selection on later events: a fixed
    # number of event-loop passes was once not enough (all three checks saw no rows)
    wait_until(lambda: "Tolerance" in dict(editor_rows()), 20)
    rows = dict(editor_rows())
    check("editor: Tolerance shown with its unit", "µm" in rows.get("Tolerance", ""),
          rows.get("Tolerance"))
    check("editor: distance to the curve in mm", rows.get("Fit Distance", "").endswith("mm"),
          rows.get("Fit Distance"))
    check("editor: groups Fit and Result", "Fit" in rows and "Result" in rows,
          [k for k in rows if k in ("Fit", "Piecewise", "Result", "Elastica")])
    check("editor: piecewise options hidden in single mode", "FitTolerance" not in rows
          and "Piecewise" not in rows)
    guikit.shot("property_editor_units.png")


def preferences_apply(doc):
    """Edit > Preferences > Elastica: the page is there, what it saves is what new
    panels and features start with."""
    from PySide import QtCore, QtGui
    import freecad_elastica
    from tests.freecad import support
    from tests.freecad.test_piecewise import s_arcs_sketch
    seen = {}

    def on_page():
        dlg = QtGui.QApplication.activeModalWidget()
        if dlg is None:
            return
        tabs = [t for t in dlg.findChildren(QtGui.QTabWidget)
                if any(t.tabText(i) == "Elastica" for i in range(t.count()))]
        seen["page"] = bool(tabs)
        boxes = dlg.findChildren(QtGui.QSpinBox, "samplesBox")
        if boxes:
            boxes[0].setValue(77)  # as a designer would, then OK saves it
            seen["set"] = True
            dlg.grab().save(os.path.join(guikit.OUT, "preferences_page.png"))
        for box in dlg.findChildren(QtGui.QDialogButtonBox):
            if box.button(QtGui.QDialogButtonBox.Ok):
                box.button(QtGui.QDialogButtonBox.Ok).click()
                return
        dlg.accept()

    QtCore.QTimer.singleShot(3000, on_page)
    QtCore.QTimer.singleShot(20000, lambda: QtGui.QApplication.activeModalWidget()
                             and QtGui.QApplication.activeModalWidget().reject())
    Gui.runCommand("Std_DlgPreferences")
    settle()
    check("preferences: Elastica page listed", seen.get("page"), seen)
    saved = App.ParamGet("User parameter:BaseApp/Preferences/Mod/Elastica").GetInt("Samples", 0)
    check("preferences: the page saves the samples", seen.get("set") and saved == 77, saved)
    params = App.ParamGet("User parameter:BaseApp/Preferences/Mod/Elastica")
    params.SetFloat("PiecewiseTolerance", 0.2)
    params.SetInt("Continuity", 2)
    params.SetInt("CombTeeth", 40)
    sk = support.bezier_sketch(doc, name="Prefs")
    doc.recompute()
    guikit.select((sk,))
    Gui.runCommand("Elastica_FitElastica")
    wait_until(lambda: not guikit.visible("QProgressBar", "progressBar"), 120)
    box = guikit.visible("QSpinBox", "samplesBox")
    check("preferences: a new fit starts with the samples", box and box[0].value() == 77,
          box and box[0].value())
    form, buttons = guikit.panel("ElasticaTaskPanel")
    guikit.press(buttons, "Cancel")
    guikit.select((s_arcs_sketch(doc),))
    Gui.runCommand("Elastica_FitPiecewise")
    settle()
    tol = guikit.visible_number("toleranceBox")
    cont = guikit.visible("QComboBox", "continuityBox")
    check("preferences: a new piecewise fit starts with tolerance and continuity",
          tol and abs(tol.value() - 0.2) < 1e-12 and cont and cont[0].currentText() == "G2",
          (tol and tol.value(), cont and cont[0].currentText()))
    form, buttons = guikit.panel("ElasticaTaskPanel")
    guikit.press(buttons, "Cancel")
    feat = freecad_elastica.make_fit(sk)
    check("preferences: a new feature's comb density", feat.ViewObject.CombTeeth == 40,
          feat.ViewObject.CombTeeth)
    for name in ("Samples", "PiecewiseTolerance", "Continuity", "CombTeeth"):
        params.RemInt(name)
        params.RemFloat(name)
    # the dialog's OK wrote user.cfg, which the next GUI script (same HOME) reads
    App.saveParameter()
    check("preferences: put back", params.GetInt("Samples", -1) == -1)


def main():
    import FreeCAD as App
    Gui.activateWorkbench("ElasticaWorkbench")
    doc = App.newDocument("GuiPanels")
    settle()
    wrapper_types()
    panels_at_default_width(doc)
    property_editor_units(doc)
    preferences_apply(doc)
    failure_shown(doc)


guikit.run(main, "result_panels.json")
