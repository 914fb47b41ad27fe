"""Membership functions and TSK consequent functions.

Every membership function is a small frozen dataclass, validated at construction and callable on
a scalar (returns a ``float``) or an array (returns an ``ndarray`` of the same shape). Degrees
are always in [0, 1]. Piecewise-linear functions expose their corner points through
``.points()``; beyond the first and last point they hold the end values. Where two points share
an x (a vertical edge, e.g. a rectangle), the degree *at* that x is the larger of the two values,
so rectangles and shoulders are closed sets.

Errors raise ``DefinitionError`` with the reason only; ``Term``/``Variable`` (and the file
readers) prefix it with the variable and term names.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from fuzzyarm.infra.errors import DefinitionError

__all__ = [
    "Arc",
    "Bell",
    "Binary",
    "Complement",
    "Concave",
    "Constant",
    "Cosine",
    "Gaussian",
    "GaussianProduct",
    "LeftShoulder",
    "Linear",
    "MembershipFunction",
    "PiShape",
    "PiecewiseLinear",
    "Product",
    "Ramp",
    "Rectangle",
    "RightShoulder",
    "SShape",
    "SemiEllipse",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "Singleton",
    "Spike",
    "Trapezoid",
    "Triangle",
    "ZShape",
]


def _finite(name: str, values: tuple[float, ...]) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise DefinitionError(f"{name} parameters must be numbers, got {values!r}") from None
    if not all(math.isfinite(v) for v in out):
        raise DefinitionError(f"{name} parameters must be finite, got {out}")
    return out


def _ordered_breakpoints(mf: MembershipFunction, kind: str) -> tuple[float, ...]:
    """Check ``mf``'s fields (its breakpoints, in order) are finite numbers in non-decreasing
    order, store them as floats, and return them."""
    names = [f.name for f in fields(mf)]
    values = _finite(kind, tuple(getattr(mf, n) for n in names))
    if any(values[i] > values[i + 1] for i in range(len(values) - 1)):
        raise DefinitionError(f"breakpoints must be ordered ({' ≤ '.join(names)}), got {values}")
    for name, value in zip(names, values, strict=True):
        object.__setattr__(mf, name, value)
    return values


def _result(x, y: np.ndarray):
    """Return a float for scalar input, an ndarray otherwise."""
    return float(y) if np.ndim(x) == 0 and not isinstance(x, np.ndarray) else y


def _quiet(method):
    @functools.wraps(method)
    def quiet(self, x):
        with np.errstate(all="ignore"):
            return method(self, x)

    return quiet


class MembershipFunction:
    """Base class: ``mf(x)`` gives degrees in [0, 1] (x in the variable's unit).

    Monotonic functions (``monotonic = True``) also give ``inverse(y)``: the x where the
    degree is y (Tsukamoto consequents).
    """

    piecewise_linear: ClassVar[bool] = False
    monotonic: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs):
        """Evaluate every subclass's ``degrees``/``inverse`` with floating-point warnings off:
        far tails and extreme parameters overflow in intermediate steps (to inf, then masked
        or clipped to the right degree), which is not the user's concern."""
        super().__init_subclass__(**kwargs)
        for name in ("degrees", "inverse"):
            method = cls.__dict__.get(name)
            if method is not None:
                setattr(cls, name, _quiet(method))

    def __call__(self, x):
        xa = np.asarray(x, dtype=float)
        return _result(x, self.degrees(xa))

    def degrees(self, x: np.ndarray) -> np.ndarray:
        """Degrees for a float ndarray ``x`` (always returns an ndarray)."""
        raise NotImplementedError

    def points(self) -> tuple[tuple[float, float], ...]:
        """Corner points ``((x, y), ...)`` of a piecewise-linear function."""
        raise DefinitionError(f"{type(self).__name__} is not piecewise linear")

    def inverse(self, y: np.ndarray) -> np.ndarray:
        """The x of degree ``y`` (monotonic functions only)."""
        raise DefinitionError(f"{type(self).__name__} is not monotonic")


class _PiecewiseLinearBase(MembershipFunction):
    """Shared evaluation for functions defined by corner points."""

    piecewise_linear: ClassVar[bool] = True

    def _arrays(self) -> tuple[np.ndarray, np.ndarray, tuple[tuple[float, float], ...]]:
        cached = self.__dict__.get("_cache")
        if cached is None:
            pts = self.points()
            xs = np.array([p[0] for p in pts], dtype=float)
            ys = np.array([p[1] for p in pts], dtype=float)
            jumps = tuple(
                (pts[i][0], max(pts[i][1], pts[i + 1][1]))
                for i in range(len(pts) - 1)
                if pts[i][0] == pts[i + 1][0]
            )
            cached = (xs, ys, jumps)
            object.__setattr__(self, "_cache", cached)
        return cached

    def degrees(self, x: np.ndarray) -> np.ndarray:
        xs, ys, jumps = self._arrays()
        y = np.interp(x, xs, ys)
        if not ((y >= 0.0) & (y <= 1.0)).all():  # a gap so narrow (~1e-308) its slope overflows
            k = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2)
            gap = xs[k + 1] - xs[k]
            t = np.clip((x - xs[k]) / np.where(gap > 0, gap, 1.0), 0.0, 1.0)
            y = ys[k] + (ys[k + 1] - ys[k]) * np.where(gap > 0, t, 1.0)
        for xj, yj in jumps:
            y = np.where(x == xj, yj, y)
        return y

    def is_continuous(self) -> bool:
        """True unless two corner points share an x with different degrees (a jump)."""
        pts = self.points()
        return all(
            not (pts[i][0] == pts[i + 1][0] and pts[i][1] != pts[i + 1][1])
            for i in range(len(pts) - 1)
        )


