"""Benchmark of the continuous fit: cost, accuracy, warm refits, scaling, batches.

All costs are CPU time (``time.process_time``, this process, all its threads)
and, to be machine-independent, *model evaluations*: one model evaluation is
a fresh ``Elastica(k, s0, ell, S, phi, x0, y0)`` plus ``.points(t)`` with
len(t) = n, timed in the same run at the same n (median of a few hundred
repetitions, on the initializer's start curve of C-shallow at that n, k moved
by a relative 1e-9 each time so that no per-k constant is reused, as in a fit).
Each row's cost is its time over the unit timed right after it (100
repetitions), so that load from other processes on a shared machine
changes both alike; the unit printed below the table is a separate median.
R4 of every answer (the fit's and the peers') is measured the same way: by
foot points (``foot_parameters``, 30 Newton steps from the chord parameters).
Peers (free mode only): ``scipy.optimize.least_squares`` "lm" and "trf" on
the §4 residuals sqrt(w_i)·(γ(τ_i) − P_i), 7 parameters, analytic
Jacobian, from the initializer's start ("skip" where that start is no
elastica, e.g. an arc; "fail" where the peer raised), and "lm" from each of
the fit's own 3 best ranked starts (the best answer kept; the ranking's time
counted).

    /usr/bin/python3 bench/fit_bench.py [--table cold|warm|scaling|batch|all] [--quick]
                                        [--max-n 100000]

``--quick`` uses the first 4 Béziers only (cold, warm and batch tables).
"""

import argparse
import os
import sys
import time

import numpy as np
from scipy.optimize import least_squares

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from freecad_elastica.engine import Elastica, ElasticaError, fit, initial_guess  # noqa: E402
from freecad_elastica.engine.continuous.fit_projection import foot_parameters  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier, bezier_points  # noqa: E402
from freecad_elastica.engine.objective import Sample, r4  # noqa: E402

MODES = {"free": {}, "ends+tangents": {"fix_endpoints": True, "fix_tangents": True}}
_EVAL_CACHE = {}


def model_eval_time(n, reps=300, fresh=False):
    """Median CPU seconds of Elastica(*params) + .points(t), len(t) = n.

    ``fresh``: measured now (``reps`` repetitions) and not cached: a row's cost is
    its fit time over the unit timed right after it, so that a load that comes and
    goes on a shared machine changes both alike.
    """
    if fresh:
        _EVAL_CACHE.pop(n, None)
    if n not in _EVAL_CACHE:
        params = initial_guess(bezier_points("C-shallow", n)).elastica.params
        t = np.linspace(0.0, 1.0, n)
        Elastica(*params).points(t)
        times = []
        for i in range(reps if n <= 10000 else 50):
            # a fresh model each time, k moved by a relative 1e-9: a fit rarely evaluates
            # the same k twice, and the per-k constants are cached (same k: ~2x cheaper)
            p = params.copy()
            p[0] *= 1.0 + 1e-9 * (i + 1)
            t0 = time.process_time()
            Elastica(*p).points(t)
            times.append(time.process_time() - t0)
        _EVAL_CACHE[n] = float(np.median(times))
    value = _EVAL_CACHE[n]
    if fresh:
        del _EVAL_CACHE[n]
    return value


def cpu(func):
    """(CPU seconds, value) of one call."""
    t0 = time.process_time()
    value = func()
    return time.process_time() - t0, value


def foot_r4(curve, pts):
    """R4 of any curve by foot points (the fit's own measure)."""
    sample = Sample.from_points(pts)
    tau = foot_parameters(curve, pts, sample.tau, iterations=30)
    d = np.hypot(*(curve.points(tau) - pts).T)
    return r4(0.5 * float(np.sum(sample.weights * d * d)), sample.length)


def fit_starts(pts, keep=3):
    """The fit's own ``keep`` best ranked starts (initializer and shape table, one
    evaluation each) as Elastica of the input's frame, and the CPU seconds they took."""
    from freecad_elastica.engine.continuous.fit import make_problem, ranked_starts
    from freecad_elastica.engine.guard import entered
    t0 = time.process_time()
    with entered():
        problem, guess = make_problem(np.asarray(pts, dtype=float), "free")
        qs, red = ranked_starts(problem, guess, keep)
        starts = []
        for q in qs:
            curve = red.elastica(q)
            if curve is not None:
                starts.append(problem.to_user(curve))
    return starts, time.process_time() - t0


def peer_from_fit_starts(pts, method):
    """``peer`` from each of the fit's 3 best starts; the best answer by foot-point R4
    (the ranking's time included)."""
    starts, t_rank = fit_starts(pts)
    best, t_all = None, t_rank
    for start in starts:
        try:
            t_p, el = cpu(lambda: peer(pts, start, method))
        except Exception:  # noqa: BLE001 - a peer's failure is a result
            continue
        t_all += t_p
        r = foot_r4(el, pts)
        if best is None or r < best:
            best = r
    return best, t_all


