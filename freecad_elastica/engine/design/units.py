"""The Euclidean kinds are solved at unit span L = 1 and scaled back.

Scaling the plane by c maps a solution of (2), (6) or (10) to a solution
of the same system with β scaled by c^{−p} (classical p = 2, minimum
variation p = 4) or, for (6), K scaled by 1/c (the §4 law), and the
multipliers scaled by c^{−p} (p = 0 for (6)); l scales by c.  Solving at
L = 1 makes Newton's tolerance independent of the drawing units: at
L = 0.02 the terms of (10) are of size α/l⁴ ~ 10¹³ and no absolute 1e-9
could be met, while at unit span it is met to round-off.

Decision: ``converged`` is judged at unit span (max |residual| <= 1e-9
there); ``residual_norm`` of the result is the residual of the system as
posed, at the caller's scale, so that the two differ by a power of L.
"""

import numpy as np

#: multipliers and β scale with L^{−p}
POWERS = {"classical": 2, "turn_limited": 0, "min_variation": 4}


def unit_problem(kind, p):
    """(parameters at unit span, L) or (p, None) when the kind is scale-free or L = 0."""
    L = p["L"]
    if kind not in POWERS or L == 0.0:
        return p, None
    q = dict(p, L=1.0, beta=p["beta"] * L ** POWERS[kind])
    if kind == "turn_limited":
        q["K"] = p["K"] * L
    return q, L


def restore(kind, x, L):
    """The unknown vector (Ψ₁ … Ψ_{N−1}, λ₁, λ₂, l) at unit span mapped to span L."""
    if L is None:
        return x
    y = np.array(x, dtype=float)
    y[-3:-1] /= L ** POWERS[kind]
    y[-1] *= L
    return y
