"""Arc length, unit tangents, tangent angle and curvature of an ordered planar sample.

Brander et al. §4 need, for an arbitrary sampled curve x(t), the arc length
s(t), the tangent t = dx/ds and the curvature κ = dθ/ds.  Real samples are
neither arc-length parameterized nor uniform, and may be noisy, so naive
finite differences (which assume equal steps and amplify noise by 1/h²) are
not used.

Method (local weighted polynomial regression in arc length):

* The parameter is the chord length c of the polyline (any monotone
  parameter would do; chord length makes the local fits well scaled).
* Around each sample i, x(c) and y(c) are fitted by a polynomial of degree
  ``DEGREE`` = 5 in (c − c_i) over the 2m + 1 nearest samples by index
  (shifted inwards at the ends), with tricube weights in |c − c_i|.  The
  fit gives x, x', x'' at c_i, hence the unit tangent x'/|x'|, the curvature
  κ = (x'y'' − y'x'')/|x'|³ and the speed |x'(c)|.  Because the fit is in c,
  nonuniform spacing costs nothing.  On clean samples the errors fall like
  h⁴ or faster (measured on a nonuniformly sampled cubic Bézier, 200
  samples: arc length 4e-10·L, tangent angle 2e-8 rad, curvature 1.2e-5
  of max |κ|; from 100 to 400 samples each halving of h cuts them by 38
  to 65, the curvature by 16, until round-off); the test suite checks the
  accuracy and an order of at least 2.
* Arc length is the integral of the fitted speed, ∫|x'(c)| dc, by Simpson's
  rule on every interval (speed at both ends and at the midpoint).  The
  chord length is only O(h²), and it is inflated by noise: noise of size σ
  lengthens each chord by ≈ σ²/h, which the fitted (smooth) speed does not
  see.
* The half-width m is chosen from the data.  The noise σ normal to the
  curve is estimated from the residuals of the narrowest fit (m = 3), each
  divided by its standard deviation under unit white noise,
  √(1 − 2H_ii + Σ_j H_ij²) (H the smoother), through the median absolute
  deviation so that a few outliers do not count.  Each m
  on a geometric ladder then has a predicted curvature noise
  σ·|smoother row of x''|/|x'|² per sample, and Lepski's rule takes the
  widest m whose curvature agrees with that of every narrower m within
  ``LEPSKI`` times the narrower one's predicted noise (median over the
  samples): growing bias shows up as disagreement, pure noise does not.
  When the predicted curvature noise at m = 3 is below ``CLEAN_RATIO`` of
  the curvature scale max(1/L, rms κ), m = 3 is kept without trying more.
* On noisy data (when the window was widened) the fit is repeated once with
  the chord length of the fitted, denoised points as the parameter: the
  raw chord length runs fast where noise is large against the spacing.
  On noisy elastica (3 curves × 4 seeds per setting; σ = 1e-4 and 1e-3
  of L; 1000 samples, even or random spacing) this cut the initializer's
  median distance to the truth by 1.2–2.2×.
  Windows are counted in samples, so they are narrow where samples crowd;
  where crowded samples are also noisy (spacing ≈ noise) the estimates
  still degrade (tests/engine/test_initializer.py, test_crowded_noisy_…).

The estimates feed the linear least-squares problems (3.2) and (3.5), in
which zero-mean noise in κ and θ does not bias the result, and on an exact
elastica their pointwise residuals vanish, so the quadrature rule (trapezoid
in the fitted arc length) does not matter there either.
"""

import dataclasses

import numpy as np

from .errors import ElasticaError
from .inputs import chord_arclength, trapezoid_weights
from .noisy_geometry import binned_geometry

#: degree of the local polynomials
DEGREE = 5
#: smallest half-window (samples on each side)
MIN_HALF = 3
#: Lepski's constant: allowed median disagreement, in units of the predicted κ noise
LEPSKI = 2.0
#: predicted curvature noise (fraction of the curvature scale) below which m stays minimal
CLEAN_RATIO = 1e-6
#: growth factor of the half-window ladder, and its widest half-window
LADDER_GROWTH = 1.4
MAX_HALF = 64


