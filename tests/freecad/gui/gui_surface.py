"""GUI test of Rationalize Surface, run inside FreeCAD under xvfb-run by tests/freecad/gui/run.sh.

Selects one face of a B-spline wave roof, runs the command, presses the
task panel's OK (the fit runs in a background process: the event loop keeps
turning while it does), waits for the ElasticaSurface, checks it against the
roof (sections x pieces edges on their planes, one loft per piece, one undo
step), saves screenshots, edits it through the panel (double-click), checks
a refused input, then undoes everything.  The preferences' Rationalize Surface
defaults are set for a quick run and restored afterwards.  Writes
result_surface.json and exits with 0 only when every check passed.
"""

import math
import os
import sys
import time

import FreeCAD as App
import FreeCADGui as Gui

ROOT = os.environ["ELASTICA_ROOT"]
sys.path.insert(0, ROOT)
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import OUT, check, panel, press, settle, wait_until  # noqa: E402

PARAMS = "User parameter:BaseApp/Preferences/Mod/Elastica"
SECTIONS, SAMPLES = 6, 60


def wave_roof(doc):
    """z = (5 + 2y/60)·sin(2πx/100) over [0, 125] x [0, 60], as a B-spline face."""
    grid = [[App.Vector(125.0 * i / 12, 15.0 * j,
                        (5.0 + 0.5 * j) * math.sin(2 * math.pi * (125.0 * i / 12) / 100.0))
             for j in range(5)] for i in range(13)]
    import Part
    surface = Part.BSplineSurface()
    surface.interpolate(grid)
    obj = doc.addObject("Part::Feature", "Roof")
    obj.Shape = surface.toShape()
    doc.recompute()
    return obj


def fits_narrow_combo_view(form, width=270):
    """The panel in a Combo View of its default width (about 270 px): no horizontal
    scrolling, the form's minimum width fits (as gui_panels.py checks the other panels)."""
    from PySide import QtCore, QtGui
    mw = Gui.getMainWindow()
    dock = mw.findChild(QtGui.QDockWidget, "Combo View")
    mw.resizeDocks([dock], [width], QtCore.Qt.Horizontal)
    settle(5)
    area = guikit.scroll_area(form)
    room = area.viewport().width()
    check("panel fits a %d px Combo View" % width,
          form.minimumSizeHint().width() <= room and not area.horizontalScrollBar().isVisible(),
          (form.minimumSizeHint().width(), room))
    bare = [w.objectName() for cls in ("QAbstractSpinBox", "QComboBox")
            for w in form.findChildren(getattr(QtGui, cls)) if not w.toolTip().strip()]
    check("every input has a tooltip", not bare, bare)


def main():
    from freecad_elastica.gui import surface_job
    params = App.ParamGet(PARAMS)
    params.SetInt("SurfaceSections", SECTIONS)
    params.SetInt("SurfaceSamples", SAMPLES)
    try:
        run_command(surface_job)
    finally:
        params.RemInt("SurfaceSections")
        params.RemInt("SurfaceSamples")


