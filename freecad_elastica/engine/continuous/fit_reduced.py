"""The fit of Brander et al. §4 reduced to the three shape parameters (k, s0, ell).

Write points as complex numbers.  The elastica is γ(t) = a·ζ_k(s0 + ℓt) + b
with a = S·e^{iφ} and b = x0 + i·y0 (§2.2).  For fixed q = (k, s0, ℓ) the
objective F of §4,

    F = ½ Σ_i w_i |a·Z_i + b − X_i|²,   Z_i = ζ_k(s0 + ℓ·τ_i),

is a linear least-squares problem in (a, b), and the end conditions are
linear in (a, b) or fix arg(a).  Eliminating (a, b) (variable projection,
Golub–Pereyra) leaves a problem in q alone; by the envelope theorem the
gradient of the reduced F is the partial derivative at the optimal (a, b).
The four end-condition modes:

``free``             a, b: weighted least squares; no constraint.
``ends``             γ(0) = X_first, γ(1) = X_last fix a and b:
                     a = (X_last − X_first) / (ζ(s1) − ζ(s0)), b = X_first − a·ζ(s0).
``tangents``         the end tangent *directions* are prescribed: the angle
                     of γ' is arg(a) + θ_ζ(s) (+ π when ℓ < 0), so
                     arg(a) = θ_A − θ_ζ(s0) (− π) is fixed by q, S ≥ 0 and b
                     are least squares, and the one constraint in q is the
                     total turning θ_ζ(s1) − θ_ζ(s0) = θ_B − θ_A.
``ends+tangents``    a, b from the ends; two constraints: the start angle and
                     the total turning.

θ_ζ is the continuous tangent angle of the basic elastica ζ_k, so the
turning constraint counts whole turns: a blade that turns 2π + δ is not
confused with one that turns δ.
"""

import math

import numpy as np

from .elastica import Elastica, _basic_half_angle, basic_theta, basic_zeta_partials
from .elliptic import evaluate

MODES = ("free", "ends", "tangents", "ends+tangents")


def wrap_angle(x):
    """x reduced to (−π, π]."""
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def signed_zeta_partials(s, k):
    """(ζ_k, ∂ζ/∂s, ∂ζ/∂k) for any real k, negative k included.

    ζ_k(s) = (2E(s,k) − s, 2k(1 − cn(s,k))) and E, cn depend on k² only, so
    ζ_{−k} is the mirror image (x, −y) of ζ_k: the x part is even in k, the
    y part odd.  Letting the optimizer pass through k = 0 this way avoids a
    bound there; :meth:`ReducedProblem.elastica` maps a negative k back to
    the paper's k >= 0 by (−k, s0, ℓ, a) ≡ (k, −s0, −ℓ, −a), which follows
    from ζ_k(−s) = −conj(ζ_k(s)).
    """
    z, zs, zk = basic_zeta_partials(s, abs(k))
    if k < 0:
        flip = np.array([1.0, -1.0])
        z, zs, zk = z * flip, zs * flip, -zk * flip
    return z, zs, zk


def basic_theta_partials(s, k):
    """θ_ζ(s), ∂θ_ζ/∂s = 2k·cn(s) (the curvature of ζ_k, cf. (2.4)) and ∂θ_ζ/∂k.

    Any real k: θ_{−k} = −θ_k (the mirror image), so ∂θ/∂k is even in k.
    """
    s = np.atleast_1d(np.asarray(s, dtype=float))
    basic = Elastica(k=abs(k), s0=0.0, ell=1.0, S=1.0, phi=0.0, x0=0.0, y0=0.0)
    theta = basic.tangent_angle(s)
    jac = basic.tangent_angle_jacobian(s)  # columns (k, s0, ell, S, phi, x0, y0)
    sign = -1.0 if k < 0 else 1.0
    return sign * theta, sign * jac[:, 1], jac[:, 0]


def _complex(v):
    return v[..., 0] + 1j * v[..., 1]


