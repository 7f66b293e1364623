"""The ``design`` subcommand: JSON contents, exit codes, the plot."""

import argparse
import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from freecad_elastica.cli import design_cmd

REPO = Path(__file__).resolve().parents[2]


def _run(argv):
    ap = argparse.ArgumentParser(prog="freecad_elastica")
    design_cmd.add_parser(ap.add_subparsers())
    args = ap.parse_args(argv)
    return args.func(args)


def test_json_holds_the_design(tmp_path, capsys):
    out, png = tmp_path / "d.json", tmp_path / "d.png"
    rc = _run(["design", "--start", "1", "2", "--start-angle", "135", "--end", "22", "2",
               "--end-angle", "-45", "-N", "32", "--kind", "turn_limited", "--K", "0.4",
               "--m", "100", "--beta", "1", "--json", str(out), "--plot", str(png)])
    assert rc == 0
    d = json.loads(out.read_text())
    for key in ("kind", "parameters", "points", "angles", "link_length", "energy",
                "multipliers", "converged", "message", "residual_norm", "local_minimum"):
        assert key in d, key
    assert d["kind"] == "turn_limited" and d["converged"] is True
    assert d["parameters"]["K"] == 0.4 and d["parameters"]["m"] == 100
    pts = np.array(d["points"])
    assert pts.shape == (34, 2)
    assert np.allclose(pts[0], (1, 2), atol=0) and np.allclose(pts[-1], (22, 2), atol=0)
    assert d["angles"][0] == math.radians(135)            # degrees in, radians out
    assert set(d["multipliers"]) == {"lambda1", "lambda2"}
    assert d["residual_norm"] <= 1e-9
    steps = np.diff(pts, axis=0)
    assert np.allclose(np.hypot(*steps.T), d["link_length"], rtol=1e-9)
    assert png.stat().st_size > 5000


def test_stdout_and_radians(capsys):
    rc = _run(["design", "--end", "1", "0", "--start-angle", "1.0", "--end-angle", "-0.5",
               "--radians", "--kind", "similarity", "-N", "12"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["angles"][0] == 1.0 and d["angles"][-1] == -0.5
    assert set(d["multipliers"]) == {"lambda"}


def test_bad_input_exit_code_2(capsys):
    rc = _run(["design", "--end", "0", "0", "--start-angle", "0", "--end-angle", "90",
               "--kind", "similarity"])
    assert rc == 2
    assert "distinct start and end" in capsys.readouterr().err


def test_no_solution_exit_code_1(tmp_path, capsys):
    out = tmp_path / "d.json"
    rc = _run(["design", "--end", "3.58", "-19.02", "--start-angle", "2.48", "--end-angle",
               "-0.49", "--radians", "-N", "16", "--kind", "similarity", "--json", str(out)])
    assert rc == 1
    assert json.loads(out.read_text())["converged"] is False
    assert "no solution found" in capsys.readouterr().err


def test_python_m_entry_point_when_wired():
    """Through the lead's cli/main.py, once it exists (reported in the skip reason otherwise)."""
    if importlib.util.find_spec("freecad_elastica.cli.main") is None:
        import pytest
        pytest.skip("freecad_elastica/cli/main.py (the lead's) is not there yet; "
                    "design_cmd is tested directly above")
    proc = subprocess.run([sys.executable, "-m", "freecad_elastica", "design", "--end", "10",
                           "0", "--start-angle", "45", "--end-angle", "-45", "-N", "16"],
                          cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["converged"] is True