def peer(pts, start, method):
    """least_squares on §4's residuals at fixed τ; returns its Elastica."""
    sample = Sample.from_points(pts)
    sw = np.sqrt(sample.weights)

    def resid(p):
        try:
            el = Elastica(*p)
        except (ElasticaError, ValueError):
            return np.full(2 * len(pts), 1e6)
        return ((el.points(sample.tau) - pts) * sw[:, None]).ravel()

    def jac(p):
        try:
            el = Elastica(*p)
        except (ElasticaError, ValueError):
            return np.zeros((2 * len(pts), 7))
        return (el.jacobian(sample.tau) * sw[:, None, None]).reshape(-1, 7)

    if method == "lm":
        out = least_squares(resid, start.params, jac=jac, method="lm", x_scale="jac",
                            max_nfev=2000)
    else:
        out = least_squares(resid, start.params, jac=jac, method="trf", x_scale="jac",
                            max_nfev=2000)
    return Elastica(*out.x)


def fmt(x, spec="%.3g"):
    """``spec % x``; "fail" for None, strings as they are."""
    if x is None:
        return "fail"
    return x if isinstance(x, str) else spec % x


def table_cold(names):
    print("## Cold fits\n")
    print("| Bézier | n | mode | fit CPU (ms) | cost (model evals) | R4 fit | converged "
          "| R4 lm | lm CPU (ms) | R4 trf | trf CPU (ms) | R4 lm, fit's 3 starts "
          "| its CPU (ms) | R4 best | fit gap to best |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    costs, within, ratios_lm, ratios_trf = {}, {m: [0, 0] for m in MODES}, [], []
    ratios_lm3, peer_r4 = [], {}
    for n in (200, 1000):
        t_eval = model_eval_time(n)
        for mode, kw in MODES.items():
            for name in names:
                pts = bezier_points(name, n)
                try:
                    t_fit, res = cpu(lambda: fit(pts, **kw))
                except ElasticaError as exc:
                    print("| %s | %d | %s | fit raised: %s |" % (name, n, mode, exc))
                    continue
                r_fit = foot_r4(res.elastica, pts)
                cost = t_fit / model_eval_time(n, reps=100, fresh=True)
                costs.setdefault((mode, n), []).append(cost)
                peers = {}
                if mode == "free":
                    start = initial_guess(pts).elastica
                    for method in ("lm", "trf"):
                        if start.kind != "elastica":
                            peers[method] = ("skip", "skip")
                            continue
                        try:
                            t_p, el = cpu(lambda: peer(pts, start, method))
                            peers[method] = (foot_r4(el, pts), t_p)
                        except Exception:  # noqa: BLE001 - a peer's failure is a result
                            peers[method] = (None, None)
                    peers["lm3"] = peer_from_fit_starts(pts, "lm")
                    if isinstance(peers["lm3"][1], float):
                        ratios_lm3.append(t_fit / peers["lm3"][1])
                        peer_r4.setdefault(("lm3", n), []).append((peers["lm3"][0], r_fit))
                    if isinstance(peers["lm"][1], float):
                        ratios_lm.append(t_fit / peers["lm"][1])
                    if isinstance(peers["trf"][1], float):
                        ratios_trf.append(t_fit / peers["trf"][1])
                best = min([r_fit] + [p[0] for p in peers.values()
                                      if isinstance(p[0], float)])
                gap = r_fit / best - 1.0 if best > 0 else 0.0
                within[mode][0] += gap <= 0.02
                within[mode][1] += 1
                cells = []
                for method in ("lm", "trf", "lm3"):
                    if mode != "free":
                        cells += ["—", "—"]
                    else:
                        r, t = peers[method]
                        cells += [fmt(r, "%.4g"), fmt(t if not isinstance(t, float) else 1e3 * t,
                                                      "%.1f")]
                print("| %s | %d | %s | %.1f | %.0f | %.4g | %s | %s | %.4g | %+.2f %% |"
                      % (name, n, mode, 1e3 * t_fit, cost, r_fit, res.converged,
                         " | ".join(cells), best, 100 * gap))
    print()
    for n in (200, 1000):
        print("- model evaluation at n = %d: %.3f ms CPU" % (n, 1e3 * model_eval_time(n)))
    for (mode, n), c in costs.items():
        print("- fit cost, %s, n = %d: median %.0f, max %.0f model evaluations"
              % (mode, n, np.median(c), np.max(c)))
    print("- fit within 2 %% of the best R4: free %d of %d rows; ends+tangents %d of %d "
          "(no peers there, so trivially)" % tuple(within["free"] + within["ends+tangents"]))
    if ratios_lm:
        print("- median CPU time ratio fit / lm: %.2f" % np.median(ratios_lm))
    if ratios_trf:
        print("- median CPU time ratio fit / trf: %.2f" % np.median(ratios_trf))
    if ratios_lm3:
        print("- median CPU time ratio fit / (lm from the fit's 3 best starts): %.2f"
              % np.median(ratios_lm3))
        for (name, n), pairs in sorted(peer_r4.items()):
            at_best = sum(r is not None and r <= 1.02 * f for r, f in pairs)
            print("- %s at n = %d: within 2 %% of the fit's R4 on %d of %d"
                  % (name, n, at_best, len(pairs)))
    print()


def table_warm(names, n=200):
    print("## Warm refits (third control point moved by 0.002·L along (0.6, 0.8), n = %d)\n"
          % n)
    print("| Bézier | mode | warm cost (model evals) | cold cost (model evals) "
          "| R4 warm / R4 cold | warm raised | warm converged | cold converged |")
    print("|---|---|---|---|---|---|---|---|")
    t_eval = model_eval_time(n)
    warm_costs, within = [], [0, 0]
    for mode, kw in MODES.items():
        for name in names:
            try:
                cold = fit(bezier_points(name, n), **kw)
            except ElasticaError as exc:
                print("| %s | %s | cold fit of the Bézier raised: %s |" % (name, mode, exc))
                continue
            control = np.array(BEZIERS[name], dtype=float)
            control[2] += 0.002 * cold.length * np.array([0.6, 0.8])
            pts2 = bezier(control, np.linspace(0.0, 1.0, n))
            t_cold, cold2 = cpu(lambda: fit(pts2, **kw))
            raised, warm, t_warm = "no", None, None
            try:
                t_warm, warm = cpu(lambda: fit(pts2, start=cold.elastica, **kw))
            except ElasticaError as exc:
                raised = "yes: %s" % exc
            t_eval = model_eval_time(n, reps=100, fresh=True)     # this row's unit
            if warm is not None:
                warm_costs.append(t_warm / t_eval)
                ratio = warm.R4 / cold2.R4 if cold2.R4 > 0 else 1.0
                within[0] += ratio <= 1.02
            within[1] += 1
            print("| %s | %s | %s | %.0f | %s | %s | %s | %s |"
                  % (name, mode, fmt(t_warm and t_warm / t_eval, "%.0f"), t_cold / t_eval,
                     fmt(warm and ratio, "%.4f"), raised, warm and warm.converged,
                     cold2.converged))
    print()
    print("- model evaluation at n = %d: %.3f ms CPU" % (n, 1e3 * model_eval_time(n)))
    if warm_costs:
        print("- median warm cost: %.0f model evaluations" % np.median(warm_costs))
    print("- warm R4 within 2 %% of cold: %d of %d" % tuple(within))
    print()


def table_scaling(max_n):
    sizes = [n for n in (100, 1000, 10000, 100000) if n <= max_n]
    print("## Scaling (free mode)\n")
    print("| Bézier | n | fit CPU (s) | model eval CPU (ms) | cost (model evals) "
          "| time(n) / time(10000) | R4 |")
    print("|---|---|---|---|---|---|---|")
    for name in ("C-shallow", "S-symmetric"):
        rows = []
        for n in sizes:
            pts = bezier_points(name, n)
            t_fit, res = cpu(lambda: fit(pts))
            rows.append((n, t_fit, model_eval_time(n), res.R4))
        ref = dict((r[0], r[1]) for r in rows).get(10000)
        for n, t_fit, t_eval, r in rows:
            print("| %s | %d | %.3f | %.3f | %.0f | %s | %.4g |"
                  % (name, n, t_fit, 1e3 * t_eval, t_fit / t_eval,
                     "%.2f" % (t_fit / ref) if ref else "—", r))
    print()


def table_batch(names):
    from batch_bench import SAMPLES, batch_table, markdown
    curves = [bezier_points(name, n) for n in SAMPLES for name in names]
    print("## Batch (fit_many, %d curves: %d Béziers × %s samples; wall times)\n"
          % (len(curves), len(names), "/".join(map(str, SAMPLES))))
    print(markdown(batch_table(curves)))
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", choices=["cold", "warm", "scaling", "batch", "all"],
                    default="cold")
    ap.add_argument("--quick", action="store_true", help="first 4 Béziers only")
    ap.add_argument("--max-n", type=int, default=100000, help="largest n of the scaling table")
    args = ap.parse_args()
    names = list(BEZIERS)[:4] if args.quick else list(BEZIERS)
    # the shape-space table of the starts is built once per process (~40 ms): built here,
    # before any timing, so that the first row does not carry it
    fit(bezier_points("C-shallow", 50))
    tables = ["cold", "warm", "scaling", "batch"] if args.table == "all" else [args.table]
    if "cold" in tables:
        table_cold(names)
    if "warm" in tables:
        table_warm(names)
    if "scaling" in tables:
        table_scaling(args.max_n)
    if "batch" in tables:
        table_batch(names)


if __name__ == "__main__":
    main()
