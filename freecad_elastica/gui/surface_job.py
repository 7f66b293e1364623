"""Rationalize Surface from the GUI: cut the face here, fit in the background, then add the feature.

The face is cut in the GUI thread (OpenCascade, a fraction of a second);
the sections' family fit (seconds to minutes: one cold fit per block of
sections, warm fits for the rest) runs in a separate plain-Python process
(fit_worker.EngineJob, app/engine_job.py's "sections" call), so the GUI
stays responsive; a busy cursor and the status bar say that it runs and how
long it has run.  When the answer comes, the ElasticaSurface is added in one
undo transaction (surface_api.add_surface_feature: the engine does not run
again) and the call is recorded as a macro line.  Later recomputes (after
the face or a property changed) fit in the GUI thread, as every feature's
recompute does; editing through the task panel (surface_panel) fits in the
background first and hands the feature the answer.
"""

import traceback

import FreeCAD as App
import FreeCADGui as Gui

from ..app import surface_api, surface_feature, surface_fit, surface_sections
from . import fit_worker, preferences

#: the runs in progress (kept referenced until they finish)
RUNNING = []


def _status(text, ms=0):
    mw = Gui.getMainWindow()
    if mw is not None:
        mw.statusBar().showMessage(text, ms)


def defaults(face):
    """(normal, options) a new feature starts with: the default axis, the preferences."""
    return (surface_sections.default_normal(face),
            surface_fit.options(**preferences.surface_defaults()))


def start(obj, sub, normal=None, feature=None, on_finished=None, **given):
    """Start Rationalize Surface on ``obj``'s face ``sub`` (``normal`` and ``given`` options
    override the defaults); the SurfaceRun, or None after an input error (reported).

    ``feature``: an ElasticaSurface to update instead of adding one; ``on_finished(run)``
    is called when the run has ended (``run.feature`` set, or ``run.error``).
    """
    try:
        face = surface_feature.source_face(obj, [sub])
        default_normal, opts = defaults(face)
        normal = tuple(float(c) for c in surface_sections.unit_normal(
            normal if normal is not None else default_normal))
        opts = surface_fit.options(**dict(opts, **given))
        sections = surface_fit.cut(face, normal, opts)
    except ValueError as exc:  # FitInputError, ElasticaError: the user can fix these
        App.Console.PrintError("Rationalize Surface: %s\n" % exc)
        _status("Rationalize Surface: %s" % exc, 15000)
        if on_finished is not None:
            on_finished(FailedRun(str(exc)))
        return None
    run = SurfaceRun(obj, sub, face, normal, sections, opts, feature, on_finished)
    run.start()
    return run


class FailedRun:
    """What ``on_finished`` gets when the input was refused before any fit."""

    feature = None

    def __init__(self, error):
        self.error = error


class SurfaceRun:
    """One background fit of a face's sections, ending in a new ElasticaSurface."""

    def __init__(self, obj, sub, face, normal, sections, opts, feature=None, on_finished=None):
        self.obj, self.sub, self.face, self.normal = obj, sub, face, normal
        self.sections, self.opts = sections, opts
        self.target, self.on_finished = feature, on_finished
        self.feature = None
        self.error = None
        self.job = None

    def start(self):
        from PySide import QtCore, QtGui
        self.label = "%s.%s" % (self.obj.Label, self.sub)
        self.job = fit_worker.EngineJob(surface_fit.engine_request(self.sections, self.opts),
                                        self.done, self.progress)
        RUNNING.append(self)
        QtGui.QApplication.setOverrideCursor(QtCore.Qt.BusyCursor)
        _status("Rationalize Surface: fitting %d sections of %s in the background…"
                % (len(self.sections), self.label))
        self.job.start()

    @property
    def running(self):
        return self in RUNNING

    def progress(self, fits, seconds):
        text = "Rationalize Surface: fitting %d sections of %s… %.0f s" % (
            len(self.sections), self.label, seconds)
        if fits:
            text += ", %d single-piece fits" % fits
        _status(text)

    def cancel(self):
        """Stop the fit; the document was never touched by it (on_finished is not called)."""
        if self.job is not None and self.running:
            self.job.cancel()
            self._finish()
            _status("Rationalize Surface stopped; nothing was changed.", 10000)

    def _finish(self):
        from PySide import QtGui
        if self in RUNNING:
            RUNNING.remove(self)
            QtGui.QApplication.restoreOverrideCursor()

    def done(self, reply):
        self._finish()
        try:
            fit_worker.check_reply(reply)
            doc = self.obj.Document  # the document (or the face) may have gone meanwhile
            if doc.Name not in App.listDocuments() or doc.getObject(self.obj.Name) is None:
                raise ValueError("the face's document or object was closed during the fit")
            fit = surface_fit.SurfaceFit(self.face, self.sections, reply["result"], self.opts)
            if self.target is not None:
                self.feature = surface_api.update_surface_feature(self.target, self.normal, fit)
            else:
                self.feature = surface_api.add_surface_feature(doc, self.obj, [self.sub],
                                                               App.Vector(*self.normal), fit)
                self.record_macro()
            _status("%s: %s" % (self.feature.Label, self.feature.Status), 15000)
        except ValueError as exc:
            self.error = str(exc)
            App.Console.PrintError("Rationalize Surface: %s\n" % exc)
            _status("Rationalize Surface: %s" % exc, 15000)
        except Exception as exc:  # a bug: report it
            self.error = str(exc)
            App.Console.PrintError(traceback.format_exc())
            _status("Rationalize Surface: unexpected error (details in the report view)", 15000)
        if self.on_finished is not None:
            self.on_finished(self)

    def record_macro(self):
        record = getattr(Gui, "doCommandSkip", None) or (lambda line: App.Console.PrintLog(line + "\n"))
        o = self.opts
        record("import freecad_elastica")
        spacing = ", spacing=%r" % o["spacing"] if o["spacing"] else ""
        record("freecad_elastica.rationalize_face((App.getDocument(%r).getObject(%r), %r), %r, %r, "
               "%r, continuity=%r, samples=%r%s)"
               % (self.obj.Document.Name, self.obj.Name, self.sub, tuple(self.normal), o["count"],
                  o["tolerance"], o["continuity"], o["samples"], spacing))
