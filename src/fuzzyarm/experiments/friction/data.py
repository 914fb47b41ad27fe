"""The friction study's report data: Tables 2–6 and the text's percentages (SPEC §3.6),
with a data-integrity check, and the controllers' display names. Values in degrees.

Below everything else of the study: the runs, the verdicts, the documents and the map of
unmeasured parameters read it from here.
"""

from __future__ import annotations

#: Tables 3/4 (Table 2 is the "fuzzy" row of Table 3): controller → joint → (N1→N2, N2→N1, avg)
REPORT_TABLES: dict[float, dict[str, dict[int, tuple[float, float, float]]]] = {
    5.0: {
        "pd": {1: (7.283, 4.574, 5.929), 2: (0.515, 0.077, 0.296), 3: (0.887, 0.332, 0.609)},
        "pid": {1: (0.120, 1.339, 0.730), 2: (0.046, 0.539, 0.293), 3: (0.314, 0.051, 0.183)},
        "fuzzy-e": {1: (0.034, 0.033, 0.034), 2: (0.076, 0.102, 0.089),
                    3: (0.217, 0.117, 0.167)},
    },
    10.0: {
        "pd": {1: (7.632, 5.268, 6.446), 2: (1.784, 1.615, 1.699), 3: (3.345, 3.021, 3.183)},
        "pid": {1: (0.496, 1.886, 1.191), 2: (0.501, 0.603, 0.552), 3: (3.264, 2.290, 2.777)},
        "fuzzy-e": {1: (0.014, 0.060, 0.037), 2: (0.289, 0.800, 0.545),
                    3: (1.348, 0.485, 0.917)},
    },
}
#: Tables 5/6: (numerator, denominator) → ratio of averages [%] for joints 1, 2, 3
REPORT_RATIOS: dict[float, dict[tuple[str, str], tuple[float, float, float]]] = {
    5.0: {("pid", "pd"): (12.31, 98.99, 30.05), ("fuzzy-e", "pd"): (0.57, 30.07, 27.42),
          ("fuzzy-e", "pid"): (4.66, 30.37, 91.26)},
    10.0: {("pid", "pd"): (18.48, 32.49, 87.24), ("fuzzy-e", "pd"): (0.57, 32.08, 28.81),
           ("fuzzy-e", "pid"): (3.11, 98.73, 33.02)},
}
#: the text's joint-1, 5-s percentages: (scheme, baseline) → {metric: change [%]}
REPORT_CHANGES: dict[tuple[str, str], dict[str, float]] = {
    ("fuzzy-evd", "fuzzy-e"): {"dynamic_error": -30.0, "max_error_deg": -40.0,
                               "steady_state_error_deg": 735.0},
    ("fuzzy-tune", "fuzzy-e"): {"dynamic_error": -21.0, "max_error_deg": -23.0,
                                "steady_state_error_deg": 410.0},
    ("fuzzy-tune", "pid"): {"dynamic_error": -55.0},
}
REPORT_VALUES = {"fuzzy-evd": 0.285, "fuzzy-tune": 0.17}  # joint-1 steady state [deg]
LIMIT_DEG = 0.5
#: cells SPEC §3.6 flags as averaged from unrounded data (kept as reported): table, ctl, joint
KNOWN_ROUNDING = {(10.0, "pd", 1): "6.446 vs computed 6.450 (report averaged unrounded data)"}
LABELS = {"pd": "PD", "pid": "PID", "fuzzy-e": "Fuzzy error-only (FFC)",
          "fuzzy-evd": "Fuzzy e + v_ref", "fuzzy-ev": "Fuzzy e + v", "fuzzy-ee": "Fuzzy e + ė",
          "fuzzy-tune": "Fuzzy-tuning PD", "pd-vref": "PD, τ0·sgn(v_ref)",
          "pid-vref": "PID, τ0·sgn(v_ref)", "fuzzy-e-fit": "Fuzzy e, fitted consequents",
          "fuzzy-pid": "Fuzzy e + PID", "fuzzy-e-alt": "Fuzzy e, singletons 0.5-1"}


#: why a claim may not reproduce: (regex on the claim, what it depends on); read by the


def label(name: str) -> str:
    """Short display name of a controller (without the "(FFC)" tag)."""
    return LABELS.get(name, name).split(" (")[0]


def integrity_check(tol_deg: float = 0.001, tol_pct: float = 0.01) -> list[str]:
    """SPEC §7 item 3: recompute averages and ratios of the stored report tables.

    Returns a list of problems (empty when consistent). Averages: |mean − avg| ≤ tol_deg plus
    half a unit of the last digit, except the cells of :data:`KNOWN_ROUNDING`; ratios:
    |100·num/den − ratio| ≤ tol_pct plus the rounding of the three-decimal averages.
    """
    problems = []
    for duration, table in REPORT_TABLES.items():
        for name, joints in table.items():
            for joint, (a, b, avg) in joints.items():
                if (duration, name, joint) in KNOWN_ROUNDING:
                    continue
                if abs((a + b) / 2 - avg) > tol_deg + 0.0005:
                    problems.append(f"{duration:g}-s {name} J{joint}: ({a}+{b})/2 != {avg}")
        for (num, den), ratios in REPORT_RATIOS[duration].items():
            for joint, ratio in zip((1, 2, 3), ratios, strict=True):
                n, d = table[num][joint][2], table[den][joint][2]
                rounding = 100 * 0.0005 * (1 / d + n / d**2)
                if abs(100 * n / d - ratio) > tol_pct + rounding:
                    problems.append(f"{duration:g}-s {num}/{den} J{joint}: "
                                    f"{100 * n / d:.2f} % != {ratio} %")
    return problems
