"""EQ 3-22 = EQ 3-25 under an ideal mapping, the p matrix (EQ 3-26) and the JDN (§4.5, §4.7.5)."""

import numpy as np
import pytest

from fuzzyarm.ik.analysis import effective_inverse, effective_jacobian, ideal_mapping, jdn, p_matrix
from fuzzyarm.ik.fikm_weights import combination_weights, combine


def _random_jacobians(rng, count, m, n, zero_fraction=0.2):
    J = rng.normal(scale=30.0, size=(count, m, n))
    J[rng.random(J.shape) < zero_fraction] = 0.0
    return J


def _ideal_fm(J, dx):
    """dθ^F_ij = dx_i / c_ij exactly (0 where c_ij = 0, which EQ 3-22 skips anyway)."""
    out = np.zeros(np.broadcast_shapes(J.shape, dx.shape))
    np.divide(np.broadcast_to(dx, out.shape), J, out=out, where=J != 0)
    return out


@pytest.mark.parametrize(("m", "n"), [(2, 2), (2, 3), (2, 7), (6, 7), (3, 2)])
def test_eq_3_22_with_ideal_mapping_equals_eq_3_25(m, n):
    rng = np.random.default_rng(m * 10 + n)
    J = _random_jacobians(rng, 200, m, n)
    dx = rng.normal(size=(200, m))
    via_22 = combine(J, _ideal_fm(J, dx[..., :, None]))
    np.testing.assert_allclose(via_22, ideal_mapping(J, dx), rtol=1e-12, atol=1e-15)


def test_weight_invariants_row_and_column_sums():
    rng = np.random.default_rng(1)
    J = _random_jacobians(rng, 500, 2, 4)
    w = np.abs(J)
    wj, wc = w.sum(-1, keepdims=True), w.sum(-2, keepdims=True)
    a = np.divide(w, wj, out=np.zeros_like(w), where=wj > 0)  # EQ 3-21, Σ_j a_ij = 1
    b = np.divide(w, wc, out=np.zeros_like(w), where=wc > 0)  # EQ 3-20, Σ_i b_ij = 1
    np.testing.assert_allclose(a.sum(-1)[wj[..., 0] > 0], 1.0)
    np.testing.assert_allclose(b.sum(-2)[wc[..., 0, :] > 0], 1.0)
    k = combination_weights(J)
    np.testing.assert_allclose(k, a * b)
    assert np.all((k >= 0) & (k <= 1))
    assert np.all(k.sum(-2) <= 1 + 1e-12)
    # invariant to the l_max normalisation (any uniform scaling of c)
    np.testing.assert_allclose(combination_weights(J / 38.23), k)


def test_guards_empty_row_and_column_contribute_nothing():
    J = np.array([[10.0, 0.0, 5.0], [0.0, 0.0, 0.0]])
    k = combination_weights(J)
    assert np.all(np.isfinite(k))
    assert np.all(k[1] == 0) and np.all(k[:, 1] == 0)
    dq = ideal_mapping(J, np.array([1.0, 3.0]))
    assert dq[1] == 0.0 and np.all(np.isfinite(dq))
    assert np.all(combination_weights(np.zeros((2, 2))) == 0)


def test_p_matrix_maps_desired_to_commanded_displacement():
    rng = np.random.default_rng(2)
    J = _random_jacobians(rng, 300, 2, 3)
    dx = rng.normal(size=(300, 2))
    commanded = np.einsum("...ij,...j->...i", J, ideal_mapping(J, dx))
    np.testing.assert_allclose(commanded, np.einsum("...ik,...k->...i", p_matrix(J), dx),
                               atol=1e-12)


@pytest.mark.parametrize("n", [2, 3, 5, 7])
def test_p11_in_unit_interval_on_random_jacobians(n):
    rng = np.random.default_rng(n)
    P = p_matrix(_random_jacobians(rng, 2000, 2, n, zero_fraction=0.1))
    diag = np.diagonal(P, axis1=-2, axis2=-1)
    assert np.all((diag >= -1e-12) & (diag <= 1 + 1e-12))
    assert diag.min() < 0.6 < diag.max()  # the interval is actually explored


def test_p11_is_one_when_the_second_row_is_zero():
    J = np.array([[3.0, -2.0, 7.0], [0.0, 0.0, 0.0]])
    assert p_matrix(J)[0, 0] == pytest.approx(1.0)
    dominated = np.array([[100.0, -80.0], [1e-6, 1e-6]])
    assert p_matrix(dominated)[0, 0] == pytest.approx(1.0, abs=1e-6)


def test_effective_inverse_reproduces_the_mapping_and_inverts_to_j():
    rng = np.random.default_rng(3)
    J = _random_jacobians(rng, 50, 2, 3, zero_fraction=0.0)
    dx = rng.normal(size=(50, 2))
    fm = lambda c, d: _ideal_fm(c, d)  # noqa: E731  (normalisation cancels in d/c)
    F = effective_inverse(J, dx, fm, l_max=40.0)
    assert F.shape == (50, 3, 2)
    np.testing.assert_allclose(np.einsum("...ji,...i->...j", F, dx), ideal_mapping(J, dx),
                               atol=1e-12)
    JF = effective_jacobian(F)
    np.testing.assert_allclose(JF @ F, np.broadcast_to(np.eye(2), (50, 2, 2)), atol=1e-9)
    # dx_i = 0 falls back to the EQ 3-25 form, which the ideal mapping equals
    F0 = effective_inverse(J, np.zeros((50, 2)), fm, l_max=40.0)
    np.testing.assert_allclose(F0, F, atol=1e-12)


def test_jdn_is_the_infinity_norm_of_the_difference():
    J = np.array([[1.0, -2.0], [3.0, 4.0]])
    assert jdn(J, J) == 0.0
    assert jdn(J, np.zeros((2, 2))) == pytest.approx(7.0)
    assert jdn(np.stack([J, 2 * J]), 0 * J).tolist() == [7.0, 14.0]
