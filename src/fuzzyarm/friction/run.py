"""Run one tuned controller on either plant (the ``fuzzyarm friction run`` back end)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from fuzzyarm.friction.controllers import ControllerConfig
from fuzzyarm.friction.experiment import DIRECTIONS, run_arm_direction, run_experiment
from fuzzyarm.plants.gains import load_tuned, tuned_configs
from fuzzyarm.plants.joint import JointPlant


def run_controller(name: str, duration: float = 5.0, plant: str = "joint",
                   friction_scale: float = 1.0, payload: float | None = None,
                   tuned_path: str | Path | None = None, keep_log: bool = False,
                   flexible: bool = False, driven: int = 3, hold: float = 15.0,
                   friction_model: str | None = None, sensor: str = "motor",
                   params: str = "default", fcl: Mapping[int, str] | None = None,
                   symmetric: bool = False) -> list[dict]:
    """Both directions of the standard experiment with the tuned controller ``name``; each
    row also carries the controller's ``rest_stiffness`` [N·m/rad] and ``stiffness_ratio``
    (to its limit, :func:`fuzzyarm.friction.tuning.with_stiffness`).

    plant: "joint" (single-joint plants) or "mujoco" (the SM² arm; ``flexible`` and
    ``driven`` = 3 or 7 apply there); friction_scale multiplies every friction level,
    payload [kg] replaces the nominal one, friction_model (default: LuGre) and sensor
    ("motor" or "link" side encoder, joint plant) change the plant, with the controllers
    left as tuned; hold [s]: the runs' end (≥ 15 s, the report's protocol; longer holds let
    slow hunting show); params: the parameter set whose committed tuning is used
    (:mod:`fuzzyarm.friction.params`; ``tuned_path`` overrides its file); fcl: joint
    (1–3) → FCL file or shipped controller name replacing that joint's membership functions
    (SPEC §3.3: each joint has its own set); symmetric: Figure 9's breakpoints at ±0.0026 rad
    (every joint's FLC). Both need a fuzzy controller; a bad joint, file or FLC raises
    InputError/DefinitionError/ParseError before any simulation.
    """
    from dataclasses import replace

    from fuzzyarm.friction.models import sm2_friction
    from fuzzyarm.friction.params import param_set
    from fuzzyarm.friction.tuning import with_stiffness

    nominal = JointPlant()
    changes = {"friction_scale": float(friction_scale), "sensor": sensor}
    if payload is not None:
        changes["payload"] = float(payload)
    if friction_model is not None:
        changes["friction"] = replace(nominal.friction, params=sm2_friction(friction_model))
    joint_plant = nominal.with_(**changes)
    tuned = load_tuned(param_set(params).tuned if tuned_path is None else tuned_path)
    configs = with_fcl(tuned_configs(name, tuned=tuned), fcl or {}, symmetric)
    if plant == "mujoco":
        from fuzzyarm.plants.mujoco_arm import ArmConfig, MujocoArm

        arm = MujocoArm(ArmConfig(joint=joint_plant, flexible=flexible, driven=driven))
        rows = [row for d in DIRECTIONS
                for row in run_arm_direction(arm, configs, d, duration, keep_log, hold)]
    else:
        rows = run_experiment(joint_plant, configs, duration, keep_log, hold)
    return [with_stiffness([r], configs[r["joint"] - 1], nominal, r["joint"] - 1)[0]
            for r in rows]


def with_fcl(configs: Sequence[ControllerConfig], fcl: Mapping[int, str],
             symmetric: bool = False) -> list[ControllerConfig]:
    """``configs`` (joints 1–3) with the FLC files of ``fcl`` (joint 1–3 → file or shipped
    name) and Figure 9's breakpoints made symmetric if ``symmetric``; every FLC is compiled
    here, so a bad file fails now (InputError, DefinitionError or ParseError)."""
    from dataclasses import replace

    from fuzzyarm.friction.controllers import FLC_INPUTS
    from fuzzyarm.infra.errors import InputError

    name = configs[0].name
    if (fcl or symmetric) and name not in FLC_INPUTS:
        option = "`fcl`" if fcl else "`symmetric`"
        raise InputError(f"{option}: controller {name} has no fuzzy part; use one of "
                         f"{', '.join(FLC_INPUTS)}")
    for joint in fcl:
        if joint not in (1, 2, 3):
            raise InputError(f"`fcl` {joint}=…: joint must be 1, 2 or 3 (the compensated "
                             "joints)")
    out = [replace(c, fcl=fcl.get(j + 1, c.fcl), symmetric=symmetric)
           for j, c in enumerate(configs)]
    for c in out:
        c.tables()
    return out
