"""The inputs of ``bench/fuzz.py``: generated and hostile calls of every entry point.

Each case is (entry name, label, thunk); the thunk makes the call and returns its result.
Everything is drawn from one seeded generator, so a run is reproducible.
"""

import math
import os
import tempfile

import numpy as np

from freecad_elastica.engine import (CircularArc, Elastica, design, fit, fit_discrete,
                                     fit_many, fit_piecewise, initial_guess)
from freecad_elastica.engine.examples import bezier_points, example_names

HUGE = 10 ** 400
BAD_CELLS = [None, "x", "", float("nan"), float("inf"), HUGE, -HUGE, 1e200, [1.0], {}, 1j,
             b"1", True]
BAD_VALUES = [None, "abc", float("nan"), float("inf"), -1, 0, HUGE, -1e300, [1, 2, 3],
              (float("nan"), 0.0), True, 2.5, 10 ** 20, (0.0,), "G3"]


def random_elastica(rng):
    k = float(rng.choice([0.05, 0.3, 0.6, 0.85, 0.99, 1.0, 1.01, 1.3, 2.0, 5.0]))
    return Elastica(k, float(rng.uniform(-3, 3)), float(rng.choice([-1, 1]) * rng.uniform(0.5, 4)),
                    float(rng.uniform(0.5, 30)), float(rng.uniform(-3, 3)),
                    float(rng.uniform(-50, 50)), float(rng.uniform(-50, 50)))


def valid_curve(rng):
    """An odd but valid open curve: exact elastica, Béziers, noise, outliers, bunching,
    lines and arcs, at scales 1e-100 .. 1e100 and offsets up to 1e12."""
    n = int(rng.choice([5, 12, 40, 120, 400, 2000]))
    kind = rng.integers(0, 6)
    if kind == 0:
        pts = random_elastica(rng).points(np.sort(rng.uniform(0, 1, n)) if n > 5 else n)
    elif kind == 1:
        pts = bezier_points(str(rng.choice(example_names())), n)
    elif kind == 2:
        pts = Elastica.line((0, 0), (rng.uniform(1, 9), rng.uniform(-9, 9))).points(n)
    elif kind == 3:
        pts = CircularArc(ell=float(rng.uniform(0.3, 5.5)), S=float(rng.uniform(0.1, 20))).points(n)
    elif kind == 4:
        t = np.linspace(0, 1, n) ** float(rng.choice([1, 4, 8]))
        pts = random_elastica(rng).points(t)
    else:
        pts = np.cumsum(rng.normal(size=(n, 2)), axis=0)
    pts = np.array(pts, dtype=float)
    L = float(np.hypot(*np.diff(pts, axis=0).T).sum()) or 1.0
    if rng.uniform() < 0.3:
        pts = pts + rng.normal(scale=float(rng.choice([1e-4, 1e-2, 0.05])) * L, size=pts.shape)
    if rng.uniform() < 0.15:
        pts[rng.integers(0, n)] += rng.uniform(10, 1000) * L
    if rng.uniform() < 0.2:
        pts = np.repeat(pts, 2, axis=0)
    scale = 10.0 ** float(rng.choice([0, 0, 0, -100, -30, -5, 5, 30, 100]))
    offset = float(rng.choice([0, 0, 0, 1e3, 1e6, 1e12]))
    return pts * scale + offset


def bad_points(rng):
    """Points with at least one defect."""
    n = int(rng.integers(5, 40))
    rows = rng.uniform(-100, 100, (n, 2)).tolist()
    kind = rng.integers(0, 7)
    if kind == 0:
        rows[rng.integers(0, n)][rng.integers(0, 2)] = BAD_CELLS[rng.integers(len(BAD_CELLS))]
        return rows
    if kind == 1:
        i = rng.integers(0, n)
        rows[i] = rows[i][:1] if rng.uniform() < 0.5 else rows[i] + [0.0]
        return rows
    if kind == 2:
        return rows[:int(rng.integers(0, 4))]
    if kind == 3:
        return np.tile(rows[0], (n, 1))
    if kind == 4:
        return np.array(rows) * float(rng.choice([1e152, 1e306, 1e-160, 1e-300]))
    if kind == 5:
        t = np.linspace(0, 2 * np.pi, n)
        return np.column_stack([np.cos(t), np.sin(t)])
    return [None, 3.5, "points", b"\x00", {"x": 1}, set(), np.zeros((3, 4, 2)),
            np.zeros(5, dtype=[("x", float), ("y", float)])][rng.integers(0, 8)]


