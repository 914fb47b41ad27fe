"""6-D tracking of a moving operator against IK substeps (issue #23, item 4).

The operator is the scripted bird of the teleop study (3-s straight moves, 2-s rests, with its
noise, rate, drops and latency) on a seeded distribution of *brisk 6-D moves*: waypoints are
random reachable SM² poses near home (joint angles within ±``spread`` rad of the home pose on
β = 0, inside the joint limits less the margin, condition number below 8), kept when the move
to them is ``min_move`` … ``max_move`` in long, and the bird goes to each in a straight line in the
task space — position and both angles at once. :func:`measure` runs each stream at a loop rate
with N IK substeps per cycle (:class:`~fuzzyarm.teleop.substeps.SubstepSolver`) and judges the
issue's figures: max error ≤ ``MAX_SHARE`` of the largest move, and ≤ ``REST_ERROR`` in at the
end of every rest.
"""

from __future__ import annotations

from dataclasses import replace

from fuzzyarm.experiments.teleop.streams import MAX_SHARE, REST_ERROR, brisk_moves

__all__ = ["MAX_SHARE", "REST_ERROR", "brisk_moves", "measure", "run"]


def run(moves, method: str = "fikm", rate: float = 40.0, substeps: int = 1,
        arm: str = "kinematic") -> dict:
    """One scripted session of ``moves`` on the sm2; the study's tracking figures."""
    from fuzzyarm.experiments.teleop.runs import script, tracking
    from fuzzyarm.teleop import BirdConfig, SessionConfig, build_loop

    waypoints, windows, duration = script("sm2", moves)
    config = SessionConfig(robot="sm2", method=method, rate=rate, arm=arm, ik_substeps=substeps,
                           scheme=3 if method == "fikm" else None,
                           bird=replace(BirdConfig(), waypoints=waypoints))
    log = build_loop(config).run(duration)
    out = tracking(log, windows, arm)
    out["compute_us_p99"] = log.summary()["compute_us_p99"]
    out["meets"] = bool(out["max_error_share"] <= MAX_SHARE
                        and out["worst_rest_error"] <= REST_ERROR)
    return out


def measure(streams: int = 10, rates=(40.0, 15.0), substeps=(1, 2, 4, 8),
            method: str = "fikm") -> list[dict]:
    """Rows (stream, rate, substeps, figures) over Example 1 and ``streams`` seeded streams."""
    from fuzzyarm.experiments.teleop.data import SPATIAL_EXAMPLES

    cases = [("example1", SPATIAL_EXAMPLES[1])]
    cases += [(f"brisk{seed}", brisk_moves(seed)) for seed in range(streams)]
    rows = []
    for rate in rates:
        for n in substeps:
            for name, moves in cases:
                rows.append({"stream": name, "rate": rate, "substeps": n, "method": method,
                             **run(moves, method, rate, n)})
    return rows