@dataclass(frozen=True)
class Triangle(_PiecewiseLinearBase):
    """0 outside (a, c), rising to 1 at b, falling to 0 at c (a ≤ b ≤ c, a < c)."""

    a: float
    b: float
    c: float

    def __post_init__(self):
        v = _ordered_breakpoints(self, "triangle")
        if v[0] == v[2]:
            raise DefinitionError(f"triangle needs a < c, got {v}")

    def points(self) -> tuple[tuple[float, float], ...]:
        return ((self.a, 0.0), (self.b, 1.0), (self.c, 0.0))


@dataclass(frozen=True)
class Trapezoid(_PiecewiseLinearBase):
    """0 outside (a, d), rising on [a, b], 1 on [b, c], falling on [c, d] (a ≤ b ≤ c ≤ d)."""

    a: float
    b: float
    c: float
    d: float

    def __post_init__(self):
        v = _ordered_breakpoints(self, "trapezoid")
        if v[0] == v[3]:
            raise DefinitionError(f"trapezoid needs a < d, got {v}")

    def points(self) -> tuple[tuple[float, float], ...]:
        return ((self.a, 0.0), (self.b, 1.0), (self.c, 1.0), (self.d, 0.0))


@dataclass(frozen=True)
class LeftShoulder(_PiecewiseLinearBase):
    """1 for x ≤ a, linear down to 0 at b, 0 for x ≥ b (a ≤ b; a "Z" shape)."""

    a: float
    b: float

    def __post_init__(self):
        _ordered_breakpoints(self, "left shoulder")

    def points(self) -> tuple[tuple[float, float], ...]:
        return ((self.a, 1.0), (self.b, 0.0))


@dataclass(frozen=True)
class RightShoulder(_PiecewiseLinearBase):
    """0 for x ≤ a, linear up to 1 at b, 1 for x ≥ b (a ≤ b; an "S" shape)."""

    a: float
    b: float

    def __post_init__(self):
        _ordered_breakpoints(self, "right shoulder")

    def points(self) -> tuple[tuple[float, float], ...]:
        return ((self.a, 0.0), (self.b, 1.0))


@dataclass(frozen=True)
class Rectangle(_PiecewiseLinearBase):
    """1 on the closed interval [a, b], 0 elsewhere (a crisp interval, a ≤ b)."""

    a: float
    b: float

    def __post_init__(self):
        _ordered_breakpoints(self, "rectangle")

    def points(self) -> tuple[tuple[float, float], ...]:
        return ((self.a, 0.0), (self.a, 1.0), (self.b, 1.0), (self.b, 0.0))


