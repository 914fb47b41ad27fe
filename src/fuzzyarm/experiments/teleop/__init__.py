"""The teleoperation study: the report's §6.3–6.5 observations re-run on the simulated SM².

``data`` (the report's statements, rates, tolerances) ← ``runs`` (the sessions) ←
``verdicts`` (:class:`~fuzzyarm.experiments.results.Claim` per claim) ← ``document`` (CSV and
Markdown) ← ``study`` (``run_all``).
"""
