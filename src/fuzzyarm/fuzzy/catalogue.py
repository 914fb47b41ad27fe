"""The term catalogue: every membership-function kind and how each file format spells it.

One table, read by the FCL, FLL and FIS readers and writers alike. A row gives a kind (its
class: the canonical name; its dataclass fields: the canonical parameter order) and, for each
format, the names it goes by: ``"A | B"`` lists several (a reader accepts each, a writer uses
the first), ``"~A"`` is a name only read (a dialect's: fuzzylite's ``rampmf``, ``cosinemf`` …
in ``.fis`` files, which MATLAB does not read, so the writer never uses them), ``""`` means
the format has no name for the kind (its reader and writer handle it,
if at all, by a rule of their own: FCL writes piecewise-linear terms as point lists, FLL
singletons as ``Constant`` terms, FIS shoulders and rectangles as ``trapmf``). A name takes
the parameters in the canonical order unless ``_ORDERS`` gives its own (fuzzylite's ``Bell c
a b``, MATLAB's ``gaussmf sigma mean`` …).

Two kinds take any number of parameters: ``Linear`` (one coefficient per input, then the
constant) and ``PiecewiseLinear`` (``x y`` pairs, FCL's and FLL's ``Discrete``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from fuzzyarm.fuzzy import membership as m
from fuzzyarm.infra.errors import DefinitionError

__all__ = [
    "FORMATS",
    "KINDS",
    "Kind",
    "Spelling",
    "build",
    "mf_from_points",
    "number_text",
    "parameters",
    "spelling",
    "spellings",
]

FORMATS = ("fcl", "fll", "fis")
_VARIADIC = (m.Linear, m.PiecewiseLinear)

#    kind                  FCL                  FLL                  FIS
_TABLE = (
    (m.Triangle,           "TRIAN | Triangle",  "Triangle",          "trimf"),
    (m.Trapezoid,          "TRAPE | Trapezoid", "Trapezoid",         "trapmf"),
    (m.Rectangle,          "Rectangle",         "Rectangle",         "~rectmf"),
    (m.Gaussian,           "GAUSS | Gaussian",  "Gaussian",          "gaussmf"),
    (m.GaussianProduct,    "GaussianProduct",   "GaussianProduct",   "gauss2mf"),
    (m.Bell,               "GBELL | Bell",      "Bell",              "gbellmf"),
    (m.Sigmoid,            "SIGM | Sigmoid",    "Sigmoid",           "sigmf"),
    (m.SigmoidDifference,  "SigmoidDifference", "SigmoidDifference", "dsigmf"),
    (m.SigmoidProduct,     "SigmoidProduct",    "SigmoidProduct",    "psigmf"),
    (m.Ramp,               "",                  "Ramp",              "linsmf | linzmf | ~rampmf"),
    (m.SShape,             "SShape",            "SShape",            "smf"),
    (m.ZShape,             "ZShape",            "ZShape",            "zmf"),
    (m.PiShape,            "PiShape",           "PiShape",           "pimf"),
    (m.Cosine,             "Cosine",            "Cosine",            "~cosinemf"),
    (m.Spike,              "Spike",             "Spike",             "~spikemf"),
    (m.Concave,            "Concave",           "Concave",           "~concavemf"),
    (m.Arc,                "Arc",               "Arc",               ""),
    (m.SemiEllipse,        "SemiEllipse",       "SemiEllipse",       ""),
    (m.Binary,             "Binary",            "Binary",            "~binarymf"),
    (m.Constant,           "Constant",          "Constant",          ""),
    (m.Singleton,          "Singleton",         "",                  "constant"),
    (m.Linear,             "Linear",            "Linear",            "linear"),
    (m.PiecewiseLinear,    "Discrete",          "Discrete",          "~discretemf"),
)  # fmt: skip

# parameter orders of the names that take them in another order than the kind's fields
_ORDERS = {
    "Bell": "c a b",  # fuzzylite (FCL and FLL)
    "Sigmoid": "center slope",  # fuzzylite (FCL and FLL)
    "gaussmf": "sigma mean",  # MATLAB
    "gauss2mf": "sigma_a mean_a sigma_b mean_b",  # MATLAB
    "dsigmf": "rising left falling right",  # MATLAB
    "psigmf": "rising left falling right",  # MATLAB
    "linzmf": "end start",  # 1 at the first number, 0 at the second
}


@dataclass(frozen=True)
class Spelling:
    """One format's name for a kind and the order it writes the kind's parameters in
    (``order`` is empty for the two variadic kinds)."""

    name: str
    kind: type
    order: tuple[str, ...]
    read_only: bool = False  # a dialect's name: read, never written

    @property
    def arity(self) -> int | None:
        """How many numbers the name takes (None: any number)."""
        return None if self.kind in _VARIADIC else len(self.order)


@dataclass(frozen=True)
class Kind:
    """A membership-function kind: its class, its canonical parameter order (``fields``) and
    each format's spellings of it (the first is the one written)."""

    cls: type
    fields: tuple[str, ...]
    spelled: dict[str, tuple[Spelling, ...]]

    @property
    def name(self) -> str:
        """The canonical name (the class name)."""
        return self.cls.__name__


