"""GUI test of Fit Piecewise Elastica and Elastica Between Ends (run by run.sh).

Runs both commands from a selection, presses the panels' buttons (Fit,
Export, OK), checks the objects and their geometry (joins on the written
B-splines, ends and end directions of the designed curve), edits the
ElasticaFit through both modes of its panel (undo and redo included) and an
older ElasticaPiecewise, then saves screenshots.  Writes result_piecewise_design.json and exits with 0 only
when every check passed.
"""

import math
import os
import sys
import tempfile

import FreeCAD as App
import FreeCADGui as Gui

ROOT = os.environ["ELASTICA_ROOT"]
OUT = os.environ.get("ELASTICA_TEST_OUTPUT") or os.path.join(ROOT, "test-output", "gui")
sys.path.insert(0, ROOT)
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import check, press, select, settle  # noqa: E402

guikit.WAIT_FOR_FITS = True   # fits run in the background: settle waits for them


def panel(name):
    from PySide import QtGui
    mw = Gui.getMainWindow()
    forms = [w for w in mw.findChildren(QtGui.QWidget, name) if w.isVisible()]
    boxes = [b for b in mw.findChildren(QtGui.QDialogButtonBox) if b.isVisible()
             and b.button(QtGui.QDialogButtonBox.Ok) is not None]
    return (forms[0] if forms else None), (boxes[0] if boxes else None)


def wait_until(predicate, timeout):
    import time
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        settle(1)
        time.sleep(0.02)
    return bool(predicate())


def touched(doc):
    return [o.Name for o in doc.Objects if "Touched" in o.State or "Invalid" in o.State]


def angle(v):
    return math.atan2(v.y, v.x)


