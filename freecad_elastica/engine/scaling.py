"""Scale-free entry: fit far from unit size in a unit frame, report in the input's units.

The fits are similarity invariant, but their inner numbers are not: the
objective grows as L³, tolerances and guards are absolute somewhere, and a
curve offset by 1e12 from the origin has its shape only in the last digits
of its coordinates.  So an input whose chord length L lies outside
[2⁻³⁰, 2³⁰], or whose centroid is more than 2¹⁰·L from the origin, is moved
by its centroid c and divided by σ, the power of two nearest L (dividing by
a power of two is exact), fitted there, and the result mapped back:
x ↦ c + σx for positions, σ for lengths and distances, σ³ for the objective
and the gradient norm, angles and the relative numbers (R1–R4, constraint
residuals) unchanged.  Inputs of ordinary size and place are passed through
untouched, so their results are bitwise those of the fit itself.

A mapped result that does not fit in a float (an objective ∝ L³ near 1e300)
is refused with an ElasticaError rather than reported as inf.
"""

import dataclasses
import math

import numpy as np

from .errors import ElasticaError
from .inputs import clean_points

#: chord lengths in [2^-LENGTH_BAND, 2^LENGTH_BAND] are fitted as they are
LENGTH_BAND = 30
#: centroids within 2^OFFSET_BAND chord lengths of the origin are not moved
OFFSET_BAND = 10


@dataclasses.dataclass(frozen=True)
class Frame:
    """x_user = centre + scale · x_unit."""

    centre: np.ndarray
    scale: float

    @classmethod
    def of(cls, arr):
        """The unit frame of the (finite) sample ``arr``, or None when it needs none."""
        length = float(np.hypot(*np.diff(arr, axis=0).T).sum())
        if not (math.isfinite(length) and length > 0.0):
            return None
        centre = arr.mean(axis=0)
        far = float(np.hypot(*centre)) > math.ldexp(length, OFFSET_BAND)
        exponent = math.frexp(length)[1]
        if abs(exponent) <= LENGTH_BAND and not far:
            return None
        return cls(centre if far else np.zeros(2), math.ldexp(1.0, exponent))

    def to_unit(self, arr):
        return (arr - self.centre) / self.scale

    def curve_in(self, curve):
        """An Elastica of the user's frame in the unit frame."""
        return self._moved(curve, lambda x, y: ((x - self.centre[0]) / self.scale,
                                                (y - self.centre[1]) / self.scale),
                           1.0 / self.scale)

    def curve_out(self, curve):
        """An Elastica or DiscreteElastica of the unit frame in the user's frame."""
        return self._moved(curve, lambda x, y: (self.centre[0] + self.scale * x,
                                                self.centre[1] + self.scale * y),
                           self.scale)

    @staticmethod
    def _moved(curve, place, factor):
        if curve is None:
            return None
        values = {n: getattr(curve, n) for n in _param_names(curve)}
        values["x0"], values["y0"] = place(values["x0"], values["y0"])
        if "S" in values:                       # continuous: S is the length scale
            values["S"] *= factor
        else:                                   # discrete: link h, curvature-like z
            values["h"] *= factor
            values["z"] /= factor
        _check_finite("the fitted curve", values)
        return type(curve)(**values)

    def result_out(self, result):
        """A FitResult of the unit frame in the user's units (see the module docstring)."""
        s = self.scale
        out = dataclasses.replace(
            result, elastica=self.curve_out(result.elastica),
            start=self.curve_out(result.start) if _is_curve(result.start) else result.start,
            points=self.centre + s * np.asarray(result.points),
            objective=result.objective * s * s * s, max_distance=result.max_distance * s,
            rms_distance=result.rms_distance * s, gradient_norm=result.gradient_norm * s * s * s,
            length=result.length * s)
        _check_finite("the fit's result", {
            "objective": out.objective, "max_distance": out.max_distance,
            "rms_distance": out.rms_distance, "gradient_norm": out.gradient_norm,
            "length": out.length, "points": out.points})
        return out


def _param_names(curve):
    from .continuous.elastica import PARAM_NAMES, Elastica
    from .discrete.model import PARAM_NAMES as DISCRETE_NAMES
    return PARAM_NAMES if isinstance(curve, Elastica) else DISCRETE_NAMES


def _is_curve(value):
    from .continuous.elastica import Elastica
    from .discrete.model import DiscreteElastica
    return isinstance(value, (Elastica, DiscreteElastica))


def _check_finite(what, values):
    for name, value in values.items():
        if name != "k" and not np.all(np.isfinite(value)):   # an arc's k = inf is its definition
            raise ElasticaError(
                "%s cannot be represented in floating point at this scale (%s overflows); "
                "fit the curve in a smaller unit" % (what, name))


def rescale_fit(fn, bound):
    """``guard.public`` hook of ``fit`` and ``fit_discrete``: the call in the unit frame."""
    args = bound.arguments
    arr = clean_points(args["points"])       # refusals in the user's units
    frame = Frame.of(arr)
    if frame is None:                        # ordinary size and place: the fit as it is
        return fn(*bound.args, **bound.kwargs)
    args["points"] = frame.to_unit(arr)
    if _is_curve(args.get("start")):
        args["start"] = frame.curve_in(args["start"])
    return frame.result_out(fn(*bound.args, **bound.kwargs))


def rescale_guess(fn, bound):
    """``guard.public`` hook of ``initial_guess``: the initializer in the unit frame, its
    §3 quantities mapped back (κ ≈ λ₂x − λ₁y + α and P(u) = ½λu² + αu + β in user units)."""
    arr = clean_points(bound.arguments["points"])
    frame = Frame.of(arr)
    if frame is None:
        return fn(*bound.args, **bound.kwargs)
    bound.arguments["points"] = frame.to_unit(arr)
    guess = fn(*bound.args, **bound.kwargs)
    s, (cx, cy) = frame.scale, frame.centre
    lam = math.hypot(guess.lambda1, guess.lambda2)
    d = (guess.lambda2 * cx - guess.lambda1 * cy) / lam if lam > 0 else 0.0   # u offset
    geometry = guess.geometry
    if geometry is not None:
        geometry = geometry.transformed(-frame.centre / s, 1.0 / s)
    out = dataclasses.replace(
        guess, elastica=frame.curve_out(guess.elastica),
        candidates=[frame.curve_out(c) for c in guess.candidates],
        lambda1=guess.lambda1 / (s * s), lambda2=guess.lambda2 / (s * s),
        alpha=guess.alpha / s - lam * d / (s * s),
        beta=guess.beta + 0.5 * lam * d * d / (s * s) - guess.alpha * d / s,
        u_min=guess.u_min * s + d, u_max=guess.u_max * s + d, S=guess.S * s, geometry=geometry)
    _check_finite("the initial guess", {n: getattr(out, n) for n in (
        "lambda1", "lambda2", "alpha", "beta", "u_min", "u_max", "S")})
    return out
