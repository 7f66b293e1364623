"""The fit task panel: Fit Elastica, Fit Discrete Elastica, Fit Piecewise Elastica, and
editing an ElasticaFit (either mode) or an older ElasticaPiecewise.

A mode box on top chooses the page: one elastica (fit_page.SinglePage) or a
chain of elastica (piecewise_panel.PiecewisePage); each page keeps its own
options and fit, so switching back and forth loses nothing.  OK writes the
objects of the page shown in one undo transaction; editing a feature opens
the transaction when the panel opens and Cancel aborts it.  Every failure is
shown in the page (and the report view), never as a traceback dialog.
"""

import traceback

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

from ..app import api, sketch_follow
from . import fit_page, piecewise_panel, resources

#: the entries of the panel's modeBox (resources/ui/fit_mode_panel.ui) and of each page's createBox
MODES = ("single", "piecewise")
CREATE = ("both", "sketch", "feature")


def _is_legacy(feature):
    """An ElasticaPiecewise: piecewise only, no Mode property."""
    return feature is not None and "Mode" not in feature.PropertiesList


class FitTaskPanel:
    def __init__(self, source, subnames=(), model="continuous", feature=None, mode=None):
        self.source, self.subnames, self.feature = source, list(subnames), feature
        if mode is None:
            mode = "piecewise" if _is_legacy(feature) else \
                (feature.Mode if feature is not None else "single")
        self.pages = {"piecewise": piecewise_panel.PiecewisePage(source, subnames, feature)}
        if not _is_legacy(feature):
            self.pages["single"] = fit_page.SinglePage(source, subnames, model, feature)
        self.form = self._container()
        if feature is not None:
            source.Document.openTransaction("Edit %s" % feature.Label)
        self.form.modeBox.setCurrentIndex(MODES.index(mode))
        self.mode_changed()
        self.form.modeBox.currentIndexChanged.connect(self.mode_changed)

    def _container(self):
        """Mode box over a stack of the pages' forms (every form from its .ui file: a
        widget made in Python and deleted by the task dialog would leave a stale wrapper)."""
        form = resources.load_ui("fit_mode_panel")
        for mode in MODES:
            if mode in self.pages:
                form.stack.addWidget(self.pages[mode].form)
        if len(self.pages) == 1:  # an ElasticaPiecewise has no single mode
            form.modeBox.setEnabled(False)
        return form

    @property
    def mode(self):
        return MODES[self.form.modeBox.currentIndex()]

    @property
    def page(self):
        return self.pages.get(self.mode)

    def mode_changed(self, *args):
        if self.page is None:  # the single mode of an ElasticaPiecewise
            self.form.modeBox.setCurrentIndex(MODES.index("piecewise"))
            return
        for page in self.pages.values():
            if page is not self.page:
                page.deactivate()
        self.form.stack.setCurrentWidget(self.page.form)
        title = ("Edit %s" % self.feature.Label) if self.feature is not None else self.page.title
        self.form.setWindowTitle(title)
        self.form.setWindowIcon(QtGui.QIcon(resources.icon(self.page.icon)))
        self.page.activate()

    # what tests and macros reach for
    @property
    def fit(self):
        return self.page.fit

    def refit(self):
        return self.page.refit()

    # buttons
    def getStandardButtons(self):
        buttons = QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel
        try:
            return int(buttons)
        except TypeError:  # PySide6 flags (FreeCAD 1.x with Qt 6)
            return buttons.value

    def accept(self):
        page = self.page
        fit = page.current(then=self.accept)
        if fit is None:
            return False  # the reason is on the page, or a fit runs and OK follows it
        doc = self.source.Document
        try:
            if self.feature is None:
                self.created = self.create(page, fit)
            else:
                page.update_feature(fit)
                doc.commitTransaction()
        except Exception as exc:
            if self.feature is not None:
                doc.abortTransaction()
            App.Console.PrintError(traceback.format_exc())
            page.show_error(str(exc))
            return False
        self.close()
        return True

    def create(self, page, fit):
        """Write what the page's createBox asks for: one undo transaction."""
        doc = self.source.Document
        choice = CREATE[page.form.createBox.currentIndex()]
        made = []
        with api.document_change(doc, page.title):
            if choice in ("both", "sketch"):
                made.append(page.write_sketch(fit))
            if choice in ("both", "feature"):
                made.append(page.write_feature(fit))
            if choice == "both":     # the sketch shows the feature's curve from now on
                sketch_follow.attach(made[0], made[1])
        doc.recompute()
        page.record_macro(choice, fit.options)
        return made

    def reject(self):
        if self.feature is not None:
            self.source.Document.abortTransaction()
            self.source.Document.recompute()  # feature.recompute() would leave it Touched
        self.close()
        return True

    def close(self):
        for page in self.pages.values():
            getattr(page, "dispose", page.deactivate)()
        Gui.Control.closeDialog()
        if self.feature is not None and Gui.ActiveDocument is not None:
            Gui.ActiveDocument.resetEdit()