def piecewise(doc):
    from PySide import QtGui
    from tests.freecad import support, test_piecewise
    sk = test_piecewise.s_arcs_sketch(doc)
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    before = support.sketch_state(sk)
    cmd = Gui.Command.get("Elastica_FitPiecewise")
    select()
    check("piecewise: inactive without selection", not cmd.isActive())
    select((box,))
    check("piecewise: inactive for a solid", not cmd.isActive())
    select((sk,))
    check("piecewise: active for a sketch", cmd.isActive())
    names, undo = set(o.Name for o in doc.Objects), doc.UndoCount
    Gui.runCommand("Elastica_FitPiecewise")
    settle()
    form, buttons = panel("ElasticaPiecewisePanel")
    check("piecewise: task panel open", form is not None and buttons is not None)
    form.findChild(QtGui.QSpinBox, "samplesBox").setValue(120)
    form.findChild(QtGui.QPushButton, "fitButton").click()
    Gui.updateGui()  # not settle(): that waits for the fit
    bar = form.findChild(QtGui.QProgressBar, "progressBar")
    check("piecewise: fitting in the background", bar.isVisible())
    check("piecewise: the fit ends", wait_until(lambda: not bar.isVisible(), 300))
    # live preview: a changed tolerance refits after a moment, no button pressed
    label = form.findChild(QtGui.QLabel, "resultsLabel")
    tol_box = guikit.number(form, "toleranceBox")
    tol = round(tol_box.value() * 1.5, 5)
    tol_box.setValue(tol)
    want = "(tolerance %g mm)" % tol
    check("piecewise: live refit starts", wait_until(lambda: bar.isVisible() or want in label.text(), 10))
    wait_until(lambda: not bar.isVisible(), 300)
    check("piecewise: live refit shows the new tolerance's fit", want in label.text(),
          label.text()[:200])
    table = form.findChild(QtGui.QTableWidget, "segmentTable")
    rows = table.rowCount()
    check("piecewise: the table lists the pieces", rows >= 2, rows)
    path = os.path.join(tempfile.mkdtemp(), "segments.csv")
    real = QtGui.QFileDialog.getSaveFileName
    QtGui.QFileDialog.getSaveFileName = staticmethod(lambda *a, **k: (path, "CSV (*.csv)"))
    try:
        form.findChild(QtGui.QPushButton, "exportButton").click()
        settle()
    finally:
        QtGui.QFileDialog.getSaveFileName = real
    lines = open(path).read().splitlines() if os.path.exists(path) else []
    check("piecewise: export wrote the CSV", len(lines) == rows + 1, len(lines))
    os.makedirs(OUT, exist_ok=True)
    Gui.getMainWindow().grab().save(os.path.join(OUT, "piecewise_panel.png"))
    press(buttons, "Ok")
    check("piecewise: panel closed", panel("ElasticaPiecewisePanel")[0] is None)
    new = [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - names]
    sketches = [o for o in new if o.TypeId == "Sketcher::SketchObject"]
    feats = [o for o in new if type(getattr(o, "Proxy", None)).__name__ == "ElasticaFit"]
    check("piecewise: one sketch and one ElasticaFit", len(sketches) == 1 and len(feats) == 1,
          [o.Name for o in new])
    check("piecewise: one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    check("piecewise: source unchanged", support.sketch_state(sk) == before)
    out = sketches[0]
    geos = out.Geometry
    check("piecewise: one B-spline per piece", len(geos) == rows
          and all(g.TypeId == "Part::GeomBSplineCurve" for g in geos), len(geos))
    gaps = [(a.value(a.LastParameter) - b.value(b.FirstParameter)).Length
            for a, b in zip(geos[:-1], geos[1:])]
    turns = [abs(math.remainder(angle(a.tangent(a.LastParameter)[0])
                                - angle(b.tangent(b.FirstParameter)[0]), 2 * math.pi))
             for a, b in zip(geos[:-1], geos[1:])]
    check("piecewise: joins coincident and tangent", max(gaps) < 1e-9 and max(turns) < 1e-9,
          (max(gaps), max(turns)))
    check("piecewise: endpoint tangent constraints at the joins",
          [(c.Type, c.First, c.FirstPos, c.Second, c.SecondPos) for c in out.Constraints]
          == [("Tangent", i, 2, i + 1, 1) for i in range(rows - 1)])
    feat = feats[0]
    check("piecewise: feature in piecewise mode", feat.Mode == "piecewise"
          and feat.Status.startswith("ok") and feat.Pieces == rows, (feat.Mode, feat.Status))
    check("piecewise: view provider", type(feat.ViewObject.Proxy).__name__
          == "ViewProviderElasticaFit")
    edit_modes(doc, feat, rows)
    legacy(doc, feat, rows)
    return sk


def mode_box():
    from PySide import QtGui
    boxes = [b for b in Gui.getMainWindow().findChildren(QtGui.QComboBox, "modeBox")
             if b.isVisible()]
    return boxes[0] if boxes else None


def edit_modes(doc, feat, rows):
    """Edit the ElasticaFit: the panel offers the mode; each mode shows its page."""
    from PySide import QtGui
    Gui.Selection.clearSelection()
    Gui.ActiveDocument.setEdit(feat.Name, 0)
    settle()
    box = mode_box()
    check("mode: edit panel offers the mode, piecewise chosen",
          box is not None and box.isEnabled() and box.currentIndex() == 1)
    form, buttons = panel("ElasticaPiecewisePanel")
    shown = form.findChild(QtGui.QTableWidget, "segmentTable").rowCount() if form else -1
    check("mode: edit panel shows the pieces", shown == rows, shown)
    Gui.SendMsgToActiveView("ViewFit")
    settle()
    Gui.getMainWindow().grab().save(os.path.join(OUT, "fit_panel_piecewise_mode.png"))
    box.setCurrentIndex(0)  # single: that page fits at once
    settle()
    single, _ = panel("ElasticaFitPanel")
    text = single.findChild(QtGui.QLabel, "resultsLabel").text() if single else ""
    check("mode: single page shown and fitted", single is not None
          and panel("ElasticaPiecewisePanel")[0] is None and "R4" in text, text[:60])
    Gui.getMainWindow().grab().save(os.path.join(OUT, "fit_panel_single_mode.png"))
    undo = doc.UndoCount
    press(buttons, "Ok")
    check("mode: OK in single mode", feat.Mode == "single" and feat.Kind != "piecewise"
          and feat.Pieces == 0 and len(feat.Shape.Edges) == 1, (feat.Mode, feat.Kind, feat.Status))
    check("mode: the edit is one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    check("mode: nothing left Touched after OK", not touched(doc), touched(doc))
    # back to piecewise: the pieces are still known, the table shows without fitting
    Gui.ActiveDocument.setEdit(feat.Name, 0)
    settle()
    mode_box().setCurrentIndex(1)
    settle()
    form, buttons = panel("ElasticaPiecewisePanel")
    shown = form.findChild(QtGui.QTableWidget, "segmentTable").rowCount() if form else -1
    check("mode: piecewise page keeps the pieces", shown == rows, shown)
    press(buttons, "Ok")
    check("mode: OK in piecewise mode", feat.Mode == "piecewise" and feat.Pieces == rows
          and len(feat.Shape.Edges) == rows, (feat.Mode, feat.Status))
    check("mode: nothing Touched after OK (piecewise)", not touched(doc), touched(doc))
    doc.undo()
    doc.recompute()
    check("mode: undo goes back to single", feat.Mode == "single" and feat.Pieces == 0,
          (feat.Mode, feat.Pieces))
    doc.redo()
    doc.recompute()
    check("mode: redo goes to piecewise", feat.Mode == "piecewise" and feat.Pieces == rows,
          (feat.Mode, feat.Pieces, feat.Status))


def legacy(doc, feat, rows):
    """An ElasticaPiecewise (older documents) still recomputes and edits, piecewise only."""
    from PySide import QtGui
    from freecad_elastica.app import piecewise_feature
    from freecad_elastica.gui import piecewise_view
    old = doc.addObject("Part::FeaturePython", "ElasticaPiecewise")
    piecewise_feature.ElasticaPiecewise(old)
    piecewise_view.ViewProviderElasticaPiecewise(old.ViewObject)
    old.Source = feat.Source
    piecewise_feature.set_options(old, feat.Proxy.piecewise.options_of(feat))
    for name in ("PiecesData", "InputsKey", "SegmentTable"):  # as saved: no refit needed
        setattr(old, name, getattr(feat, name))
    doc.recompute()
    check("legacy: ElasticaPiecewise recomputes", old.Status.startswith("ok")
          and old.Pieces == rows, old.Status)
    Gui.ActiveDocument.setEdit(old.Name, 0)
    settle()
    box = mode_box()
    form, buttons = panel("ElasticaPiecewisePanel")
    check("legacy: piecewise page only", form is not None and box is not None
          and not box.isEnabled())
    press(buttons, "Ok")  # OK fits first if the page holds no fit, then applies it
    wait_until(lambda: panel("ElasticaPiecewisePanel")[0] is None, 300)
    check("legacy: edit applied", panel("ElasticaPiecewisePanel")[0] is None
          and old.Status.startswith("ok") and old.Pieces == rows, old.Status)


def between_ends(doc):
    from PySide import QtGui
    from tests.freecad import test_design
    sk = test_design.two_edge_sketch(doc, App.Placement(App.Vector(0, 0, -40), App.Rotation()))
    doc.recompute()
    cmd = Gui.Command.get("Elastica_BetweenEnds")
    select((sk, "Edge1"))
    check("design: inactive for one edge", not cmd.isActive())
    select((sk, "Edge1"), (sk, "Edge2"))
    check("design: active for two edges", cmd.isActive())
    names, undo = set(o.Name for o in doc.Objects), doc.UndoCount
    Gui.runCommand("Elastica_BetweenEnds")
    settle()
    form, buttons = panel("ElasticaDesignPanel")
    check("design: task panel open", form is not None and buttons is not None)
    text = form.findChild(QtGui.QLabel, "resultsLabel").text()
    check("design: panel shows the energy", "energy" in text and "converged" in text, text[:80])
    form.findChild(QtGui.QSpinBox, "nBox").setValue(20)
    Gui.getMainWindow().grab().save(os.path.join(OUT, "design_panel.png"))
    press(buttons, "Ok")
    new = [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - names]
    sketches = [o for o in new if o.TypeId == "Sketcher::SketchObject"]
    feats = [o for o in new if type(getattr(o, "Proxy", None)).__name__ == "ElasticaDesign"]
    check("design: one sketch and one feature", len(sketches) == 1 and len(feats) == 1,
          [o.Name for o in new])
    check("design: one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    segs = [g for g in sketches[0].Geometry if g.TypeId == "Part::GeomLineSegment"]
    check("design: N + 1 links", len(segs) == 21, len(segs))
    a, b = segs[0], segs[-1]
    ok = ((a.StartPoint - App.Vector(0, 0, 0)).Length < 1e-9
          and (b.EndPoint - App.Vector(80, 30, 0)).Length < 1e-9
          and abs(angle(a.EndPoint - a.StartPoint)) < 1e-9
          and abs(angle(b.EndPoint - b.StartPoint) + math.pi / 2) < 1e-9)
    check("design: ends and directions continue the edges", ok,
          (a.StartPoint, b.EndPoint))
    feat = feats[0]
    check("design: feature ok", feat.Status.startswith("ok") and feat.Converged, feat.Status)
    # editing the feature: N changes, the shape follows
    Gui.Selection.clearSelection()
    Gui.ActiveDocument.setEdit(feat.Name, 0)
    settle()
    form, buttons = panel("ElasticaDesignPanel")
    check("design: edit panel open", form is not None)
    form.findChild(QtGui.QSpinBox, "nBox").setValue(12)
    press(buttons, "Ok")
    wire = [w for w in feat.Shape.SubShapes if w.ShapeType == "Wire"]
    check("design: edit applied", feat.N == 12 and wire and len(wire[0].Edges) == 13,
          (feat.N, len(wire[0].Edges) if wire else None))
    check("design: nothing Touched after OK", not touched(doc), touched(doc))
    sk.movePoint(0, 2, App.Vector(10, 5, 0))
    doc.recompute()
    v = feat.Shape.Vertexes
    first = min(v, key=lambda x: (feat.Placement.inverse().multVec(x.Point)
                                  - App.Vector(10, 5, 0)).Length)
    check("design: feature follows the moved edge",
          (feat.Placement.inverse().multVec(first.Point) - App.Vector(10, 5, 0)).Length < 1e-9)


def main():
    Gui.activateWorkbench("ElasticaWorkbench")
    settle()
    doc = App.newDocument("GuiPiecewise")
    doc.UndoMode = 1
    piecewise(doc)
    between_ends(doc)
    Gui.SendMsgToActiveView("ViewFit")
    settle(10)
    view = Gui.ActiveDocument.ActiveView
    view.viewTop()
    Gui.SendMsgToActiveView("ViewFit")
    settle(5)
    shot = os.path.join(OUT, "piecewise_design_3d.png")
    view.saveImage(shot, 1200, 800, "Current")
    Gui.getMainWindow().grab().save(os.path.join(OUT, "piecewise_design.png"))
    drawn = guikit.drawn_pixels(shot)
    check("screenshot saved, curves drawn in it", drawn > 500, "%s: %d pixels" % (shot, drawn))


guikit.run(main, "result_piecewise_design.json")
