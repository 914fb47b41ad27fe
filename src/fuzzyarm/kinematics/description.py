"""Robot description files: YAML/JSON (planar, DH or chain) and URDF (via the optional yourdfpy).

``type: chain`` files (URDF-style joint origins, pose task, tips, inertias) are read by
``kinematics.chainfile``; the arm presets (panda, iiwa14, gen3) are such files.

YAML/JSON keys::

    name: my-arm
    type: planar                 # or: dh, chain (see kinematics.chainfile)
    lengths: [40, 40]            # planar: link lengths (robot unit, e.g. inches)
    offsets: [0, 0]              # planar, optional: joint offsets [rad]
    row_order: xy                # planar, optional: xy (default) or yx (report's EQ 3-47)
    convention: standard         # dh: standard | modified
    dh: [[0, 0, 40, 0], ...]     # dh: rows θ_off, d, a, α (or mappings with these keys)
    cartesian: [0, 1, 2]         # dh, optional: TCP components used as task rows
    linear: [[...]]              # dh, optional: extra task rows c·q + c_0 (n+1 columns)
    q_min: [...]  q_max: [...]  q_home: [...]  l_max: 40   # optional, radians / robot unit
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from fuzzyarm.infra.errors import DefinitionError, InputError, ParseError
from fuzzyarm.infra.optional import require
from fuzzyarm.kinematics.chainfile import chain_from_mapping
from fuzzyarm.kinematics.robot import Robot, chain, from_dh, planar

_COMMON = {"name", "type", "q_min", "q_max", "q_home", "l_max"}
_KEYS = {
    "planar": _COMMON | {"lengths", "offsets", "row_order"},
    "dh": _COMMON | {"convention", "dh", "cartesian", "linear"},
}


_NUMBER_LISTS = ("lengths", "offsets", "q_min", "q_max", "q_home", "cartesian")
_TEXT = ("name", "type", "convention", "row_order")


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_types(data: dict, source: str) -> None:
    """DefinitionError naming the file and key for a value of the wrong kind."""
    for key, value in data.items():
        if key in _TEXT:
            ok, kind = isinstance(value, str), "a string"
        elif key in _NUMBER_LISTS:
            ok = isinstance(value, list) and all(map(_is_number, value))
            kind = "a list of numbers"
        elif key == "l_max":
            ok, kind = _is_number(value), "a number"
        elif key == "linear":
            ok = isinstance(value, list) and all(
                isinstance(row, list) and all(map(_is_number, row)) for row in value)
            kind = "a list of rows of numbers"
        else:  # dh: rows are checked (and named by number) by from_dh
            ok, kind = isinstance(value, list), "a list of rows"
        if not ok:
            raise DefinitionError(f"{source}: key {key!r} must be {kind}, got {value!r}")


def robot_from_mapping(data: Any, source: str = "<mapping>", tip: str | None = None) -> Robot:
    """Build a ``Robot`` from a parsed description (see the module docstring); errors name
    ``source`` and the offending key. ``tip`` chooses a chain file's tip frame."""
    if not isinstance(data, dict):
        raise DefinitionError(f"{source}: a robot description must be a mapping of keys")
    if data.get("type") == "chain":
        return chain_from_mapping(data, source, tip)
    if tip is not None:
        raise InputError(f"{source}: a tip applies to URDF robots only, and chain files")
    _check_types(data, source)
    kind = data.get("type", "dh" if "dh" in data else "planar")
    if kind not in _KEYS:
        raise DefinitionError(f"{source}: type must be 'planar', 'dh' or 'chain', got "
                              f"{kind!r}")
    unknown = set(data) - _KEYS[kind]
    if unknown:
        raise DefinitionError(f"{source}: unknown key(s) {sorted(unknown)} for type {kind!r}; "
                              f"valid: {sorted(_KEYS[kind])}")
    required = "lengths" if kind == "planar" else "dh"
    if required not in data:
        raise DefinitionError(f"{source}: missing key {required!r} for type {kind!r}")
    name = data.get("name", Path(source).stem)
    limits = {k: data.get(k) for k in ("q_min", "q_max", "q_home", "l_max")}
    try:
        if kind == "planar":
            return planar(data["lengths"], data.get("offsets"), name=name,
                          row_order=data.get("row_order", "xy"), **limits)
        return from_dh(data["dh"], data.get("convention", "standard"), name=name,
                       cartesian=data.get("cartesian", (0, 1, 2)), linear=data.get("linear"),
                       **limits)
    except (TypeError, ValueError) as exc:  # DefinitionError is a ValueError
        raise DefinitionError(f"{source}: {exc}") from None