@dataclass(frozen=True)
class PiecewiseLinear(_PiecewiseLinearBase):
    """Linear between ``points`` ((x, y), ...), x non-decreasing, y in [0, 1]; holds end values."""

    points_: tuple[tuple[float, float], ...]

    def __init__(self, points):
        try:
            pts = tuple((float(px), float(py)) for px, py in points)
        except (TypeError, ValueError):
            raise DefinitionError(f"points must be (x, y) pairs, got {points!r}") from None
        if not pts:
            raise DefinitionError("a point list needs at least one point")
        if not all(math.isfinite(px) and math.isfinite(py) for px, py in pts):
            raise DefinitionError(f"points must be finite, got {pts}")
        xs = tuple(p[0] for p in pts)
        if any(xs[i] > xs[i + 1] for i in range(len(xs) - 1)):
            raise DefinitionError(f"point x values must be non-decreasing, got {xs}")
        if any(xs[i] == xs[i + 2] for i in range(len(xs) - 2)):
            raise DefinitionError(f"at most two points may share an x, got {xs}")
        if not all(0.0 <= p[1] <= 1.0 for p in pts):
            raise DefinitionError(f"degrees must be in [0, 1], got {tuple(p[1] for p in pts)}")
        object.__setattr__(self, "points_", pts)

    def points(self) -> tuple[tuple[float, float], ...]:
        return self.points_

    def __repr__(self) -> str:
        return f"PiecewiseLinear(points={self.points_!r})"


@dataclass(frozen=True)
class Singleton(MembershipFunction):
    """1 exactly at ``value``, 0 elsewhere (crisp consequents)."""

    value: float

    def __post_init__(self):
        object.__setattr__(self, "value", _finite("singleton", (self.value,))[0])

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return (x == self.value).astype(float)


@dataclass(frozen=True)
class Gaussian(MembershipFunction):
    """exp(−(x − mean)² / (2 sigma²)), sigma > 0."""

    mean: float
    sigma: float

    def __post_init__(self):
        m, s = _finite("gaussian", (self.mean, self.sigma))
        if s <= 0:
            raise DefinitionError(f"gaussian sigma must be > 0, got {s}")
        object.__setattr__(self, "mean", m)
        object.__setattr__(self, "sigma", s)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore"):  # far tails overflow to inf: degree 0
            return np.exp(-0.5 * ((x - self.mean) / self.sigma) ** 2)


@dataclass(frozen=True)
class Bell(MembershipFunction):
    """Generalised bell 1 / (1 + |(x − c)/a|^(2b)), a ≠ 0, b > 0."""

    a: float
    b: float
    c: float

    def __post_init__(self):
        a, b, c = _finite("bell", (self.a, self.b, self.c))
        if a == 0 or b <= 0:
            raise DefinitionError(f"bell needs a ≠ 0 and b > 0, got (a={a}, b={b}, c={c})")
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        object.__setattr__(self, "c", c)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore"):  # far tails overflow to inf: degree 0
            return 1.0 / (1.0 + np.abs((x - self.c) / self.a) ** (2.0 * self.b))


