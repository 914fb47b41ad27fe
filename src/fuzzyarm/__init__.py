"""fuzzyarm: fuzzy-logic control of robot manipulators (after the CMU SM² report)."""

import sys

from fuzzyarm.infra import errors, shipped

__version__ = "0.1.0"

# The stable public paths of the exceptions and the shipped files (they live in infra/).
sys.modules.setdefault("fuzzyarm.errors", errors)
sys.modules.setdefault("fuzzyarm.shipped", shipped)
__all__ = ["__version__", "errors", "shipped"]
