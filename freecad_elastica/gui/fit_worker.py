"""Engine calls off the GUI thread: a separate plain-Python process run by QProcess.

Why a process and not a thread: the piecewise search runs its joint fits
for 20 s and more without calling back into anything we could pass it (a
single-fit hook is the only one), so a thread could not be stopped; a
process is killed at once, its half-done work dies with it, and it never
holds the GUI thread's interpreter lock.  FreeCAD's own executable is not a
plain interpreter, so the job runs under the Python FreeCAD was built with
(:func:`plain_python`); the request and the reply are pickled plain data
(points, options, the engine's result), and the document is only touched by
the caller, in the GUI thread, after :attr:`on_done`.  Where no such
interpreter exists, the job runs in a thread instead: Cancel then returns
at once and its result is thrown away when it comes.  Single fits (a
second or so) run in such a thread on purpose: a process would take
longer to start (numpy, scipy) than the fit.

QProcess reports through the Qt event loop, so no polling is needed: the
panel gets ``on_progress(fits, seconds)`` per progress line and
``on_done(reply)`` once (``reply`` as app/engine_job.py describes; a
cancelled job reports nothing).
"""

import os
import pickle
import sys
import threading
import time

import FreeCAD as App
from PySide import QtCore

#: seconds to wait for a killed job to be gone
KILL_WAIT = 1.0
#: how often the time shown for a fit in another process ticks (ms)
CLOCK_MS = 500


def _package_root():
    import freecad_elastica
    return os.path.dirname(os.path.dirname(os.path.abspath(freecad_elastica.__file__)))


def plain_python():
    """Path of a Python interpreter of FreeCAD's version, or None."""
    given = os.environ.get("ELASTICA_PYTHON")
    names = ["python%d.%d" % sys.version_info[:2], "python3", "python"]
    if os.path.basename(sys.executable or "").startswith("python"):
        names.insert(0, os.path.basename(sys.executable))
    places = [os.path.join(sys.exec_prefix, "bin"), sys.exec_prefix,
              os.path.dirname(sys.executable or "")]
    found = [given] if given else []
    found += [os.path.join(d, n + ext) for n in names for d in places if d
              for ext in ("", ".exe")]
    return next((p for p in found if os.path.isfile(p) and os.access(p, os.X_OK)), None)


def _environment():
    """The job's environment: our package first, then this interpreter's search path."""
    env = QtCore.QProcessEnvironment.systemEnvironment()
    path = [_package_root()] + [p for p in sys.path if p and os.path.isdir(p)]
    env.insert("PYTHONPATH", os.pathsep.join(dict.fromkeys(path)))
    env.insert("PYTHONWARNINGS", "ignore::DeprecationWarning")
    return env


def check_reply(reply):
    """Raise for a failed job ``reply``: ValueError with the message for input the user can
    fix, else RuntimeError with its last line (the whole message goes to the report view)."""
    if reply["ok"]:
        return
    if not reply.get("user_error"):
        App.Console.PrintError("Elastica: %s\n" % reply["message"])
        raise RuntimeError(reply["message"].strip().splitlines()[-1])
    raise ValueError(reply["message"])


class EngineJob:
    """One engine request; start it, then either it reports ``on_done`` or you cancel it.

    ``request`` is plain data for app/engine_job.py (run in a process), or a
    callable of no arguments (``in_thread``: short fits, a second or so, where a
    process would cost more to start than the fit; Cancel discards the answer).
    """

    def __init__(self, request, on_done, on_progress=None):
        self.request, self.on_done, self.on_progress = request, on_done, on_progress
        self.started = None
        self.fits = 0
        self.process = self.thread = None
        self._stderr = b""
        self._cancelled = False

    @property
    def running(self):
        if self.process is not None:
            return self.process.state() != QtCore.QProcess.NotRunning
        return self.thread is not None and self.thread.is_alive() and not self._cancelled

    def start(self):
        self.started = time.monotonic()
        python = None if callable(self.request) else plain_python()
        if python is None:
            return self._start_thread()
        proc = QtCore.QProcess()
        proc.setProcessEnvironment(_environment())
        proc.readyReadStandardError.connect(self._read_progress)
        proc.finished.connect(self._finished)
        self.process = proc
        proc.start(python, ["-m", "freecad_elastica.app.engine_job"])
        proc.write(QtCore.QByteArray(pickle.dumps(self.request, protocol=pickle.HIGHEST_PROTOCOL)))
        proc.closeWriteChannel()
        if self.on_progress:
            # the time shown ticks on its own: a process slow to start (a loaded machine) or
            # between two progress lines still shows that the fit goes on
            self.clock = QtCore.QTimer()
            self.clock.setInterval(CLOCK_MS)
            self.clock.timeout.connect(self._tick)
            self.clock.start()

    def _tick(self):
        if self._cancelled or not self.running:
            self.clock.stop()
        else:
            self.on_progress(self.fits, self.elapsed())

    def cancel(self):
        """Stop the job (within KILL_WAIT seconds); nothing is reported afterwards."""
        self._cancelled = True
        for timer in (getattr(self, "timer", None), getattr(self, "clock", None)):
            if timer is not None:
                timer.stop()
        proc = self.process
        if proc is not None and proc.state() != QtCore.QProcess.NotRunning:
            proc.kill()
            proc.waitForFinished(int(KILL_WAIT * 1000))

    def elapsed(self):
        return 0.0 if self.started is None else time.monotonic() - self.started

    # the process
    def _read_progress(self):
        self._stderr += bytes(self.process.readAllStandardError())
        *lines, self._stderr = self._stderr.split(b"\n")
        for line in lines:
            if line.startswith(b"progress "):
                self.fits = int(line.split()[1])
                if self.on_progress and not self._cancelled:
                    self.on_progress(self.fits, self.elapsed())
            elif line.strip():
                App.Console.PrintLog("Elastica job: %s\n" % line.decode(errors="replace"))

    def _finished(self, *args):
        if getattr(self, "clock", None) is not None:
            self.clock.stop()
        if self._cancelled:
            return
        proc = self.process
        data = bytes(proc.readAllStandardOutput())
        try:
            reply = pickle.loads(data)
        except Exception:
            rest = (self._stderr + bytes(proc.readAllStandardError())).decode(errors="replace")
            reply = {"ok": False, "error": "JobFailed", "user_error": False,
                     "message": "the fitting process ended without an answer (exit code %s): %s"
                     % (proc.exitCode(), rest.strip()[-2000:])}
        self.on_done(reply)

    # no interpreter: a thread, polled by a timer; a cancelled one is left to finish
    def _start_thread(self):
        from ..app import engine_job
        box = {}

        run = self.request if callable(self.request) else (lambda: engine_job.run(self.request))

        def work():
            try:
                box["reply"] = {"ok": True, "result": run()}
            except Exception as exc:
                box["reply"] = {"ok": False, "error": type(exc).__name__,
                                "user_error": isinstance(exc, ValueError), "message": str(exc)}

        self.thread = threading.Thread(target=work, name="elastica-fit", daemon=True)
        self.thread.start()
        self.timer = QtCore.QTimer()
        self.timer.setInterval(20 if callable(self.request) else 100)
        self.timer.timeout.connect(lambda: self._poll(box))
        self.timer.start()

    def _poll(self, box):
        if self._cancelled:
            self.timer.stop()
        elif not self.thread.is_alive():
            self.timer.stop()
            self.on_done(box.get("reply") or {"ok": False, "error": "JobFailed",
                                              "user_error": False, "message": "no answer"})
        elif self.on_progress:
            self.on_progress(None, self.elapsed())