@dataclass(frozen=True)
class Sigmoid(MembershipFunction):
    """1 / (1 + exp(−slope (x − center)))."""

    slope: float
    center: float

    def __post_init__(self):
        s, c = _finite("sigmoid", (self.slope, self.center))
        object.__setattr__(self, "slope", s)
        object.__setattr__(self, "center", c)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return _sigmoid(x, self.center, self.slope)

    monotonic: ClassVar[bool] = True

    def inverse(self, y: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.center + np.log(1.0 / y - 1.0) / -self.slope


def _store(mf, kind: str) -> tuple[float, ...]:
    """Check ``mf``'s fields are finite numbers, store them as floats and return them."""
    names = [f.name for f in fields(mf)]
    values = _finite(kind, tuple(getattr(mf, n) for n in names))
    for name, value in zip(names, values, strict=True):
        object.__setattr__(mf, name, value)
    return values


def _s_curve(x: np.ndarray, s: float, e: float) -> np.ndarray:
    """The smooth S from 0 at ``s`` to 1 at ``e`` (two parabolas meeting at the midpoint)."""
    u = _unit(x, s, e)
    return np.where(
        x <= s,
        0.0,
        np.where(x <= 0.5 * (s + e), 2.0 * u * u, np.where(x < e, 1.0 - 2.0 * (1.0 - u) ** 2, 1.0)),
    )


def _s_inverse(y: np.ndarray, low: float, high: float, d: float) -> np.ndarray:
    """Where a smooth S (or Z) reaches degree ``y``: low + d √(y/2) up to y = ½, then
    high − d √((1 − y)/2) (``d`` = end − start for an S, start − end for a Z)."""
    return np.where(
        y <= 0.5,
        low + d * np.sqrt(np.maximum(y, 0) / 2),
        high - d * np.sqrt(np.maximum(1 - y, 0) / 2),
    )


def _increasing(kind: str, v: tuple[float, ...]) -> None:
    """Refuse (start, end) unless start < end and their distance fits a float."""
    if not v[0] < v[1]:
        raise DefinitionError(f"{kind} needs start < end, got {v}")
    _span(kind, *v)


def _positive(what: str, value: float) -> None:
    if value <= 0:
        raise DefinitionError(f"{what} must be > 0, got {value}")


def _distinct(kind: str, a: float, b: float) -> None:
    if a == b:
        raise DefinitionError(f"{kind} needs start ≠ end, got {a}")
    _span(kind, a, b)


def _span(kind: str, a: float, b: float) -> None:
    """Refuse parameters further apart than a float can hold (their difference overflows)."""
    if not math.isfinite(b - a):
        raise DefinitionError(f"{kind}: {a} and {b} are further apart than a float can hold")


def _unit(x: np.ndarray, s: float, e: float) -> np.ndarray:
    """(x − s)/(e − s) clipped to [0, 1]: 0 at and before ``s``, 1 at and beyond ``e``."""
    return np.clip((x - s) / (e - s), 0.0, 1.0)


@dataclass(frozen=True)
class Ramp(_PiecewiseLinearBase):
    """Linear from 0 at ``start`` to 1 at ``end`` (rising if start < end, falling otherwise)."""

    start: float
    end: float
    monotonic: ClassVar[bool] = True

    def __post_init__(self):
        _distinct("ramp", *_store(self, "ramp"))

    def points(self) -> tuple[tuple[float, float], ...]:
        if self.start < self.end:
            return ((self.start, 0.0), (self.end, 1.0))
        return ((self.end, 1.0), (self.start, 0.0))

    def inverse(self, y: np.ndarray) -> np.ndarray:
        return self.start + (self.end - self.start) * y


@dataclass(frozen=True)
class SShape(MembershipFunction):
    """Smooth rise from 0 at ``start`` to 1 at ``end`` (MATLAB ``smf``; start < end)."""

    start: float
    end: float
    monotonic: ClassVar[bool] = True

    def __post_init__(self):
        _increasing("s-shape", _store(self, "s-shape"))

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return _s_curve(x, self.start, self.end)

    def inverse(self, y: np.ndarray) -> np.ndarray:
        return _s_inverse(y, self.start, self.end, self.end - self.start)


@dataclass(frozen=True)
class ZShape(MembershipFunction):
    """Smooth fall from 1 at ``start`` to 0 at ``end`` (MATLAB ``zmf``; start < end)."""

    start: float
    end: float
    monotonic: ClassVar[bool] = True

    def __post_init__(self):
        _increasing("z-shape", _store(self, "z-shape"))

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return 1.0 - _s_curve(x, self.start, self.end)

    def inverse(self, y: np.ndarray) -> np.ndarray:
        return _s_inverse(y, self.end, self.start, -(self.end - self.start))


@dataclass(frozen=True)
class PiShape(MembershipFunction):
    """S-shape rising over [a, b] times Z-shape falling over [c, d] (MATLAB ``pimf``)."""

    a: float
    b: float
    c: float
    d: float

    def __post_init__(self):
        v = _store(self, "pi-shape")
        if not (v[0] < v[1] and v[2] < v[3]):
            raise DefinitionError(f"pi-shape needs a < b and c < d, got {v}")
        _span("pi-shape", v[0], v[1])
        _span("pi-shape", v[2], v[3])

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return _s_curve(x, self.a, self.b) * (1.0 - _s_curve(x, self.c, self.d))


@dataclass(frozen=True)
class Cosine(MembershipFunction):
    """½(1 + cos(2π (x − center)/width)) on [center − width/2, center + width/2], 0 outside."""

    center: float
    width: float

    def __post_init__(self):
        _positive("cosine width", _store(self, "cosine")[1])

    def degrees(self, x: np.ndarray) -> np.ndarray:
        c, w = self.center, self.width
        inside = (x >= c - 0.5 * w) & (x <= c + 0.5 * w)
        return np.where(inside, 0.5 * (1.0 + np.cos(2.0 * np.pi * (x - c) / w)), 0.0)


@dataclass(frozen=True)
class Spike(MembershipFunction):
    """exp(−|10 (x − center) / width|), width > 0."""

    center: float
    width: float

    def __post_init__(self):
        _positive("spike width", _store(self, "spike")[1])

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return np.exp(-10.0 * (np.abs(x - self.center) / self.width))


@dataclass(frozen=True)
class Concave(MembershipFunction):
    """(e − i)/(2e − i − x) below ``end`` when ``inflection`` ≤ ``end`` (rising to 1 at end; ½ at
    the inflection), mirrored when inflection > end; 1 beyond end. inflection ≠ end."""

    inflection: float
    end: float
    monotonic: ClassVar[bool] = True

    def __post_init__(self):
        i, e = _store(self, "concave")
        if i == e:
            raise DefinitionError(f"concave needs inflection ≠ end, got {i}")
        _span("concave", i, e)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        i, e = self.inflection, self.end
        d = abs(e - i)
        gap = e - x if i < e else x - e  # how far x is before the end (≤ 0: at or beyond it)
        return np.where(gap > 0, d / (d + gap), 1.0)

    def inverse(self, y: np.ndarray) -> np.ndarray:
        return self.end + (self.inflection - self.end) * (1.0 / y - 1.0)


@dataclass(frozen=True)
class Arc(MembershipFunction):
    """Quarter circle from 0 at ``start`` up to 1 at ``end`` (1 beyond end, 0 before start;
    mirrored when start > end). start ≠ end."""

    start: float
    end: float
    monotonic: ClassVar[bool] = True

    def __post_init__(self):
        _distinct("arc", *_store(self, "arc"))

    def degrees(self, x: np.ndarray) -> np.ndarray:
        u = _unit(x, self.start, self.end)  # the circle of radius 1 about u = 1
        return np.sqrt(u * (2.0 - u))

    def inverse(self, y: np.ndarray) -> np.ndarray:
        r = self.end - self.start
        return self.end - r * np.sqrt(np.maximum(1.0 - y * y, 0.0))


@dataclass(frozen=True)
class SemiEllipse(MembershipFunction):
    """Upper half of the circle over [start, end] scaled to height 1 (0 outside); start < end."""

    start: float
    end: float

    def __post_init__(self):
        _increasing("semi-ellipse", _store(self, "semi-ellipse"))

    def degrees(self, x: np.ndarray) -> np.ndarray:
        u = _unit(x, self.start, self.end)  # the half circle over [0, 1], scaled to height 1
        return 2.0 * np.sqrt(u * (1.0 - u))


@dataclass(frozen=True)
class Binary(MembershipFunction):
    """1 from ``start`` towards ``direction`` (x ≥ start if direction > start, x ≤ start if
    direction < start), 0 elsewhere; ``direction`` may be ±inf."""

    start: float
    direction: float

    def __post_init__(self):
        start = _finite("binary", (self.start,))[0]
        try:
            direction = float(self.direction)
        except (TypeError, ValueError):
            raise DefinitionError(
                f"binary direction must be a number, got {self.direction!r}"
            ) from None
        if math.isnan(direction) or direction == start:
            raise DefinitionError(f"binary needs a direction ≠ start, got {direction}")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "direction", direction)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        on = (x >= self.start) if self.direction > self.start else (x <= self.start)
        return on.astype(float)


