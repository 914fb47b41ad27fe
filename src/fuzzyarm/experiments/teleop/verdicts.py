"""The teleoperation study's verdicts: one :class:`~fuzzyarm.experiments.results.Claim` per
§6.3–6.5 statement the sessions in hand can judge (the dynamic arm's when it was run).

"Works" (the report's "satisfactory") is judged by two operator-level criteria fixed in
:mod:`.data`: the largest position error stays within ``MAX_ERROR_SHARE`` of the largest
move, and after every move the tip settles within ``SETTLE_LIMIT`` s of the target stopping.
Both must hold on the kinematic arm (the loop and the IK); on the dynamic arm the FIKM must
follow (the first criterion), since its rest error is the arm's own (DLS shows the same).
"""

from __future__ import annotations

import numpy as np

from fuzzyarm.experiments.results import Claim
from fuzzyarm.experiments.teleop.data import (
    CLAIMS,
    MAX_ERROR_SHARE,
    NOT_RUN,
    SEEDED_SHARE,
    SETTLE_LIMIT,
    STRETCH_NEAR,
)


def _verdict(claim_id: str, ok: bool | None, detail: str) -> Claim:
    """The verdict of the claim ``claim_id`` (:data:`~.data.CLAIMS`)."""
    statement, depends_on = CLAIMS[claim_id]
    return Claim(claim_id, statement, detail, bool(ok), depends_on)


def _works_detail(row: dict) -> str:
    settle = "never" if row["worst_settle"] is None else f"{row['worst_settle']:.2f} s"
    return (f"{row['arm']} arm: max error {row['max_error']:.2f} in "
            f"({row['max_error_share']:.0%} of a {row['largest_move']:.0f}-in move), rms "
            f"{row['rms_error']:.2f} in, slowest settling {settle}, rests up to "
            f"{row['worst_rest_error']:.2f} in off")


def _works_verdict(claim: str, rows: list[dict], faster: list[dict]) -> Claim:
    """The FIKM works when it meets both criteria on the kinematic arm (the loop and the IK)
    and follows the operator on the dynamic arm (max-error criterion); the dynamic arm's rest
    error belongs to the arm, shown by DLS on the same arm."""
    fikm = [r for r in rows if r["method"] == "fikm"]
    kin = [r for r in fikm if r["arm"] == "kinematic"]
    dyn = [r for r in fikm if r["arm"] == "mujoco"]
    ok = all(r["works"] for r in kin) and all(r["max_error_share"] <= MAX_ERROR_SHARE
                                              for r in dyn)
    parts = [f"Example {r['example']}, " + _works_detail(r) for r in kin + dyn]
    for r in rows:
        if r["method"] == "dls" and r["arm"] == "mujoco":
            parts.append(f"DLS on the dynamic arm, Example {r['example']}: max error "
                         f"{r['max_error_share']:.0%} of the move, rests up to "
                         f"{r['worst_rest_error']:.2f} in off (the arm's static error: GC "
                         f"residual against the servos)")
    parts += [f"FIKM at {r['rate']:g} Hz, Example {r['example']}, {r['arm']} arm: max error "
              f"{r['max_error_share']:.0%} ({'works' if r['works'] else 'no'})"
              for r in faster if r["method"] == "fikm"]
    if not dyn:
        parts.append(NOT_RUN)
    return _verdict(claim, ok, "; ".join(parts) + f" (criteria: max error ≤ "
                    f"{MAX_ERROR_SHARE:.0%} of the largest move; settled within "
                    f"{SETTLE_LIMIT:g} s on the kinematic arm)")


def _seeded_verdict(rows: list[dict]) -> Claim:
    """The 7-DOF claim on the seeded streams: the share that works at 15 Hz with one IK step
    per cycle (the report's configuration), beside the default session's tracking figures."""
    report = [r for r in rows if r["rate"] == 15.0 and r["ik_steps"] == 1]
    default = [r for r in rows if r["rate"] == 40.0]
    works = sum(r["works"] for r in report)
    share = works / len(report)
    detail = (f"{works} of {len(report)} seeded streams work at 15 Hz, one IK step per cycle "
              f"({share:.0%}; criterion ≥ {SEEDED_SHARE:.0%}); max error up to "
              f"{max(r['max_error_share'] for r in report):.0%} of the largest move")
    if default:
        meets = sum(r["meets"] for r in default)
        detail += (f"; the default session (40 Hz, {default[0]['ik_steps']} IK steps per "
                   f"cycle) meets ≤ 10 % of the largest move and ≤ 0.05 in after each rest on "
                   f"{meets} of {len(default)} (max error up to "
                   f"{max(r['max_error_share'] for r in default):.1%}, rests up to "
                   f"{max(r['worst_rest_error'] for r in default):.3f} in)")
    return _verdict("teleop.spatial.works_15hz.seeded", share >= SEEDED_SHARE, detail)


def spearman(x, y) -> float:
    """Spearman rank correlation of two sequences (no ties expected)."""
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


