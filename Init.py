# Elastica Workbench: headless start-up (run by FreeCAD and freecadcmd).
# FreeCAD puts this add-on's folder on sys.path, so ``import freecad_elastica``
# works from here on; nothing heavy is imported at start-up.
import FreeCAD

# FreeCAD's Test framework (Test workbench, ``freecadcmd -t TestElasticaApp``)
# runs the headless suite; each test makes and closes its own document.
FreeCAD.__unit_test__ += ["tests.freecad.TestElasticaApp",
                          "tests.freecad.test_piecewise", "tests.freecad.test_fit_piecewise_mode",
                          "tests.freecad.test_piecewise_discrete_mode", "tests.freecad.test_design",
                          "tests.freecad.test_surface"]
