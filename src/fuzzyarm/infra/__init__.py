"""Infrastructure shared by every layer, knowing nothing of fuzzy logic or robots.

- :mod:`~fuzzyarm.infra.errors`: the project exceptions (what a user can cause);
- :mod:`~fuzzyarm.infra.optional`: imports of optional dependencies, one message format;
- :mod:`~fuzzyarm.infra.files`: atomic writes and result folders that complete or not at all;
- :mod:`~fuzzyarm.infra.tables`: CSV/Parquet tables of rows;
- :mod:`~fuzzyarm.infra.executor`: serial, process-pool and Dask executors for sweeps;
- :mod:`~fuzzyarm.infra.jitcache`: keeps numba's on-disk cache honest about inlined callees;
- :mod:`~fuzzyarm.infra.shipped`: files shipped inside the package (controllers, tables, gains).
"""
