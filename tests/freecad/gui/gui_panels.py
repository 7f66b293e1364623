"""GUI test of the task panels as widgets (run by run.sh).

Forms come back with the widget types their .ui files declare, however
often panels open and close (the stale-wrapper flake of design_panel's
endAngleBox); a feature that cannot recompute shows FreeCAD's error state
and says why in the status bar.  Writes result_panels.json.
"""

import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.environ["ELASTICA_ROOT"])
from tests.freecad.gui import guikit  # noqa: E402
from tests.freecad.gui.guikit import check, settle  # noqa: E402

import FreeCADGui as Gui  # noqa: E402

FORMS = ("design_panel", "fit_panel", "piecewise_panel", "fit_mode_panel")


def declared(name):
    """{objectName: class} of the named widgets of a .ui file."""
    from freecad_elastica.gui import resources
    form = ET.parse(resources.ui_file(name)).getroot().find("widget")
    return {w.get("name"): w.get("class") for w in form.iter("widget") if w is not form}


class _Shown:
    """The least a task dialog needs: a form and buttons that close it."""

    def __init__(self, form):
        self.form = form

    def accept(self):
        Gui.Control.closeDialog()
        return True

    reject = accept


def wrapper_types(cycles=40):
    """Open and close each form in the task dialog many times, keeping the forms
    alive as panels do; every load must give each named widget its declared class."""
    from freecad_elastica.gui import resources
    kept, wrong = [], []
    for i in range(cycles):
        for name in FORMS:
            form = resources.load_ui(name)
            for child, cls in declared(name).items():
                got = type(getattr(form, child, None)).__name__
                if got != cls:
                    wrong.append((i, name, child, got))
            Gui.Control.showDialog(_Shown(form))
            settle(2)
            Gui.Control.closeDialog()
            settle(2)
            kept.append(form)
    check("forms: every widget of %d loads has its declared type" % (cycles * len(FORMS)),
          not wrong, wrong[:5])


def failure_shown(doc):
    """A feature that cannot recompute: error state, Status, and the status bar say why."""
    import freecad_elastica
    from tests.freecad import support
    sk = support.bezier_sketch(doc)
    feat = freecad_elastica.make_fit(sk)
    doc.recompute()
    settle()
    check("failure: fit ok first", feat.isValid() and feat.Status.startswith("ok"), feat.Status)
    sk.delGeometry(0)
    doc.recompute()
    settle()
    bar = Gui.getMainWindow().statusBar().currentMessage()
    check("failure: error state", "Invalid" in feat.State and not feat.isValid(), feat.State)
    check("failure: Status says why", "no edges" in feat.Status, feat.Status)
    check("failure: the status bar says why", feat.Label in bar and "no edges" in bar, bar)
    guikit.shot("failed_feature.png")


def main():
    import FreeCAD as App
    Gui.activateWorkbench("ElasticaWorkbench")
    doc = App.newDocument("GuiPanels")
    settle()
    wrapper_types()
    failure_shown(doc)


guikit.run(main, "result_panels.json")