def _spellings(cls: type, fields: tuple[str, ...], text: str) -> tuple[Spelling, ...]:
    out = []
    for word in filter(None, (p.strip() for p in text.split("|"))):
        name = word.lstrip("~")
        names = tuple(_ORDERS.get(name, "").split()) or fields
        if sorted(names) != sorted(fields):
            raise ValueError(f"{name}: parameters {names} are not those of {cls.__name__}")
        out.append(Spelling(name, cls, names, read_only=word.startswith("~")))
    return tuple(out)


def _kind(cls: type, *texts: str) -> Kind:
    fields = () if cls in _VARIADIC else tuple(f.name for f in dataclasses.fields(cls))
    spelled = {fmt: _spellings(cls, fields, t) for fmt, t in zip(FORMATS, texts, strict=True)}
    return Kind(cls, fields, spelled)


#: every kind, by class, in catalogue order
KINDS = {row[0]: _kind(*row) for row in _TABLE}


def spelling(fmt: str, mf) -> Spelling | None:
    """The spelling format ``fmt`` writes term ``mf`` by (None if the format has no name for
    its kind, or the catalogue does not list the kind, e.g. a formula)."""
    kind = KINDS.get(type(mf))
    written = [s for s in kind.spelled[fmt] if not s.read_only] if kind else []
    return written[0] if written else None


def spellings(fmt: str, key=str) -> dict[str, Spelling]:
    """Every name format ``fmt`` reads, as {``key(name)``: spelling}, in catalogue order."""
    return {key(s.name): s for k in KINDS.values() for s in k.spelled[fmt]}


def parameters(spelling: Spelling, mf) -> list[float]:
    """The numbers of term ``mf`` in ``spelling``'s order (flat ``x y`` pairs for a point
    list, the coefficients then the constant for ``Linear``)."""
    if isinstance(mf, m.Linear):
        return [*mf.coefficients, mf.constant]
    if isinstance(mf, m.PiecewiseLinear):
        return [v for point in mf.points() for v in point]
    return [getattr(mf, f) for f in spelling.order]


def build(spelling: Spelling, values: list[float], points=m.PiecewiseLinear):
    """The term ``spelling`` names, from ``values`` in its order (``DefinitionError`` if they
    do not define one; the caller checks the arity). ``points`` makes a point list's term."""
    if spelling.kind is m.Linear:
        if not values:
            raise DefinitionError("Linear takes one coefficient per input and then a constant")
        return m.Linear(tuple(values[:-1]), values[-1])
    if spelling.kind is m.PiecewiseLinear:
        if len(values) % 2:
            raise DefinitionError(f"Discrete needs x y pairs, got {len(values)} numbers")
        return points(list(zip(values[0::2], values[1::2], strict=True)))
    return spelling.kind(**dict(zip(spelling.order, values, strict=True)))


def number_text(x: float) -> str:
    """Shortest text that reads back as exactly ``x`` (``nan``, ``inf``, ``-inf`` as such)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def mf_from_points(points) -> m.MembershipFunction:
    """The simplest named shape whose corner points are exactly ``points``.

    ``(a,0) (b,1) (c,0)`` is a ``Triangle``, ``(a,1) (b,0)`` a ``LeftShoulder`` and so on
    (flat end segments are dropped first: end values are held anyway); anything else stays a
    ``PiecewiseLinear``. The result evaluates identically either way.
    """
    pts = [(float(x), float(y)) for x, y in points]
    while len(pts) > 2 and pts[0][1] == pts[1][1]:  # a flat start is held anyway
        pts.pop(0)
    while len(pts) > 2 and pts[-1][1] == pts[-2][1]:
        pts.pop()
    pts = tuple(pts)
    xs = [p[0] for p in pts]
    candidates = {
        2: (m.LeftShoulder, m.RightShoulder),
        3: (m.Triangle,),
        4: (m.Rectangle, m.Trapezoid),
    }.get(len(pts), ())
    for cls in candidates:
        args = (xs[0], xs[-1]) if cls is m.Rectangle else tuple(xs)
        try:
            mf = cls(*args)
        except DefinitionError:
            continue
        if mf.points() == pts:
            return mf
    return m.PiecewiseLinear(pts)