def shape_partials(s, k, n_angle=0):
    """ζ_k, ∂ζ/∂s, ∂ζ/∂k at s as complex numbers x + iy, from one evaluation.

    Same values as :func:`signed_zeta_partials` (any real k); when
    ``n_angle`` > 0 also θ_ζ, ∂θ_ζ/∂s and ∂θ_ζ/∂k of
    :func:`basic_theta_partials` at the last ``n_angle`` arguments, taken from
    the same Jacobi values (the fit needs both at the two ends).
    """
    kk = abs(k)
    ev = evaluate(s, kk, True)
    one_cn = 1.0 - ev.cn
    mirror = -1.0 if k < 0 else 1.0      # ζ_{−k} = conj(ζ_k)
    Z = np.empty(s.shape, dtype=complex)
    Z.real = 2.0 * ev.e - s
    Z.imag = (2.0 * k) * one_cn          # 2|k|(1 − cn), mirrored for k < 0
    Zs = np.empty(s.shape, dtype=complex)
    Zs.real = 2.0 * ev.dn * ev.dn - 1.0
    Zs.imag = (2.0 * k) * (ev.sn * ev.dn)
    Zk = np.empty(s.shape, dtype=complex)
    Zk.real = (2.0 * mirror) * ev.e_k    # −conj(∂ζ/∂k) for k < 0: x odd, y even
    Zk.imag = 2.0 * one_cn - (2.0 * kk) * ev.cn_k
    if not n_angle:
        return Z, Zs, Zk, None
    tail = ev.__class__(*(v[-n_angle:] for v in ev))
    th, thk, ths = basic_theta(tail, kk)
    return Z, Zs, Zk, (mirror * th, mirror * ths, thk)


