"""The friction study: the report's Tables 2–6 and §3 claims against the simulated joint
plant, and the map of unmeasured parameters.

``data`` (the report's numbers) ← ``runs`` (tuning, evaluation, sweeps) ← ``verdicts``
(:class:`~fuzzyarm.experiments.results.Claim` per claim) ← ``document`` (tables, discussion,
Markdown) ← ``map`` (the map) ← ``study`` (``run_set``, ``run_all``).
"""
