"""Named parameter sets of the friction study: which values the tuner may move, which it
holds, and which feasibility limits it enforces.

Three sets ship (:data:`PARAM_SETS`):

- ``default`` — the equal-rules tuning (today's behaviour, ``data/tuned.json``): every
  controller tunes every parameter of :data:`~fuzzyarm.friction.controllers.TUNABLE` under
  the same feasibility rule (no hunting, ripple ≤ 5 % of peak, rest stiffness ≤
  J·(2π·1.5 Hz)²). The set says so for the one LEGIBLE value it moves: the hybrid schemes'
  output scale ``k_scale`` (× the report's K_j), which the stiffness limit pulls down to
  0.03–0.08.
- ``report`` — the report's configuration (``data/tuned_report.json``): the LEGIBLE values
  held — K_j as given (K_1 = 4500, K_2 = K_3 = 2800 command units = 45/28/28 N·m, SPEC
  §3.3.1: ``k_scale`` = 1) for every K·FLC scheme, Figure 9's breakpoints, Table 1's rules
  and singletons (the shipped FCL files, never tuned) — and only what the report does not
  give tuned (kp, kd of the hybrid schemes, all of PD/PID's and fuzzy-tuning PD's gains).
  Limits: enforced where they can be met, reported where they cannot. Hunting and the
  ripple limit are enforced for every controller (kp, kd can meet the ripple limit with K_j
  held). The rest-stiffness limit stays enforced for PD, PID, fuzzy-tuning PD and the
  τ0·sgn(v_ref) variants (so their tuning is the default set's) and is **reported, not
  enforced**, for the K-held schemes: their rest stiffness is K_j times the FLC's slope at
  e = 0 (45 N·m · 0.333/0.0026 rad ≈ 5760 N·m/rad on joint 1, 4.8× the 1195 N·m/rad cap)
  before kp adds anything, so no kp/kd can meet it. kp and kd search the same boxes as in
  the default set (kp ≤ the cap).
- ``report-no-ripple`` — as ``report`` with the ripple limit also waived for the K-held
  schemes (hunting only; ``data/tuned_report_no_ripple.json``): beside ``report`` it shows
  what the ripple limit costs at the report's K_j.

The tuner refuses a set that would move a LEGIBLE value it does not list in
``tune_legible`` (:meth:`ParamSet.check`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from fuzzyarm.friction.controllers import TUNABLE
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError, InputError

#: the feasibility limits of :func:`fuzzyarm.friction.tuning.violation`
LIMITS = ("hunting", "ripple", "stiffness")
#: the LEGIBLE values among each controller's tunable parameters (SPEC §3.3.1: K_j)
LEGIBLE: dict[str, tuple[str, ...]] = {
    "fuzzy-e": ("k_scale",), "fuzzy-evd": ("k_scale",), "fuzzy-ev": ("k_scale",),
    "fuzzy-ee": ("k_scale",), "fuzzy-pid": ("k_scale",),
}
#: the report's output scales K_j of joints 1–3 [SM² command units] (SPEC §3.3.1)
REPORT_K_UNITS = (4500.0, 2800.0, 2800.0)


@dataclass(frozen=True)
class ParamSet:
    """A parameter set: ``held`` controller → {gain: value} fixed for the tuner (the value
    in the gain's own units; ``k_scale`` × K_j), ``tune_legible`` the LEGIBLE gains it lets
    the tuner move, ``limits`` controller → the feasibility limits enforced for it (others:
    all of :data:`LIMITS`), ``tuned`` the committed tuning file, ``summary`` one line."""

    name: str
    summary: str
    tuned: Path
    held: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    tune_legible: frozenset[str] = frozenset()
    limits: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    def held_gains(self, controller: str) -> dict[str, float]:
        """The gains of ``controller`` the tuner holds in this set (empty: none)."""
        return dict(self.held.get(controller, {}))

    def limits_of(self, controller: str) -> tuple[str, ...]:
        """The feasibility limits enforced for ``controller`` in this set."""
        return tuple(self.limits.get(controller, LIMITS))

    def searched(self, controller: str) -> tuple[str, ...]:
        """The parameters the tuner searches for ``controller`` (checked, :meth:`check`)."""
        self.check(controller)
        held = self.held_gains(controller)
        return tuple(p for p in TUNABLE[controller] if p not in held)

    def check(self, controller: str) -> None:
        """Refuse (DefinitionError) a set that would let the tuner move a LEGIBLE value of
        ``controller`` it does not name in ``tune_legible``, hold an unknown gain or enforce
        an unknown limit."""
        held = self.held_gains(controller)
        unknown = set(held) - set(TUNABLE[controller])
        if unknown:
            raise DefinitionError(f"parameter set {self.name!r}: {controller} has no gain "
                                  f"{sorted(unknown)[0]!r}")
        moved = [p for p in LEGIBLE.get(controller, ())
                 if p not in held and p not in self.tune_legible]
        if moved:
            raise DefinitionError(f"parameter set {self.name!r} would tune the LEGIBLE value "
                                  f"{moved[0]!r} of {controller}: hold it or list it in "
                                  "tune_legible")
        bad = set(self.limits_of(controller)) - set(LIMITS)
        if bad:
            raise DefinitionError(f"parameter set {self.name!r}: unknown limit "
                                  f"{sorted(bad)[0]!r}; valid: {', '.join(LIMITS)}")

    def same_tuning_as(self, other: ParamSet, controller: str) -> bool:
        """True when this set tunes ``controller`` exactly as ``other`` does (same held
        gains, same limits), so the two tunings are the same numbers."""
        return (self.held_gains(controller) == other.held_gains(controller)
                and self.limits_of(controller) == other.limits_of(controller))


_K_HELD = tuple(LEGIBLE)
DEFAULT = ParamSet(
    "default", "equal rules: every parameter tuned (K_j too, as k_scale) under the same "
    "feasibility limits", shipped.TUNED, tune_legible=frozenset({"k_scale"}))
REPORT = ParamSet(
    "report", "the report's legible values held (K_j = 4500/2800/2800, Figure 9, Table 1); "
    "kp, kd and PD/PID's gains tuned; the rest-stiffness limit reported, not enforced, for "
    "the K-held fuzzy schemes", shipped.TUNED_REPORT,
    held={name: {"k_scale": 1.0} for name in _K_HELD},
    limits={name: ("hunting", "ripple") for name in _K_HELD})
REPORT_NO_RIPPLE = ParamSet(
    "report-no-ripple", "as report, with the ripple limit waived too for the K-held fuzzy "
    "schemes (hunting only)", shipped.TUNED_REPORT_NO_RIPPLE,
    held=REPORT.held, limits={name: ("hunting",) for name in _K_HELD})
PARAM_SETS: dict[str, ParamSet] = {"default": DEFAULT, "report": REPORT,
                                   "report-no-ripple": REPORT_NO_RIPPLE}


def param_set(name: str | ParamSet) -> ParamSet:
    """The named parameter set (a :class:`ParamSet` passes through)."""
    if isinstance(name, ParamSet):
        return name
    if name not in PARAM_SETS:
        raise InputError(f"parameter set {name!r}; valid: {', '.join(PARAM_SETS)}")
    return PARAM_SETS[name]
