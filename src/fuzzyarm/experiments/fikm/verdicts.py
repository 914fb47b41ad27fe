"""The FIKM study's verdicts: one :class:`~fuzzyarm.experiments.results.Claim` per claim of
SPEC §5.6.3 / §4.7 / §6 that the runs in hand can judge, each with its margin (how far the
verdict is from flipping; the parameter recovery's objective reads it).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

import numpy as np

from fuzzyarm.experiments.fikm.data import (
    CLAIMS,
    ORIENTATION_TOL,
    SETTLE_TOL,
    STEADY_TOL,
    STUDY_CLAIMS,
    T_END,
    T_END_LONG,
    T_SET,
    THRESHOLD_TOL,
    THRESHOLDS,
)
from fuzzyarm.experiments.fikm.runs import paired_rows
from fuzzyarm.experiments.results import Claim


def _share(flags: Iterable[bool]) -> tuple[int, int]:
    flags = list(flags)
    return sum(flags), len(flags)


def _verdict(claim_id: str, ok: bool, detail: str, margin: float) -> Claim:
    """The verdict of the claim ``claim_id`` (:data:`~.data.CLAIMS` or
    :data:`~.data.STUDY_CLAIMS`); ``margin``: how far it
    is from flipping, > 0 when it holds and < 0 when not (a share above its threshold, a log
    ratio to its bound, …; see :func:`verdicts`), for the parameter recovery's objective."""
    margin = float(margin) if math.isfinite(margin) else (1.0 if ok else -1.0)
    spec = CLAIMS.get(claim_id) or STUDY_CLAIMS[claim_id]
    return Claim(claim_id, spec.statement, detail, bool(ok), spec.depends_on, margin=margin)


def _log_margin(value: float, bound: float, below: bool = True) -> float:
    """log10(bound / value) when ``value`` must stay below ``bound`` (else the reverse);
    non-positive or non-finite values count as a decade on the wrong side."""
    if not (math.isfinite(value) and value > 0):
        return -1.0 if below else 1.0
    return math.log10(bound / value) if below else math.log10(value / bound)


