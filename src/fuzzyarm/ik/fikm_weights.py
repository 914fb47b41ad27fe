"""Combination of the per-element fuzzy results: the row/column weighting of EQ 3-11 … 3-22.

Every Jacobian element c_ij gives a fuzzy joint step dθ^F_ij = FM(c_ij, dx_i) (rad). The steps
are combined with weights w_ij = |c_ij| (EQ 3-12):

    dθ_j = Σ_i  w_ij² / (wcsum_j · wjsum_i) · dθ^F_ij                          (EQ 3-22)

with the row sums wjsum_i = Σ_j w_ij (EQ 3-13) and column sums wcsum_j = Σ_i w_ij (EQ 3-14).
Numerical guards (SPEC §4.4): a term with w_ij = 0 is skipped, a column with wcsum_j = 0 gives
dθ_j = 0, a row with wjsum_i = 0 is dropped. The coefficients are invariant to a uniform scaling
of c, so raw (inch) or normalised Jacobians give the same weights.
"""

from __future__ import annotations

import numpy as np


def combination_weights(J: np.ndarray) -> np.ndarray:
    """EQ 3-22 coefficients k_ij = w_ij² / (wcsum_j · wjsum_i) of a (..., m, n) Jacobian.

    Guarded: 0 wherever w_ij = 0 (so empty rows and columns contribute nothing). Each row of
    coefficients lies in [0, 1] and each column sums to at most 1.
    """
    w = np.abs(np.asarray(J, dtype=float))
    col = w.sum(axis=-2, keepdims=True)
    row = w.sum(axis=-1, keepdims=True)
    denom = col * row
    out = np.zeros_like(w)
    np.divide(w * w, denom, out=out, where=w > 0.0)
    return out


def combine(J: np.ndarray, dtheta_f: np.ndarray) -> np.ndarray:
    """Combine per-element joint steps ``dtheta_f`` (..., m, n) [rad] into dθ (..., n) [rad]."""
    return np.sum(combination_weights(J) * np.asarray(dtheta_f, dtype=float), axis=-2)
