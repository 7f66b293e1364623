"""Initial guesses: the circle-line-circle path of §4.1 and the §6.1.1 start.

§4.1 builds a circle-line-circle (CLC) path of radius R = 1/K between the end
conditions and starts Newton from a polyline that turns by slightly less
than l₀K per joint along each circle and runs straight along the tangent.
The paper treats two of Dubins' words (its Figs. 11 and 12: a right turn
first, then left along an interior tangent or right along an exterior one)
after reflecting so that Ψ₀ ≥ 0.

Decisions:

* All four CSC words (LSL, RSR, LSR, RSL) are built and the shortest one whose
  total turn equals Ψ_N − Ψ₀ *exactly* is used (whole loops are added to an
  arc turning the right way when the winding asks for it).  This contains
  the paper's two cases and needs no reflection.
* "Slightly less than l₀K" is a factor 1 − ``SLACK`` with SLACK = 0.02.
* Where the two arcs would need more than the N + 1 links (short lines),
  the links are shared between the arcs in proportion to their angles.
* When no CSC word has the asked winding (large circles, L < 4R, the case
  the paper sets aside as "of less practical interest"), the start spreads
  the turn evenly over the joints (:func:`spiral_angles`).
"""

import math

import numpy as np

TWO_PI = 2.0 * math.pi
#: how much below the limit l₀K each guessed turn is (§4.1, "slightly more than Ψ₀ − l₀K")
SLACK = 0.02
_ANGLE_EPS = 1e-9


def _left_normal(psi):
    return np.array([-math.sin(psi), math.cos(psi)])


def _arc_angle(a):
    """Reduce a turning angle to [0, 2π), treating a hair below 2π as zero."""
    a = a % TWO_PI
    return 0.0 if a > TWO_PI - _ANGLE_EPS else a


class CLCPath:
    """One circle-line-circle path: arc (turn sign s1, angle a1), line, arc (s2, a2).

    Signs are +1 for a left (counter-clockwise) turn, −1 for a right turn.
    ``gamma`` is the unwrapped direction of the line, Ψ₀ + s1·a1.
    """

    def __init__(self, start, psi0, R, s1, a1, line, s2, a2):
        self.start = np.asarray(start, float)
        self.psi0, self.R = float(psi0), float(R)
        self.s1, self.a1, self.line, self.s2, self.a2 = s1, a1, line, s2, a2
        self.gamma = self.psi0 + s1 * a1

    @property
    def word(self):
        t = {1: "L", -1: "R"}
        return t[self.s1] + "S" + t[self.s2]

    @property
    def length(self):
        return self.R * (self.a1 + self.a2) + self.line

    def points(self, n):
        """n points spread evenly in arc length along the path."""
        s = np.linspace(0.0, self.length, n)
        out = np.empty((n, 2))
        R, p0 = self.R, self.start
        c1 = p0 + self.s1 * R * _left_normal(self.psi0)
        A = c1 - self.s1 * R * _left_normal(self.gamma)
        e = np.array([math.cos(self.gamma), math.sin(self.gamma)])
        B = A + self.line * e
        c2 = B + self.s2 * R * _left_normal(self.gamma)
        l1 = R * self.a1
        for k, sk in enumerate(s):
            if sk <= l1:
                ang = self.psi0 + self.s1 * sk / R
                out[k] = c1 - self.s1 * R * _left_normal(ang)
            elif sk <= l1 + self.line:
                out[k] = A + (sk - l1) * e
            else:
                ang = self.gamma + self.s2 * (sk - l1 - self.line) / R
                out[k] = c2 - self.s2 * R * _left_normal(ang)
        return out


def clc_paths(psi0, psiN, L, R):
    """Every CSC path of radius R from (0, 0) at Ψ₀ to (L, 0) at Ψ_N with total turn Ψ_N − Ψ₀."""
    p0, p1 = np.zeros(2), np.array([float(L), 0.0])
    turn = psiN - psi0
    paths = []
    for s1 in (1, -1):
        for s2 in (1, -1):
            c1 = p0 + s1 * R * _left_normal(psi0)
            c2 = p1 + s2 * R * _left_normal(psiN)
            v = c2 - c1
            d = math.hypot(v[0], v[1])
            theta = math.atan2(v[1], v[0]) if d > 0 else psi0
            if s1 == s2:                       # exterior tangent, parallel to C₁C₂
                gamma, line = theta, d
            else:                              # interior tangent, needs d ≥ 2R
                if d < 2 * R:
                    continue
                gamma = theta + s1 * math.asin(2 * R / d)
                line = math.sqrt(max(d * d - 4 * R * R, 0.0))
            a1 = _arc_angle(s1 * (gamma - psi0))
            a2 = _arc_angle(s2 * (psiN - gamma))
            k = round((turn - (s1 * a1 + s2 * a2)) / TWO_PI)
            if k != 0:                         # the winding asks for whole loops
                if s1 == (1 if k > 0 else -1):
                    a1 += TWO_PI * abs(k)
                elif s2 == (1 if k > 0 else -1):
                    a2 += TWO_PI * abs(k)
                else:
                    continue
            paths.append(CLCPath(p0, psi0, R, s1, a1, line, s2, a2))
    return paths


