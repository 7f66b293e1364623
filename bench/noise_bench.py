"""Noisy scans of known elastica: how close the fit comes to the samples, against the truth.

For every true curve of ``tests/engine/scan_cases.py`` (k < 1, k near 1 on both sides,
k > 1), sample count and noise σ (fraction of the length L), one fit of the noisy
samples and one of the same samples with 1 % gross outliers (0.2–1·L off the curve):

    rho        the measured noise / spacing (engine.noise_level; > 1: bin-mean geometry)
    noise      RMS distance of the fit / RMS of the true curve, to all samples
    outl.      the same over the inliers of the sample with outliers
    found      outliers reported / planted (missed, false)
    cpu        CPU seconds of each fit (time.process_time)

Distances: nearest point on 200,001 points of each curve (scipy cKDTree), not the
engine's foot points.  Fixed seeds (``--seeds`` of them per case, the worst ratio
shown).

    /usr/bin/python3 bench/noise_bench.py [--seeds 1] [--n 200,1000,10000]
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))

from freecad_elastica.engine import fit  # noqa: E402
from freecad_elastica.engine.noise_level import noise_level  # noqa: E402
from tests.engine.scan_cases import SIGMAS, TRUTHS, judge, scan  # noqa: E402


def _timed_fit(pts):
    t0 = time.process_time()
    result = fit(pts)
    return result, time.process_time() - t0


def row(name, n, sigma, seeds):
    worst = dict(noise=0.0, outl=0.0, found=0, planted=0, missed=0, false=0, cpu_n=0.0,
                 cpu_o=0.0, rho=0.0)
    for seed in range(seeds):
        truth, pts, _ = scan(name, n, sigma, seed=seed)
        result, cpu = _timed_fit(pts)
        worst["rho"] = max(worst["rho"], noise_level(pts).ratio)
        worst["noise"] = max(worst["noise"], judge(result, truth, pts, [])["ratio"])
        worst["cpu_n"] = max(worst["cpu_n"], cpu)
        truth, pts, planted = scan(name, n, sigma, outliers=True, seed=seed)
        result, cpu = _timed_fit(pts)
        j = judge(result, truth, pts, planted)
        worst["outl"] = max(worst["outl"], j["ratio"])
        worst["cpu_o"] = max(worst["cpu_o"], cpu)
        for key in ("found", "planted", "missed", "false"):
            worst[key] += j[key]
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--n", default="200,1000,10000")
    args = ap.parse_args()
    sizes = [int(v) for v in args.n.split(",")]
    print("%-24s %6s %6s %6s %7s %7s %12s %6s %6s" % (
        "case", "n", "sigma", "rho", "noise", "outl.", "found", "cpu", "cpu o."))
    worst_all = 0.0
    for name in TRUTHS:
        for n in sizes:
            for sigma in SIGMAS:
                w = row(name, n, sigma, args.seeds)
                worst_all = max(worst_all, w["noise"], w["outl"])
                found = "%d/%d" % (w["found"], w["planted"])
                if w["missed"] or w["false"]:
                    found += " (-%d,+%d)" % (w["missed"], w["false"])
                print("%-24s %6d %5.1f%% %6.2f %7.4f %7.4f %12s %6.2f %6.2f" % (
                    name, n, 100 * sigma, w["rho"], w["noise"], w["outl"], found, w["cpu_n"],
                    w["cpu_o"]), flush=True)
    print("worst ratio %.4f (must be <= 1.05)" % worst_all)


if __name__ == "__main__":
    main()
