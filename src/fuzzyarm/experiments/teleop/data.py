"""The teleoperation study's fixed inputs: the operator's scripted moves, the criteria of
"works", the stretch and rate cases, and the claims (id → the report's statement, what its
verdict depends on). Inches, radians, seconds.
"""

from __future__ import annotations

MOVE_TIME, REST_TIME = 3.0, 2.0
"""s per scripted move and per rest after it."""
PLANAR_MOVES = ((10.0, 0, 0, 0, 0), (0, 0, 15.0, 0, 0), (-20.0, 0, 0, 0, 0), (0, 0, -15.0, 0, 0))
"""3-link example: moves (dx, dy, dz [in], dα, dγ [rad]) of the operator; x is radial."""
SPATIAL_EXAMPLES = {
    1: ((10.0, 0, 0, 0, 0), (0, 10.0, 0, 0, 0), (0, 0, 10.0, 0, 0), (-10.0, -10.0, -10.0, 0, 0)),
    2: ((6.0, 6.0, 0, 0.3, 0), (0, 0, -8.0, 0, 0.4), (-6.0, -6.0, 8.0, -0.3, -0.4)),
}
"""7-DOF Examples 1 (position along x, y, z, then back) and 2 (position with α and γ)."""
REST_TOL = {"kinematic": 0.1, "mujoco": 0.5}
"""in: settled position error (kinematic: 5× the bird's noise; dynamic: the servos' static
error against friction and the GC residual is up to about 0.3 in)."""
ORIENTATION_TOL = 0.01
"""rad: settled orientation error (6-D)."""
MAX_ERROR_SHARE = 0.25
SETTLE_LIMIT = 1.0
"""s after the target stops."""
STRETCH_NEAR = 0.99
"""Reach fraction of the 'close to stretched-out' stream."""
STRETCH_FRACTIONS = (0.90, 0.97, 1.00, 1.05)
RATES = (15.0, 30.0, 60.0, 120.0, 240.0)
REALTIME_RATES = (40.0, 250.0, 1000.0, 2000.0, 4000.0)
SEEDED_STREAMS, SEEDED_STREAMS_QUICK = 10, 3
"""Seeded brisk 6-D operator streams (:mod:`.streams`) the 7-DOF claim is judged on too."""
SEEDED_SHARE = 0.8
"""Share of the seeded streams that must work for the 7-DOF claim to hold on them."""
RESAMPLE = 100.0
"""Hz: the tip is resampled at this rate before differentiating (rate-independent roughness)."""


RATE_VARIANTS = {"commanded": ("commanded", False), "measured": ("measured", False),
                 "commanded, filter per second": ("commanded", True)}
"""Feedback of the rate runs, and whether the dx filter keeps its 15-Hz time constant."""


NOT_RUN = "not run: the dynamic arm needs MuJoCo (pip install 'fuzzyarm[sim]')"


_ARM = "Depends on the simulated arm and the reconstructed FIKM parameters."
#: every claim of the study by id, in reading order: (the report's statement, what it depends on)
CLAIMS: dict[str, tuple[str, str]] = {
    "teleop.planar.works_30hz": (
        "3-link teleoperation (joints 2-4, vertical plane) works at 30 Hz (§6.3)", _ARM),
    "teleop.spatial.works_15hz": (
        "7-DOF teleoperation in 6-D works at 15 Hz (§6.4)",
        "The FIKM's 6-row EQ 3-22 weighting has a small per-cycle gain under the "
        "reconstruction (λ_min 0.04–0.13): at 15 Hz it lags a moving operator "
        "(docs/teleop.md)."),
    "teleop.spatial.works_15hz.seeded": (
        "7-DOF teleoperation in 6-D works at 15 Hz (§6.4), judged on seeded brisk 6-D "
        "operator streams as well",
        "The streams are the project's (random reachable poses near home, 10–30-in moves in "
        "3 s); the report shows two examples. Also measured: the default session (40 Hz, "
        "8 IK steps per cycle) against the tracking figures ≤ 10 % of the largest move and "
        "≤ 0.05 in after a 2-s rest."),
    "teleop.axes.x_better": (
        "x-direction tracking is significantly better than y and z, from the GC (§6.5)",
        "x is the FIKM's slow direction on the SM²; the simulated arm's own share of the "
        "error is nearly equal in x, y and z (docs/teleop.md)."),
    "teleop.stretched.smoother": (
        "Near the stretched-out pose FIKM moves much more smoothly than conventional IK "
        "(§6.5)", _ARM),
    "teleop.full_stretch.oscillates": (
        "Stretching the arm completely excites tip oscillations (flexible booms, §6.5)",
        "Depends on the servo gains (the friction study's tuning under the rest-stiffness "
        "cap) and the boom stiffness, which the report does not give."),
    "teleop.rates.low_not_worse": (
        "Low control rates are not a disadvantage: on the dynamic arm higher loop rates are "
        "less smooth (§6.5)", _ARM),
    "teleop.realtime.15_30hz": (
        "The 7-DOF loop runs in real time at least at the report's 15 and 30 Hz (§6.3-6.4)",
        _ARM),
}
