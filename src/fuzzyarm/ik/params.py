"""Named FIKM parameter sets: ``--params NAME|FILE`` wherever FIKM parameters are accepted.

A parameter set is a JSON file ``{"name": …, "description": …, "params": {FIKMConfig field:
value, …}}`` holding only values that differ from the SPEC reconstruction (lists become
tuples). Shipped sets (``fuzzyarm/data/fikm_params/*.json``):

- ``spec`` — the SPEC §4 reconstruction, the default everywhere (no overrides);
- ``report-fit`` — the values recovered from the report's legible results by
  ``fuzzyarm ik study recovery`` (:mod:`fuzzyarm.experiments.fikm.recovery`).

Every set is validated by :func:`fuzzyarm.ik.fikm.make_config`; a value that the report makes
legible cannot be changed by a set (see :data:`LEGIBLE`).
"""

from __future__ import annotations

import json
from pathlib import Path

from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError, ParseError

FOLDER = shipped.DATA / "fikm_params"
"""Where the shipped parameter sets live."""
#: FIKMConfig values the report makes legible (SPEC §4): a parameter set cannot move them
LEGIBLE: dict[str, object] = {
    "c_small": 0.3, "c_medium": 0.8,                          # Figure 18 breakpoints
    "rho_singletons": (("ONE", 1.0), ("B", 2.6), ("M", 0.8), ("S", 0.4), ("VS", 0.1),
                       ("VVS", 0.03)),                        # Table 9 singletons
    "osc_length": 10, "osc_threshold": 4,                     # §4.6.2 ring and count
    "c_dx": 0.4,                                              # EQ 3-33 typical value
}


def available() -> list[str]:
    """Names of the shipped parameter sets (``spec`` first)."""
    names = sorted(p.stem for p in FOLDER.glob("*.json"))
    return ["spec", *(n for n in names if n != "spec")]


def _tupled(value):
    if isinstance(value, list):
        return tuple(_tupled(v) for v in value)
    return value


def check(params: dict, source: str = "parameter set") -> dict:
    """``params`` validated as FIKMConfig overrides (InputError naming ``source``): known
    fields, valid values, legible values unchanged. Returns them with lists as tuples."""
    from fuzzyarm.ik.fikm import make_config

    if not isinstance(params, dict):
        raise InputError(f"{source}: 'params' must be an object of FIKM options")
    out = {str(k): _tupled(v) for k, v in params.items()}
    if "scheme" in out:
        raise InputError(f"{source}: a parameter set does not choose the scheme")
    for name, value in out.items():
        if name in LEGIBLE and value != LEGIBLE[name]:
            raise InputError(f"{source}: {name} is legible in the report ({LEGIBLE[name]!r}) "
                             f"and cannot be changed, got {value!r}")
    try:
        make_config(3, **out)
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None
    return out


def load_params(name_or_path: str | Path) -> dict:
    """The FIKMConfig overrides of a shipped set (by name) or a parameter-set file."""
    text = str(name_or_path)
    if text == "spec":
        return {}
    path = FOLDER / f"{text}.json" if (FOLDER / f"{text}.json").exists() else Path(text)
    if not path.exists():
        raise InputError(f"`params` {text}: no such file, and not a shipped set "
                         f"({', '.join(available())})")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the parameter set ({exc})") from None
    return params_from_text(text, str(path))


def params_from_text(text: str, source: str) -> dict:
    """The FIKMConfig overrides of a parameter set's JSON ``text`` (errors name ``source``)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ParseError(exc.msg, source, exc.lineno, exc.colno) from None
    except RecursionError:
        raise ParseError("lists or mappings nested too deeply", source, 1, 1) from None
    except ValueError as exc:  # e.g. an integer beyond Python's digit limit
        raise ParseError(f"cannot read a value: {exc}", source, 1, 1) from None
    if not isinstance(data, dict) or "params" not in data:
        raise InputError(f"{source}: not a FIKM parameter set (no 'params')")
    return check(data["params"], source)


def save_params(params: dict, path: str | Path, name: str, description: str = "") -> Path:
    """Write a parameter set (validated) atomically; tuples become lists."""
    from fuzzyarm.infra.files import atomic_write, dumps_json

    checked = check(params, name)
    return atomic_write(Path(path), dumps_json({"name": name, "description": description,
                                                "params": checked}, indent=1) + "\n")


def with_params(options: dict, params: str | dict | None, method: str = "fikm") -> dict:
    """Solver ``options`` with a parameter set's values underneath (explicit options win);
    ``params`` (a shipped set's name, a file, or overrides already validated by
    :func:`check`) applies to the FIKM only."""
    if params is None:
        return dict(options)
    if method != "fikm":
        raise InputError("`params` applies to `method` fikm only")
    return {**(params if isinstance(params, dict) else load_params(params)), **options}