class ReducedProblem:
    """F(q) and its constraints for one sample, one mode and a fixed ℓ sign.

    ``tau`` are the curve parameters matched to the samples (τ_0 = 0 and
    τ_{n−1} = 1); ``theta_a``, ``turning`` are the prescribed start tangent
    angle and total turning θ_B − θ_A (used by the tangent modes).
    """

    def __init__(self, points, weights, tau, mode, *, theta_a=0.0, turning=0.0):
        if mode not in MODES:
            raise ValueError("unknown mode %r" % mode)
        self.X = _complex(np.asarray(points, dtype=float))
        self.w = np.asarray(weights, dtype=float)
        self.tau = np.asarray(tau, dtype=float)
        self._tau_ends = np.concatenate([self.tau, [0.0, 1.0]])  # samples, then both ends
        # constants of the linear least squares in (a, b)
        self._inv_w_sum = 1.0 / self.w.sum()
        self._w_complex = self.w.astype(complex)   # numpy's complex dot wants both complex
        self._sqrt_w = np.sqrt(self.w)
        self._mean_X = np.dot(self.w, self.X) * self._inv_w_sum
        self._w_Xc = self.w * (self.X - self._mean_X)
        self.mode = mode
        self.theta_a = float(theta_a)
        self.turning = float(turning)
        self.n_eq = {"free": 0, "ends": 0, "tangents": 1, "ends+tangents": 2}[mode]
        self._cache_q = None
        self._cache = None
        self.evaluations = 0

    # -- evaluation ---------------------------------------------------------
    def _evaluate(self, q):
        key = tuple(np.asarray(q, dtype=float).tolist())  # plain floats: cheap to compare
        if key == self._cache_q:
            return self._cache
        self.evaluations += 1
        k, s0, ell = key
        if not (math.isfinite(k) and math.isfinite(s0) and math.isfinite(ell)):
            # a wild trial step: report it as hopeless
            out = {"F": np.inf, "grad": np.zeros(3), "a": 0.0, "b": 0.0,
                   "dr": np.zeros((len(self.tau), 3)), "theta": np.zeros(2),
                   "dtheta0": np.zeros(3), "dtheta1": np.zeros(3), "da": np.zeros(3)}
            self._cache_q, self._cache = key, out
            return out
        n = len(self.tau)
        s = s0 + ell * self._tau_ends
        Z, Zs, Zk, ang = shape_partials(s, k, 2 if "tangents" in self.mode else 0)
        # dZ/dq: columns k, s0, ell (for the samples and the two ends)
        dZ = np.empty((n + 2, 3), dtype=complex)
        dZ[:, 0] = Zk
        dZ[:, 1] = Zs
        np.multiply(Zs, self._tau_ends, out=dZ[:, 2])
        out = {"Z": Z[:n], "dZ": dZ[:n], "Z0": Z[n], "Z1": Z[n + 1],
               "dZ0": dZ[n], "dZ1": dZ[n + 1]}
        if ang is not None:
            th, ths, thk = ang
            out["theta"] = th
            out["dtheta0"] = np.array([thk[0], ths[0], 0.0])
            out["dtheta1"] = np.array([thk[1], ths[1], ths[1]])
        with np.errstate(all="ignore"):  # degenerate q (a chord of zero length) gives inf/NaN,
            getattr(self, "_solve_" + self.mode.replace("+", "_"))(out, ell)  # SLSQP backs off
        self._cache_q, self._cache = key, out
        return out

    def _finish(self, out, a, b, dr):
        """Objective and gradient from residuals r and their q-derivatives dr."""
        r = a * out["Z"] + (b - self.X)
        out["a"], out["b"], out["r"] = a, b, r
        wr = self.w * r.conjugate()
        out["F"] = 0.5 * float(np.dot(wr, r).real)
        out["grad"] = (wr @ dr).real
        out["dr"] = dr

    def _centred(self, Z):
        """Z minus its weighted mean, the mean, and D = Σ w |Z − mean|²."""
        mean = np.dot(self._w_complex, Z) * self._inv_w_sum
        Zc = Z - mean
        return Zc, mean, float(np.vdot(Zc, self._w_complex * Zc).real)

    def _solve_free(self, out, ell):
        Zc, mean, D = self._centred(out["Z"])
        # a = Σ w conj(Zc) Xc / D (vdot conjugates its first argument)
        a = np.vdot(Zc, self._w_Xc) / D if D > 0 else 0.0
        b = self._mean_X - a * mean
        out["basis"] = (Zc, D)
        # envelope theorem: (a, b) optimal, differentiate through Z only
        self._finish(out, a, b, a * out["dZ"])

    def _solve_ends(self, out, ell):
        X0, X1 = self.X[0], self.X[-1]
        chord = out["Z1"] - out["Z0"]
        a = (X1 - X0) / chord
        b = X0 - a * out["Z0"]
        da = -a * (out["dZ1"] - out["dZ0"]) / chord
        out["da"] = da
        # r_i = a (Z_i − Z0) + X0 − X_i
        dr = da[None, :] * (out["Z"] - out["Z0"])[:, None] + a * (out["dZ"] - out["dZ0"][None, :])
        self._finish(out, a, b, dr)

    def _solve_tangents(self, out, ell):
        phi = self.theta_a - out["theta"][0] - (np.pi if ell < 0 else 0.0)
        U = np.exp(1j * phi)
        dphi = -out["dtheta0"]
        Z = out["Z"]
        Zc, mean, D = self._centred(Z)
        # S = Re Σ w conj(U Zc) Xc / D
        S = float((np.vdot(Zc, self._w_Xc) * U.conjugate()).real) / D if D > 0 else 0.0
        a = S * U
        b = self._mean_X - a * mean
        out["basis"] = (U * Zc, D)
        # envelope theorem in (S, b): q enters through Z and through U = e^{iφ(q)}
        dr = a * out["dZ"] + (1j * a * Z)[:, None] * dphi[None, :]
        self._finish(out, a, b, dr)

    def _solve_ends_tangents(self, out, ell):
        self._solve_ends(out, ell)

    def value(self, q):
        """F(q) alone, from one Jacobi evaluation without k-derivatives (ranking a start
        needs no more); the same arithmetic as :meth:`fun`, so the same number."""
        k, s0, ell = (float(v) for v in q)
        self.evaluations += 1
        if not (math.isfinite(k) and math.isfinite(s0) and math.isfinite(ell)):
            return np.inf
        n = len(self.tau)
        s = s0 + ell * self._tau_ends
        ev = evaluate(s, abs(k))
        Z = np.empty(s.shape, dtype=complex)
        Z.real = 2.0 * ev.e - s
        Z.imag = (2.0 * k) * (1.0 - ev.cn)
        with np.errstate(all="ignore"):
            if self.mode.startswith("ends"):
                a = (self.X[-1] - self.X[0]) / (Z[n + 1] - Z[n])
                b = self.X[0] - a * Z[n]
            else:
                Zc, mean, D = self._centred(Z[:n])
                if not D > 0:
                    return np.inf
                if self.mode == "tangents":
                    half = _basic_half_angle(ev.__class__(*(v[n:n + 1] if v is not None else None
                                                            for v in ev)), abs(k))
                    theta0 = (-2.0 if k < 0 else 2.0) * float(half[0])
                    U = np.exp(1j * (self.theta_a - theta0 - (np.pi if ell < 0 else 0.0)))
                    a = float((np.vdot(Zc, self._w_Xc) * U.conjugate()).real) / D * U
                else:
                    a = np.vdot(Zc, self._w_Xc) / D
                b = self._mean_X - a * mean
            r = a * Z[:n] + (b - self.X)
            wr = self.w * r.conjugate()
            F = 0.5 * float(np.dot(wr, r).real)
        return F if math.isfinite(F) else np.inf

    # -- NLopt-facing callables -------------------------------------------
    def fun(self, q):
        out = self._evaluate(q)
        return out["F"], out["grad"]

    def eq(self, q):
        """Equality constraints (radians) and their Jacobian in q."""
        out = self._evaluate(q)
        c_turn = out["theta"][1] - out["theta"][0] - self.turning
        j_turn = out["dtheta1"] - out["dtheta0"]
        if self.mode == "tangents":
            return np.array([c_turn]), j_turn[None, :]
        a = out["a"]
        flip = np.pi if q[2] < 0 else 0.0
        with np.errstate(all="ignore"):  # a = 0 at degenerate q: NaN, caught by the caller
            c_start = wrap_angle(np.angle(a) + out["theta"][0] + flip - self.theta_a)
            j_start = np.imag(out["da"] / a) + out["dtheta0"]
        return np.array([c_start, c_turn]), np.vstack([j_start, j_turn])

    def residuals(self, q):
        """Weighted real residuals √w·(γ(τ_i) − x_i) (real parts, then imaginary) and
        their Kaufman Jacobian in q, or None at a degenerate q.

        Kaufman's variable-projection Jacobian: the q-derivative of the
        residual with the linear parameters held, projected off the span of
        the linear model (its columns are what (a, b) cannot absorb).  For
        ``free`` the span is {Zc, 1} over ℂ (a = S·e^{iφ} and b both
        complex); for ``tangents`` {U·Zc} over ℝ (S real, φ fixed by q) and
        {1} over ℂ; with held ends (a, b) are functions of q and the full
        Jacobian is already exact.
        """
        out = self._evaluate(q)
        F = out["F"]
        if not np.isfinite(F) or "r" not in out:
            return None
        dr = out["dr"]
        basis = out.get("basis")
        if basis is not None and self.mode in ("free", "tangents"):
            B, D = basis
            if not D > 0:
                return None
            dr = dr - (self._w_complex @ dr) * self._inv_w_sum      # off the constants
            coef = (B.conjugate() * self.w) @ dr / D
            if self.mode == "tangents":
                coef = coef.real
            dr = dr - B[:, None] * coef[None, :]
        sw = self._sqrt_w
        r = out["r"]
        res = np.concatenate([sw * r.real, sw * r.imag])
        jac = np.vstack([sw[:, None] * dr.real, sw[:, None] * dr.imag])
        if not (np.all(np.isfinite(res)) and np.all(np.isfinite(jac))):
            return None
        return res, jac

    def gauss_newton_hessian(self, q):
        """Re(drᴴ W dr): the Gauss–Newton model of ∇²F, used to precondition SLSQP."""
        dr = self._evaluate(q)["dr"]
        return np.real(np.einsum("i,ij,ik->jk", self.w, dr.conjugate(), dr))

    def elastica(self, q):
        """The full 7-parameter Elastica for q with its optimal (a, b), k >= 0."""
        out = self._evaluate(q)
        return elastica_of(q, out["a"], out["b"])



