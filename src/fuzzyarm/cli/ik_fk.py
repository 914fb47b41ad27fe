"""``fuzzyarm ik fk``: the tip pose of a robot at given joint angles."""

from __future__ import annotations

import argparse

COMMAND = ("ik", "fk")
HELP = "print the tip pose (position, quaternion, roll-pitch-yaw) at joint angles --q"


def register(parser: argparse.ArgumentParser) -> None:
    from fuzzyarm.cli.ik_simulate import add_robot_options

    add_robot_options(parser, None)
    parser.add_argument("--q", required=True, metavar="Q1,...,QN",
                        help="joint angles [rad], one per joint")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def tip_pose(robot, q) -> dict:
    """The fields of ``ik fk``: position (robot unit), quaternion (w, x, y, z), rpy [rad],
    rotation matrix, task vector, and whether q lies within the joint limits."""
    import numpy as np

    from fuzzyarm.kinematics.rotations import quaternion_from_matrix, rpy_from_matrix

    T = robot.pose(np.asarray(q, dtype=float))
    return {"robot": robot.name, "unit": robot.unit, "tip": robot.tip,
            "q": [float(v) for v in q], "position": T[:3, 3].tolist(),
            "quaternion": quaternion_from_matrix(T[:3, :3]).tolist(),
            "rpy": rpy_from_matrix(T[:3, :3]).tolist(), "rotation": T[:3, :3].tolist(),
            "task": robot.fk(np.asarray(q, dtype=float)).tolist(),
            "within_limits": bool(robot.within_limits(q))}


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.cli.ik_simulate import _robot
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json

    robot = _robot(args.robot, args.tip)
    q = parse_vector(args.q, "q")
    if len(q) != robot.n:
        raise InputError(f"--q: robot {robot.name!r} has {robot.n} joints, got {len(q)} values")
    doc = tip_pose(robot, q)
    if args.json:
        print(dumps_json(doc))
        return 0
    fmt = ", ".join
    print(f"{robot.name} tip{f' {robot.tip}' if robot.tip else ''} at q = "
          f"[{fmt(f'{v:.6g}' for v in q)}] rad")
    print(f"  position   [{fmt(f'{v:.9f}' for v in doc['position'])}] {robot.unit}")
    print(f"  quaternion [{fmt(f'{v:.9f}' for v in doc['quaternion'])}] (w, x, y, z)")
    print(f"  rpy        [{fmt(f'{v:.9f}' for v in doc['rpy'])}] rad")
    if not doc["within_limits"]:
        print("  note: q lies outside the joint limits")
    return 0