@dataclasses.dataclass
class SampledGeometry:
    """Differential geometry estimated from an ordered sample (see module doc)."""

    raw: np.ndarray        # the input samples, (n, 2)
    points: np.ndarray     # the locally fitted positions, (n, 2)
    s: np.ndarray          # arc length of the fitted curve, s[0] = 0
    weights: np.ndarray    # trapezoid weights in s: Σ w f ≈ ∫ f ds
    tangent: np.ndarray    # unit tangents, (n, 2)
    theta: np.ndarray      # continuous (unwrapped) tangent angle
    curvature: np.ndarray  # signed curvature dθ/ds
    noise: float           # estimated noise of the positions normal to the curve
    half_window: int       # m chosen

    @property
    def length(self):
        return float(self.s[-1])

    def reversed(self):
        """The same curve traversed backwards (tangent and curvature change sign)."""
        return SampledGeometry(
            raw=self.raw[::-1].copy(), points=self.points[::-1].copy(),
            s=self.length - self.s[::-1], weights=self.weights[::-1].copy(),
            tangent=-self.tangent[::-1], theta=self.theta[::-1] + np.pi,
            curvature=-self.curvature[::-1], noise=self.noise,
            half_window=self.half_window)

    def transformed(self, centre, scale):
        """The geometry of (x − centre) / scale: lengths scale, curvature inversely."""
        return dataclasses.replace(
            self, raw=(self.raw - centre) / scale, points=(self.points - centre) / scale,
            s=self.s / scale, weights=self.weights / scale,
            curvature=self.curvature * scale, noise=self.noise / scale)


def _windows(n, m):
    """Index windows (n, w) of 2m + 1 samples, shifted inwards at the ends."""
    w = min(2 * m + 1, n)
    starts = np.arange(n) - m
    np.clip(starts, 0, n - w, out=starts)
    return starts[:, None] + np.arange(w)


def _spd_inverse(A):
    """Inverses of a batch of small SPD matrices, via LAPACK's batched Cholesky.

    (numpy's batched LU inverse is slow for thousands of 6×6 systems; the
    triangular solves are vectorized over the batch instead.)  A window whose
    samples nearly coincide in z (an outlier far away sets the window's scale,
    or samples bunch at one end) has a singular moment matrix: then the whole
    batch takes the symmetric pseudo-inverse, the least-norm local polynomial.
    """
    try:
        L = np.linalg.cholesky(A)
    except np.linalg.LinAlgError:
        return np.linalg.pinv(A, hermitian=True)
    if not np.all(np.isfinite(L)):
        return np.linalg.pinv(A, hermitian=True)
    n, p, _ = A.shape
    Linv = np.zeros_like(A)
    inv_diag = 1.0 / np.diagonal(L, axis1=1, axis2=2)          # (n, p)
    for i in range(p):
        Linv[:, i, i] = inv_diag[:, i]
        if i:
            Linv[:, i, :i] = -np.einsum("nk,nkj->nj", L[:, i, :i], Linv[:, :i, :i]) \
                / L[:, i, i][:, None]
    return np.transpose(Linv, (0, 2, 1)) @ Linv


