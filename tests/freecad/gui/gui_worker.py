"""GUI test of the piecewise fit in the background (run by run.sh).

A 10-pole wavy B-spline at 0.5 mm, G1 (about a minute cold): Fit returns
at once, and while it fits a 100 ms timer in the main window keeps firing; Stop, and the
dialog's Cancel, end the fitting process within 1 s (seen in /proc, not
taken from the panel) and leave the document and its undo stack as they
were.  Then the parametric feature of the same curve, made cold, recomputes
after a pole move in at most 10 % of the cold CPU time.  Writes result_worker.json.
"""

import os
import sys
import time

sys.path.insert(0, os.environ["ELASTICA_ROOT"])
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import check, panel, settle, wait_until  # noqa: E402

import FreeCAD as App  # noqa: E402
import FreeCADGui as Gui  # noqa: E402

JOB = b"freecad_elastica.app.engine_job"


def _parent(pid):
    with open("/proc/%s/stat" % pid, "rb") as f:
        return int(f.read().rsplit(b")", 1)[1].split()[1])


def jobs():
    """Pids of this FreeCAD's running engine jobs (read from /proc: independent of the
    panel; only its own children, so that another FreeCAD on the machine does not count)."""
    found = []
    for pid in os.listdir("/proc"):
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                if JOB in f.read() and _parent(pid) == os.getpid():
                    found.append(int(pid))
        except (OSError, ValueError, IndexError):
            pass
    return found


def wavy_sketch(doc):
    import Part
    poles = [App.Vector(25.0 * i, 15.0 * (-1) ** i, 0) for i in range(10)]
    curve = Part.BSplineCurve()
    curve.buildFromPoles(poles)
    sk = doc.addObject("Sketcher::SketchObject", "Wavy")
    sk.addGeometry(curve, False)
    doc.recompute()
    return sk


def state(doc, sk):
    from tests.freecad import support
    return (sorted(o.Name for o in doc.Objects), doc.UndoCount, doc.RedoCount,
            support.sketch_state(sk))


class Ticks:
    """A 100 ms timer of the main window, recording when it fires."""

    def __init__(self):
        from PySide import QtCore
        self.times = []
        self.timer = QtCore.QTimer(Gui.getMainWindow())
        self.timer.setInterval(100)
        self.timer.timeout.connect(lambda: self.times.append(time.monotonic()))
        self.timer.start()

    def largest_gap(self, since):
        """(largest gap between firings since ``since``, when it began after ``since``)."""
        t = [since] + [x for x in self.times if x >= since] + [time.monotonic()]
        return max((b - a, a - since) for a, b in zip(t[:-1], t[1:]))


def open_panel(doc, sk):
    from PySide import QtGui
    guikit.select((sk,))
    Gui.runCommand("Elastica_FitPiecewise")
    settle()
    form, buttons = panel("ElasticaPiecewisePanel")
    guikit.number(form, "toleranceBox").setValue(0.5)
    form.findChild(QtGui.QSpinBox, "samplesBox").setValue(200)
    return form, buttons


def stop_ends_it(doc, sk, ticks):
    from PySide import QtGui
    before = state(doc, sk)
    form, buttons = open_panel(doc, sk)
    check("worker: panel open", form is not None)
    start = time.monotonic()
    form.findChild(QtGui.QPushButton, "fitButton").click()
    clicked = time.monotonic() - start
    # a fit in the GUI thread would hold the click for the whole fit (a minute); sampling the
    # source and starting the process took 0.37 s once under load 6, so a second is the bound
    check("worker: Fit returns at once (<= 1 s)", clicked <= 1.0, "%.3f s" % clicked)
    settle(2)  # the panel's first repaint (under Xvfb's software GL alone up to 0.2 s)
    painted = time.monotonic()
    bar = form.findChild(QtGui.QProgressBar, "progressBar")
    check("worker: busy bar shown", bar.isVisible())
    wait_until(lambda: False, 5.0)  # the event loop runs; the fit goes on elsewhere
    running = jobs()
    check("worker: the fit still runs after 5 s (a long fit)", len(running) == 1, running)
    gap, at = ticks.largest_gap(painted)
    check("worker: while fitting, the 100 ms timer kept firing (largest gap <= 0.3 s)",
          gap <= 0.3, "%.3f s, %.2f s into the fit (click %.3f s, first repaint %.3f s)"
          % (gap, at, clicked, painted - start - clicked))
    text = form.findChild(QtGui.QLabel, "progressLabel").text()
    check("worker: progress text", "background" in text and " s" in text, text)
    guikit.shot("piecewise_fitting.png")
    stop = time.monotonic()
    form.findChild(QtGui.QPushButton, "stopButton").click()
    gone = wait_until(lambda: not jobs(), 1.0)
    took = time.monotonic() - stop
    check("worker: Stop ends the fitting process within 1 s", gone and took <= 1.0, "%.3f s" % took)
    settle()
    check("worker: panel idle again", not bar.isVisible()
          and "stopped" in form.findChild(QtGui.QLabel, "resultsLabel").text())
    check("worker: document and undo stack unchanged after Stop", state(doc, sk) == before)
    return form, buttons


def cancel_ends_it(doc, sk, form, buttons):
    from PySide import QtGui
    before = state(doc, sk)
    form.findChild(QtGui.QPushButton, "fitButton").click()
    wait_until(lambda: bool(jobs()), 5.0)
    check("worker: fitting again", len(jobs()) == 1)
    stop = time.monotonic()
    guikit.press(buttons, "Cancel")
    gone = wait_until(lambda: not jobs(), 1.0)
    took = time.monotonic() - stop
    check("worker: Cancel ends the fitting process within 1 s", gone and took <= 1.0,
          "%.3f s" % took)
    check("worker: Cancel closed the panel", panel("ElasticaPiecewisePanel")[0] is None)
    check("worker: document and undo stack unchanged after Cancel", state(doc, sk) == before)


def warm_recompute(doc, sk):
    """The parametric feature made cold, then one pole moved by 0.5 % of the length: the
    recompute refits from the stored chain (CPU time of this process, where both run)."""
    import Part
    import freecad_elastica
    t0 = time.process_time()
    feat = freecad_elastica.make_fit(sk, mode="piecewise", tolerance=0.5, samples=200)
    cold = time.process_time() - t0
    pieces = feat.Pieces
    check("warm: the cold feature is a long fit (>= 5 s CPU)", cold >= 5.0, "%.1f s" % cold)
    curve = sk.Geometry[0]
    poles = curve.getPoles()
    poles[5] = poles[5] + App.Vector(0.0, 0.005 * curve.length(), 0.0)
    moved = Part.BSplineCurve()
    moved.buildFromPoles(poles)
    sk.Geometry = [moved]
    t0 = time.process_time()
    doc.recompute()
    warm = time.process_time() - t0
    check("warm: the moved source refits, same pieces", feat.Status.startswith("ok")
          and feat.Pieces == pieces, feat.Status[:80])
    check("warm: the recompute takes <= 10 % of the cold fit", warm <= 0.1 * cold,
          "%.2f s of %.2f s CPU" % (warm, cold))


def main():
    Gui.activateWorkbench("ElasticaWorkbench")
    doc = App.newDocument("GuiWorker")
    doc.UndoMode = 1
    settle()
    sk = wavy_sketch(doc)
    ticks = Ticks()
    check("worker: no job before", not jobs())
    form, buttons = stop_ends_it(doc, sk, ticks)
    cancel_ends_it(doc, sk, form, buttons)
    warm_recompute(doc, sk)


guikit.run(main, "result_worker.json")
