"""The one-link FIKM of Table 7 (SPEC §4.2) in closed loop: a 40-in link moves its tip's x to
a target with the shipped ``table7`` rule base alone.

Each cycle: c_x = −l·sin θ, dx = x_target − l·cos θ, dθ = FM(c_x / l, dx / l), θ ← θ + dθ.
Run: ``python examples/fikm_one_link.py [THETA0 [X_TARGET]]`` (rad, in; default 1.2 and 10).
"""

from __future__ import annotations

import math
import sys

from fuzzyarm.fuzzy import load
from fuzzyarm.infra import shipped

LINK = 40.0
"""Link length l [in]."""


def one_link(theta0: float, x_target: float, cycles: int = 10) -> list[tuple[float, ...]]:
    """(cycle, θ [rad], x [in], dx [in], dθ [rad]) per cycle of the one-link loop."""
    ctl = load(shipped.controller("table7"))
    theta, rows = theta0, []
    for k in range(cycles):
        x = LINK * math.cos(theta)
        dx = x_target - x
        dtheta = float(ctl.evaluate({"c": -math.sin(theta), "dx": dx / LINK})["dtheta"])
        rows.append((k, theta, x, dx, dtheta))
        theta += dtheta
    return rows


def main(argv: list[str]) -> None:
    theta0 = float(argv[0]) if argv else 1.2
    target = float(argv[1]) if len(argv) > 1 else 10.0
    print("cycle  theta [rad]   x [in]    dx [in]   dtheta [rad]")
    for k, theta, x, dx, dtheta in one_link(theta0, target):
        print(f"{k:5d}  {theta:11.5f}  {x:8.4f}  {dx:9.4f}  {dtheta:12.5f}")


if __name__ == "__main__":
    main(sys.argv[1:])
