"""The piecewise page of the fit task panel (resources/ui/piecewise_panel.ui).

Shown by Fit Piecewise Elastica, by the panel's mode box, and when editing a
feature in piecewise mode (an ElasticaFit, or an older ElasticaPiecewise).
A piecewise fit can take a minute, so the page does not fit when shown; it
fits when "Fit" is pressed, on OK when it has not fitted yet, and a moment
after an option that changes the fit is changed (``live``: the running fit
is killed and the new one started).  The fit runs in another process
(fit_worker): a busy bar, the time and the single fits tried so far show
meanwhile, "Stop" (or Cancel, or leaving the page) kills it; OK pressed
during a fit applies the fit when it ends.  The pieces
are drawn as a preview outside the document and listed in the segment
table, which "Export" writes as CSV or JSON.  The panel
(task_panel.FitTaskPanel) owns the buttons and the transaction.  The model
box (continuous or discrete pieces) is added here, under the continuity
box; an older ElasticaPiecewise has no Model property, so there it is off.
"""

import html
import math
import traceback

import numpy as np
import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..app import piecewise_api, piecewise_fit, piecewise_input
from . import coin_lines, fit_worker, live, preferences, quantity, resources

#: table columns shown (the export writes all of them)
SHOWN = ("index", "length", "k", "start_angle_deg", "end_angle_deg", "min_bend_radius",
         "inflection", "max_deviation")
#: their headers and header tooltips (the CSV export keeps the table's own keys)
HEADERS = ("#", "length (mm)", "k", "start (°)", "end (°)", "min bend radius (mm)",
           "inflection", "largest distance (mm)")
HEADER_TIPS = ("Piece number, from the start of your curve",
               "Arc length of the piece",
               "Elliptic modulus: the piece's shape (∞ for a circular arc)",
               "Direction at the piece's start, from the sketch's x axis",
               "Direction at the piece's end, from the sketch's x axis",
               "Smallest radius of curvature along the piece (the tightest bend)",
               "Whether the piece changes its bending side inside",
               "Farthest distance of your curve from this piece")
CONTINUITY_WORDS = {"G0": "G0: pieces share their ends", "G1": "G1: shared ends and tangents",
                    "G2": "G2: shared ends, tangents and curvature"}
COLORS = ((0.1, 0.4, 0.85), (0.1, 0.6, 0.3))
#: pause after the last change of an option before the live refit (ms): longer than
#: the single page's, a piecewise fit is dearer to start and to throw away
LIVE_DELAY_MS = 600


def release_items(table):
    """Empty ``table`` by taking its items (cells and headers) back, so that Python
    deletes them and forgets their wrappers.  Items the table deleted itself (clear(),
    or the table's own end) would leave their wrappers registered, and a widget
    later made at such an address came back to Python as that QTableWidgetItem."""
    for row in range(table.rowCount()):
        for col in range(table.columnCount()):
            table.takeItem(row, col)
    for col in range(table.columnCount()):
        table.takeHorizontalHeaderItem(col)
    table.setRowCount(0)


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


def PiecewiseTaskPanel(source, subnames=(), feature=None):
    """The fit task panel opened on its piecewise page (kept for older callers)."""
    from .task_panel import FitTaskPanel
    return FitTaskPanel(source, subnames, mode="piecewise", feature=feature)


