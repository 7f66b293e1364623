"""The headless suite for FreeCAD's own Test framework (registered in Init.py):

    freecadcmd -t tests.freecad.TestElasticaApp

Every case makes a fresh document and closes it afterwards (support.DocTestCase).
"""

from .test_inputs import TestSampling, TestRefusals  # noqa: F401
from .test_fit_output import TestFitSketch, TestFitEdge, TestDiscrete  # noqa: F401
from .test_feature import TestElasticaFit  # noqa: F401
from .test_bad_input import TestDocumentUntouched  # noqa: F401
from .test_comb import TestComb, TestFitComb  # noqa: F401
from .test_fit_output import TestPartEdgeToSketch  # noqa: F401
from .test_fit_piecewise_mode import TestModeMigrationAndRefusals, TestWarmRecompute  # noqa: F401
from .test_failure_state import FailureStateTest  # noqa: F401
from .test_property_layout import PropertyLayoutTest  # noqa: F401
