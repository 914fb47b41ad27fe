"""Figures and tables drawn from saved results (no physics here)."""
