"""How large the noise of an ordered sample is against its spacing.

The geometry estimate (:mod:`.sampled_geometry`) fits local polynomials in
the chord length of the samples.  That parameter is only meaningful while
the noise σ normal to the curve is small against the spacing h of the
samples along it: each chord is ≈ √(h² + 4σ²) long, so at σ = 10 h the
polyline is ~17 times longer than the curve and its chord length is a
random walk.  This module measures ρ = σ/h without using chord length:

* σ from the part of each sample x_i normal to the chord of its neighbours,
  r_i = (x_i − (x_{i−1} + x_{i+1})/2)·n_i with n_i ⟂ x_{i+1} − x_{i−1}.
  Under isotropic white noise r_i has variance 1.5 σ² whatever the
  direction of that chord (x_{i+1} + x_{i−1} and x_{i+1} − x_{i−1} are
  independent), and on a clean curve it is only ≈ h²κ/2, so clean samples
  give ρ ≈ hκ/2, far below 1 (about the turning per sample).  The median
  absolute value makes a few gross outliers harmless.
* h as |x_{i+K} − x_{i−K}| / 2K (median over i), the lag K doubled until
  that chord is ``GAP`` times σ, so that the noise no longer inflates it.
"""

import dataclasses

import numpy as np

#: the lag's chord must reach this many σ before it measures the spacing
GAP = 20.0
#: Gaussian consistency of the median absolute deviation
MAD = 1.4826
#: fewest samples for which the measure is attempted (ρ = 0 below)
MIN_SAMPLES = 12


@dataclasses.dataclass
class NoiseLevel:
    sigma: float      # noise std normal to the curve
    spacing: float    # typical distance between neighbouring samples along the curve
    lag: int          # the lag K that measured the spacing

    @property
    def ratio(self):
        return self.sigma / self.spacing if self.spacing > 0 else 0.0


def normal_noise(xy):
    """σ̂ from the normal residuals of each sample against its two neighbours."""
    d = xy[2:] - xy[:-2]
    r = xy[1:-1] - 0.5 * (xy[2:] + xy[:-2])
    norm = np.hypot(d[:, 0], d[:, 1])
    ok = norm > 0
    if not ok.any():
        return 0.0
    perp = np.abs(d[ok, 0] * r[ok, 1] - d[ok, 1] * r[ok, 0]) / norm[ok]
    return float(MAD * np.median(perp) / np.sqrt(1.5))


def spacing(xy, sigma):
    """(h, K): the median chord over lag 2K divided by 2K, K doubled until it clears GAP·σ."""
    n = len(xy)
    K = 1
    while True:
        chord = np.hypot(*(xy[2 * K:] - xy[:-2 * K]).T)
        med = float(np.median(chord))
        if med >= GAP * sigma or 4 * K > n // 4:
            return med / (2 * K), K
        K *= 2


def noise_level(xy):
    """:class:`NoiseLevel` of the ordered (n, 2) sample ``xy`` (ρ = 0 for tiny samples)."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) < MIN_SAMPLES:
        return NoiseLevel(0.0, 0.0, 0)
    sigma = normal_noise(xy)
    h, K = spacing(xy, sigma)
    return NoiseLevel(sigma, h, K)