class PiecewisePage:
    icon = "FitPiecewiseElastica"
    title = "Fit Piecewise Elastica"

    def __init__(self, source, subnames=(), feature=None):
        self.source, self.subnames, self.feature = source, list(subnames), feature
        self.fit, self.fit_opts = None, None
        self.preview = PiecewisePreview()
        self.form = resources.load_ui("piecewise_panel")
        quantity.unit_fields(self.form, {"toleranceBox": "mm", "maxLengthBox": "mm"})
        # a feature holds the piecewise options under its class's names (Proxy.piecewise)
        self.props = getattr(getattr(feature, "Proxy", None), "piecewise", None)
        self.add_model_box(feature is None or "model" in self.props.property_of)
        try:
            opts = piecewise_fit.options(**preferences.piecewise_defaults()) if feature is None \
                else self.props.options_of(feature)
        except ValueError:  # e.g. G2 with the discrete model, set in the property editor
            opts = self.props.options_of(feature, continuity="G1")
        self.spline_tolerance = opts["spline_tolerance"]
        self.set_widgets(opts)
        what = ", ".join(self.subnames) if self.subnames else "all edges"
        self.form.sourceLabel.setText("Source: <b>%s</b> (%s)" % (html.escape(source.Label), what))
        if feature is not None:
            for name in ("createBox", "createLabel", "constructionBox"):
                getattr(self.form, name).hide()
            fit = getattr(feature.Proxy, "last_pieces", None)
            if hasattr(fit, "bsplines"):  # the feature's last piecewise fit, even in single mode
                self.fit, self.fit_opts = fit, dict(fit.options)
                self.show_result()
        self.job, self.job_opts, self.job_curve, self.then = None, None, None, None
        self.set_busy(False)
        self.form.fitButton.clicked.connect(self.refit)
        self.form.stopButton.clicked.connect(self.stop)
        self.form.exportButton.clicked.connect(self.export)
        f = self.form
        self.live = live.LiveRefit([f.toleranceBox, f.continuityBox, self.model_box, f.samplesBox,
                                    f.maxSegmentsBox, f.holdEndsBox, f.noInflectionBox,
                                    f.maxCurvatureBox, f.maxLengthBox], self.live_refit,
                                   LIVE_DELAY_MS)

    def add_model_box(self, enabled):
        self.model_box = QtGui.QComboBox(self.form.fitGroup)
        self.model_box.addItems(list(piecewise_fit.MODELS))
        self.model_box.setEnabled(enabled)
        self.model_box.setToolTip("discrete: Graiff Zurita-Kajiwara pieces (G0 or G1), "
                                  "each written as a B-spline through its vertices")
        self.form.fitGroup.layout().insertRow(2, "Model", self.model_box)
        resources.fit_narrow(self.form)

    # shown and hidden by the panel's mode box
    def activate(self):
        self.live.enabled = True
        self.preview.show(self.fit)  # no fit here: it can take a minute, "Fit" starts it

    def deactivate(self):
        self.live.stop()
        self.stop(quiet=True)
        self.preview.clear()

    def dispose(self):
        """The panel closes: its form goes next (see release_items)."""
        self.deactivate()
        release_items(self.form.segmentTable)

    def set_widgets(self, opts):
        f = self.form
        f.toleranceBox.setValue(opts["tolerance"])
        f.continuityBox.setCurrentIndex(piecewise_fit.CONTINUITIES.index(opts["continuity"]))
        self.model_box.setCurrentIndex(piecewise_fit.MODELS.index(opts["model"]))
        f.samplesBox.setValue(opts["samples"])
        f.maxSegmentsBox.setValue(opts["max_segments"])
        f.holdEndsBox.setChecked(opts["hold_ends"])
        f.noInflectionBox.setChecked(opts["no_inflection"])
        f.maxCurvatureBox.setValue(opts["max_curvature"])
        f.maxLengthBox.setValue(opts["max_length"])
        f.constructionBox.setChecked(opts["construction"])

    def options(self):
        f = self.form
        return piecewise_fit.options(
            tolerance=f.toleranceBox.value(),
            continuity=piecewise_fit.CONTINUITIES[f.continuityBox.currentIndex()],
            model=piecewise_fit.MODELS[self.model_box.currentIndex()],
            samples=f.samplesBox.value(), max_segments=f.maxSegmentsBox.value(),
            hold_ends=f.holdEndsBox.isChecked(), no_inflection=f.noInflectionBox.isChecked(),
            max_curvature=f.maxCurvatureBox.value(), max_length=f.maxLengthBox.value(),
            spline_tolerance=self.spline_tolerance, construction=f.constructionBox.isChecked())

    def live_refit(self):
        """An option changed: refit unless the fit shown (or running) has these options."""
        try:
            opts = self.options()
        except ValueError:
            opts = None                 # refit shows what is wrong
        running = self.job is not None and self.job_opts == opts
        if opts is None or not (running or (self.job is None and self._same_fit(opts))):
            self.refit()

    def _same_fit(self, opts):
        if self.fit is None or self.fit_opts is None:
            return False
        return all(self.fit_opts[k] == opts[k] for k in opts if k != "construction")

    def refit(self):
        """Start a fit with the current options in the background (True if it started)."""
        self.stop(quiet=True)
        self.fit, self.fit_opts = None, None
        self.form.exportButton.setEnabled(False)
        self.preview.clear()
        try:
            opts = self.options()  # G2 with the discrete model is refused here, shown below
            curve = piecewise_input.planar_curve(self.source, self.subnames, opts["samples"])
            request = piecewise_fit.engine_request(curve.points, opts, curve.closed)
        except ValueError as exc:  # FitInputError, ElasticaError: the user can fix these
            self.show_error(str(exc))
            return False
        except Exception as exc:  # a bug: report it, keep the panel usable
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
            return False
        self.job_opts, self.job_curve = dict(opts), curve
        self.job = fit_worker.EngineJob(request, self._job_done, self._job_progress)
        self.set_busy(True)
        self.job.start()
        return True

    @property
    def busy(self):
        return self.job is not None

    def set_busy(self, busy):
        f = self.form
        for w in (f.progressBar, f.stopButton, f.progressLabel):
            w.setVisible(busy)
        f.fitButton.setText("Fit again" if busy else "Fit")
        if busy:
            f.progressLabel.setText("Fitting in the background…")
            f.resultsLabel.setText("")
            release_items(f.segmentTable)

    def _job_progress(self, fits, seconds):
        text = "Fitting in the background… %.0f s" % seconds
        if fits:
            text += ", %d single-piece fits tried" % fits
        self.form.progressLabel.setText(text)

    def _job_done(self, reply):
        opts, curve, then = self.job_opts, self.job_curve, self.then
        self.job, self.then = None, None
        self.set_busy(False)
        try:
            fit_worker.check_reply(reply)
            self.fit = piecewise_fit.PlanarPiecewise(curve, reply["result"], opts)
            self.fit_opts = opts
            self.show_result()
        except ValueError as exc:
            self.show_error(str(exc))
        except Exception as exc:
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
        self.preview.show(self.fit)
        if then is not None and self.fit is not None:
            then()

    def stop(self, *args, quiet=False):
        """Kill a running fit; the document was never touched by it."""
        if self.job is None:
            return
        job, self.job, self.then = self.job, None, None
        job.cancel()
        self.set_busy(False)
        if not quiet:
            self.form.resultsLabel.setText("Fit stopped after %.1f s; nothing was changed."
                                           % job.elapsed())

    def wait(self, timeout=600.0):
        """Run the event loop until the fit in progress ends (for macros and tests)."""
        import time
        end = time.monotonic() + timeout
        while self.job is not None and time.monotonic() < end:
            QtGui.QApplication.processEvents(QtCore.QEventLoop.AllEvents, 50)
            time.sleep(0.01)
        return self.fit is not None

    def current(self, then=None):
        """The fit for the current options, or None: then a fit is started (or one is
        running) and ``then()`` is called once it succeeds."""
        try:
            opts = self.options()
        except ValueError as exc:
            self.show_error(str(exc))
            return None
        if self.job is None and self._same_fit(opts):
            self.fit.options = opts
            return self.fit
        if self.job is None or self.job_opts != opts:
            if not self.refit():
                return None
        self.then = then
        return None

    def show_result(self):
        fit = self.fit
        r = fit.result
        rows = [("<b>largest distance to your curve</b>", "%.3g mm (tolerance %g mm)"
                 % (r.max_distance, fit.options["tolerance"])),
                ("pieces", "%d%s" % (len(r.segments), " (closed loop)" if fit.closed else "")),
                ("joins", CONTINUITY_WORDS.get(r.continuity, r.continuity)),
                ("B-splines within", "%.2g mm of the pieces" % max(fit.deviations)),
                ("status", "within the tolerance and limits" if r.converged
                 else "not converged: " + r.message)]
        body = "".join("<tr><td>%s</td><td>%s</td></tr>" % (a, html.escape(b)) for a, b in rows)
        self.form.resultsLabel.setText("<table>%s</table>" % body)
        table = piecewise_api.segment_table(fit)
        widget = self.form.segmentTable
        release_items(widget)
        widget.setColumnCount(len(SHOWN))
        widget.setHorizontalHeaderLabels(list(HEADERS))
        for j, tip in enumerate(HEADER_TIPS):
            widget.horizontalHeaderItem(j).setToolTip(tip)
        widget.setRowCount(len(table.rows))
        for i, row in enumerate(table.rows):
            for j, col in enumerate(SHOWN):
                v = row.get(col)
                if col == "k" and (v is None or v == math.inf):  # an arc (null in strict JSON)
                    v = "∞ (arc)"
                text = ("yes" if v else "no") if isinstance(v, bool) else \
                    ("%.6g" % v if isinstance(v, float) else ("" if v is None else str(v)))
                widget.setItem(i, j, QtGui.QTableWidgetItem(text))
        widget.resizeColumnsToContents()
        self.form.exportButton.setEnabled(True)

    def show_error(self, message):
        App.Console.PrintError("Elastica: %s\n" % message)
        release_items(self.form.segmentTable)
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

    # writing (the panel chooses, by the createBox, and holds the transaction)
    def write_sketch(self, fit):
        return piecewise_api.write_piecewise_sketch(self.source.Document, fit)

    def write_feature(self, fit):
        return piecewise_api.add_piecewise_feature(self.source, self.subnames, fit)

    def update_feature(self, fit):
        """Put the page's options and fit on the feature (ElasticaFit or ElasticaPiecewise)."""
        obj = self.feature
        if "Mode" in obj.PropertiesList:
            obj.Mode = "piecewise"
        self.props.set_options(obj, fit.options)
        obj.Proxy.adopt_pieces(obj, fit)
        obj.Document.recompute()  # obj.recompute() would leave it Touched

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
