"""The FIKM study's fixed inputs: the benchmark set (``BENCHMARKS``: 8 trajectories per arm,
2-link and 3-link, 40 Hz, t_set 5 s, t_end 7 s), the baseline and SM² 7-DOF cases, the
tolerances, the one legible Table 11 column and the claims (id, the report's statement, which
half of the parameter recovery it belongs to, what it depends on). Units: inches, in·s,
seconds, radians.

Below everything else of the study: the runs, the verdicts, the documents and the parameter
recovery read it from here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

T_SET, T_END, RATE = 5.0, 7.0, 40.0
STEADY_TOL = 1e-3
"""Zero steady-state acceptance: final error below 1e-3 in at t_end (SPEC §4.7.4)."""
SETTLE_TOL = 0.01
"""Error band [in] for the settling time after t_set."""


@dataclass(frozen=True)
class Benchmark:
    """One benchmark run: robot preset, start joint angles q0 [rad], Cartesian target [in].

    ``via`` set → three-point trajectory (two quarter ellipses, SPEC §5.3), else a straight
    line with velocity profile. Both reach the target at t_set.
    """

    number: int
    name: str
    robot: str
    q0: tuple[float, ...]
    target: tuple[float, float]
    via: tuple[float, float] | None = None

    @property
    def label(self) -> str:
        return f"#{self.number} {self.name}"

    def trajectory(self, robot, t_set: float = T_SET):
        from fuzzyarm.sim import ellipse3, linear_profile

        x0 = robot.fk(np.asarray(self.q0, dtype=float))
        if self.via is None:
            return linear_profile(x0, self.target, t_set)
        return ellipse3(x0, self.via, self.target, t_set)


# Start tips (30,-20), (45,10), (77,-12), (15,-10), (60,-40), (-50,-30) in; the 3-link wrist
# link points 0.5 rad left of the radial direction. #7 is the report's legible Example 3,
# #8 passes the fully stretched-out singularity (via point on the reach circle).
_PATHS = (
    ("easy", (20.0, 45.0), None),
    ("short", (50.0, 25.0), None),
    ("stretched pass", (77.0, 12.0), None),
    ("near the base", (-10.0, 15.0), None),
    ("long diagonal", (-30.0, 60.0), None),
    ("sweep below", (50.0, -30.0), None),
    ("example 3 (3-point)", (30.0, 30.0), (60.0, 0.0)),
    ("through stretched-out", (30.0, 30.0), "reach"),
)
_Q0 = {
    "planar2": ((-1.6913, 2.2065), (-0.738, 1.9134), (-0.3826, 0.456), (-1.9315, 2.687),
                (-1.0358, 0.8957), (-3.3553, 1.5083), (-2.0, 2.2), (-2.0, 2.2)),
    "planar3": ((-1.7929, 2.274, -0.5691), (-0.8198, 1.9735, -0.435), (-0.4401, 0.512, 0.2735),
                (-2.1261, 2.7679, -0.7298), (-1.0905, 0.9409, 0.0615),
                (-3.4212, 1.5599, -0.2398), (-2.0, 2.2, 0.0), (-2.0, 2.2, 0.0)),
}
_REACH = {"planar2": 80.0, "planar3": 81.01}
BENCHMARKS: tuple[Benchmark, ...] = tuple(
    Benchmark(k + 1, name, robot, q0, target,
              (_REACH[robot], 0.0) if via == "reach" else via)
    for robot, starts in _Q0.items()
    for k, ((name, target, via), q0) in enumerate(zip(_PATHS, starts, strict=True))
)
ROBOTS = tuple(_Q0)


def benchmarks(robot: str | None = None, quick: bool = False) -> list[Benchmark]:
    """The fixed benchmark set (optionally one robot; ``quick``: #1, #3, #7, #8 only)."""
    keep = {1, 3, 7, 8} if quick else None
    return [b for b in BENCHMARKS
            if (robot is None or b.robot == robot) and (keep is None or b.number in keep)]


UNREACHABLE = {"planar2": (90.0, 10.0), "planar3": (90.0, 10.0)}
"""Targets beyond reach [in] (reach 80 and 81.01 in) for the baseline comparison."""
BASELINE_METHODS: dict[str, dict] = {
    "fikm": {"scheme": 3}, "pinv": {}, "dls": {}, "sdls": {}, "transpose": {},
}


SPATIAL_TARGETS: tuple[tuple[float, ...], ...] = (
    (0.3, 0.2, -0.3, 0.1, 0.0, 0.2, 0.0),
    (-0.4, -0.2, 0.4, -0.2, 0.1, -0.3, 0.5),
    (0.6, 0.35, -0.2, 0.3, -0.2, 0.4, -0.6),
    (0.0, -0.3, 0.6, 0.0, 0.0, 0.0, 0.0),
)
"""SM² 7-DOF targets as joint offsets [rad] from ``q_home``; the task target is f(q_home + offset)
(position and orientation α, β, γ), reached by a straight task-space line with profile."""


ORIENTATION_TOL = 1e-3
"""rad: orientation tolerance of a reached 6-D target (with ``SETTLE_TOL`` in for position)."""
T_END_LONG = 25.0
"""s: extended hold of the 15/40-Hz scheme-3 spatial runs, to time convergence past t_end."""


TABLE_11_COLUMN = (26.8828, 14.0296, 5.2561)
"""The one legible column of Table 11: integral error [in·s] of schemes 1, 2, 3 (SPEC §5.6.3;
very probably trajectory #6)."""


_RECONSTRUCTED = "Reconstructed FIKM parameters (SPEC §8 items 1–6)"


@dataclass(frozen=True)
class ClaimSpec:
    """One claim of the study: the report's ``statement``, the recovery ``half`` it belongs
    to ("fit": §5.6.3 and Table 11, fitted; "check": §4.3.1, §4.7, §6, only checked — fixed
    before any search was run) and what its verdict ``depends_on``."""

    statement: str
    half: str
    depends_on: str = "Depends on the reconstructed FIKM parameters (SPEC §8 items 1–6)."


#: every claim of the study by id, in verdict order (the recovery table's claim01… columns)
CLAIMS: dict[str, ClaimSpec] = {
    "fikm.schemes.s3_improves": ClaimSpec(
        "Scheme 3 improves results considerably for most trajectories, especially those with "
        "large error (§5.6.3)", "fit",
        f"{_RECONSTRUCTED}; no set within the recovery's bounds makes it hold (see the "
        "recovery section)."),
    "fikm.schemes.detection_raises_max": ClaimSpec(
        "Oscillation detection without the dx filter increases the maximum error (§5.6.3)",
        "fit"),
    "fikm.schemes.detection_lowers_integral": ClaimSpec(
        "Oscillation detection decreases the integral error for most trajectories (§5.6.3)",
        "fit"),
    "fikm.schemes.filter_lowers_both": ClaimSpec(
        "dx low-pass filtering decreases both maximum and integral error for most "
        "trajectories (§5.6.3)", "fit"),
    "fikm.table11.ordering": ClaimSpec(
        "Integral error ordering scheme 1 > 2 > 3 as in the legible Table 11 column "
        "(26.88, 14.03, 5.26 in·s)", "fit",
        f"{_RECONSTRUCTED}; the recovered report-fit set changes it (see the recovery "
        "section)."),
    "fikm.steady_state.zero": ClaimSpec(
        "Zero steady-state error (final error < 1e-3 in at t_end = 7 s, §4.7.4)", "check"),
    "fikm.steady_state.convergence_0.5s": ClaimSpec(
        "Convergence takes about 0.5 s after t_set at 40 Hz (§4.7.4)", "check",
        "The speed of convergence is set by the reconstructed ρ partition and filter (SPEC §8 "
        "items 3, 5); the report judged it from lost plots."),
    "fikm.rates.s3_improves": ClaimSpec(
        "Full scheme: errors decrease with higher f_c (40 → 60 → 80 Hz) (§5.6.3)", "fit"),
    "fikm.rates.s2_rises": ClaimSpec(
        "Oscillation detection alone: at higher frequencies errors rise for some trajectories "
        "(§5.6.3)", "fit"),
    "fikm.rates.only_filtered_improves": ClaimSpec(
        "Only the dx-filtered scheme improves both errors for almost every frequency "
        "increase (§5.6.3)", "fit"),
    "fikm.parity.same_magnitude": ClaimSpec(
        "2-link and 3-link errors are of the same magnitude (§5.6.3)", "fit"),
    "fikm.singularity.degrades_no_failure": ClaimSpec(
        "Near singular positions performance degrades (large errors locally) but there is "
        "no total failure (§4.7.1)", "check"),
    "fikm.aligned.no_motion": ClaimSpec(
        "All links aligned and dx along the links: no motion (§4.7.2)", "check"),
    "fikm.baselines.smooth_near_stretch": ClaimSpec(
        "Near the stretched-out position the FIKM moves much more smoothly than "
        "conventional IK (§6.5)", "check"),
    "fikm.link_compensation.no_difference": ClaimSpec(
        "Per-link compensation: no significant difference, sometimes worse (§4.3.1)",
        "check"),
    "fikm.spatial.works_15hz": ClaimSpec(
        "The 7-DOF robot in 6-D space works at 15 Hz (§6.4): scheme 3 reaches 6-D targets "
        "(final error < 0.01 in, < 1e-3 rad at t_end)", "check",
        "The EQ 3-22 weighting on 6 rows has a small per-cycle gain (λ_min 0.04–0.13 under "
        "the reconstruction): 30 cycles at 15 Hz are too few (docs/fikm.md, 'Why 6-D "
        "convergence is slow')."),
    "fikm.jdn.no_relation": ClaimSpec(
        "No significant relation between error and JDN that would predict the error "
        "(§4.7.5)", "check",
        "Depends on the reconstructed error partition and ρ cells (SPEC §8 items 3–4)."),
}


THRESHOLDS = (3, 4, 5)
"""Oscillation thresholds (set flags of the 10-entry ring) compared by the threshold study
(§4.6.2: "any value from 3 to 5 gives virtually the same results")."""
THRESHOLD_TOL = 0.10
"""Relative tolerance of "virtually the same": a run's max and integral error at threshold 3
and 5 within 10 % of threshold 4's."""
P12_SAMPLES = 20_000
"""Uniform joint-space samples (θ_j ∈ [−π, π)) of the p12 workspace average (§4.5)."""

#: claims the study judges besides :data:`CLAIMS`: not part of the parameter recovery (its
#: committed table has one column per entry of CLAIMS), judged with the SPEC reconstruction
STUDY_CLAIMS: dict[str, ClaimSpec] = {
    "fikm.threshold.not_critical": ClaimSpec(
        "The oscillation threshold is not critical: any value from 3 to 5 gives virtually "
        "the same results (§4.6.2)", "study",
        "Depends on the reconstructed ρ partition and Table 9 cells (SPEC §8 items 3-4); "
        "'virtually the same' is read as within 10 % (THRESHOLD_TOL)."),
    "fikm.p12.average_zero": ClaimSpec(
        "p12·dx2 may be positive or negative; over the whole workspace its average "
        "contribution is zero (§4.5, EQ 3-26)", "study",
        "Exact EQ 3-26 under the ideal mapping; 'the whole workspace' is read as joint angles "
        "uniform in [−π, π) (P12_SAMPLES samples)."),
}
