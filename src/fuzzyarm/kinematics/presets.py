"""The report's robots, in inches and radians (SPEC §5.2, §6.3, §6.4, §6.6).

- ``planar2``: 2-link planar arm, l = (40, 40) in.
- ``planar3``: 3-link planar arm with the SM² dimensions (38.23, 38.23, 4.55) in.
- ``sm2-planar3``: the 3-link teleoperation model of SM² joints 2–4, with the fixed chain
  4–7 as one effective link l̃4 = 16.548 in at the offset θ̃4 = θ4 − δ, δ = 0.19645 rad.
- ``sm2``: the PROPOSED 7-DOF standard-DH model of SPEC §6.6, task [x, y, z, α, β, γ] with
  α = 3π/2 − (θ2+θ3+θ4+θ6), β = θ1 + θ5, γ = θ7 (SPEC §6.4).

Real arms, in metres and radians, with the 6-D pose task (position + rotation vector) and
the tip at the flange: ``panda`` (Franka Emika Panda), ``iiwa14`` (KUKA LBR iiwa 14 R820),
``gen3`` (Kinova Gen3 7-DOF). Their model files ship in ``data/arms`` and cite the source of
every number; ``arm(name, tip)`` picks another of a file's tip frames.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.kinematics.robot import Robot, from_dh, planar

SM2_L2 = 38.23
"""SM² link 2 (flexible boom) [in]."""
SM2_L3 = 38.23
"""SM² link 3 (flexible boom) [in]."""
SM2_L4 = 4.55
"""SM² link 4 proper [in]."""
SM2_L4_EFFECTIVE = 16.548
"""Effective link of the fixed chain 4–7 [in] (SPEC §6.3)."""
SM2_DELTA = 0.19645
"""Offset angle of the effective link [rad] (SPEC §6.3, EQ 3-43)."""
SM2_L5 = SM2_L4_EFFECTIVE * math.sin(SM2_DELTA)
"""Joint-5 offset derived from l̃4 and δ [in] (≈ 3.230)."""
SM2_L67 = SM2_L4_EFFECTIVE * math.cos(SM2_DELTA) - SM2_L4
"""l6 + l7 derived from l̃4 and δ [in] (≈ 11.680)."""


def sm2_arm(base_height: float = 0.0, q_min=None, q_max=None, q_home=None,
            joint_offsets=None, alpha_offset: float = 3 * math.pi / 2) -> Robot:
    """The SM² 7-DOF arm of SPEC §6.6 (standard DH, inches); unknowns are parameters.

    ``base_height`` is d_1 [in]; joint limits [rad] default to unlimited; ``joint_offsets``
    (7,) [rad] are added to the DH θ offsets (default 0); ``alpha_offset`` [rad] is the
    reconstructed constant of EQ 3-50, α = alpha_offset − (θ2+θ3+θ4+θ6). The split of
    l6 + l7 = 11.68 in is left out: both lie on the joint-7 roll axis, so it does not
    change the kinematics.
    """
    half = math.pi / 2
    table = np.array([
        (0.0, base_height, 0.0, half),   # 1 yaw, vertical axis
        (0.0, 0.0, SM2_L2, 0.0),         # 2 shoulder pitch
        (0.0, 0.0, SM2_L3, 0.0),         # 3 middle pitch
        (0.0, 0.0, SM2_L4, -half),       # 4 wrist pitch
        (0.0, -SM2_L5, 0.0, half),       # 5 yaw-type
        (half, 0.0, 0.0, half),          # 6 pitch
        (0.0, SM2_L67, 0.0, 0.0),        # 7 roll about the tool axis
    ])
    if joint_offsets is not None:
        offsets = np.asarray(joint_offsets, dtype=float).reshape(-1)
        if offsets.shape != (7,) or not np.all(np.isfinite(offsets)):
            raise DefinitionError(f"robot 'sm2': joint_offsets needs 7 finite angles [rad], "
                                  f"got {joint_offsets!r}")
        table[:, 0] += offsets
    if not math.isfinite(alpha_offset):
        raise DefinitionError(f"robot 'sm2': alpha_offset must be finite, got {alpha_offset!r}")
    linear = [
        [0, -1, -1, -1, 0, -1, 0, alpha_offset],     # α (EQ 3-50)
        [1, 0, 0, 0, 1, 0, 0, 0.0],                  # β (EQ 3-51)
        [0, 0, 0, 0, 0, 0, 1, 0.0],                  # γ (EQ 3-52)
    ]
    home = (0.0, 0.6, -1.4, 0.5, 0.0, 0.0, 0.0) if q_home is None else q_home
    return from_dh(table, "standard", name="sm2", cartesian=(0, 1, 2), linear=linear,
                   q_min=q_min, q_max=q_max, q_home=home, l_max=SM2_L2)


def _planar2() -> Robot:
    return planar((40.0, 40.0), name="planar2", q_home=(-2.0, 2.2), l_max=40.0)


def _planar3() -> Robot:
    return planar((SM2_L2, SM2_L3, SM2_L4), name="planar3", q_home=(-1.6, 2.4, 0.6),
                  l_max=SM2_L2)


def _sm2_planar3() -> Robot:
    return planar((SM2_L2, SM2_L3, SM2_L4_EFFECTIVE), (0.0, 0.0, -SM2_DELTA),
                  name="sm2-planar3", q_home=(0.6, -1.4, 0.5), l_max=SM2_L2)


ARMS = ("panda", "iiwa14", "gen3")
"""The real arms shipped as model files (``data/arms/NAME.yaml``)."""
_ARM_CACHE: dict[tuple[str, str | None], Robot] = {}


def arm(name: str, tip: str | None = None) -> Robot:
    """A shipped arm (``ARMS``) with its default tip, or the tip frame named ``tip`` (the
    file's ``tips``: e.g. panda ``hand_tcp``, iiwa14 ``link7``, gen3 ``bracelet``)."""
    if name not in ARMS:
        raise InputError(f"unknown arm {name!r}; valid: {', '.join(ARMS)}")
    key = (name, tip)
    if key not in _ARM_CACHE:  # Robot is immutable: one parse per process
        from fuzzyarm.infra.shipped import DATA
        from fuzzyarm.kinematics.description import load_robot

        _ARM_CACHE[key] = load_robot(DATA / "arms" / f"{name}.yaml", tip)
    return _ARM_CACHE[key]


PRESETS = {"planar2": _planar2, "planar3": _planar3, "sm2-planar3": _sm2_planar3,
           "sm2": sm2_arm, **{name: partial(arm, name) for name in ARMS}}
"""Preset name → constructor."""


def preset(name: str, tip: str | None = None) -> Robot:
    """One of the presets by name (see ``PRESETS``); ``tip`` applies to the arms only."""
    if tip is not None:
        if name not in ARMS:
            raise InputError(f"robot {name!r}: `tip` applies to URDF robots only, chain "
                             f"files and the arms ({', '.join(ARMS)})")
        return arm(name, tip)
    try:
        return PRESETS[name]()
    except KeyError:
        raise InputError(f"unknown robot preset {name!r}; valid: {', '.join(PRESETS)}") from None

