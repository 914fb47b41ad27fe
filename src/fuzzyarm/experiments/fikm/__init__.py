"""The report's FIKM simulation study (SPEC §5.6, §4.7), re-run on the reconstruction, and
the recovery of the FIKM's lost parameters from the report's legible results.

``data`` (benchmarks, tolerances, the claims) ← ``runs`` (the simulations) ← ``verdicts``
(:class:`~fuzzyarm.experiments.results.Claim` per claim) ← ``document`` (tables) ←
``recovery`` (the parameter search) ← ``study`` (``run``, ``run_all``).
"""
