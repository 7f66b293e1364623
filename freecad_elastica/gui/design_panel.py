"""Task panel of Elastica Between Ends, and of editing an ElasticaDesign.

A design takes milliseconds, so the panel designs when it opens and on
"Design again"; the preview is not part of the document.  OK writes the
objects in one undo transaction; editing a feature opens its transaction
when the panel opens and Cancel aborts it.  Failures go to the panel.
"""

import html
import math
import traceback

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

from ..app import design_api, design_curve, design_feature, sketch_follow
from . import coin_lines, quantity, resources

CREATE = ("both", "sketch", "feature")
PREVIEW_COLOR = (0.55, 0.2, 0.7)


class DesignTaskPanel:
    def __init__(self, first=None, second=None, feature=None):
        if feature is not None:
            first, second = design_feature.picks(feature)
        self.first, self.second, self.feature = first, second, feature
        self.design = None
        self.node = self.graph = None
        self.form = resources.load_ui("design_panel")
        quantity.unit_fields(self.form, {"startAngleBox": "deg", "endAngleBox": "deg"})
        self.form.setWindowIcon(QtGui.QIcon(resources.icon("ElasticaBetweenEnds")))
        self.form.picksLabel.setText("From <b>%s.%s</b> to <b>%s.%s</b>" % tuple(
            html.escape(t) for t in (first[0].Label, first[1], second[0].Label, second[1])))
        opts = design_curve.options() if feature is None else design_feature.options_of(feature)
        self.set_widgets(opts)
        if feature is not None:
            self.form.setWindowTitle("Edit %s" % feature.Label)
            for name in ("createBox", "createLabel", "constructionBox"):
                getattr(self.form, name).hide()
            feature.Document.openTransaction("Edit %s" % feature.Label)
        self.form.designButton.clicked.connect(self.redesign)
        self.form.givenAnglesBox.toggled.connect(self.angles_toggled)
        self.angles_toggled()
        self.redesign()

    def set_widgets(self, opts):
        f = self.form
        f.kindBox.setCurrentIndex(design_curve.KINDS.index(opts["kind"]))
        f.nBox.setValue(opts["N"])
        f.alphaBox.setValue(opts["alpha"])
        f.betaBox.setValue(opts["beta"])
        f.kBox.setValue(opts["K"])
        f.mBox.setValue(opts["m"])
        given = opts["start_angle"] is not None
        f.givenAnglesBox.setChecked(given)
        f.startAngleBox.setValue(opts["start_angle"] or 0.0)
        f.endAngleBox.setValue(opts["end_angle"] or 0.0)
        f.outputBox.setCurrentIndex(design_curve.OUTPUTS.index(opts["output"]))
        f.constructionBox.setChecked(opts["construction"])

    def options(self):
        f = self.form
        given = f.givenAnglesBox.isChecked()
        return design_curve.options(
            kind=design_curve.KINDS[f.kindBox.currentIndex()], N=f.nBox.value(),
            alpha=f.alphaBox.value(), beta=f.betaBox.value(), K=f.kBox.value(), m=f.mBox.value(),
            start_angle=f.startAngleBox.value() if given else None,
            end_angle=f.endAngleBox.value() if given else None,
            output=design_curve.OUTPUTS[f.outputBox.currentIndex()],
            construction=f.constructionBox.isChecked())

    def angles_toggled(self, *args):
        on = self.form.givenAnglesBox.isChecked()
        if on and self.design is not None and self.form.startAngleBox.value() == 0.0 \
                and self.form.endAngleBox.value() == 0.0:
            # start from the continued tangents
            self.form.startAngleBox.setValue(math.degrees(self.design.a0))
            self.form.endAngleBox.setValue(math.degrees(self.design.a1))
        self.form.startAngleBox.setEnabled(on)
        self.form.endAngleBox.setEnabled(on)

    def redesign(self):
        self.design = None
        try:
            self.design = design_curve.design_planar(self.first, self.second, self.options())
            self.show_result()
        except ValueError as exc:  # FitInputError, ElasticaError
            self.show_error(str(exc))
        except Exception as exc:
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
        self.draw()
        return self.design is not None

    def draw(self):
        self.clear_preview()
        view = getattr(Gui.ActiveDocument, "ActiveView", None) if Gui.ActiveDocument else None
        if self.design is None or view is None or not hasattr(view, "getSceneGraph"):
            return
        self.node = coin_lines.polylines_node([self.design.result.points], PREVIEW_COLOR, 3.0,
                                              self.design.placement.toMatrix())
        self.graph = view.getSceneGraph()
        self.graph.addChild(self.node)

    def clear_preview(self):
        if self.node is not None and self.graph is not None:
            self.graph.removeChild(self.node)
        self.node = self.graph = None

    def show_result(self):
        v = self.design.values()
        rows = [("kind", self.design.result.kind), ("links", "%d × %.6g mm" % (
            self.design.result.N + 1, v["LinkLength"])), ("length", "%.6g mm" % v["Length"]),
            ("energy", "%.6g" % v["Energy"]), ("residual", "%.3e" % v["ResidualNorm"]),
            ("start, end direction", "%.4f°, %.4f°" % (math.degrees(self.design.a0),
                                                     math.degrees(self.design.a1))),
            ("status", "converged" if v["Converged"] else "not converged: " + v["Message"])]
        body = "".join("<tr><td>%s</td><td>%s</td></tr>" % (html.escape(a), html.escape(b))
                       for a, b in rows)
        self.form.resultsLabel.setText("<table>%s</table>" % body)

    def show_error(self, message):
        App.Console.PrintError("Elastica: %s\n" % message)
        self.form.resultsLabel.setText(
            "<span style='color:#b00020'><b>Cannot design:</b> %s</span>" % html.escape(message))

    def getStandardButtons(self):
        buttons = QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel
        try:
            return int(buttons)
        except TypeError:  # PySide6 flags (FreeCAD 1.x with Qt 6)
            return buttons.value

    def accept(self):
        if not self.redesign():  # with the options as they are now
            return False
        doc = self.first[0].Document
        try:
            if self.feature is None:
                self.created = self.create(self.design)
            else:
                design_feature.set_options(self.feature, self.design.options)
                if self.design.options["start_angle"] is not None:
                    self.feature.StartAngle = self.design.options["start_angle"]
                    self.feature.EndAngle = self.design.options["end_angle"]
                doc.recompute()  # feature.recompute() would leave it Touched
                doc.commitTransaction()
        except Exception as exc:
            if self.feature is not None:
                doc.abortTransaction()
            App.Console.PrintError(traceback.format_exc())
            self.show_error(str(exc))
            return False
        self.close()
        return True

    def reject(self):
        if self.feature is not None:
            self.feature.Document.abortTransaction()
            self.feature.Document.recompute()
        self.close()
        return True

    def close(self):
        self.clear_preview()
        Gui.Control.closeDialog()
        if self.feature is not None and Gui.ActiveDocument is not None:
            Gui.ActiveDocument.resetEdit()

    def create(self, design):
        from ..app import api
        doc = self.first[0].Document
        choice = CREATE[self.form.createBox.currentIndex()]
        made = []
        with api.document_change(doc, "Elastica Between Ends"):
            if choice in ("both", "sketch"):
                made.append(design_api.write_design_sketch(doc, design))
            if choice in ("both", "feature"):
                made.append(design_api.add_design_feature(self.first, self.second, design))
            if choice == "both":     # the sketch shows the feature's curve from now on
                sketch_follow.attach(made[0], made[1])
        doc.recompute()
        record = getattr(Gui, "doCommandSkip", None) or (lambda line: App.Console.PrintLog(line + "\n"))
        picks = ", ".join("(App.getDocument(%r).getObject(%r), %r)" % (o.Document.Name, o.Name, s)
                          for o, s in (self.first, self.second))
        args = "".join(", %s=%r" % (k, v) for k, v in sorted(design.options.items())
                       if v != design_curve.DEFAULTS[k])
        record("import freecad_elastica")
        if choice in ("both", "sketch"):
            record("freecad_elastica.design_between_edges(%s%s)" % (picks, args))
        if choice in ("both", "feature"):
            record("freecad_elastica.make_design(%s%s)" % (picks, args))
        return made
