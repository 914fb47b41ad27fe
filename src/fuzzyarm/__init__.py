"""fuzzyarm: fuzzy-logic control of robot manipulators (after the CMU SM² report)."""

__version__ = "0.1.0"
