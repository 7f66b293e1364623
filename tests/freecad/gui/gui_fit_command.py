"""GUI test, run inside FreeCAD under xvfb-run by tests/freecad/gui/run.sh.

Starts from FreeCAD as the user has it (the add-on installed in a fresh user
Mod folder), activates the workbench, selects a sketch, runs Fit Elastica
through its command, accepts the task panel with its OK button, checks the new
objects and their geometry, then saves a screenshot.  Writes result.json and
exits with 0 only when every check passed.
"""

import os
import sys

import FreeCAD as App
import FreeCADGui as Gui

ROOT = os.environ["ELASTICA_ROOT"]
OUT = os.environ.get("ELASTICA_TEST_OUTPUT") or os.path.join(ROOT, "test-output", "gui")
sys.path.insert(0, ROOT)
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import check, press, settle  # noqa: E402

guikit.WAIT_FOR_FITS = True   # fits run in the background: settle waits for them


def panel_widgets():
    from PySide import QtGui
    mw = Gui.getMainWindow()
    forms = [w for w in mw.findChildren(QtGui.QWidget, "ElasticaFitPanel") if w.isVisible()]
    boxes = [b for b in mw.findChildren(QtGui.QDialogButtonBox) if b.isVisible()
             and b.button(QtGui.QDialogButtonBox.Ok) is not None]
    return (forms[0] if forms else None), (boxes[0] if boxes else None)