def _local_fit(c, xy, m, degree=None, weighted=True):
    """Local polynomial fits around every sample.

    Returns (coef, h, row2, resid_var): ``coef`` (n, p+1, 2) are the
    polynomial coefficients in z = (c − c_i)/h_i, ``h`` the window scales,
    ``row2`` the Euclidean norm of the smoother row that gives coef₂ (its
    noise gain) and ``resid_var`` the variance of the residual x_i − x̂_i
    for unit white noise, 1 − 2H_ii + Σ_j H_ij² (H the smoother).
    ``c`` must be nondecreasing (a chord length).
    """
    n = len(c)
    idx = _windows(n, m)
    w = idx.shape[1]
    p = min(DEGREE if degree is None else degree, w - 1)
    d = c[idx]
    d -= c[:, None]
    # c is nondecreasing, so the farthest offset is at one end of the window
    h = np.maximum(-d[:, 0], d[:, -1])
    z = d / h[:, None]
    # Vandermonde rows 1, z, z², … (the same products as a cumulative product)
    V = np.empty(z.shape + (p + 1,))
    V[..., 0] = 1.0
    if p >= 1:
        V[..., 1] = z
    for j in range(2, p + 1):
        np.multiply(V[..., j - 1], z, out=V[..., j])
    if weighted:
        # tricube, widened so the farthest sample still counts
        wt = (1.0 - (np.abs(z) / 1.2) ** 3) ** 3
        VW = V * wt[..., None]
    else:
        VW = V.copy()
    # (VWᵀ stays a strided view: a contiguous copy sends matmul down another BLAS
    # path, with other rounding)
    VWt = np.transpose(VW, (0, 2, 1))
    ainv = _spd_inverse(VWt @ V)
    coef = ainv @ (VWt @ xy[idx])
    # smoother = ainv·VWᵀ: row j is VW·ainv_j, and H_ii is row 0 at the centre
    rows = VW @ np.transpose(ainv[:, [0, min(2, p)], :], (0, 2, 1))     # (n, w, 2)
    row2 = np.sqrt(np.sum(rows[:, :, 1] ** 2, axis=1)) if p >= 2 else np.zeros(n)
    centre = np.arange(n) - idx[:, 0]
    hat = rows[np.arange(n), centre, 0]
    return coef, h, row2, 1.0 - 2.0 * hat + np.sum(rows[:, :, 0] ** 2, axis=1)


def _derivatives(coef, h, zeta=None, second=True):
    """First and second derivative (n, 2) in c at offset ``zeta`` (units of h, per row; None: 0).

    With ``second`` false only the first is formed (the second is None).
    """
    p = coef.shape[1] - 1
    hh = h[:, None]
    if zeta is None:
        if not second:
            return coef[:, 1] / hh, None
        d2 = 2.0 * coef[:, 2] / hh ** 2 if p >= 2 else np.zeros_like(coef[:, 1])
        return coef[:, 1] / hh, d2
    z = np.asarray(zeta, dtype=float)[:, None]
    # Horner on the derivative polynomials Σ j a_j z^(j-1) and Σ j(j-1) a_j z^(j-2)
    d1 = p * coef[:, p]
    d2 = p * (p - 1) * coef[:, p] if p >= 2 else np.zeros_like(d1)
    for j in range(p - 1, 0, -1):
        d1 *= z
        d1 += j * coef[:, j]
        if second and j >= 2:
            d2 *= z
            d2 += j * (j - 1) * coef[:, j]
    return d1 / hh, (d2 / hh ** 2 if second else None)


def _noise(xy, coef, d1, resid_var, speed=None):
    """Noise std of the positions normal to the curve, from one level's residuals.

    Each residual is divided by its standard deviation under unit white
    noise, and the median absolute deviation makes a few outliers harmless.
    ``speed`` is |d1| when the caller has it.
    """
    normal = np.empty(d1.shape)
    np.negative(d1[:, 1], out=normal[:, 0])
    normal[:, 1] = d1[:, 0]
    if speed is None:
        speed = np.hypot(d1[:, 0], d1[:, 1])
    normal /= np.maximum(speed, 1e-300)[:, None]
    resid = np.einsum("nk,nk->n", xy - coef[:, 0, :], normal)
    ok = resid_var > 1e-6
    if not ok.any():
        return 0.0
    return float(1.4826 * np.median(np.abs(resid[ok]) / np.sqrt(resid_var[ok])))


