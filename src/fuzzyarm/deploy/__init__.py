"""Code export of compiled controllers: C99 in double or in fixed point, with a test driver.

- :mod:`~fuzzyarm.deploy.table`: the table an export holds (exact multilinear or lookup);
- :mod:`~fuzzyarm.deploy.fixed`: Q-formats and the proven bound of the fixed-point form;
- :mod:`~fuzzyarm.deploy.c_code`, :mod:`~fuzzyarm.deploy.driver`: the C text;
- :mod:`~fuzzyarm.deploy.export`: ``export_controller`` → ``Export`` (files, bounds, write);
- :mod:`~fuzzyarm.deploy.verify`: compile with ``cc`` and compare with the engine.

Imports :mod:`fuzzyarm.fuzzy`; nothing in ``fuzzy/`` imports this package.
"""

from fuzzyarm.deploy.export import TARGETS, Export, export_controller
from fuzzyarm.deploy.verify import Verification, verify

__all__ = ["TARGETS", "Export", "Verification", "export_controller", "verify"]
