"""Seeded brisk 6-D operator streams for the SM² (issue #23, item 4), and the tracking figures
a default session must meet on them.

Waypoints are random reachable SM² poses near home (joint angles within ±``spread`` rad of the
home pose on β = 0, inside the joint limits less the margin, condition number below 8), kept
when the move to them is ``min_move`` … ``max_move`` in long; the scripted bird goes to each in
a straight line in the task space, position and both angles at once. Inches, radians.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

MAX_SHARE = 0.10
REST_ERROR = 0.05
"""in: position error at the end of a 2-s rest."""


@lru_cache(maxsize=1)
def _sm2():
    """(robot, task map, joint limits less the default margin) of the sm2."""
    from fuzzyarm.kinematics import preset
    from fuzzyarm.teleop import TaskMap
    from fuzzyarm.teleop.safety import joint_limits

    robot = preset("sm2")
    return robot, TaskMap(robot), joint_limits(robot, 0.05)


def brisk_moves(seed: int, count: int = 4, spread: float = 0.6, min_move: float = 10.0,
                max_move: float = 30.0):
    """``count`` 6-D moves (dx, dy, dz [in], dα, dγ [rad]) of one seeded operator stream,
    each ``min_move`` … ``max_move`` in long (3-s moves: 3–10 in/s on average)."""
    from fuzzyarm.teleop.safety import condition_number

    robot, tm, (lo, hi) = _sm2()
    rng = np.random.default_rng((seed, 23))
    c = robot.linear[1][:-1]  # β row: keep β = 0
    pose = tm.pose(robot.fk(robot.q_home))
    moves = []
    while len(moves) < count:
        q = robot.q_home + rng.uniform(-spread, spread, robot.n)
        q = q - c * (c @ q + robot.linear[1][-1]) / (c @ c)
        if np.any(q < lo) or np.any(q > hi):
            continue
        x, J = robot.fk_jacobian(q)
        if tm.clamp(x)[1] or condition_number(J, robot) >= 8.0:
            continue
        goal = tm.pose(x)
        move = goal - pose
        if not min_move <= np.linalg.norm(move[:3]) <= max_move:
            continue
        moves.append(tuple(float(v) for v in move))
        pose = goal
    return tuple(moves)
