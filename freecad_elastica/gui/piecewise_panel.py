"""Task panel of Fit Piecewise Elastica, and of editing an ElasticaPiecewise.

A piecewise fit can take a minute, so the panel fits when "Fit" is pressed
(or on OK when it has not fitted yet), never on every change.  The pieces
are drawn as a preview outside the document and listed in the segment
table, which "Export" writes as CSV or JSON.  OK writes the objects in one
undo transaction; editing a feature opens its transaction when the panel
opens and Cancel aborts it.  Failures go to the panel and the report view.
"""

import html
import traceback

import numpy as np
import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..app import piecewise_api, piecewise_feature, piecewise_fit, piecewise_input
from . import coin_lines, resources

CREATE = ("both", "sketch", "feature")
#: table columns shown (the export writes all of them)
SHOWN = ("index", "length", "k", "start_angle_deg", "end_angle_deg", "min_bend_radius",
         "inflection", "max_deviation")
COLORS = ((0.1, 0.4, 0.85), (0.1, 0.6, 0.3))


class PiecewisePreview:
    def __init__(self):
        self.node, self.graph = None, None

    def show(self, fit):
        self.clear()
        view = getattr(Gui.ActiveDocument, "ActiveView", None) if Gui.ActiveDocument else None
        if fit is None or view is None or not hasattr(view, "getSceneGraph"):
            return
        from pivy import coin
        sep = coin.SoSeparator()
        for i, curve in enumerate(fit.bsplines):  # alternate colours show the joins
            pts = [tuple(curve.value(float(u)))[:2] for u in np.linspace(0.0, 1.0, 120)]
            sep.addChild(coin_lines.polylines_node([pts], COLORS[i % 2], 3.0,
                                                   fit.placement.toMatrix()))
        self.graph = view.getSceneGraph()
        self.graph.addChild(sep)
        self.node = sep

    def clear(self):
        if self.node is not None and self.graph is not None:
            self.graph.removeChild(self.node)
        self.node, self.graph = None, None


