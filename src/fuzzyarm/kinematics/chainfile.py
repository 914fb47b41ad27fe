"""Chain description files (``type: chain``): URDF-style joint origins in YAML/JSON.

Keys::

    name: panda
    type: chain
    unit: m                      # the length unit's name (default m)
    task: pose                   # pose (position + rotation vector, 6 rows) or position
    joints:                      # one mapping per revolute joint, base to tip
      - {name: j1, xyz: [0, 0, 0.333], rpy: [0, 0, 0], axis: [0, 0, 1],
         lower: -2.8973, upper: 2.8973,           # optional limits [rad] (±inf)
         mass: 4.97, com: [...], inertia: [ixx, ixy, ixz, iyy, iyz, izz]}   # optional
    tips: {flange: {xyz: [0, 0, 0.107], rpy: [0, 0, 0]}}   # fixed frames after the last joint
    tip: flange                  # the default tip (else the last joint's frame)
    q_home: [...]                # optional home pose [rad]
    l_max: 0.4                   # optional normalisation length (robot unit)

A joint's ``xyz``/``rpy`` place its frame in the previous link's frame (URDF ``origin``,
rpy = Rz(yaw)·Ry(pitch)·Rx(roll)); the joint turns about ``axis`` (default z) in that frame.
Any number may be written as a short expression of ``pi``: ``pi/2``, ``-3*pi/4``, and angles
with a ``deg`` suffix: ``-128.9deg``.
"""

from __future__ import annotations

import ast
import math
import operator
from typing import Any

import numpy as np

from fuzzyarm.infra.errors import DefinitionError
from fuzzyarm.kinematics.robot import Inertial, Robot, chain
from fuzzyarm.kinematics.rotations import matrix_from_rpy

KEYS = {"name", "type", "unit", "task", "joints", "tips", "tip", "q_home", "l_max"}
JOINT_KEYS = {"name", "xyz", "rpy", "axis", "lower", "upper", "mass", "com", "inertia"}
TIP_KEYS = {"xyz", "rpy"}

_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv}


def number(value: Any, where: str) -> float:
    """A number of the file: int/float, or text like ``pi/2``, ``-3*pi/4``, ``-128.9deg``."""
    if isinstance(value, bool):
        raise DefinitionError(f"{where}: expected a number, got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str) or len(value) > 40:
        raise DefinitionError(f"{where}: expected a number, got {value!r}")
    text = value.strip()
    scale = 1.0
    if text.endswith("deg"):
        text, scale = text[:-3], math.pi / 180.0
    try:
        result = _evaluate(ast.parse(text, mode="eval").body)
    except (SyntaxError, ValueError, ZeroDivisionError):
        raise DefinitionError(f"{where}: cannot read {value!r} as a number (numbers, pi, "
                              "+ - * /, optional 'deg' suffix)") from None
    if not math.isfinite(result):
        raise DefinitionError(f"{where}: {value!r} is not finite")
    return result * scale


def _evaluate(node: ast.AST) -> float:
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.Name) and node.id == "pi":
        return math.pi
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _evaluate(node.operand)
        return -inner if isinstance(node.op, ast.USub) else inner
    if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
        return _OPS[type(node.op)](_evaluate(node.left), _evaluate(node.right))
    raise ValueError("unsupported expression")


def _numbers(value: Any, size: int, where: str) -> list[float]:
    if not isinstance(value, list) or len(value) != size:
        raise DefinitionError(f"{where}: expected a list of {size} numbers, got {value!r}")
    return [number(v, f"{where}[{i}]") for i, v in enumerate(value)]


def _frame(spec: dict, where: str) -> np.ndarray:
    """4×4 transform of a mapping with optional ``xyz`` and ``rpy``."""
    T = np.eye(4)
    T[:3, 3] = _numbers(spec.get("xyz", [0, 0, 0]), 3, f"{where}.xyz")
    T[:3, :3] = matrix_from_rpy(_numbers(spec.get("rpy", [0, 0, 0]), 3, f"{where}.rpy"))
    return T