@dataclass(frozen=True)
class GaussianProduct(MembershipFunction):
    """Left half of a Gaussian (mean_a, sigma_a), 1 between the means, right half of a Gaussian
    (mean_b, sigma_b) (MATLAB ``gauss2mf``); sigmas > 0."""

    mean_a: float
    sigma_a: float
    mean_b: float
    sigma_b: float

    def __post_init__(self):
        v = _store(self, "gaussian product")
        if v[1] <= 0 or v[3] <= 0:
            raise DefinitionError(f"gaussian product sigmas must be > 0, got {v}")

    def degrees(self, x: np.ndarray) -> np.ndarray:
        a = np.where(x < self.mean_a, np.exp(-0.5 * ((x - self.mean_a) / self.sigma_a) ** 2), 1.0)
        b = np.where(x > self.mean_b, np.exp(-0.5 * ((x - self.mean_b) / self.sigma_b) ** 2), 1.0)
        return a * b


def _sigmoid(x: np.ndarray, center: float, slope: float) -> np.ndarray:
    z = np.nan_to_num(-slope * (x - center), nan=0.0)  # NaN only for slope 0 × inf
    return 1.0 / (1.0 + np.exp(np.clip(z, -700.0, 700.0)))


@dataclass(frozen=True)
class SigmoidDifference(MembershipFunction):
    """|σ(x; left, rising) − σ(x; right, falling)| (MATLAB ``dsigmf``), σ the logistic
    1 / (1 + exp(−slope (x − center)))."""

    left: float
    rising: float
    falling: float
    right: float

    def __post_init__(self):
        _store(self, "sigmoid difference")

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return np.abs(_sigmoid(x, self.left, self.rising) - _sigmoid(x, self.right, self.falling))


