"""The single-elastica page of the fit task panel (resources/ui/fit_panel.ui).

It fits as soon as it is shown, after "Fit again" and a moment after any
option that changes the fit is changed (``live``: no button needed), in a
thread (fit_worker; a busy bar shows meanwhile, and OK pressed then applies
the fit when it ends); the 3D view shows a preview that is not part of the
document, so Cancel leaves nothing behind.  Only the engine runs in the
thread: sampling the source and writing the B-spline stay in the GUI thread.
The panel (task_panel.FitTaskPanel) owns the buttons and the transaction.
"""

import html
import traceback

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..app import api, edges_in, fit_feature, fitting, geometry_out
from . import fit_worker, live, preferences, preview, quantity, resources

#: what the results mean, shown as the results' tooltip
RESULTS_TIP = (
    "<b>largest distance to your curve</b>: the farthest of your curve's samples from the fit<br>"
    "<b>B-spline within</b>: how far the written B-spline may be from the exact elastica<br>"
    "<b>k</b>: the elliptic modulus, the elastica's shape (k &lt; 1 bends both ways, "
    "k &gt; 1 one way, k = 1 a single loop)<br>"
    "<b>s₀, ℓ, S, φ, x₀, y₀</b>: where the curve starts and how long it runs on the "
    "basic elastica, its scale, rotation and position (Brander et al.)<br>"
    "<b>R1</b>: how far your curve's curvature is from an affine function of position "
    "(0 for an exact elastica; measured on your curve, before fitting)<br>"
    "<b>R2</b>, <b>R3</b>: how well the start's tangent and phase relations hold "
    "(Brander et al. §4; before fitting)<br>"
    "<b>R4</b>: the fit's normalised distance from your curve, √(2F/L³): "
    "0.001 is about 0.1 % of the length")


def results_table(rows):
    """Rows of (name, value) as the panel's HTML table; a name in ``<b>`` stands out."""
    body = "".join("<tr><td>%s</td><td>%s</td></tr>" % (a, html.escape(b)) for a, b in rows)
    return "<table>%s</table>" % body


def result_rows(v, tolerance):
    """The fit's values (PlanarFit.values()) as rows in the designer's words, with units."""
    import math
    kind = v["Kind"]
    discrete = kind == "discrete"
    rows = [("<b>largest distance to your curve</b>", "%.3g mm" % v["FitDistance"])]
    if discrete:
        rows.append(("B-spline within", "%.2g mm of the polyline" % v["Deviation"]))
    else:
        rows.append(("B-spline within", "%.2g mm of the elastica (tolerance %g mm)"
                     % (v["Deviation"], tolerance)))
    rows.append(("length", "%.6g mm" % v["Length"]))
    shape = {"arc": "circular arc", "line": "straight line"}.get(kind)
    rows.append(("kind", shape or "%s, k = %.6g" % ("discrete elastica" if discrete else
                                                     "elastica", v["k"])))
    if discrete:
        rows += [("link h", "%.6g mm" % v["h"]), ("z, q", "%.6g, %.6g" % (v["z"], v["q"]))]
    else:
        rows += [("s₀, ℓ", "%.6g, %.6g" % (v["s0"], v["ell"])), ("scale S", "%.6g mm" % v["S"])]
    rows += [("rotation φ", "%.4f° (%.6g rad)" % (math.degrees(v["phi"]), v["phi"])),
             ("position x₀, y₀", "%.6g, %.6g mm" % (v["x0"], v["y0"])),
             ("R1, R2, R3 (before fitting)", "%.2e, %.2e, %.2e" % (v["R1"], v["R2"], v["R3"])),
             ("R4 (the fit)", "%.2e" % v["R4"]),
             ("optimiser", ("converged in %d iterations" if v["Converged"] else
                            "stopped after %d iterations, not converged") % v["Iterations"])]
    return rows


#: options that change the fit itself (not only how it is written)
FIT_KEYS = ("model", "samples", "tolerance", "fix_endpoints", "fix_tangents", "segments", "max_iter")
#: pause after the last change of an option before the live refit (ms)
LIVE_DELAY_MS = 250