class PiecewiseTaskPanel:
    def __init__(self, source, subnames=(), feature=None):
        self.source, self.subnames, self.feature = source, list(subnames), feature
        self.fit, self.fit_opts = None, None
        self.preview = PiecewisePreview()
        self.form = Gui.PySideUic.loadUi(resources.ui_file("piecewise_panel"))
        self.form.setWindowIcon(QtGui.QIcon(resources.icon("FitPiecewiseElastica")))
        opts = piecewise_fit.options() if feature is None else piecewise_feature.options_of(feature)
        self.set_widgets(opts)
        what = ", ".join(self.subnames) if self.subnames else "all edges"
        self.form.sourceLabel.setText("Source: <b>%s</b> (%s)" % (html.escape(source.Label), what))
        if feature is not None:
            self.form.setWindowTitle("Edit %s" % feature.Label)
            for name in ("createBox", "createLabel", "constructionBox"):
                getattr(self.form, name).hide()
            source.Document.openTransaction("Edit %s" % feature.Label)
            fit = getattr(feature.Proxy, "fit", None)
            if fit is not None:
                self.fit, self.fit_opts = fit, dict(fit.options)
                self.show_result()
        self.form.fitButton.clicked.connect(self.refit)
        self.form.exportButton.clicked.connect(self.export)

    def set_widgets(self, opts):
        f = self.form
        f.toleranceBox.setValue(opts["tolerance"])
        f.continuityBox.setCurrentIndex(piecewise_fit.CONTINUITIES.index(opts["continuity"]))
        f.samplesBox.setValue(opts["samples"])
        f.maxSegmentsBox.setValue(opts["max_segments"])
        f.holdEndsBox.setChecked(opts["hold_ends"])
        f.noInflectionBox.setChecked(opts["no_inflection"])
        f.maxCurvatureBox.setValue(opts["max_curvature"])
        f.maxLengthBox.setValue(opts["max_length"])
        f.constructionBox.setChecked(opts["construction"])

    def options(self):
        f = self.form
        spline = self.feature.SplineTolerance if self.feature is not None else \
            piecewise_fit.DEFAULTS["spline_tolerance"]
        return piecewise_fit.options(
            tolerance=f.toleranceBox.value(),
            continuity=piecewise_fit.CONTINUITIES[f.continuityBox.currentIndex()],
            samples=f.samplesBox.value(), max_segments=f.maxSegmentsBox.value(),
            hold_ends=f.holdEndsBox.isChecked(), no_inflection=f.noInflectionBox.isChecked(),
            max_curvature=f.maxCurvatureBox.value(), max_length=f.maxLengthBox.value(),
            spline_tolerance=spline, construction=f.constructionBox.isChecked())

    def _same_fit(self, opts):
        if self.fit is None or self.fit_opts is None:
            return False
        return all(self.fit_opts[k] == opts[k] for k in opts if k != "construction")

    def refit(self):
        opts = self.options()
        self.fit, self.fit_opts = None, None
        self.form.exportButton.setEnabled(False)
        QtGui.QApplication.setOverrideCursor(QtCore.Qt.WaitCursor)
        try:
            curve = piecewise_input.planar_curve(self.source, self.subnames, opts["samples"])
            self.fit = piecewise_fit.fit_planar(curve, opts)
            self.fit_opts = dict(opts)
            self.show_result()
        except ValueError as exc:  # FitInputError, ElasticaError: the user can fix these
            self.show_error(str(exc))
        except Exception as exc:  # a bug: report it, keep the panel usable
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
        finally:
            QtGui.QApplication.restoreOverrideCursor()
        self.preview.show(self.fit)
        return self.fit is not None

    def current(self):
        opts = self.options()
        if not self._same_fit(opts) and not self.refit():
            return None
        self.fit.options = opts
        return self.fit

    def show_result(self):
        fit = self.fit
        r = fit.result
        rows = [("pieces", "%d%s" % (len(r.segments), " (closed loop)" if fit.closed else "")),
                ("continuity", r.continuity),
                ("max deviation", "%.3e mm (tolerance %.3g)" % (r.max_distance, r.tolerance)),
                ("B-splines vs pieces", "%.3e mm" % max(fit.deviations)),
                ("status", "converged" if r.converged else "not converged: " + r.message)]
        body = "".join("<tr><td>%s</td><td>%s</td></tr>" % (html.escape(a), html.escape(b))
                       for a, b in rows)
        self.form.resultsLabel.setText("<table>%s</table>" % body)
        table = piecewise_api.segment_table(fit)
        widget = self.form.segmentTable
        widget.clear()
        widget.setColumnCount(len(SHOWN))
        widget.setHorizontalHeaderLabels(list(SHOWN))
        widget.setRowCount(len(table.rows))
        for i, row in enumerate(table.rows):
            for j, col in enumerate(SHOWN):
                v = row.get(col)
                text = ("yes" if v else "no") if isinstance(v, bool) else \
                    ("%.6g" % v if isinstance(v, float) else ("" if v is None else str(v)))
                widget.setItem(i, j, QtGui.QTableWidgetItem(text))
        widget.resizeColumnsToContents()
        self.form.exportButton.setEnabled(True)

    def show_error(self, message):
        App.Console.PrintError("Elastica: %s\n" % message)
        self.form.segmentTable.setRowCount(0)
        self.form.resultsLabel.setText(
            "<span style='color:#b00020'><b>Cannot fit:</b> %s</span>" % html.escape(message))

    def export(self, path=None):
        """Write the segment table; ``path`` skips the file dialog (used by tests)."""
        if self.fit is None:
            return None
        if not path:
            path, _ = QtGui.QFileDialog.getSaveFileName(
                self.form, "Export segment table", "%s_segments.csv" % self.source.Label,
                "CSV (*.csv);;JSON (*.json)")
        if not path:
            return None
        try:
            return piecewise_api.export_segment_table(self.fit, path)
        except (OSError, ValueError) as exc:
            self.show_error("could not write %s: %s" % (path, exc))
            return None

    def getStandardButtons(self):
        buttons = QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel
        try:
            return int(buttons)
        except TypeError:  # PySide6 flags (FreeCAD 1.x with Qt 6)
            return buttons.value

    def accept(self):
        fit = self.current()
        if fit is None:
            return False  # the reason is on the panel; keep it open
        try:
            if self.feature is None:
                self.created = self.create(fit)
            else:
                self.update_feature(fit)
        except Exception as exc:
            if self.feature is not None:
                self.source.Document.abortTransaction()
            App.Console.PrintError(traceback.format_exc())
            self.show_error(str(exc))
            return False
        self.close()
        return True

    def reject(self):
        if self.feature is not None:
            self.source.Document.abortTransaction()
            self.feature.recompute()
        self.close()
        return True

    def close(self):
        self.preview.clear()
        Gui.Control.closeDialog()
        if self.feature is not None and Gui.ActiveDocument is not None:
            Gui.ActiveDocument.resetEdit()

    def create(self, fit):
        from ..app import api
        doc = self.source.Document
        choice = CREATE[self.form.createBox.currentIndex()]
        made = []
        with api.document_change(doc, "Fit Piecewise Elastica"):
            if choice in ("both", "sketch"):
                made.append(piecewise_api.write_piecewise_sketch(doc, fit))
            if choice in ("both", "feature"):
                made.append(piecewise_api.add_piecewise_feature(self.source, self.subnames, fit))
        doc.recompute()
        self.record_macro(choice, fit.options)
        return made

    def update_feature(self, fit):
        obj = self.feature
        piecewise_feature.set_options(obj, fit.options)
        fit.key = piecewise_feature.inputs_key(fit.sampled, piecewise_feature.options_of(obj))
        fit.table_json = piecewise_fit.table_json(fit.result.table)
        obj.Proxy.fit = fit
        obj.recompute()
        self.source.Document.commitTransaction()

    def record_macro(self, choice, opts):
        record = getattr(Gui, "doCommandSkip", None) or (lambda line: App.Console.PrintLog(line + "\n"))
        src = "App.getDocument(%r).getObject(%r)" % (self.source.Document.Name, self.source.Name)
        args = "".join(", %s=%r" % (k, opts[k]) for k in sorted(opts)
                       if opts[k] != piecewise_fit.DEFAULTS[k])
        record("import freecad_elastica")
        if choice in ("both", "sketch"):
            record("freecad_elastica.fit_sketch_piecewise(%s, edges=%r%s)" % (src, self.subnames, args))
        if choice in ("both", "feature"):
            args = args.replace(", construction=True", "")
            record("freecad_elastica.make_piecewise_fit(%s, %r%s)" % (src, self.subnames, args))