def _mapping(value: Any, where: str, keys: set[str]) -> dict:
    if not isinstance(value, dict):
        raise DefinitionError(f"{where}: expected a mapping of keys, got {value!r}")
    unknown = set(value) - keys
    if unknown:
        raise DefinitionError(f"{where}: unknown key(s) {sorted(unknown)}; valid: "
                              f"{sorted(keys)}")
    return value


def _inertial(spec: dict, where: str) -> Inertial | None:
    keys = [k for k in ("mass", "com", "inertia") if k in spec]
    if not keys:
        return None
    if len(keys) != 3:
        raise DefinitionError(f"{where}: give mass, com and inertia together (got {keys})")
    mass = number(spec["mass"], f"{where}.mass")
    if mass < 0:
        raise DefinitionError(f"{where}.mass must be >= 0 kg, got {mass}")
    ixx, ixy, ixz, iyy, iyz, izz = _numbers(spec["inertia"], 6, f"{where}.inertia")
    com = _numbers(spec["com"], 3, f"{where}.com")
    inertia = ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))
    return Inertial(mass=mass, com=(com[0], com[1], com[2]), inertia=inertia)


def chain_from_mapping(data: dict, source: str, tip: str | None = None) -> Robot:
    """``Robot`` of a ``type: chain`` description; ``tip`` picks one of ``tips`` (default: the
    file's ``tip``). Errors name ``source`` and the key."""
    _mapping(data, source, KEYS)
    joints = data.get("joints")
    if not isinstance(joints, list) or not joints:
        raise DefinitionError(f"{source}: 'joints' must be a non-empty list of joint mappings")
    task = data.get("task", "pose")
    if task not in ("pose", "position"):
        raise DefinitionError(f"{source}: task must be 'pose' or 'position', got {task!r}")
    frames, axes, lo, hi, names, inertials = [], [], [], [], [], []
    for k, spec in enumerate(joints):
        where = f"{source}: joints[{k}]"
        _mapping(spec, where, JOINT_KEYS)
        frames.append(_frame(spec, where))
        axes.append(_numbers(spec.get("axis", [0, 0, 1]), 3, f"{where}.axis"))
        lo.append(number(spec["lower"], f"{where}.lower") if "lower" in spec else -np.inf)
        hi.append(number(spec["upper"], f"{where}.upper") if "upper" in spec else np.inf)
        names.append(str(spec.get("name", f"joint{k + 1}")))
        inertials.append(_inertial(spec, where))
    tips = data.get("tips", {})
    if not isinstance(tips, dict):
        raise DefinitionError(f"{source}: 'tips' must map tip names to {{xyz, rpy}} frames")
    tip = data.get("tip") if tip is None else tip
    if tip is None:
        end = np.eye(4)
    elif tip not in tips:
        raise DefinitionError(f"{source}: unknown tip {tip!r}; valid: "
                              f"{', '.join(map(str, tips)) or '(none)'}")
    else:
        end = _frame(_mapping(tips[tip], f"{source}: tips.{tip}", TIP_KEYS), f"{source}: "
                     f"tips.{tip}")
    home = data.get("q_home")
    if home is not None:
        home = _numbers(home, len(joints), f"{source}: q_home")
    l_max = data.get("l_max")
    name = data.get("name", "chain")
    unit = data.get("unit", "m")
    if not isinstance(name, str) or not isinstance(unit, str):
        raise DefinitionError(f"{source}: 'name' and 'unit' must be strings")
    has_inertia = [i is not None for i in inertials]
    if any(has_inertia) and not all(has_inertia):
        raise DefinitionError(f"{source}: give mass properties for every joint's link or none")
    return chain([*frames, end], axes, name=name,
                 q_min=lo, q_max=hi, q_home=home,
                 l_max=None if l_max is None else number(l_max, f"{source}: l_max"),
                 rotation=task == "pose", unit=unit,
                 inertials=inertials if all(has_inertia) else None, joint_names=names,
                 tip=tip)