def main():
    from tests.freecad import support
    from freecad_elastica.app import edges_in

    check("workbench listed", "ElasticaWorkbench" in Gui.listWorkbenches())
    Gui.activateWorkbench("ElasticaWorkbench")
    settle()
    check("workbench active", Gui.activeWorkbench().name() == "ElasticaWorkbench")
    doc = App.newDocument("GuiFit")
    doc.UndoMode = 1
    sk = support.bezier_sketch(doc, placement=support.tilted())
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    before = support.sketch_state(sk)
    cmd = Gui.Command.get("Elastica_FitElastica")
    Gui.Selection.clearSelection()
    settle()
    check("inactive without selection", not cmd.isActive())
    Gui.Selection.addSelection(box)
    settle()
    check("inactive for a solid", not cmd.isActive())
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(sk)
    settle()
    check("active for a sketch", cmd.isActive())

    undo = doc.UndoCount
    names = set(o.Name for o in doc.Objects)
    Gui.runCommand("Elastica_FitElastica")
    settle()
    form, buttons = panel_widgets()
    check("task panel open", form is not None and buttons is not None)
    text = form.findChild(__import__("PySide").QtGui.QLabel, "resultsLabel").text()
    check("panel shows the distance to the curve, in mm, and the residuals",
          "largest distance to your curve" in text and " mm" in text and "R4" in text, text[:80])
    # live preview: an option changed refits after a moment, no button pressed
    QtGui = __import__("PySide").QtGui
    label = form.findChild(QtGui.QLabel, "resultsLabel")
    guikit.number(form, "toleranceBox").setValue(0.0037)
    bar = form.findChild(QtGui.QProgressBar, "progressBar")
    started = guikit.wait_until(lambda: bar.isVisible() or "tolerance 0.0037 mm" in label.text(), 10)
    settle()
    check("live: a changed tolerance refits without Fit", started
          and "tolerance 0.0037 mm" in label.text(), label.text()[:200])
    guikit.number(form, "toleranceBox").setValue(0.001)
    guikit.wait_until(lambda: "tolerance 0.001 mm" in label.text(), 30)
    settle()
    check("live: and back", "tolerance 0.001 mm" in label.text(), label.text()[:200])
    form.findChild(__import__("PySide").QtGui.QCheckBox, "showCombBox").setChecked(True)
    settle()
    os.makedirs(OUT, exist_ok=True)
    Gui.getMainWindow().grab().save(os.path.join(OUT, "task_panel.png"))
    press(buttons, "Ok")
    check("panel closed", panel_widgets()[0] is None)
    new = [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - names]
    sketches = [o for o in new if o.TypeId == "Sketcher::SketchObject"]
    fits = [o for o in new if getattr(getattr(o, "Proxy", None), "__class__", type).__name__ == "ElasticaFit"]
    check("one sketch and one ElasticaFit", len(sketches) == 1 and len(fits) == 1, [o.Name for o in new])
    check("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    check("source unchanged", support.sketch_state(sk) == before)
    curve = edges_in.planar_curve(sk, (), 100)
    ref = support.engine_fit(curve.points)
    out = sketches[0]
    spline = [g for g in out.Geometry if g.TypeId == "Part::GeomBSplineCurve"][0].toShape()
    spline.Placement = out.Placement
    d = support.distance_curve_elastica(spline, ref, curve.placement)
    check("sketch B-spline within 1e-3 of the engine's elastica", d <= 1e-3, d)
    fit = fits[0]
    d = support.distance_curve_elastica(fit.Shape.Edges[0], ref, curve.placement)
    check("ElasticaFit shape within tolerance", d <= fit.Tolerance, d)
    check("ElasticaFit view provider", fit.ViewObject.Proxy.__class__.__name__ == "ViewProviderElasticaFit")
    check("comb drawn", fit.ViewObject.ShowComb and fit.ViewObject.Proxy.comb_root.getNumChildren() > 0)
    link = getattr(out, "FollowsFit", None)
    check("the sketch follows its feature", link is not None and link.Name == fit.Name)

    # the comb toggle works on the selected fit
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(fit)
    settle()
    toggle = Gui.Command.get("Elastica_ToggleComb")
    check("comb toggle active for a fit", toggle.isActive())
    Gui.runCommand("Elastica_ToggleComb")
    settle()
    check("comb toggled off", not fit.ViewObject.ShowComb
          and fit.ViewObject.Proxy.comb_root.getNumChildren() == 0)
    fit.ViewObject.ShowComb = True
    fit.ViewObject.ShowSourceComb = True
    settle()
    check("fit and source combs drawn", fit.ViewObject.Proxy.comb_root.getNumChildren() == 2)

    # double-click edits the feature in the same panel
    Gui.Selection.clearSelection()
    Gui.ActiveDocument.setEdit(fit.Name, 0)
    settle()
    form, buttons = panel_widgets()
    check("edit panel open", form is not None)
    form.findChild(__import__("PySide").QtGui.QSpinBox, "samplesBox").setValue(60)
    press(buttons, "Ok")
    check("edit applied", fit.Samples == 60 and fit.Status.startswith("ok"), fit.Status)
    import Part
    spline = [g for g in out.Geometry if g.TypeId == "Part::GeomBSplineCurve"][0].toShape()
    spline.Placement = out.Placement
    gap = max(fit.Shape.distToShape(Part.Vertex(p))[0] for p in spline.discretize(30))
    check("edit: the sketch shows the refitted curve", gap < 1e-6, gap)

    # Fit Discrete Elastica: a sketch holding the polyline (its natural form) and the B-spline
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(sk)
    settle()
    names = set(o.Name for o in doc.Objects)
    Gui.runCommand("Elastica_FitDiscreteElastica")
    settle()
    form, buttons = panel_widgets()
    QtGui = __import__("PySide").QtGui
    form.findChild(QtGui.QComboBox, "createBox").setCurrentIndex(1)  # sketch only
    press(buttons, "Ok")
    new = [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - names]
    check("discrete: one new sketch", len(new) == 1 and new[0].TypeId == "Sketcher::SketchObject")
    dref = support.engine_fit_discrete(curve.points)
    segs = [g for g in new[0].Geometry if g.TypeId == "Part::GeomLineSegment"]
    import numpy as np
    verts = np.array([(g.StartPoint.x, g.StartPoint.y) for g in segs] + [(segs[-1].EndPoint.x, segs[-1].EndPoint.y)])
    check("discrete: polyline is the engine's", verts.shape == dref.points.shape
          and np.abs(verts - dref.points).max() < 1e-7, verts.shape)

    os.makedirs(OUT, exist_ok=True)
    Gui.SendMsgToActiveView("ViewFit")
    settle(10)
    shot = os.path.join(OUT, "fit_elastica.png")
    Gui.getMainWindow().grab().save(shot)
    drawn = guikit.drawn_pixels(shot)
    check("screenshot saved, curves drawn in it", drawn > 500, "%s: %d pixels" % (shot, drawn))
    # grab() misses the OpenGL view under Xvfb; the view renders itself off screen
    view = Gui.ActiveDocument.ActiveView
    view.viewTop()
    Gui.SendMsgToActiveView("ViewFit")
    settle(5)
    view.saveImage(os.path.join(OUT, "fit_elastica_3d.png"), 1200, 800, "Current")

    # a closed curve: the command runs, the panel says why, OK writes nothing
    circle = doc.addObject("Sketcher::SketchObject", "Circle")
    import Part
    circle.addGeometry(Part.Circle(App.Vector(), App.Vector(0, 0, 1), 10), False)
    doc.recompute()
    names = set(o.Name for o in doc.Objects)
    undo = doc.UndoCount
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(circle)
    settle()
    Gui.runCommand("Elastica_FitElastica")
    settle()
    form, buttons = panel_widgets()
    text = form.findChild(__import__("PySide").QtGui.QLabel, "resultsLabel").text() if form else ""
    check("closed curve: message in the panel", "closed" in text, text[:120])
    press(buttons, "Ok")
    check("closed curve: OK keeps the panel open", panel_widgets()[0] is not None)
    press(panel_widgets()[1], "Cancel")
    check("closed curve: nothing written", set(o.Name for o in doc.Objects) == names
          and doc.UndoCount == undo)
    Gui.getMainWindow().grab().save(os.path.join(OUT, "closed_curve_refused.png"))


guikit.run(main, "result.json")