def verdicts(data: dict) -> list[Claim]:
    """One verdict per report claim that the studies in ``data`` can judge (in the order of
    :data:`~.data.CLAIMS`)."""
    out = []
    t10 = data.get("tables_10_11") or []
    if t10:
        s31 = paired_rows(t10, 3, 1)
        big = sorted(s31, key=lambda p: -p[0]["integral_error"])[: max(1, len(s31) // 2)]
        k, n = _share(b["max_error"] < a["max_error"] and b["integral_error"]
                      < a["integral_error"] for a, b in s31)
        kb, nb = _share(b["integral_error"] < 0.5 * a["integral_error"] for a, b in big)
        out.append(_verdict(
            "fikm.schemes.s3_improves", k > n / 2 and kb > nb / 2,
            f"scheme 3 lowers max and integral error vs scheme 1 on {k}/{n} runs; halves the "
            f"integral error on {kb}/{nb} of the larger-error half",
            min(k / n - 0.5, kb / nb - 0.5)))
        s21 = paired_rows(t10, 1, 2)
        for key, word, claim in (
            ("max_error", "increases", "fikm.schemes.detection_raises_max"),
            ("integral_error", "decreases", "fikm.schemes.detection_lowers_integral"),
        ):
            # runs where detection never acted give identical errors: judged on the others
            acted = [(a, b) for a, b in s21 if not math.isclose(a[key], b[key], rel_tol=1e-6)]
            k, n = _share((b[key] > a[key]) == (word == "increases") for a, b in acted)
            out.append(_verdict(claim, n > 0 and k > n / 2,
                                f"scheme 2 {word} the {key.replace('_', ' ')} vs scheme 1 on "
                                f"{k}/{n} runs where detection changed the result "
                                f"({len(s21) - n} unchanged)", k / n - 0.5 if n else -0.5))
        s32 = paired_rows(t10, 2, 3)
        k, n = _share(b["max_error"] < a["max_error"] and b["integral_error"]
                      < a["integral_error"] for a, b in s32)
        out.append(_verdict(
            "fikm.schemes.filter_lowers_both", k > n / 2,
            f"scheme 3 < scheme 2 in both errors on {k}/{n} runs", k / n - 0.5))
        k, n = _share(a["integral_error"] > b["integral_error"] > c["integral_error"]
                      for (a, b), (_, c) in zip(paired_rows(t10, 1, 2), paired_rows(t10, 2, 3),
                                                strict=True))
        out.append(_verdict(
            "fikm.table11.ordering", k > n / 2, f"ordering holds on {k}/{n} runs",
            k / n - 0.5))
    ss = data.get("steady_state")
    if ss:
        bad = [f"{r['robot']} #{r['trajectory']}" for r in ss if not r["zero_steady_state"]]
        out.append(_verdict(
            "fikm.steady_state.zero", not bad,
            f"{len(ss) - len(bad)}/{len(ss)} scheme-3 runs below 1e-3 in"
            + (f"; not: {', '.join(bad)}" if bad else "")
            + f"; largest {max(r['final_error'] for r in ss):.2e} in",
            _log_margin(max(r["final_error"] for r in ss), STEADY_TOL)))
        settle = [r["settling_time"] for r in ss if r["settling_time"] is not None]
        med = float(np.median(settle)) if settle else math.inf
        out.append(_verdict(
            "fikm.steady_state.convergence_0.5s", 0.25 <= med <= 1.0,
            f"median settling time into {SETTLE_TOL} in: {med:.3f} s "
            f"(range {min(settle):.3f}–{max(settle):.3f} s)" if settle else "never settled",
            min(_log_margin(med, 0.25, below=False), _log_margin(med, 1.0))))
    t12 = data.get("tables_12_13")
    if t12:
        def rate_steps(scheme):
            table = {}
            for r in t12:
                if r["scheme"] == scheme:
                    table.setdefault((r["robot"], r["trajectory"]), {})[r["rate"]] = r
            steps = []
            for by_rate in table.values():
                rates = sorted(by_rate)
                steps += [(by_rate[a], by_rate[b]) for a, b in itertools.pairwise(rates)]
            return steps
        both = {s: [b["max_error"] < a["max_error"] and b["integral_error"] < a["integral_error"]
                    for a, b in rate_steps(s)] for s in (2, 3)}
        k3, n3 = _share(both[3])
        out.append(_verdict(
            "fikm.rates.s3_improves",
            k3 >= 0.75 * n3, f"both errors fall on {k3}/{n3} frequency increases (scheme 3)",
            k3 / n3 - 0.75 + 1e-9))
        rise = [not (b["max_error"] <= a["max_error"] and b["integral_error"]
                     <= a["integral_error"]) for a, b in rate_steps(2)]
        kr, nr = _share(rise)
        out.append(_verdict(
            "fikm.rates.s2_rises", kr > 0,
            f"max or integral error rises on {kr}/{nr} frequency increases (scheme 2)",
            kr / nr if kr else -0.5 / nr))
        k2, n2 = _share(both[2])
        out.append(_verdict(
            "fikm.rates.only_filtered_improves",
            k3 >= 0.75 * n3 and k3 / max(n3, 1) > k2 / max(n2, 1),
            f"both errors fall on {k3}/{n3} increases with the filter, {k2}/{n2} without",
            min(k3 / n3 - 0.75 + 1e-9, k3 / max(n3, 1) - k2 / max(n2, 1))))
    par = data.get("parity")
    if par:
        ratios = np.array([[p["max_ratio"], p["integral_ratio"]] for p in par])
        med = np.median(ratios, axis=0)
        out.append(_verdict(
            "fikm.parity.same_magnitude",
            bool(np.all((med > 0.5) & (med < 2.0))),
            f"median 3-link/2-link ratio: max error {med[0]:.2f}, integral {med[1]:.2f} "
            f"(range {ratios.min():.2f}–{ratios.max():.2f})",
            min(min(_log_margin(m, 0.5, below=False), _log_margin(m, 2.0)) for m in med)))
    s3 = [r for r in t10 if r["scheme"] == 3]
    sing = [r for r in s3 if r["name"] == "through stretched-out"]
    if sing:
        rest = float(np.median([r["max_error"] for r in s3 if r not in sing]))
        ok = all(r["status"] != "nan" and r["final_error"] < STEADY_TOL
                 and r["max_error"] > 3 * rest for r in sing)
        out.append(_verdict(
            "fikm.singularity.degrades_no_failure", ok,
            "singular pass max error " + ", ".join(f"{r['max_error']:.2f}" for r in sing)
            + f" in vs median {rest:.2f} in elsewhere; final errors "
            + ", ".join(f"{r['final_error']:.1e}" for r in sing),
            min((-1.0 if r["status"] == "nan" else
                 min(_log_margin(r["final_error"], STEADY_TOL),
                     _log_margin(r["max_error"], 3 * rest, below=False))) for r in sing)))
    aligned = data.get("aligned")
    if aligned:
        out.append(_verdict(
            "fikm.aligned.no_motion",
            aligned["dq_norm"] == 0.0 and aligned["dq_norm_dither"] > 0.0,
            f"|dq| = {aligned['dq_norm']:.1e} rad; with the dithering option "
            f"{aligned['dq_norm_dither']:.1e} rad",
            1.0 if aligned["dq_norm"] == 0.0 and aligned["dq_norm_dither"] > 0.0 else -1.0))
    base = data.get("baselines")
    if base:
        near = [r for r in base if r["name"] in ("through stretched-out", "unreachable target")]
        pairs = paired_rows(near, "fikm", "pinv", field="method")
        k, n = _share(a["peak_joint_speed"] < b["peak_joint_speed"] for a, b in pairs)
        out.append(_verdict(
            "fikm.baselines.smooth_near_stretch", n > 0 and k == n,
            f"FIKM peak joint speed below the pseudo-inverse's on {k}/{n} singular-pass and "
            "unreachable-target runs (rad/s: "
            + ", ".join(f"{a['peak_joint_speed']:.3g} vs {b['peak_joint_speed']:.3g}"
                        for a, b in pairs) + ")",
            min((_log_margin(a["peak_joint_speed"], b["peak_joint_speed"]) for a, b in pairs),
                default=-1.0)))
    comp = data.get("link_compensation")
    if comp:
        pairs = paired_rows(comp, False, True, field="compensate_links")
        change = np.array([b["integral_error"] / a["integral_error"] - 1 for a, b in pairs])
        worse = int(np.sum(change > 0))
        out.append(_verdict(
            "fikm.link_compensation.no_difference",
            bool(np.median(np.abs(change)) < 0.25 and worse > 0),
            f"median |Δ integral error| {np.median(np.abs(change)):.0%}; worse on "
            f"{worse}/{len(pairs)} 3-link runs",
            min(_log_margin(float(np.median(np.abs(change))), 0.25),
                worse / len(pairs) if worse else -0.5 / len(pairs))))
    sp = data.get("spatial")
    if sp:
        out.append(_spatial_verdict(sp))
    jd = data.get("jdn")
    if jd:
        s = jd["summary"]
        out.append(_verdict(
            "fikm.jdn.no_relation", s["r2"] < 0.25,
            f"R² = {s['r2']:.3f} (Pearson {s['pearson']:.2f}, Spearman {s['spearman']:.2f}) "
            f"over {s['cycles']} cycles", 0.25 - s["r2"]))
    return out


def _spatial_verdict(rows: list[dict]) -> Claim:
    """§6.4 verdict at 15 Hz, with the convergence mechanism measured by ``spatial``."""
    def span(values, fmt):
        values = [v for v in values if v is not None]
        lo, hi = min(values), max(values)
        return format(lo, fmt) if format(lo, fmt) == format(hi, fmt) else \
            f"{format(lo, fmt)}–{format(hi, fmt)}"

    s3 = {rate: [r for r in rows if r["method"] == "fikm" and r["scheme"] == 3
                 and r["rate"] == rate] for rate in (15.0, 40.0)}
    runs, fast = s3[15.0], s3[40.0]
    good = [r for r in runs if r["final_error"] < SETTLE_TOL
            and r["final_orientation_error"] < ORIENTATION_TOL]
    detail = (f"{len(good)}/{len(runs)} targets; final position errors "
              + ", ".join(f"{r['final_error']:.1e}" for r in runs) + " in")
    if runs:
        reached = [r["reached_after"] for r in runs]
        detail += (
            f". Mechanism (inherent in the reconstructed scheme): the EQ 3-22 mapping's per-cycle "
            f"gain on the 6×7 task has smallest eigenvalue λ_min = "
            f"{span([r['gain_min'] for r in runs], '.3f')} (largest "
            f"{span([r['gain_max'] for r in runs], '.2f')}), so near the target the error "
            f"shrinks by only ≈ ρ̄·λ_min per cycle: time constant 1/(f·λ_min) = "
            f"{span([1.0 / (r['rate'] * r['gain_min']) for r in runs], '.2f')} s at 15 Hz "
            f"against {T_END - T_SET:g} s ({runs[0]['cycles_after_t_set']} cycles) from t_set "
            f"to t_end; the oscillation detector, tripped by sign flips of small joint steps "
            f"as the fast modes ring, was on (ρ → S, VS) for "
            + ", ".join(str(r["detected_after_t_set"]) for r in runs)
            + f" of those cycles. Zero steady-state error still holds: held to "
            f"{T_END_LONG:g} s every target is reached "
            + (span(reached, ".1f") if None not in reached else "(not all)")
            + " s after t_set")
    if fast:
        detail += (f" (40 Hz: final ≤ {max(r['final_error'] for r in fast):.0e} in, reached "
                   f"{span([r['reached_after'] for r in fast], '.2f')} s after t_set)")
    margin = min((min(_log_margin(r["final_error"], SETTLE_TOL),
                      _log_margin(r["final_orientation_error"], ORIENTATION_TOL))
                  for r in runs), default=-1.0)
    return _verdict(
        "fikm.spatial.works_15hz", len(good) == len(runs) > 0, detail,
        margin)


def study_verdicts(data: dict) -> list[Claim]:
    """The verdicts of :data:`~.data.STUDY_CLAIMS` that ``data`` can judge (``thresholds``,
    ``p12`` rows): the claims outside the parameter recovery."""
    out = []
    rows = data.get("thresholds")
    if rows:
        out.append(_threshold_verdict(rows))
    p12 = data.get("p12")
    if p12:
        ok = all(abs(r["p12_mean"]) <= 3 * r["p12_se"] for r in p12)
        out.append(_verdict(
            "fikm.p12.average_zero", ok,
            "; ".join(f"{r['robot']}: mean p12 {r['p12_mean']:+.4f} ± {r['p12_se']:.4f} (SE, "
                      f"{r['samples']} uniform joint samples), spread σ {r['p12_std']:.3f}, "
                      f"mean |p12| {r['p12_abs_mean']:.3f}, 5–95 % {r['p12_p05']:+.2f} … "
                      f"{r['p12_p95']:+.2f}, positive in {r['p12_positive']:.1%}" for r in p12)
            + "; zero = |mean| ≤ 3 SE",
            min(1.0 - abs(r["p12_mean"]) / (3 * r["p12_se"]) for r in p12)))
    return out


def _threshold_verdict(rows: list[dict]) -> Claim:
    """Thresholds 3 and 5 against 4: the share of runs with both errors within
    ``THRESHOLD_TOL`` (holds at ≥ 3/4 of the runs)."""
    lo, mid, hi = THRESHOLDS
    table: dict = {}
    for r in rows:
        table.setdefault((r["robot"], r["trajectory"], r["scheme"]), {})[r["threshold"]] = r
    changes, within = [], []
    for by in table.values():
        if not set(THRESHOLDS) <= set(by):
            continue
        rel = [abs(by[t][k] / by[mid][k] - 1.0) if by[mid][k] > 0 else 0.0
               for t in (lo, hi) for k in ("max_error", "integral_error")]
        changes.append(max(rel))
        within.append(max(rel) <= THRESHOLD_TOL)
    k, n = _share(within)
    share = float(np.mean([r["mid_count_share"] for r in rows]))
    worst = max(rows, key=lambda r: r["mid_count_share"])
    return _verdict(
        "fikm.threshold.not_critical", n > 0 and k >= 0.75 * n,
        f"thresholds {lo} and {hi} keep max and integral error within "
        f"{THRESHOLD_TOL:.0%} of threshold {mid}'s on {k}/{n} scheme-2/3 runs (median largest "
        f"change {np.median(changes):.1%}, worst {max(changes):.1%}); flag counts 3–5 on "
        f"{share:.1%} of the cycles on average (up to {worst['mid_count_share']:.0%}, "
        f"{worst['robot']} #{worst['trajectory']} scheme {worst['scheme']})",
        k / n - 0.75 + 1e-9 if n else -1.0)