def shortest_clc(psi0, psiN, L, R):
    """The shortest CSC path with the asked winding, or None.

    None happens when the circles are large against L and both arcs of the
    one-sided words (LSL, RSR) together exceed 2π in the wrong sense; see
    :func:`spiral_angles` for the start used then.
    """
    paths = clc_paths(psi0, psiN, L, R)
    return min(paths, key=lambda p: p.length) if paths else None


def spiral_angles(psi0, psiN, L, N, R):
    """A start with evenly spread turns Ψ_i = Ψ₀ + (Ψ_N − Ψ₀)·i/N (an arc-like curve).

    Its length is taken as the larger of 1.2·L and |Ψ_N − Ψ₀|·R (the turning
    needs at least that much length at radius R).
    """
    psi = psi0 + (psiN - psi0) * np.arange(N + 1) / N
    length = max(1.2 * L, abs(psiN - psi0) * R, R)
    return psi, length / (N + 1)


def clc_angles(path, N, K=None):
    """The §4.1 starting angles Ψ₀ … Ψ_N and l₀ = length / (N + 1) for a CLC path.

    Each joint on an arc turns by (1 − SLACK)·l₀K with K = 1/R unless given.
    """
    K = 1.0 / path.R if K is None else K
    l0 = path.length / (N + 1)
    step = (1.0 - SLACK) * l0 * K
    step1 = step2 = step
    n1 = int(math.ceil(path.a1 / step)) if path.a1 > 0 else 0
    n2 = int(math.ceil(path.a2 / step)) if path.a2 > 0 else 0
    if n1 + n2 > N:                            # arcs too long for the links: share them
        n1 = max(1, int(round(N * path.a1 / (path.a1 + path.a2))))
        n2 = max(1, N - n1)
        step1, step2 = path.a1 / n1, path.a2 / n2
    i = np.arange(N + 1)
    psiN = path.gamma + path.s2 * path.a2
    psi = np.full(N + 1, path.gamma)
    head = i <= n1
    psi[head] = path.psi0 + path.s1 * np.minimum(i[head] * step1, path.a1)
    tail = (N - i) < n2
    psi[tail] = psiN - path.s2 * np.minimum((N - i[tail]) * step2, path.a2)
    psi[0], psi[-1] = path.psi0, psiN
    return psi, l0


def min_variation_angles(psi0, psiN, L, N, R):
    """The §6.1.1 start: two graded turns at each end, a straight middle.

    Ψ₁ = Ψ₀ + s₁δ, Ψ₂ = Ψ₁ + 2s₁δ and Ψ_{N−1} = Ψ_N − s₂δ, Ψ_{N−2} = Ψ_{N−1} − 2s₂δ
    with δ = KL/N (K = 1/R); the paper's signs (s₁ = −1; s₂ = +1 for Ψ_N ≥ 0,
    −1 otherwise) are taken from the shortest CLC word instead, which also
    covers Ψ₀ < 0.  The middle angles are the direction of P₂P_{N−2}, unwrapped
    next to the CLC line direction so that the winding is kept.
    """
    path = shortest_clc(psi0, psiN, L, R)
    if path is None or not path.length > 1e-12 * R:
        return spiral_angles(psi0, psiN, L, N, R)
    l0 = path.length / (N + 1)
    delta = L / (R * N) if L > 0 else l0 / R
    psi = np.full(N + 1, 0.0)
    psi[0], psi[-1] = psi0, psiN
    if N >= 6:
        psi[1] = psi0 + path.s1 * delta
        psi[2] = psi[1] + 2 * path.s1 * delta
        psi[N - 1] = psiN - path.s2 * delta
        psi[N - 2] = psi[N - 1] - 2 * path.s2 * delta
        p2 = l0 * np.array([np.cos(psi[:2]).sum(), np.sin(psi[:2]).sum()])
        pN2 = np.array([L, 0.0]) - l0 * np.array([np.cos(psi[N - 2:]).sum(),
                                                   np.sin(psi[N - 2:]).sum()])
        g = math.atan2(pN2[1] - p2[1], pN2[0] - p2[0])
        g += TWO_PI * round((path.gamma - g) / TWO_PI)
        psi[3:N - 2] = g
    else:                                       # too few links for the graded ends
        psi[1:N] = clc_angles(path, N)[0][1:N]
    return psi, l0