def _engine_cases(rng, count):
    cases = []
    P = bezier_points("C-deep", 60)
    for i in range(count):
        which = i % 10
        if which in (0, 1):
            pts = valid_curve(rng) if rng.uniform() < 0.6 else bad_points(rng)
            opts = {}
            if rng.uniform() < 0.3:
                opts = {"fix_endpoints": bool(rng.integers(2)), "fix_tangents": bool(rng.integers(2))}
            if rng.uniform() < 0.1:
                opts[str(rng.choice(["max_iter", "tangents", "fix_endpoints"]))] = \
                    BAD_VALUES[rng.integers(len(BAD_VALUES))]
            cases.append(("fit", "", lambda p=pts, o=opts: fit(p, **o)))
        elif which == 2:
            pts = valid_curve(rng) if rng.uniform() < 0.6 else bad_points(rng)
            cases.append(("initial_guess", "", lambda p=pts: initial_guess(p)))
        elif which in (3, 4):
            pts = valid_curve(rng) if rng.uniform() < 0.6 else bad_points(rng)
            N = None if rng.uniform() < 0.6 else (int(rng.integers(4, 300)) if rng.uniform() < 0.8
                                                 else BAD_VALUES[rng.integers(len(BAD_VALUES))])
            ft = bool(rng.integers(2))
            tg = None if rng.uniform() < 0.8 else (float(rng.uniform(-4, 4)), float(rng.uniform(-4, 4)))
            cases.append(("fit_discrete", "", lambda p=pts, N=N, ft=ft, tg=tg:
                          fit_discrete(p, N, fix_tangents=ft, tangents=tg)))
        elif which == 5:
            # piecewise: quick refusals, and a few modest valid chains
            if rng.uniform() < 0.7:
                name = str(rng.choice(["tolerance", "max_segments", "continuity", "max_length",
                                       "closed", "points"]))
                bad = BAD_VALUES[rng.integers(len(BAD_VALUES))]
                if name == "points":
                    call = lambda b=bad_points(rng): fit_piecewise(b, 1.0)
                elif name == "tolerance":
                    call = lambda b=bad: fit_piecewise(P, b)
                else:
                    call = lambda n=name, b=bad: fit_piecewise(P, 1.0, **{n: b})
            else:
                pts = bezier_points(str(rng.choice(example_names())), 80)
                tol = float(rng.choice([0.5, 1.0, 3.0]))
                cont = str(rng.choice(["G0", "G1"]))
                call = lambda p=pts, t=tol, c=cont: fit_piecewise(p, t, continuity=c)
            cases.append(("fit_piecewise", "", call))
        elif which == 6:
            args = dict(start=(float(rng.uniform(-5, 5)), 0.0), start_angle=float(rng.uniform(-2, 2)),
                        end=(float(rng.uniform(6, 30)), float(rng.uniform(-5, 5))),
                        end_angle=float(rng.uniform(-2, 2)), N=int(rng.integers(2, 40)),
                        kind=str(rng.choice(["classical", "similarity", "turn_limited",
                                             "min_variation"])))
            if rng.uniform() < 0.3:
                args[str(rng.choice(list(args)))] = BAD_VALUES[rng.integers(len(BAD_VALUES))]
            if rng.uniform() < 0.1:
                args["end"] = (float(10.0 ** rng.uniform(-80, 80)), 0.0)
            cases.append(("design", "", lambda a=args: design(**a)))
        elif which in (7, 8):
            params = [float(10 ** rng.uniform(-3, 8)), float(rng.normal() * 10 ** rng.uniform(0, 9)),
                      float(rng.normal() * 10 ** rng.uniform(0, 9)), float(10 ** rng.uniform(-300, 300)),
                      float(rng.uniform(-4, 4)), float(rng.normal() * 10 ** rng.uniform(0, 300)), 0.0]
            if rng.uniform() < 0.2:
                params[rng.integers(0, 7)] = BAD_VALUES[rng.integers(len(BAD_VALUES))]
            t = [5, np.linspace(0, 1, 7), float("nan"), None, [0.5, float("inf")], "a",
                 0.3][rng.integers(0, 7)]

            def call(p=params, t=t):
                el = Elastica(*p)
                return np.vstack([el.points(t), el.velocity(t)]), el.tangent_angle(t), el.curvature(t)
            cases.append(("Elastica", "", call))
        else:
            curves = [valid_curve(rng) if rng.uniform() < 0.7 else bad_points(rng)
                      for _ in range(int(rng.integers(1, 4)))]
            cases.append(("fit_many", "", lambda c=curves: fit_many(c)))
    return cases


