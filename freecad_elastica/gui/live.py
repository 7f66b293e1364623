"""Live refits: an option changed in a panel refits after a short pause, no Fit button needed.

Every change signal of the given widgets restarts one single-shot timer; when
it fires (the user has stopped typing or clicking for ``delay_ms``), the
callback runs, which refits only if the options now differ from those of the
fit shown or in progress.  The fits run off the GUI thread (``fit_worker``),
so the panel stays responsive while one replaces the next.  Off while the page
is hidden (``enabled``), so that filling the widgets never starts a fit.
"""

from PySide import QtCore, QtGui


def _signal(widget):
    if isinstance(widget, QtGui.QAbstractButton):
        return widget.toggled
    if isinstance(widget, QtGui.QComboBox):
        return widget.currentIndexChanged
    return widget.valueChanged          # spin boxes, and anything with a value


class LiveRefit:
    def __init__(self, widgets, callback, delay_ms):
        self.enabled = False
        self.callback = callback
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.setInterval(int(delay_ms))
        self.timer.timeout.connect(self._fire)
        for widget in widgets:
            _signal(widget).connect(self.changed)

    def changed(self, *args):
        if self.enabled:
            self.timer.start()          # (re)start: one refit after the last change

    def _fire(self):
        if self.enabled:
            self.callback()

    def stop(self):
        self.enabled = False
        self.timer.stop()
