"""Add-on layout: package.xml, icons, installation into a fresh user Mod folder,
and ``import freecad_elastica`` in freecadcmd and in a plain Python."""

import os
import shutil
import subprocess
import tempfile
import unittest
import xml.dom.minidom

from .support import App, ROOT

FREECADCMD = shutil.which("freecadcmd")
PLAIN_PYTHON = "/usr/bin/python3"


def run(cmd, env=None, cwd=None):
    full = dict(os.environ)
    full.update(env or {})
    return subprocess.run(cmd, env=full, cwd=cwd, capture_output=True, text=True, timeout=300)


class TestPackage(unittest.TestCase):
    def test_package_xml_for_the_addon_manager(self):
        meta = App.Metadata(os.path.join(ROOT, "package.xml"))
        self.assertEqual(meta.Name, "Elastica Workbench")
        self.assertTrue(meta.Description)
        import freecad_elastica
        self.assertEqual(meta.Version, freecad_elastica.__version__)
        self.assertTrue(meta.Maintainer and meta.Maintainer[0]["email"])
        self.assertTrue(meta.License)
        self.assertTrue(any(u["type"] == "repository" for u in meta.Urls))
        wb = meta.Content["workbench"][0]
        self.assertEqual(wb.Classname, "ElasticaWorkbench")
        with open(os.path.join(ROOT, "InitGui.py")) as f:
            self.assertIn("class %s(" % wb.Classname, f.read())
        self.assertTrue(os.path.isfile(os.path.join(ROOT, wb.Subdirectory, "Init.py")))
        self.assertTrue(os.path.isfile(os.path.join(ROOT, wb.Icon)))
        self.assertEqual(wb.FreeCADMin, "0.20.0")
        self.assertEqual(sorted(d["package"] for d in wb.Depend), ["nlopt", "numpy", "scipy"])

    def test_an_icon_for_every_command_and_the_workbench(self):
        src = open(os.path.join(ROOT, "freecad_elastica", "gui", "commands.py")).read()
        names = ["ElasticaWorkbench", "ElasticaFit", "FitElastica", "FitDiscreteElastica",
                 "CurvatureComb", "RationalizeSurface"]
        for name in names:
            path = os.path.join(ROOT, "resources", "icons", name + ".svg")
            dom = xml.dom.minidom.parse(path)
            self.assertEqual(dom.documentElement.tagName, "svg", name)
        for name in names[2:]:
            self.assertIn('"%s"' % name, src)


@unittest.skipUnless(FREECADCMD, "freecadcmd is not installed")
class TestInstall(unittest.TestCase):
    def test_install_into_a_fresh_mod_folder(self):
        home = tempfile.mkdtemp()
        try:
            for _ in range(2):  # idempotent
                r = run([os.path.join(ROOT, "tools", "install_addon.sh")], {"HOME": home})
                self.assertEqual(r.returncode, 0, r.stderr)
            target = os.path.join(home, ".local", "share", "FreeCAD", "Mod", "ElasticaWorkbench")
            self.assertTrue(os.path.isfile(os.path.join(target, "package.xml")))
            probe = ("import FreeCAD, freecad_elastica;"
                     "print('UT', 'tests.freecad.TestElasticaApp' in FreeCAD.__unit_test__);"
                     "print('AT', freecad_elastica.__file__)")
            r = run([FREECADCMD, "-c", probe], {"HOME": home}, cwd=home)
            self.assertIn("UT True", r.stdout, r.stdout + r.stderr)
            self.assertIn("AT " + target, r.stdout)
        finally:
            shutil.rmtree(home)

    def test_copy_install_refuses_foreign_folder(self):
        mod = tempfile.mkdtemp()
        try:
            os.makedirs(os.path.join(mod, "ElasticaWorkbench"))
            r = run([os.path.join(ROOT, "tools", "install_addon.sh"), "--copy"], {"MOD_DIR": mod})
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("not an Elastica Workbench", r.stderr)
            shutil.rmtree(os.path.join(mod, "ElasticaWorkbench"))
            r = run([os.path.join(ROOT, "tools", "install_addon.sh"), "--copy"], {"MOD_DIR": mod})
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(os.path.isfile(os.path.join(mod, "ElasticaWorkbench", "freecad_elastica",
                                                        "app", "api.py")))
        finally:
            shutil.rmtree(mod)


class TestImport(unittest.TestCase):
    @unittest.skipUnless(FREECADCMD, "freecadcmd is not installed")
    def test_headless_freecadcmd(self):
        probe = ("import sys; sys.path.insert(0, %r); import FreeCAD, freecad_elastica;"
                 "print('GUI', FreeCAD.GuiUp);"
                 "print('API', callable(freecad_elastica.make_fit), callable(freecad_elastica.fit_edge))"
                 % ROOT)
        r = run([FREECADCMD, "-c", probe])
        self.assertIn("GUI 0", r.stdout, r.stdout + r.stderr)
        self.assertIn("API True True", r.stdout, r.stdout + r.stderr)

    def test_plain_python_without_freecad(self):
        probe = ("import sys; sys.path.insert(0, %r); import freecad_elastica;"
                 "print('ENGINE', freecad_elastica.engine.ElasticaError.__name__);"
                 "\ntry:\n freecad_elastica.fit_sketch\nexcept AttributeError as e:\n print('NOAPI', e)"
                 % ROOT)
        r = run([PLAIN_PYTHON, "-c", probe], cwd=tempfile.gettempdir())
        self.assertIn("ENGINE ElasticaError", r.stdout, r.stderr)
        self.assertIn("NOAPI", r.stdout)
        self.assertIn("needs FreeCAD", r.stdout)