def load_robot(path: str | Path, tip: str | None = None) -> Robot:
    """Load a robot from a ``.yaml``/``.yml``/``.json`` description or a ``.urdf`` file.

    For URDF, the chain runs from the root link to ``tip`` (default: the only leaf link);
    revolute and continuous joints become the robot's joints, fixed joints are folded in.
    For a ``type: chain`` file, ``tip`` names one of its ``tips``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"robot file not found: {path}")
    suffix = path.suffix.lower()
    if suffix == ".urdf":
        return _load_urdf(path, tip)
    if suffix not in (".yaml", ".yml", ".json"):
        raise InputError(f"robot file {path}: unknown extension {suffix!r}; "
                         "use .yaml, .yml, .json or .urdf")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ParseError(f"not UTF-8 text ({exc.reason} at byte {exc.start})", str(path),
                         1, 1) from None
    except OSError as exc:
        raise InputError(f"robot file {path}: cannot read ({exc.strerror})") from None
    try:
        data = _parse(text, suffix, path)
    except RecursionError:
        raise ParseError("lists or mappings nested too deeply", str(path), 1, 1) from None
    except ParseError:
        raise
    except ValueError as exc:  # e.g. an integer beyond Python's 4300-digit limit
        reason = "an integer with too many digits" if "digits" in str(exc) else str(exc)
        raise ParseError(f"cannot read a value: {reason}", str(path), 1, 1) from None
    return robot_from_mapping(data, str(path), tip)


def _parse(text: str, suffix: str, path: Path) -> Any:
    """The YAML or JSON data of ``text``; ``ParseError`` with the position for bad syntax."""
    if suffix == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as exc:
            raise ParseError(exc.msg, str(path), exc.lineno, exc.colno) from None
    import yaml

    try:
        return yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        raise ParseError(str(exc.problem), str(path), mark.line + 1 if mark else 0,
                         mark.column + 1 if mark else 0) from None
    except yaml.reader.ReaderError as exc:  # a control character, or not UTF-8
        line = text.count("\n", 0, exc.position) + 1
        column = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        raise ParseError(f"character {exc.character!r} is not allowed", str(path), line,
                         column) from None


def _load_urdf(path: Path, tip: str | None) -> Robot:
    yourdfpy = require("yourdfpy", "urdf", "loading URDF")
    try:
        model = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    except Exception as exc:  # yourdfpy raises assorted XML/parse errors
        raise ParseError(f"cannot read URDF: {exc}", str(path)) from None
    joints = {j.child: j for j in model.robot.joints}
    links = [link.name for link in model.robot.links]
    parents = {j.parent for j in model.robot.joints}
    if tip is None:
        leaves = [name for name in links if name not in parents and name in joints]
        if not leaves:
            raise DefinitionError(f"{path}: the URDF has no joints")
        if len(leaves) != 1:
            raise DefinitionError(f"{path}: the URDF has leaf links {leaves}; choose a tip link "
                                  "(`tip`)")
        tip = leaves[0]
    if tip not in links:
        raise DefinitionError(f"{path}: tip link {tip!r} not found; links: {links}")
    path_joints = []
    link = tip
    while link in joints:
        path_joints.append(joints[link])
        link = joints[link].parent
    path_joints.reverse()

    frames, axes, lo, hi = [], [], [], []
    F = np.eye(4)
    for joint in path_joints:
        origin = np.eye(4) if joint.origin is None else np.asarray(joint.origin, float)
        F = F @ origin
        if joint.type == "fixed":
            continue
        if joint.type not in ("revolute", "continuous"):
            raise DefinitionError(f"{path}: joint {joint.name!r} has unsupported type "
                                  f"{joint.type!r} (revolute, continuous and fixed only)")
        frames.append(F)
        axes.append(np.array([1.0, 0.0, 0.0]) if joint.axis is None else joint.axis)
        limit = joint.limit if joint.type == "revolute" else None
        lo.append(-np.inf if limit is None or limit.lower is None else limit.lower)
        hi.append(np.inf if limit is None or limit.upper is None else limit.upper)
        F = np.eye(4)
    frames.append(F)
    if not axes:
        raise DefinitionError(f"{path}: no revolute joint between the root and {tip!r}")
    home = np.clip(np.zeros(len(axes)), lo, hi)
    return chain(frames, axes, name=model.robot.name or path.stem, q_min=lo, q_max=hi,
                 q_home=home)
