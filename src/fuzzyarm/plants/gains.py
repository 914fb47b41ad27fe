"""The tuned gains of the servos of SM²'s joints 1–3, as shipped (``data/tuned.json``).

The friction study tunes them (:mod:`fuzzyarm.friction.tuning`, which writes the file); a
plant reads them here without the tuner or the study. Units: angles in rad, torques in N·m,
inertias in kg·m², speeds in rad/s.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from fuzzyarm.friction.controllers import TUNABLE, ControllerConfig
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.plants.joint import JointPlant

TUNED_PATH = shipped.TUNED
"""The committed tuning (``python -m fuzzyarm.friction.tuning`` rewrites it)."""
JOINTS = (0, 1, 2)
"""The servoed joints (0-based): SM²'s joints 1–3."""
PEAK_SPEEDS = (0.1830583661431591, 0.06167163049495621, 0.1218105100263566)
"""Peak reference speeds [rad/s] of joints 1–3 over both directions of the standard 5-s
experiment (:func:`fuzzyarm.friction.experiment.peak_speeds`, which tests check this
against): the velocity normalisation of the servos' fuzzy inputs."""


def servo_config(name: str, joint: int, plant: JointPlant, gains: dict,
                 v_max: Sequence[float] | None = None) -> ControllerConfig:
    """The controller ``name`` of joint ``joint`` (0-based) with ``gains``: nominal inertia of
    ``plant`` [kg·m²] for the feed-forward, K_j = the joint's peak torque [N·m], and the FLC
    velocity normalisation ``v_max[joint]`` [rad/s] (default :data:`PEAK_SPEEDS`)."""
    v_max = PEAK_SPEEDS if v_max is None else v_max
    return ControllerConfig(name, dict(gains), inertia=plant.joint_inertia(joint),
                            k_fuzzy=float(plant.peak_torque[joint]), v_max=float(v_max[joint]))


def load_tuned(path: str | Path = TUNED_PATH) -> dict:
    """The stored tuning (``tuned.json``): controllers → list of per-joint {gains, cost, …}."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no tuned gains; run `python -m fuzzyarm.friction.tuning`")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ParseError(exc.msg, str(path), exc.lineno, exc.colno) from None
    except UnicodeDecodeError as exc:
        raise ParseError(f"not UTF-8 text (byte {exc.start})", str(path), 1, 1) from None
    except (RecursionError, ValueError):  # nested too deeply, an integer of 5000 digits
        raise ParseError("not a tuning file (nested too deeply or a huge number)", str(path),
                         1, 1) from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    if not isinstance(data, dict) or not isinstance(data.get("controllers"), dict):
        raise InputError(f"{path}: not a tuning file (no 'controllers')")
    return data


def tuned_configs(name: str, tuned: dict | None = None,
                  nominal: JointPlant | None = None) -> list[ControllerConfig]:
    """Per-joint configs (joints 1–3) of a tuned controller (or variant). ``nominal``
    (default: the default plant) fixes the controller's model (inertia), so a perturbed plant
    does not retune it. Entries may name their base ``controller`` and fixed ``config``
    fields; each must give every tunable gain of its controller."""
    tuned = load_tuned() if tuned is None else tuned
    if name not in tuned["controllers"]:
        raise InputError(f"controller {name!r} not in the tuning file; valid: "
                         f"{', '.join(tuned['controllers'])}")
    entries = tuned["controllers"][name]
    if not isinstance(entries, list) or len(entries) != len(JOINTS):
        raise InputError(f"tuning of {name!r}: need one entry per joint 1-{len(JOINTS)}")
    nominal = JointPlant() if nominal is None else nominal
    configs = []
    for j, entry in enumerate(entries):
        base = entry.get("controller", name)
        missing = set(TUNABLE.get(base, ())) - set(entry.get("gains", {}))
        if missing:
            raise InputError(f"tuning of {name!r}, joint {j + 1}: missing gain "
                             f"{sorted(missing)[0]!r}")
        configs.append(replace(servo_config(base, j, nominal, entry["gains"]),
                               **entry.get("config", {})))
    return configs