def _write(path, data):
    with open(path, "wb") as handle:
        handle.write(data)
    return path


def _cli_cases(rng, count, workdir):
    P = bezier_points("C-deep", 60)
    csv = ("x,y\n" + "\n".join("%r,%r" % tuple(p) for p in P)).encode()
    arc = CircularArc(ell=2.0, S=3.0).points(40)
    files = {
        "good": csv, "utf16": csv.decode().encode("utf-16"), "binary": bytes(range(256)) * 8,
        "latin1": "x\xe9,y\n1,2\n".encode("latin-1"), "empty": b"", "header": b"x,y\n",
        "comma": b"1,5;2,5\n3,5;4,5\n", "long": b"1" * 200000 + b",2\n3,4\n",
        "deep": b"[" * 100000 + b"]" * 100000, "bigint": b'{"points": [[' + b"9" * 401 + b", 0]]}",
        "bom": b"\xef\xbb\xbf" + csv, "arc": "\n".join("%r,%r" % tuple(p) for p in arc).encode(),
        "nan": b"1,2\n3,nan\n4,5\n6,7\n", "few": b"1,2\n3,4\n",
    }
    paths = {k: _write(os.path.join(workdir, k + ".csv"), v) for k, v in files.items()}
    extra = [[], ["--discrete"], ["--discrete", "--links", "20"], ["--piecewise", "5"],
             ["--plot", os.path.join(workdir, "o.xyz")], ["--links", "abc"],
             ["--piecewise", "nan"], ["--fix-tangents"], ["--continuity", "G9"]]
    cases = []
    for i in range(count):
        if i % 4 == 3:
            argv = ["design", "--end", str(float(rng.choice([0.0, 10.0, 1e300, 1e100]))), "0",
                    "--start-angle", str(float(rng.uniform(-90, 90))), "--end-angle",
                    str(float(rng.uniform(-90, 90))), "-N", str(int(rng.choice([1, 8, 30, 5000]))),
                    "--kind", str(rng.choice(["classical", "similarity", "turn_limited"]))]
        else:
            name = str(rng.choice(sorted(paths)))
            argv = ["fit", paths[name]] + list(extra[rng.integers(len(extra))])
            if rng.uniform() < 0.5:
                argv += ["--json", os.path.join(workdir, "out%d.json" % i)]
        cases.append(("CLI", " ".join(argv[:1]), argv))
    return cases


def all_cases(count, seed=12):
    """About ``count`` cases: 85 % engine calls, 15 % command lines (argv lists)."""
    rng = np.random.default_rng(seed)
    workdir = tempfile.mkdtemp(prefix="elastica-fuzz-")
    n_cli = max(1, int(0.15 * count))
    return _engine_cases(rng, count - n_cli) + _cli_cases(rng, n_cli, workdir), workdir


__all__ = ["all_cases", "math"]
