"""Unit twists, screw axis point and pitch, Eq. B.3's exponential, and the (v, ω) ↔ (ω, v) swap."""

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg

from urdfkin.lie import screws, se3


def test_revolute_and_prismatic_unit_twists_pincher():
    """§10.5: ξ̄_3 = (1, 0, 0, 0, 10.5, 0) for the x axis through (0, 0, 10.5) (errata: six numbers)."""
    np.testing.assert_allclose(screws.revolute_twist([1, 0, 0], [0, 0, 10.5]), [1, 0, 0, 0, 10.5, 0])
    np.testing.assert_allclose(screws.revolute_twist([0, 0, 1], [0, 0, 0]), [0, 0, 1, 0, 0, 0])
    np.testing.assert_allclose(screws.revolute_twist([2, 0, 0], [5, 0, 21]), [1, 0, 0, 0, 21, 0])
    np.testing.assert_allclose(screws.prismatic_twist([0, 0, -3]), [0, 0, 0, 0, 0, -1])
    with pytest.raises(ValueError, match="non-zero"):
        screws.revolute_twist([0, 0, 0], [1, 2, 3])


def test_axis_point_and_pitch_of_general_twists():
    """App. B.3 with the errata: p = (ω × v)/‖ω‖², pitch = ωᵀv/‖ω‖²."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        w = rng.normal(size=3) * rng.uniform(0.1, 5)
        p0 = rng.normal(size=3)
        h = rng.normal()
        # a screw with axis through p0 along w and pitch h: v = p0 × w + h w (independent construction)
        v = np.cross(p0, w) + h * w
        xi = np.concatenate([w, v])
        p = screws.axis_point(xi)
        # p lies on the axis through p0 along w, and is the point closest to the origin
        assert np.linalg.norm(np.cross(p - p0, w)) < 1e-9
        assert abs(np.dot(p, w)) < 1e-9
        assert np.isclose(screws.pitch(xi), h)
    assert np.isinf(screws.pitch([0, 0, 0, 1, 0, 0]))
    assert np.all(np.isnan(screws.axis_point([0, 0, 0, 1, 0, 0])))


def test_exp_by_conjugation_equals_matrix_exponential():
    """Eq. B.3 (corrected) equals expm of the twist's hat matrix, for non-unit ω and non-zero pitch."""
    rng = np.random.default_rng(2)
    for _ in range(20):
        xi = np.concatenate([rng.normal(size=3) * 2, rng.normal(size=3)])
        t = rng.uniform(-2, 2)
        expected = scipy.linalg.expm(se3.hat(xi) * t)
        np.testing.assert_allclose(screws.exp_by_conjugation(xi, t), expected, atol=1e-10)
        np.testing.assert_allclose(se3.exp(xi * t), expected, atol=1e-10)


def test_helical_twist_translates_pitch_per_radian():
    xi = screws.helical_twist([0, 0, 1], [1, 0, 0], 0.25)
    T = se3.exp(xi * np.pi / 2)
    # rotates about the vertical axis through (1, 0, 0) by 90° and rises 0.25·π/2
    np.testing.assert_allclose(T[:3, 3], [1.0, -1.0, 0.25 * np.pi / 2], atol=1e-12)


def test_pinocchio_order_conversion():
    """Pinocchio's Motion stores (linear, angular); ours is (angular, linear)."""
    m = pin.Motion(np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0]))  # (v, ω)
    np.testing.assert_allclose(screws.pin_to_twist(m.vector), [4, 5, 6, 1, 2, 3])
    np.testing.assert_allclose(screws.twist_to_pin(screws.pin_to_twist(m.vector)), m.vector)
    J = np.arange(12.0).reshape(6, 2)
    Jo = screws.pin_jacobian_to_ours(J)
    np.testing.assert_allclose(Jo[:3], J[3:])
    np.testing.assert_allclose(Jo[3:], J[:3])
    # the adjoint agrees with Pinocchio's action matrix, up to the row/column order
    T = se3.exp(np.array([0.3, -0.5, 0.2, 1.0, 2.0, -1.0]))
    M = pin.SE3(T[:3, :3], T[:3, 3])
    P = np.array([[0, 1], [1, 0]])
    swap = np.kron(P, np.eye(3))
    np.testing.assert_allclose(swap @ M.action @ swap, se3.adjoint(T), atol=1e-12)


def test_helical_twist_broadcasts_and_refuses_nan_pitch():
    xi = screws.helical_twist([0, 0, 1], [0, 0, 0], [0.1, 0.2])
    assert xi.shape == (2, 6)
    np.testing.assert_allclose(xi[:, 5], [0.1, 0.2])
    with pytest.raises(ValueError, match="pitch"):
        screws.helical_twist([0, 0, 1], [0, 0, 0], np.nan)