class SinglePage:
    icon = "FitElastica"
    title = "Fit Elastica"

    def __init__(self, source, subnames, model="continuous", feature=None):
        self.source, self.subnames, self.feature = source, list(subnames), feature
        self.fit, self.fit_key = None, None
        self.preview = preview.Preview()
        self.form = resources.load_ui("fit_panel")
        quantity.unit_fields(self.form, {"toleranceBox": "mm"})
        if model == "discrete":
            self.icon, self.title = "FitDiscreteElastica", "Fit Discrete Elastica"
        opts = fitting.options(model=model, **preferences.fit_defaults()) if feature is None \
            else fit_feature.options_of(feature)
        self.set_widgets(opts)
        what = ", ".join(self.subnames) if self.subnames else "all edges"
        self.form.sourceLabel.setText("Source: <b>%s</b> (%s)" % (html.escape(source.Label), what))
        if feature is not None:
            for name in ("createBox", "createLabel", "outputBox", "outputLabel", "constructionBox"):
                getattr(self.form, name).hide()
            vobj = feature.ViewObject
            self.form.showCombBox.setChecked(bool(getattr(vobj, "ShowComb", False)))
            self.form.showSourceCombBox.setChecked(bool(getattr(vobj, "ShowSourceComb", False)))
        self.job, self.then, self.job_key = None, None, None
        self.form.progressBar.hide()
        self.form.fitButton.clicked.connect(self.refit)
        self.form.modelBox.currentIndexChanged.connect(self.model_changed)
        self.form.showCombBox.toggled.connect(self.redraw)
        self.form.showSourceCombBox.toggled.connect(self.redraw)
        self.model_changed()
        f = self.form
        self.live = live.LiveRefit([f.modelBox, f.samplesBox, f.segmentsBox, f.toleranceBox,
                                    f.fixEndpointsBox, f.fixTangentsBox], self.live_refit,
                                   LIVE_DELAY_MS)

    # widgets <-> options
    def set_widgets(self, opts):
        f = self.form
        f.modelBox.setCurrentIndex(fitting.MODELS.index(opts["model"]))
        f.samplesBox.setValue(opts["samples"])
        f.segmentsBox.setValue(opts["segments"])
        f.toleranceBox.setValue(opts["tolerance"])
        f.fixEndpointsBox.setChecked(opts["fix_endpoints"])
        f.fixTangentsBox.setChecked(opts["fix_tangents"])
        f.outputBox.setCurrentIndex(fitting.OUTPUTS.index(opts["output"]))
        f.constructionBox.setChecked(opts["construction"])

    def options(self):
        f = self.form
        max_iter = self.feature.MaxIterations if self.feature is not None else 0
        return fitting.options(
            model=fitting.MODELS[f.modelBox.currentIndex()], samples=f.samplesBox.value(),
            segments=f.segmentsBox.value(), tolerance=f.toleranceBox.value(),
            fix_endpoints=f.fixEndpointsBox.isChecked(), fix_tangents=f.fixTangentsBox.isChecked(),
            output=fitting.OUTPUTS[f.outputBox.currentIndex()],
            construction=f.constructionBox.isChecked(), max_iter=max_iter)

    def model_changed(self, *args):
        discrete = self.form.modelBox.currentIndex() == fitting.MODELS.index("discrete")
        self.form.segmentsBox.setEnabled(discrete)
        if self.feature is None and discrete and self.form.outputBox.currentIndex() == 0:
            # the polyline is the natural form of a discrete elastica
            self.form.outputBox.setCurrentIndex(fitting.OUTPUTS.index("both"))

    # shown and hidden by the panel's mode box
    def activate(self):
        """A single fit takes a second or two: fit at once when the page is shown."""
        self.live.enabled = True
        if self.fit is None:
            self.refit()
        else:
            self.redraw()

    def deactivate(self):
        self.live.stop()
        self.stop()
        self.preview.clear()

    def live_refit(self):
        """An option changed: refit unless the fit shown (or running) has these options."""
        try:
            key = tuple(self.options()[k] for k in FIT_KEYS)
        except ValueError:
            key = None                  # refit shows what is wrong
        if key is None or key != (self.job_key if self.job is not None else self.fit_key):
            self.refit()

    # fitting
    def refit(self):
        """Start a fit with the current options in the background (True if it started)."""
        self.stop()
        opts = self.options()
        self.fit, self.fit_key = None, None
        try:
            curve = edges_in.planar_curve(self.source, self.subnames, opts["samples"])
        except ValueError as exc:  # FitInputError: the user can fix these
            self.show_error(str(exc))
            self.redraw()
            return False
        except Exception as exc:  # a bug: report it, but keep the panel usable
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
            return False
        points = curve.points
        self.job = fit_worker.EngineJob(lambda: fitting.run_engine(points, opts),
                                        lambda reply: self._job_done(reply, curve, opts))
        self.job_key = tuple(opts[k] for k in FIT_KEYS)
        self.form.progressBar.show()
        self.form.resultsLabel.setText("Fitting…")
        self.redraw()
        self.job.start()
        return True

    def _job_done(self, reply, curve, opts):
        then = self.then
        self.job, self.then = None, None
        self.form.progressBar.hide()
        try:
            if not reply["ok"]:
                raise (ValueError if reply.get("user_error") else RuntimeError)(reply["message"])
            bspline, deviation = geometry_out.fitted_bspline(reply["result"], opts["tolerance"])
            self.fit = fitting.PlanarFit(curve, reply["result"], bspline, deviation, opts)
            self.fit_key = tuple(opts[k] for k in FIT_KEYS)
            self.show_result()
        except ValueError as exc:  # FitInputError, ElasticaError: the user can fix these
            self.show_error(str(exc))
        except Exception as exc:  # a bug: report it, but keep the panel usable
            App.Console.PrintError(traceback.format_exc())
            self.show_error("unexpected error (details in the report view): %s" % exc)
        self.redraw()
        if then is not None and self.fit is not None:
            then()

    @property
    def busy(self):
        return self.job is not None

    def stop(self):
        """Forget a fit in progress (its thread ends on its own; the answer is dropped)."""
        if self.job is not None:
            self.job.cancel()
            self.job, self.then = None, None
            self.form.progressBar.hide()

    def wait(self, timeout=120.0):
        """Run the event loop until the fit in progress ends (for macros and tests)."""
        import time
        end = time.monotonic() + timeout
        while self.job is not None and time.monotonic() < end:
            QtGui.QApplication.processEvents(QtCore.QEventLoop.AllEvents, 50)
            time.sleep(0.005)
        return self.fit is not None

    def current(self, then=None):
        """The fit for the current options, or None: then a fit is started (or one is
        running) and ``then()`` is called once it succeeds."""
        opts = self.options()
        key = tuple(opts[k] for k in FIT_KEYS)
        if self.job is None and self.fit is not None and self.fit_key == key:
            self.fit.options = opts  # output form and construction may have changed
            return self.fit
        if self.job is None and not self.refit():
            return None
        self.then = then
        return None

    def redraw(self, *args):
        self.preview.show(self.fit, self.form.showCombBox.isChecked(),
                          self.form.showSourceCombBox.isChecked())

    def show_result(self):
        v = self.fit.values()
        self.form.resultsLabel.setText(results_table(result_rows(v, self.fit.options["tolerance"])))
        self.form.resultsLabel.setToolTip(RESULTS_TIP)

    def show_error(self, message):
        App.Console.PrintError("Elastica: %s\n" % message)
        self.form.resultsLabel.setText(
            "<span style='color:#b00020'><b>Cannot fit:</b> %s</span>" % html.escape(message))

    # writing (the panel chooses, by the createBox, and holds the transaction)
    def write_sketch(self, fit):
        return api.write_fit_sketch(self.source.Document, fit)

    def write_feature(self, fit):
        obj = api.add_fit_feature(self.source, self.subnames, fit)
        obj.ViewObject.ShowComb = self.form.showCombBox.isChecked()
        obj.ViewObject.ShowSourceComb = self.form.showSourceCombBox.isChecked()
        return obj

    def update_feature(self, fit):
        obj = self.feature
        if "Mode" in obj.PropertiesList:
            obj.Mode = "single"
        fit_feature.set_options(obj, fit.options)
        obj.Proxy.cache = (obj.Proxy.inputs_key(obj, fit.sampled, fit_feature.options_of(obj)), fit)
        obj.ViewObject.ShowComb = self.form.showCombBox.isChecked()
        obj.ViewObject.ShowSourceComb = self.form.showSourceCombBox.isChecked()
        obj.Document.recompute()  # obj.recompute() would leave it Touched

    def record_macro(self, choice, opts):
        """Macro lines that redo what OK did (recorded, not run again)."""
        # FreeCAD 1.0 records without running again; 0.20 lacks doCommandSkip, so
        # there the equivalent console lines go to the report view's log
        record = getattr(Gui, "doCommandSkip", None) or (lambda line: App.Console.PrintLog(line + "\n"))
        src = "App.getDocument(%r).getObject(%r)" % (self.source.Document.Name, self.source.Name)
        args = ", ".join("%s=%r" % (k, opts[k]) for k in sorted(opts) if opts[k] != fitting.DEFAULTS[k])
        args = (", " + args) if args else ""
        record("import freecad_elastica")
        if choice in ("both", "sketch"):
            record("freecad_elastica.fit_sketch(%s, edges=%r%s)" % (src, self.subnames, args))
        if choice in ("both", "feature"):
            fit_args = ", ".join("%s=%r" % (k, opts[k]) for k in sorted(opts)
                                 if k in FIT_KEYS and opts[k] != fitting.DEFAULTS[k])
            record("freecad_elastica.make_fit(%s, %r%s)" % (src, self.subnames,
                                                            (", " + fit_args) if fit_args else ""))
