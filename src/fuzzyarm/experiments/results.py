"""What a study returns: its claims (:class:`Claim`) and everything else it made
(:class:`StudyResult`), as small frozen records with a JSON form.

A claim's ``id`` names what the claim is about, e.g. ``friction.ordering.j1.5s@default``:
the study, the topic and its qualifiers, and — after ``@`` — the parameter set it was judged
on when the study judges it under more than one. Ids are fixed in the studies' code, never
derived from a claim's wording or position, and unique within a run; the report, the
reproduction's ``summary.json`` (claims keyed by id) and the FIKM parameter recovery find
claims by them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from fuzzyarm.infra.errors import InputError


@dataclass(frozen=True)
class Claim:
    """One verdict: the report's ``statement``, what this run ``measured`` (numbers in
    words), whether it ``reproduced`` the statement, what the verdict ``depends_on`` (why
    it may not reproduce), the ``parameters`` it was judged under ("" = the study's only
    set; else a name such as "default set") and, where the study computes one, the
    ``margin`` (> 0 when it holds, < 0 when not: how far the verdict is from flipping)."""

    id: str
    statement: str
    measured: str
    reproduced: bool
    depends_on: str = ""
    parameters: str = ""
    margin: float | None = None

    @property
    def text(self) -> str:
        """The statement with its parameter set in brackets (as the documents show it)."""
        return f"{self.statement} [{self.parameters}]" if self.parameters else self.statement

    @property
    def base_id(self) -> str:
        """The id without its parameter set (``…@slug``): the same claim at every set."""
        return self.id.split("@", 1)[0]

    def at(self, parameters: str, slug: str) -> Claim:
        """The same claim judged under the named parameter set (id suffix ``@slug``)."""
        return replace(self, id=f"{self.id}@{slug}", parameters=parameters)

    def to_json(self) -> dict:
        """JSON form: ``id``, ``claim`` (:attr:`text`), ``statement``, ``parameters``,
        ``reproduced``, ``detail`` (:attr:`measured`), ``reason`` (:attr:`depends_on`) and
        ``margin`` when there is one (the names the saved results have always used)."""
        out = {"id": self.id, "claim": self.text, "statement": self.statement,
               "parameters": self.parameters, "reproduced": bool(self.reproduced),
               "detail": self.measured, "reason": self.depends_on}
        if self.margin is not None:
            out["margin"] = float(self.margin)
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Claim:
        """The claim of :meth:`to_json`'s form."""
        try:
            return cls(id=str(data["id"]), statement=str(data["statement"]),
                       measured=str(data["detail"]), reproduced=bool(data["reproduced"]),
                       depends_on=str(data.get("reason", "")),
                       parameters=str(data.get("parameters", "")),
                       margin=None if data.get("margin") is None else float(data["margin"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a saved claim ({exc}): {dict(data)!r:.200}") from None


def unique(claims: Iterable[Claim]) -> tuple[Claim, ...]:
    """The claims as a tuple, checked to have distinct ids."""
    claims = tuple(claims)
    seen: set[str] = set()
    for c in claims:
        if c.id in seen:
            raise InputError(f"two claims share the id {c.id!r}")
        seen.add(c.id)
    return claims


def by_id(claims: Iterable[Claim]) -> dict[str, Claim]:
    """Claims keyed by id (in their order)."""
    return {c.id: c for c in unique(claims)}


@dataclass(frozen=True)
class StudyResult:
    """A study's outcome: its ``claims`` (unique ids, in reading order), Markdown
    ``tables`` by name, the ``figures`` and other ``files`` it wrote (paths), Markdown
    ``sections`` for the reproduction's summary, its wall time ``seconds``, its
    ``config`` (JSON-ready) and study-specific JSON-ready ``data`` (e.g. the friction
    study's per-set tables and discussion)."""

    study: str
    claims: tuple[Claim, ...] = ()
    tables: Mapping[str, str] = field(default_factory=dict)
    figures: tuple[str, ...] = ()
    files: tuple[str, ...] = ()
    sections: tuple[str, ...] = ()
    seconds: float = 0.0
    config: Mapping[str, Any] = field(default_factory=dict)
    data: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "claims", unique(self.claims))
        for name in ("figures", "files", "sections"):
            object.__setattr__(self, name, tuple(str(x) for x in getattr(self, name)))
        for name in ("tables", "config", "data"):  # copies (a result can be pickled)
            object.__setattr__(self, name, dict(getattr(self, name) or {}))

    def claim(self, claim_id: str) -> Claim:
        """The claim with this id."""
        for c in self.claims:
            if c.id == claim_id:
                return c
        raise InputError(f"{self.study}: no claim {claim_id!r}")

    def judged_at(self, parameters: str) -> tuple[Claim, ...]:
        """The claims judged under one parameter set (its name, "" = the only set)."""
        return tuple(c for c in self.claims if c.parameters == parameters)

    def to_json(self) -> dict:
        """JSON form (a study's ``summary.json``): ``study``, ``claims`` keyed by id,
        ``tables``, ``figures``, ``files``, ``sections``, ``seconds``, then the entries of
        ``config`` and of ``data`` (the study's own fields, at the top level as before)."""
        out = {"study": self.study, "claims": {c.id: c.to_json() for c in self.claims},
               "tables": dict(self.tables), "figures": list(self.figures),
               "files": list(self.files), "sections": list(self.sections),
               "seconds": self.seconds}
        for extra in (self.config, self.data):
            clash = sorted(set(extra) & set(out))
            if clash:
                raise InputError(f"{self.study}: result field {clash[0]!r} given twice")
            out.update(extra)
        return out


def claims_from_json(data: Mapping[str, Mapping] | Iterable[Mapping]) -> tuple[Claim, ...]:
    """Claims from their JSON form: keyed by id (``summary.json``) or a list."""
    items = data.values() if isinstance(data, Mapping) else data
    return unique(Claim.from_json(c) for c in items)