def verdicts(data: dict) -> list[Claim]:
    """One verdict per §6.3–6.5 statement the data can judge (the dynamic arm's when run)."""
    out = []
    for name, claim, rate in (
            ("planar", "teleop.planar.works_30hz", 30.0),
            ("spatial", "teleop.spatial.works_15hz", 15.0)):
        rows = [r for r in data.get(name, []) if r["rate"] == rate]
        if rows:
            out.append(_works_verdict(claim, rows, [r for r in data[name] if r["rate"] != rate]))
    seeded = data.get("seeded", [])
    if seeded:
        out.append(_seeded_verdict(seeded))
    spatial_rows = [r for r in data.get("spatial", []) if r["example"] == 1
                    and r["rate"] == 15.0]
    dyn = next((r for r in spatial_rows if r["arm"] == "mujoco" and r["method"] == "fikm"),
               None)
    kin = next((r for r in spatial_rows if r["arm"] == "kinematic" and r["method"] == "fikm"),
               None)
    claim = "teleop.axes.x_better"
    if dyn is None:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        ok = dyn["rms_x"] < min(dyn["rms_y"], dyn["rms_z"])
        added = {a: dyn[f"rms_{a}"] - kin[f"rms_{a}"] for a in "xyz"}
        dls = next((r for r in spatial_rows if r["arm"] == "mujoco" and r["method"] == "dls"),
                   None)
        detail = (f"FIKM on the dynamic arm, Example 1 (equal moves along x, y, z): rms x/y/z "
                  f"{dyn['rms_x']:.2f}/{dyn['rms_y']:.2f}/{dyn['rms_z']:.2f} in; the arm's "
                  f"share (dynamic − kinematic) {added['x']:+.2f}/{added['y']:+.2f}/"
                  f"{added['z']:+.2f} in")
        if dls is not None:
            detail += (f"; DLS on the dynamic arm {dls['rms_x']:.2f}/{dls['rms_y']:.2f}/"
                       f"{dls['rms_z']:.2f} in")
        out.append(_verdict(claim, ok, detail))
    st = data.get("stretched", {}).get("rows")
    if st:
        by = {r["method"]: r for r in st}
        f, p = by["fikm"], by["pinv"]
        ok = (f["peak_joint_speed"] < p["peak_joint_speed"]
              and f["rms_joint_jerk"] <= 0.5 * p["rms_joint_jerk"])
        detail = (f"noisy bird to {STRETCH_NEAR:.0%} of the reach, 30 Hz: peak joint speed "
                  f"FIKM {f['peak_joint_speed']:.2f} vs pinv {p['peak_joint_speed']:.2f} rad/s "
                  f"({p['limit_hits']} cycles at the limit), rms jerk {f['rms_joint_jerk']:.0f}"
                  f" vs {p['rms_joint_jerk']:.0f} rad/s³")
        if "dls" in by:
            d = by["dls"]
            detail += f"; DLS {d['peak_joint_speed']:.2f} rad/s, {d['rms_joint_jerk']:.0f} rad/s³"
        detail += (f"; the price: rms error {f['rms_error']:.2f} in vs {p['rms_error']:.2f} in "
                   f"(pinv)")
        out.append(_verdict("teleop.stretched.smoother", ok, detail))
    fs = data.get("full_stretch", {}).get("rows")
    claim = "teleop.full_stretch.oscillates"
    if not fs:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        by = {r["reach_fraction"]: r for r in fs}
        base = by[0.90]["deflection_rms"]
        full = max(r["deflection_rms"] for r in fs if r["reach_fraction"] >= 1.0)
        ok = full >= 2.0 * base
        detail = ("rms boom deflection at the tip in the hold: " + ", ".join(
            f"{r['reach_fraction']:.0%}: {r['deflection_rms'] * 1000:.1f} mil" for r in fs)
            + f" (×{full / base:.1f} at full stretch; criterion ×2); commanded joints chatter "
              f"{by[max(by)]['joint_ptp']:.3f} rad peak-to-peak against "
              f"{by[0.90]['joint_ptp']:.4f} at 90 %; leaving the stretch shakes the booms "
            + ", ".join(f"{r['return_deflection_ptp']:.2f}" for r in fs)
            + " in peak-to-peak")
        out.append(_verdict(claim, ok, detail))
    rr = data.get("rates")
    claim = "teleop.rates.low_not_worse"
    if not rr:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        corr = {}
        for variant in dict.fromkeys(r["variant"] for r in rr):
            sub = [r for r in rr if r["variant"] == variant]
            corr[variant] = spearman([r["rate"] for r in sub], [r["tip_accel_rms"] for r in sub])
        main = [r for r in rr if r["variant"] == "commanded"]
        span = (f"{min(r['rate'] for r in main):g}–{max(r['rate'] for r in main):g} Hz: tip "
                f"rms acceleration " + " → ".join(f"{r['tip_accel_rms']:.0f}" for r in main)
                + " in/s²")
        detail = (f"{span}; rank correlation with the rate: " + ", ".join(
            f"{k} {v:+.2f}" for k, v in corr.items()) + " (criterion ≥ +0.5 for the default "
            "commanded feedback)")
        out.append(_verdict(claim, corr["commanded"] >= 0.5, detail))
    rt = data.get("realtime")
    if rt:
        held = [r for r in rt if r["missed_deadlines"] == 0]
        best = max((r["rate"] for r in held), default=0.0)
        detail = (f"highest rate with zero missed deadlines in {rt[0]['seconds']:g}-s real-time "
                  f"runs: {best:g} Hz (×{best / 15:.0f} the report's 15 Hz, ×{best / 30:.0f} its "
                  f"30 Hz); " + ", ".join(
                      f"{r['rate']:g} Hz: p99 {r['compute_us_p99']:.0f} µs, "
                      f"{r['missed_deadlines']} missed" for r in rt))
        out.append(_verdict("teleop.realtime.15_30hz", best >= 30.0, detail))
    return out