def run_command(surface_job):
    Gui.activateWorkbench("ElasticaWorkbench")
    settle()
    doc = App.newDocument("GuiSurface")
    doc.UndoMode = 1
    roof = wave_roof(doc)
    Gui.SendMsgToActiveView("ViewFit")
    cmd = Gui.Command.get("Elastica_RationalizeSurface")
    check("command registered", cmd is not None)
    Gui.Selection.clearSelection()
    settle()
    check("inactive without selection", not cmd.isActive())
    Gui.Selection.addSelection(roof, "Edge1")
    settle()
    check("inactive for an edge", not cmd.isActive())
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(roof, "Face1")
    settle()
    check("active for one face", cmd.isActive())

    names = set(o.Name for o in doc.Objects)
    undo = doc.UndoCount
    Gui.runCommand("Elastica_RationalizeSurface")
    settle()
    form, buttons = panel("ElasticaSurfacePanel")
    check("task panel open", form is not None and buttons is not None)
    if form is None:
        return
    check("panel starts from the defaults: normal Y, the preferences' sections",
          (form.normalXBox.value(), form.normalYBox.value(), form.normalZBox.value(),
           form.sectionsBox.value(), form.samplesBox.value()) == (0, 1, 0, SECTIONS, SAMPLES))
    fits_narrow_combo_view(form)
    guikit.shot("rationalize_surface_panel.png")
    started = time.monotonic()
    press(buttons, "Ok")
    returned = time.monotonic() - started
    mw = Gui.getMainWindow()
    check("OK returns while the fit runs in the background, the panel busy",
          bool(surface_job.RUNNING) and returned < 5.0 and form.progressBar.isVisible(),
          "%.2f s" % returned)
    check("status bar says it is fitting", "Rationalize Surface: fitting" in
          mw.statusBar().currentMessage(), mw.statusBar().currentMessage())
    check("fit finished", wait_until(lambda: not surface_job.RUNNING, 300, step=0.05),
          "%.1f s" % (time.monotonic() - started))
    settle()
    check("panel closed", panel("ElasticaSurfacePanel")[0] is None)
    new = [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - names]
    feats = [o for o in new if type(getattr(o, "Proxy", None)).__name__ == "ElasticaSurface"]
    check("one new object, an ElasticaSurface", len(new) == 1 and len(feats) == 1,
          [o.Name for o in new])
    if not feats:
        return
    feat = feats[0]
    check("one undo step", doc.UndoCount == undo + 1, doc.UndoCount - undo)
    check("feature ok", feat.Status.startswith("ok") and "Invalid" not in feat.State, feat.Status)
    check("defaults: normal Y (the roof faces Z; Y is its shorter side), the preferences' "
          "sections", (feat.Normal - App.Vector(0, 1, 0)).Length < 1e-12
          and feat.Sections == SECTIONS and feat.Samples == SAMPLES,
          (feat.Normal, feat.Sections, feat.Samples))
    shape = feat.Shape
    edges = [c for c in shape.childShapes() if c.ShapeType == "Edge"]
    faces = [c for c in shape.childShapes() if c.ShapeType == "Face"]
    check("valid shape: sections x pieces edges, one loft per piece",
          shape.isValid() and feat.Pieces >= 1 and len(edges) == SECTIONS * feat.Pieces
          and len(faces) == feat.Pieces, (len(edges), len(faces), feat.Pieces))
    ys = sorted({round(sum(p.y for p in e.discretize(Number=5)) / 5, 6) for e in edges})
    flat = all(max(abs(p.y - e.discretize(Number=5)[0].y) for p in e.discretize(Number=20)) < 1e-7
               for e in edges)
    check("edges lie in %d planes y = d" % SECTIONS, len(ys) == SECTIONS and flat, ys)
    check("within tolerance; lofts within 2x", feat.MaxDistance.Value <= feat.Tolerance.Value
          and 0 < feat.LoftDeviation.Value <= 2 * feat.Tolerance.Value,
          (feat.MaxDistance, feat.LoftDeviation, feat.Tolerance))
    vp = type(getattr(feat.ViewObject, "Proxy", None)).__name__
    check("view provider with the command's icon", vp == "ViewProviderElasticaSurface"
          and os.path.isfile(feat.ViewObject.Proxy.getIcon()), vp)
    check("status bar reports the result", feat.Label in mw.statusBar().currentMessage(),
          mw.statusBar().currentMessage())

    roof.ViewObject.Visibility = False  # the lofts lie on the roof: show them alone
    Gui.Selection.clearSelection()
    view = Gui.ActiveDocument.ActiveView
    view.viewIsometric()
    Gui.SendMsgToActiveView("ViewFit")
    settle(10)
    os.makedirs(OUT, exist_ok=True)
    shot = os.path.join(OUT, "rationalize_surface_3d.png")
    view.saveImage(shot, 1200, 800, "Current")
    Gui.Selection.addSelection(feat)  # its properties in the property editor
    settle()
    guikit.shot("rationalize_surface.png")
    drawn = guikit.drawn_pixels(shot)
    check("screenshot saved, curves drawn in it", drawn > 500, "%s: %d pixels" % (shot, drawn))
    Gui.Selection.clearSelection()

    edit(doc, feat, surface_job)
    refused(doc, roof)
    for _ in range(2):  # the edit, then the creation
        doc.undo()
    settle()
    check("undo removes it", set(o.Name for o in doc.Objects) == names)


def edit(doc, feat, surface_job):
    """Double-click -> the panel with the feature's inputs; 4 sections; OK updates it."""
    undo = doc.UndoCount
    Gui.ActiveDocument.setEdit(feat.Name, 0)
    settle()
    form, buttons = panel("ElasticaSurfacePanel")
    check("edit panel open with the feature's inputs",
          form is not None and form.sectionsBox.value() == SECTIONS)
    if form is None:
        return
    form.sectionsBox.setValue(4)
    press(buttons, "Ok")
    check("edit fitted", wait_until(lambda: not surface_job.RUNNING, 300, step=0.05))
    settle()
    edges = [c for c in feat.Shape.childShapes() if c.ShapeType == "Edge"]
    check("edit applied: 4 sections, one undo step", feat.Sections == 4
          and feat.SectionCount == 4 and len(edges) == 4 * feat.Pieces
          and doc.UndoCount == undo + 1 and "Touched" not in feat.State,
          (feat.SectionCount, len(edges), doc.UndoCount - undo, feat.State))
    check("edit panel closed", panel("ElasticaSurfacePanel")[0] is None)


def refused(doc, roof):
    """A zero normal: the panel says why and stays open; Cancel leaves the document alone."""
    names = set(o.Name for o in doc.Objects)
    undo = doc.UndoCount
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(roof, "Face1")
    settle()
    Gui.runCommand("Elastica_RationalizeSurface")
    settle()
    form, buttons = panel("ElasticaSurfacePanel")
    if not check("panel open again", form is not None):
        return
    for box in (form.normalXBox, form.normalYBox, form.normalZBox):
        box.setValue(0.0)
    press(buttons, "Ok")
    check("zero normal refused in the panel", panel("ElasticaSurfacePanel")[0] is not None
          and "zero vector" in form.statusLabel.text(), form.statusLabel.text())
    press(buttons, "Cancel")
    check("cancel closes it, nothing changed", panel("ElasticaSurfacePanel")[0] is None
          and set(o.Name for o in doc.Objects) == names and doc.UndoCount == undo)


guikit.run(main, "result_surface.json")
