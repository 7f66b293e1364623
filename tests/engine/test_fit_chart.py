"""The intrinsic chart of the last polish (fit_chart): curvature data, Jacobians, inverse map.

Checked against the model's own curvature (2.4) differentiated numerically
in arc length, and against finite differences.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica
from freecad_elastica.engine.continuous.fit_chart import IntrinsicChart, curvature_data

KS = [0.2, 0.5, 0.7071, 0.9089, 0.99, 1.0, 1.01, 1.5, 3.0]


def _shape(k, seed):
    rng = np.random.default_rng(seed)
    return np.array([k, rng.uniform(-4.0, 4.0), rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 3.0)])


@pytest.mark.parametrize("k", KS)
def test_curvature_data_are_the_scaled_curvature_and_the_ode_constant(k):
    q = _shape(k, 7)
    el = Elastica(*q, S=1.7, phi=0.4, x0=2.0, y0=-1.0)
    L = el.length

    def kap(t):  # L·κ against the segment parameter t (arc length / L)
        return L * el.curvature(np.atleast_1d(t))

    h = 1e-3
    u = curvature_data(q)[0]
    assert u[0] == pytest.approx(float(kap(0.5)[0]), abs=1e-12 * (1 + abs(u[0])))
    # five-point stencils: truncation h⁴ (κ̂ turns up to 2kℓ ≈ 18 over the segment)
    d1 = float((8 * (kap(0.5 + h) - kap(0.5 - h)) - (kap(0.5 + 2 * h) - kap(0.5 - 2 * h)))[0]
               / (12 * h))
    assert u[1] == pytest.approx(d1, abs=1e-8 * (1 + abs(u[1])))
    # κ̂'' = C κ̂ − κ̂³/2 along the whole segment with the one constant C = u[2]
    for t in (0.15, 0.5, 0.85):
        k0 = float(kap(t)[0])
        d2 = float((16 * (kap(t + h) + kap(t - h)) - (kap(t + 2 * h) + kap(t - 2 * h))
                    - 30 * kap(t))[0]) / (12 * h ** 2)
        scale = 1 + abs(d2) + abs(u[2] * k0)
        assert d2 == pytest.approx(u[2] * k0 - k0 ** 3 / 2, abs=1e-6 * scale)


@pytest.mark.parametrize("k", KS)
def test_curvature_data_jacobian_matches_finite_differences(k):
    q = _shape(k, 11)
    _, J = curvature_data(q)
    for j in range(3):
        step = np.zeros(3)
        step[j] = 1e-6 * max(1.0, abs(q[j]))
        if j == 0:
            step[j] = min(step[j], 0.5e-6)  # stay on one side of k = 1
        fd = (curvature_data(q + step)[0] - curvature_data(q - step)[0]) / (2 * step[j])
        assert np.allclose(J[:, j], fd, rtol=1e-6, atol=1e-6 * np.abs(J).max())


@pytest.mark.parametrize("k", KS)
def test_chart_round_trip_and_meaning(k):
    q = _shape(k, 3)
    p = np.concatenate([q, [2.5, -0.7, 1.0, 3.0]])
    el = Elastica(*p)
    chart = IntrinsicChart(p * (1 + 1e-4))  # Newton starts near, not at, the answer
    v = chart.to_v(p)
    assert np.allclose(v[3:5], el.points(np.array([0.5]))[0], atol=1e-14 * 10)
    assert v[5] == pytest.approx(float(el.tangent_angle(np.array([0.5]))[0]), abs=1e-14)
    assert v[6] == pytest.approx(el.length, rel=1e-14)
    back = chart.to_p(v)
    assert back is not None
    t = np.linspace(0, 1, 11)
    assert np.abs(Elastica(*back).points(t) - el.points(t)).max() <= 1e-10 * el.length
