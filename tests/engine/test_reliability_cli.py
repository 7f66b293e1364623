"""Issue 12, the command line: every refusal is exactly one ``error: …`` line with exit code 2,
hostile files included; JSON output is strict (no Infinity); no warnings leak."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from freecad_elastica.cli.main import main
from freecad_elastica.engine import CircularArc, Elastica
from freecad_elastica.engine.examples import bezier_points

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
P = bezier_points("C-deep", 60)
CSV = "x,y\n" + "\n".join("%.17g,%.17g" % tuple(p) for p in P) + "\n"


def refusal(capsys, argv, *words):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert "internal error" not in err
    return lines[0]


FILES = [
    ("binary.dat", bytes(range(256)) * 4, ("not a text file",)),
    ("latin1.csv", "x\xe9,y\n1,2\n".encode("latin-1"), ("not UTF-8",)),
    ("empty.csv", b"", ("is empty",)),
    ("blank.csv", b"\n \n\t\n", ("is empty",)),
    ("header.csv", b"x,y\n", ("no data rows", "only a header")),
    ("comma.csv", b"1,5;2,5\n3,5;4,5\n", ("decimal commas",)),
    ("long.csv", ("1" * 200000 + ",2\n3,4\n").encode(), ("200000 characters",)),
    ("deep.json", b"[" * 100000 + b"]" * 100000, ("nested too deeply",)),
    ("bigint.json", ('{"points": [[%s, 0], [1, 2], [3, 4], [5, 6]]}' % ("9" * 401)).encode(),
     ("row 0", "too large")),
    ("nopoints.json", b'{"pts": []}', ('{"points"',)),
    ("emptylist.json", b'{"points": []}', ("empty",)),
    ("bad.json", b'{"points": [[1, 2],', ("not valid JSON",)),
    ("ragged.json", b'{"points": [[1, 2], [3], [4, 5], [6, 7]]}', ("row 1", "1 values")),
    ("nulls.json", b'{"points": [[1, 2], [null, 3], [4, 5], [6, 7]]}', ("row 1", "None")),
]


@pytest.mark.parametrize("name, data, words", FILES, ids=[f[0] for f in FILES])
def test_hostile_files_get_one_line(tmp_path, capsys, name, data, words):
    path = tmp_path / name
    path.write_bytes(data)
    refusal(capsys, ["fit", str(path)], *words)
    refusal(capsys, ["fit", str(path), "--discrete"], *words)


@pytest.mark.parametrize("argv, words", [
    (["fit"], ("required: file",)),
    (["fit", "x.csv", "--links", "abc"], ("--links", "invalid int")),
    (["fit", "x.csv", "--continuity", "G7"], ("--continuity",)),
    (["nothing"], ("invalid choice",)),
    (["fit", "x.csv", "--plot", "out.xyz"], ("--plot out.xyz", ".png")),
    (["fit", "x.csv", "--piecewise", "nan"], ("tolerance", "nan")),
    (["fit", "x.csv", "--discrete", "--links", "1000000"], ("N", "2000")),
    (["design", "--end", "1e300", "0", "--start-angle", "0", "--end-angle", "10"],
     ("end", "1e+150")),
    (["design", "--end", "1", "0", "--start-angle", "0", "--end-angle", "10", "-N", "1"],
     ("N must be between 2",)),
    (["design", "--end", "1", "0", "--start-angle", "0", "--end-angle", "10", "--plot", "a.b"],
     ("--plot a.b",)),
])
def test_bad_arguments_get_one_line(tmp_path, capsys, monkeypatch, argv, words):
    (tmp_path / "x.csv").write_text(CSV)
    monkeypatch.chdir(tmp_path)
    refusal(capsys, argv, *words)
    assert not (tmp_path / "out.xyz").exists()


def test_utf16_and_bom_files_are_read(tmp_path, capsys):
    for name, data in (("u16.csv", CSV.encode("utf-16")),
                       ("bom.json", b"\xef\xbb\xbf" + json.dumps({"points": P.tolist()}).encode())):
        (tmp_path / name).write_bytes(data)
        assert main(["fit", str(tmp_path / name), "--json", str(tmp_path / "o.json")]) == 0
        data = json.loads((tmp_path / "o.json").read_text())
        assert len(data["points"]) == len(P)
        assert data["length"] == pytest.approx(float(np.hypot(*np.diff(P, axis=0).T).sum()),
                                               rel=1e-2)


def test_json_of_an_exact_arc_is_strict_and_reads_back(tmp_path):
    arc = CircularArc(ell=2.0, S=3.0, phi=0.4, x0=1.0, y0=-1.0)
    src = tmp_path / "arc.csv"
    src.write_text("\n".join("%.17g,%.17g" % tuple(p) for p in arc.points(50)))
    env = dict(os.environ, PYTHONPATH=ROOT)
    proc = subprocess.run([sys.executable, "-m", "freecad_elastica", "fit", str(src), "--json",
                           str(tmp_path / "arc.json")], env=env, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""            # no RuntimeWarning or anything else
    text = (tmp_path / "arc.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    data = json.loads(text, parse_constant=lambda c: pytest.fail("non-strict JSON: " + c))
    assert data["elastica"]["kind"] == "arc" and data["elastica"]["k"] is None
    back = Elastica.from_dict(data["elastica"])
    assert isinstance(back, CircularArc)
    t = np.linspace(0.0, 1.0, 100)
    assert np.abs(back.points(t) - arc.points(t)).max() <= 1e-9


def test_quoted_csv_cells_are_read(tmp_path, capsys):
    src = tmp_path / "quoted.csv"
    src.write_text('"x","y"\n' + "\n".join('"%.17g","%.17g"' % tuple(p) for p in P) + "\n")
    assert main(["fit", str(src), "--json", str(tmp_path / "q.json")]) == 0
    assert len(json.loads((tmp_path / "q.json").read_text())["points"]) == len(P)