def _ladder(n):
    # capped: windows that grew with n made the cost O(n²) (100,000 samples: 9 s of 18)
    top = max(MIN_HALF, min((n - 1) // 4, MAX_HALF))
    out, m = [], float(MIN_HALF)
    while int(round(m)) < top:
        if not out or int(round(m)) > out[-1]:
            out.append(int(round(m)))
        m *= LADDER_GROWTH
    out.append(top)
    return out


@dataclasses.dataclass
class _Level:
    """One local fit at half-window m, with the predicted noise of its curvature."""

    m: int
    coef: np.ndarray
    h: np.ndarray
    d1: np.ndarray
    speed: np.ndarray
    kappa: np.ndarray
    kappa_sd: np.ndarray
    noise: float


def _level(c, xy, m, noise=None):
    """The fit at half-window m; with ``noise`` None, the noise is estimated from it."""
    coef, h, row2, resid_var = _local_fit(c, xy, m)
    d1, d2 = _derivatives(coef, h)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    if not np.all(speed > 0):
        raise ElasticaError("the curve has a cusp or a repeated point: its tangent is undefined")
    kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed ** 3
    if noise is None:
        noise = _noise(xy, coef, d1, resid_var, speed)
    # κ noise ≈ (normal noise of x'') / speed², x'' = 2·coef₂/h²
    gain = 2.0 * row2 / h ** 2
    return _Level(m, coef, h, d1, speed, kappa, noise * gain / speed ** 2, noise)


def _arc_length(c, lv):
    """∫|x'(c)| dc by Simpson on every interval (ends, and midpoint as the mean of both fits)."""
    dc = np.diff(c)
    h0, h1 = lv.h[:-1], lv.h[1:]
    # the forward (from the left sample) and backward fits of every midpoint, in one pass
    mid, _ = _derivatives(np.concatenate([lv.coef[:-1], lv.coef[1:]]), np.concatenate([h0, h1]),
                          zeta=np.concatenate([0.5 * dc / h0, -0.5 * dc / h1]), second=False)
    v = np.hypot(mid[:, 0], mid[:, 1])
    vmid = 0.5 * (v[:len(dc)] + v[len(dc):])
    ds = dc / 6.0 * (lv.speed[:-1] + 4.0 * vmid + lv.speed[1:])
    s = np.empty(len(c))
    s[0] = 0.0
    np.cumsum(ds, out=s[1:])
    return s


def estimate_geometry(points, *, half_window=None):
    """Estimate arc length, tangents and curvature of the ordered sample ``points``.

    ``points`` must already be clean (see ``inputs.clean_points``).  With
    ``half_window`` given, that m is used instead of the data-driven choice.
    When the noise dominates the spacing the estimate comes from bin means
    (:mod:`.noisy_geometry`; never with ``half_window`` given).
    """
    xy = np.asarray(points, dtype=float)
    n = len(xy)
    if n < 3:
        raise ElasticaError("at least 3 points are needed to estimate curvature; got %d" % n)
    if half_window is None:
        binned = binned_geometry(xy, _local_geometry, SampledGeometry)
        if binned is not None:
            return binned
    return _local_geometry(xy, half_window)


def _local_geometry(xy, half_window=None):
    """The local-polynomial estimate of the module doc (``xy`` clean, n ≥ 3)."""
    n = len(xy)
    c = chord_arclength(xy)
    if not c[-1] > 0:
        raise ElasticaError("the curve has zero length")
    ladder = [int(half_window)] if half_window is not None else _ladder(n)
    levels = [_level(c, xy, MIN_HALF)]
    noise = levels[0].noise
    if half_window is not None:
        levels = [_level(c, xy, ladder[0], noise)]
    # clean data: the curvature noise is already negligible, nothing to gain by widening
    scale = max(1.0 / c[-1], float(np.sqrt(np.mean(levels[0].kappa ** 2))))
    if np.median(levels[0].kappa_sd) <= CLEAN_RATIO * scale:
        ladder = ladder[:1]
    # Lepski's rule: widen while the wider estimate agrees with every narrower one
    # within LEPSKI times the narrower one's noise (bias would show as disagreement);
    # medians, because a few samples with a tiny fitted speed have huge κ noise
    for m in ladder[1:]:
        wider = _level(c, xy, m, noise)
        if any(np.median(np.abs(wider.kappa - lv.kappa)) > LEPSKI * np.median(lv.kappa_sd)
               for lv in levels):
            break
        levels.append(wider)
    lv = levels[-1]
    if len(levels) > 1:
        # noisy data: chord length runs fast where samples crowd (each chord gains
        # ≈ σ²/h); refit once in the chord length of the fitted (denoised) points
        c = chord_arclength(lv.coef[:, 0, :])
        if np.all(np.diff(c) > 0):
            lv = _level(c, xy, lv.m, noise)
    s = _arc_length(c, lv)
    speed, d1 = lv.speed, lv.d1
    tangent = d1 / speed[:, None]
    theta = np.arctan2(tangent[:, 1], tangent[:, 0])
    if np.all(np.abs(np.diff(theta)) < np.pi):
        theta[1:] += 0.0        # np.unwrap with no step to correct (adds its zero corrections)
    else:
        theta = np.unwrap(theta)
    return SampledGeometry(raw=xy, points=lv.coef[:, 0, :].copy(), s=s,
                           weights=trapezoid_weights(s), tangent=tangent, theta=theta,
                           curvature=lv.kappa, noise=noise, half_window=int(lv.m))


@dataclasses.dataclass
class ChordGeometry:
    """The little a warm refit needs: chord arc length, its weights, the end tangent angles.

    ``theta`` holds the tangent angles at the first and last sample only,
    each from the same local quintic of half-window ``MIN_HALF`` that
    :func:`estimate_geometry` fits there on clean samples (so on clean input
    both give the same end tangents); the number of whole turns between them
    is taken from ``turning``, the turning of the curve being refitted.
    """

    s: np.ndarray
    weights: np.ndarray
    theta: np.ndarray

    @property
    def length(self):
        return float(self.s[-1])


def chord_geometry(points, turning):
    """:class:`ChordGeometry` of a clean sample (O(n), a few dozen numpy calls)."""
    xy = np.asarray(points, dtype=float)
    s = chord_arclength(xy)
    w = 2 * MIN_HALF + 1
    if len(xy) < w:
        raise ElasticaError("at least %d points are needed for a warm refit; got %d"
                            % (w, len(xy)))
    ends = []
    for part, index in ((xy[:w], 0), (xy[-w:], -1)):
        lv = _level(chord_arclength(part), part, MIN_HALF, noise=0.0)
        d = lv.d1[index]
        ends.append(float(np.arctan2(d[1], d[0])))
    ta, tb = ends
    tb += 2 * np.pi * np.round((ta + turning - tb) / (2 * np.pi))
    return ChordGeometry(s=s, weights=trapezoid_weights(s), theta=np.array([ta, tb]))


@dataclasses.dataclass
class DenseGeometry:
    """Arc length, weights and tangent angle of a dense sample, from a subset's estimate."""

    s: np.ndarray
    weights: np.ndarray
    theta: np.ndarray
    curvature: np.ndarray

    @property
    def length(self):
        return float(self.s[-1])


def dense_geometry(points, index, subset):
    """:class:`DenseGeometry` of all ``points`` from ``subset``, the estimate on ``points[index]``.

    Within each interval of the subset, its fitted arc length is shared out
    in proportion to the chord lengths of the dense samples (so noise, which
    lengthens short chords, only redistributes length inside an interval),
    and θ, κ are interpolated linearly in arc length.  This keeps the cost of
    the geometry linear in the number of samples: the subset's windows, not
    the dense ones, set the scale of the local fits.
    """
    c = chord_arclength(np.asarray(points, dtype=float))
    s = np.interp(c, c[index], subset.s)
    return DenseGeometry(s=s, weights=trapezoid_weights(s), theta=np.interp(s, subset.s, subset.theta),
                         curvature=np.interp(s, subset.s, subset.curvature))
