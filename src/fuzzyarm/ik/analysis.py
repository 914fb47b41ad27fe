"""Analysis of the FIKM combination (SPEC §4.5, §4.7.5): EQ 3-25, the p matrix, the JDN.

- ``ideal_mapping``: EQ 3-22 with an ideal element mapping dθ^F_ij = dx_i / c_ij, which is
  EQ 3-25: dθ_j = Σ_i c_ij·dx_i / (wcsum_j · wjsum_i).
- ``p_matrix``: the commanded displacement dx̂ = J·dθ = P·dx under the ideal mapping,
  p_ik = Σ_j c_ij·c_kj / (wcsum_j · wjsum_k) (EQ 3-26); p_ii ∈ [0, 1].
- ``effective_inverse`` / ``effective_jacobian`` / ``jdn``: the fuzzy scheme's effective
  inverse F (dθ = F·dx, EQ 3-37, secant form of SPEC §4.7.5), J_F = F⁺ (EQ 3-40) and the
  Jacobian difference norm ||J − J_F||_∞ (EQ 3-41/3-42).

All functions broadcast over leading axes: J (..., m, n), dx (..., m). Units: J and dx in the
robot's length unit (inches), dθ in radians.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.ik.fikm_weights import combination_weights


def _sums(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    w = np.abs(J)
    return w.sum(axis=-2), w.sum(axis=-1)  # wcsum (..., n), wjsum (..., m)


def _ideal_ratio(J: np.ndarray) -> np.ndarray:
    """c_ij / (wcsum_j · wjsum_i) (..., m, n) [1/in], 0 where a row or column is empty."""
    wc, wj = _sums(J)
    denom = wc[..., None, :] * wj[..., :, None]
    ratio = np.zeros(np.broadcast_shapes(J.shape, denom.shape))
    np.divide(J, denom, out=ratio, where=denom > 0)
    return ratio


def ideal_mapping(J: ArrayLike, dx: ArrayLike) -> np.ndarray:
    """EQ 3-25 joint step (..., n) [rad]; rows/columns without influence contribute 0."""
    ratio = _ideal_ratio(np.asarray(J, dtype=float))
    return np.einsum("...ij,...i->...j", ratio, np.asarray(dx, dtype=float))


def p_matrix(J: ArrayLike) -> np.ndarray:
    """EQ 3-26 matrix P (..., m, m): dx̂_i = Σ_k p_ik·dx_k under the ideal mapping."""
    J = np.asarray(J, dtype=float)
    wc, wj = _sums(J)
    g = np.zeros_like(J)
    np.divide(J, wc[..., None, :], out=g, where=wc[..., None, :] > 0)  # c_kj / wcsum_j
    inv_wj = np.zeros_like(wj)
    np.divide(1.0, wj, out=inv_wj, where=wj > 0)
    return np.einsum("...ij,...kj->...ik", J, g) * inv_wj[..., None, :]


def effective_inverse(J: ArrayLike, dx: ArrayLike, fm: Callable, l_max: float) -> np.ndarray:
    """Effective inverse F (..., n, m) of the fuzzy scheme at displacement ``dx``.

    F_ji = k_ij · FM(c_ij / l_max, dx_i / l_max) / dx_i (secant form, exact for this dx; k_ij
    the EQ 3-22 coefficients), and c_ij / (wcsum_j · wjsum_i) where dx_i = 0.
    ``fm(c_norm, dx_norm)`` is the element mapping (e.g. ``FIKM.element_mapping``), radians.
    """
    J = np.asarray(J, dtype=float)
    dx = np.broadcast_to(np.asarray(dx, dtype=float)[..., :, None], J.shape)
    k = combination_weights(J)
    fmv = np.asarray(fm(J / l_max, dx / l_max), dtype=float)
    secant = np.zeros_like(J)
    np.divide(k * fmv, dx, out=secant, where=dx != 0)
    F = np.where(dx != 0, secant, _ideal_ratio(J))
    return np.swapaxes(F, -1, -2)


def effective_jacobian(F: ArrayLike) -> np.ndarray:
    """J_F = F⁺ (..., m, n) (EQ 3-40; Moore–Penrose, so rank-deficient F is handled)."""
    return np.linalg.pinv(np.asarray(F, dtype=float))


def jdn(J: ArrayLike, J_F: ArrayLike) -> np.ndarray:
    """Jacobian difference norm ||J − J_F||_∞ = max_i Σ_j |·| (EQ 3-42), shape (...)."""
    return np.abs(np.asarray(J, float) - np.asarray(J_F, float)).sum(axis=-1).max(axis=-1)
