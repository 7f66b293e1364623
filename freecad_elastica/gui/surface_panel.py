"""Task panel of Rationalize Surface, and of editing an ElasticaSurface.

The panel opens with the inputs a new feature would get (surface_job.defaults:
the default axis, the preferences) or the feature's own.  OK cuts the face
and fits its sections in the background (surface_job: a separate process;
the panel shows a busy bar and stays responsive); when the answer comes the
feature is added, or updated with the answer so that its recompute does not
fit again in the GUI thread, in one undo step, and the panel closes.  A
refused input or a failed fit is shown in the panel, which stays open.
Cancel stops a running fit; nothing in the document changes.
"""

import html

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

from ..app import surface_feature, surface_fit
from . import quantity, resources, surface_job


class SurfaceTaskPanel:
    def __init__(self, obj, sub, feature=None):
        self.obj, self.sub, self.feature = obj, sub, feature
        self.run = None
        self.form = resources.load_ui("surface_panel")
        quantity.unit_fields(self.form, {"spacingBox": "mm", "toleranceBox": "mm"})
        self.form.setWindowIcon(QtGui.QIcon(resources.icon("RationalizeSurface")))
        self.form.faceLabel.setText("Face <b>%s.%s</b>" % (html.escape(obj.Label), html.escape(sub)))
        if feature is not None:
            self.form.setWindowTitle("Edit %s" % feature.Label)
            normal, opts = tuple(feature.Normal), surface_feature.options_of(feature)
        else:
            normal, opts = surface_job.defaults(surface_feature.source_face(obj, [sub]))
        self.set_widgets(normal, opts)
        self.set_busy(False)

    def set_widgets(self, normal, opts):
        f = self.form
        for box, value in zip((f.normalXBox, f.normalYBox, f.normalZBox), normal):
            box.setValue(float(value))
        f.sectionsBox.setValue(opts["count"])
        f.spacingBox.setValue(opts["spacing"])
        f.toleranceBox.setValue(opts["tolerance"])
        f.continuityBox.setCurrentIndex(surface_fit.CONTINUITIES.index(opts["continuity"]))
        f.samplesBox.setValue(opts["samples"])

    def inputs(self):
        f = self.form
        normal = (f.normalXBox.value(), f.normalYBox.value(), f.normalZBox.value())
        return normal, {"count": f.sectionsBox.value(), "spacing": f.spacingBox.value(),
                        "tolerance": f.toleranceBox.value(),
                        "continuity": f.continuityBox.currentText(),
                        "samples": f.samplesBox.value()}

    def set_busy(self, busy, text=None):
        f = self.form
        f.progressBar.setVisible(busy)
        for group in (f.planesGroup, f.fitGroup):
            group.setEnabled(not busy)
        if text is not None:
            f.statusLabel.setText(text)

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        if self.run is not None:  # already fitting: OK again waits for it
            return False
        normal, opts = self.inputs()
        self.set_busy(True, "Fitting the sections in the background…")
        self.run = surface_job.start(self.obj, self.sub, normal=normal, feature=self.feature,
                                     on_finished=self.finished, **opts)
        return False  # the panel closes when the feature is made (finished)

    def finished(self, run):
        self.run = None
        if run.feature is None:
            self.set_busy(False, "<span style='color:#b00'>%s</span>" % html.escape(run.error or ""))
            return
        self.feature = run.feature
        self.set_busy(False, run.feature.Status)
        Gui.Control.closeDialog()
        if Gui.ActiveDocument is not None:
            Gui.ActiveDocument.resetEdit()

    def reject(self):
        if self.run is not None:
            self.run.cancel()
            self.run = None
        Gui.Control.closeDialog()
        if self.feature is not None and Gui.ActiveDocument is not None:
            Gui.ActiveDocument.resetEdit()
        return True

    def wait(self, timeout=600.0):
        """Run the event loop until the fit in progress ends (for macros and tests)."""
        import time
        end = time.monotonic() + timeout
        while self.run is not None and time.monotonic() < end:
            QtGui.QApplication.processEvents()
            time.sleep(0.01)
        return self.run is None


def open_for(feature):
    """Open the panel on an ElasticaSurface (double-click, Edit)."""
    link = feature.Source
    if not link or link[0] is None or not link[1]:
        App.Console.PrintError("%s has no face to rationalize\n" % feature.Label)
        return False
    Gui.Control.showDialog(SurfaceTaskPanel(link[0], link[1][0], feature=feature))
    return True