def elastica_of(q, a, b):
    """The Elastica a·ζ_k(s0 + ℓt) + b for q = (k, s0, ℓ), k >= 0; None when degenerate."""
    S = abs(a)
    if not (S > 0 and np.isfinite(S) and np.isfinite(b)) or q[2] == 0:
        return None
    k, s0, ell = (float(v) for v in q)
    if k < 0:  # the mirror image: (−k, s0, ℓ, a) ≡ (k, −s0, −ℓ, −a)
        k, s0, ell, a = -k, -s0, -ell, -a
    return Elastica(k=k, s0=s0, ell=ell, S=float(S), phi=float(np.angle(a)),
                    x0=float(b.real), y0=float(b.imag))


def through_ends(q, X0, X1):
    """The Elastica of q from the complex point X0 (t = 0) to X1 (t = 1): the ``ends``
    modes' (a, b), from ζ at the two ends alone (what placing the samples' feet needs)."""
    k, s0, ell = (float(v) for v in q)
    s = np.array([s0, s0 + ell])
    ev = evaluate(s, abs(k))
    Z = (2.0 * ev.e - s) + 1j * ((2.0 * k) * (1.0 - ev.cn))
    with np.errstate(all="ignore"):
        a = (X1 - X0) / (Z[1] - Z[0])
        b = X0 - a * Z[0]
    return elastica_of(q, a, b)
