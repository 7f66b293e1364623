"""The engine job of the GUI's background fits (app/engine_job.py), run as its own process."""

import os
import pickle
import subprocess
import sys
import unittest

import numpy as np

from freecad_elastica.app import piecewise_fit

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def s_arcs(n=60):
    """Two arcs joined G1 (curvature +1/40, then -1/30): a quick two-piece fit."""
    a = np.linspace(-np.pi / 2, 0.0, n)
    b = np.linspace(np.pi, np.pi / 2, n)[1:]
    return np.vstack([np.column_stack([40 * np.cos(a), 40 + 40 * np.sin(a)]),
                      np.column_stack([70 + 30 * np.cos(b), 40 + 30 * np.sin(b)])])


def run_job(request):
    env = dict(os.environ, PYTHONPATH=ROOT)
    done = subprocess.run([sys.executable, "-m", "freecad_elastica.app.engine_job"],
                          input=pickle.dumps(request), capture_output=True, env=env, timeout=600)
    return pickle.loads(done.stdout), done.stderr.decode()


class EngineJobTest(unittest.TestCase):
    def test_same_chain_as_in_process_with_progress(self):
        opts = piecewise_fit.options(tolerance=0.05)
        points = s_arcs()
        request = piecewise_fit.engine_request(points, opts, False)
        reply, err = run_job(request)
        self.assertTrue(reply["ok"], reply)
        here = piecewise_fit.run_engine(points, opts, False)
        got = reply["result"]
        self.assertEqual(len(got.segments), len(here.segments))
        t = np.linspace(0.0, 1.0, 7)
        for a, b in zip(got.segments, here.segments):
            self.assertLess(np.max(np.abs(a.elastica.points(t) - b.elastica.points(t))), 1e-9)
        counts = [int(line.split()[1]) for line in err.splitlines() if line.startswith("progress ")]
        self.assertGreater(len(counts), 0, err)
        self.assertEqual(counts, list(range(1, len(counts) + 1)))

    def test_user_error_comes_back_as_message(self):
        opts = piecewise_fit.options()
        request = piecewise_fit.engine_request(np.zeros((3, 2)), opts, False)
        reply, _ = run_job(request)
        self.assertFalse(reply["ok"])
        self.assertTrue(reply["user_error"], reply)
        self.assertTrue(reply["message"])
