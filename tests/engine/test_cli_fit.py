"""The CLI: ``fit FILE`` with CSV and JSON input, outputs, exit codes and error messages."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from freecad_elastica.engine import Elastica

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(*args, cwd):
    env = dict(os.environ, PYTHONPATH=ROOT)
    return subprocess.run([sys.executable, "-m", "freecad_elastica", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture()
def truth():
    return Elastica(k=0.8, s0=0.3, ell=3.0, S=15.0, phi=0.2, x0=1.0, y0=2.0)


def test_fit_csv_json_and_plot(tmp_path, truth):
    pts = truth.points(np.linspace(0, 1, 150))
    src = tmp_path / "pts.csv"
    # repr of a Python float: numpy 2 writes a numpy scalar's %r as "np.float64(...)"
    src.write_text("x,y\n" + "\n".join("%r,%r" % (float(x), float(y)) for x, y in pts))
    res = run("fit", str(src), "--fix-endpoints", "--json", "out.json", "--plot", "out.png",
              cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "out.json").read_text())
    assert data["converged"] and data["fix_endpoints"]
    el = Elastica.from_dict(data["elastica"])
    tt = np.linspace(0, 1, 300)
    assert np.hypot(*(el.points(tt) - truth.points(tt)).T).max() <= 1e-7 * truth.length
    assert set(data["residuals"]) == {"R1", "R2", "R3", "R4"}
    assert len(data["points"]) == 150
    assert (tmp_path / "out.png").stat().st_size > 10000


def test_fit_json_input_discrete(tmp_path, truth):
    src = tmp_path / "pts.json"
    src.write_text(json.dumps({"points": truth.points(np.linspace(0, 1, 80)).tolist()}))
    res = run("fit", str(src), "--discrete", "--links", "40", "--json", "d.json", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "d.json").read_text())
    assert data["model"] == "discrete" and len(data["points"]) == 40


@pytest.mark.parametrize("content,needle", [
    ("1,2\n3,nan\n4,5\n6,7\n8,9\n", "NaN"),
    ("1,2\n3,4\n", "at least 4 distinct points"),
    ("1,2\n3,x\n", "not a number pair"),
])
def test_bad_files_give_a_message(tmp_path, content, needle):
    src = tmp_path / "bad.csv"
    src.write_text(content)
    res = run("fit", str(src), cwd=tmp_path)
    assert res.returncode == 2
    assert needle in res.stderr and "Traceback" not in res.stderr


def test_missing_file(tmp_path):
    res = run("fit", "nowhere.csv", cwd=tmp_path)
    assert res.returncode == 2 and "no such file" in res.stderr


def test_demo_writes_plot(tmp_path):
    res = run("demo", "--plot", "demo.png", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "R4 =" in res.stdout and (tmp_path / "demo.png").exists()