@dataclass(frozen=True)
class SigmoidProduct(MembershipFunction):
    """σ(x; left, rising) · σ(x; right, falling) (MATLAB ``psigmf``)."""

    left: float
    rising: float
    falling: float
    right: float

    def __post_init__(self):
        _store(self, "sigmoid product")

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return _sigmoid(x, self.left, self.rising) * _sigmoid(x, self.right, self.falling)


@dataclass(frozen=True)
class Complement(MembershipFunction):
    """1 − ``base``(x): the complement of another term's set (MATLAB's NOT in a consequent,
    a negative output index in a ``.fis`` rule)."""

    base: MembershipFunction

    def __post_init__(self):
        if not isinstance(self.base, MembershipFunction) or isinstance(self.base, Singleton):
            raise DefinitionError(f"a complement needs a fuzzy set, got {self.base!r}")

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return 1.0 - self.base.degrees(x)


@dataclass(frozen=True)
class Product(MembershipFunction):
    """``left``(x) · ``right``(x): MATLAB's ``pimf`` whose rising or falling side has no width
    (a step), which the smooth ``PiShape`` cannot hold."""

    left: MembershipFunction
    right: MembershipFunction

    def __post_init__(self):
        for mf in (self.left, self.right):
            if not isinstance(mf, MembershipFunction):
                raise DefinitionError(f"a product needs membership functions, got {mf!r}")

    def degrees(self, x: np.ndarray) -> np.ndarray:
        return self.left.degrees(x) * self.right.degrees(x)


@dataclass(frozen=True)
class Constant:
    """TSK zero-order consequent: the output value ``value`` (output unit)."""

    value: float

    def __post_init__(self):
        object.__setattr__(self, "value", _finite("constant", (self.value,))[0])


@dataclass(frozen=True)
class Linear:
    """TSK first-order consequent: ``coefficients · inputs + constant``.

    ``coefficients`` are in the controller's input order (one per input variable).
    """

    coefficients: tuple[float, ...]
    constant: float = 0.0

    def __post_init__(self):
        coefs = _finite("linear", tuple(np.atleast_1d(self.coefficients).tolist()))
        object.__setattr__(self, "coefficients", coefs)
        object.__setattr__(self, "constant", _finite("linear", (self.constant,))[0])

    def value(self, inputs: np.ndarray) -> np.ndarray:
        """Evaluate for ``inputs`` of shape (n_inputs, ...) (each in its input's unit)."""
        if len(inputs) != len(self.coefficients):
            raise DefinitionError(
                f"linear consequent has {len(self.coefficients)} coefficients "
                f"but the controller has {len(inputs)} inputs"
            )
        out = np.full(np.shape(inputs[0]), self.constant)
        for c, x in zip(self.coefficients, inputs, strict=True):
            out = out + c * x
        return out
