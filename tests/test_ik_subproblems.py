"""Paden–Kahan subproblems (urdfkin.ik.subproblems): random instances built from known angles, the
least-squares answers against a brute-force scan of the angle, and the degenerate cases (a point on the
axis, parallel axes, tangent circles)."""

import numpy as np
import pytest

from urdfkin.ik import subproblems as spm
from urdfkin.lie import so3

N = 500


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rot(k, t):
    """R(k, θ) from urdfkin.lie.so3.exp (an independent Rodrigues)."""
    return so3.exp(np.asarray(k) * np.asarray(t)[..., None])


def apply(k, t, p):
    return np.einsum("...ij,...j->...i", rot(k, t), p)


def angle_diff(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)


@pytest.fixture
def rng():
    return np.random.default_rng(12)


GRID = np.linspace(-np.pi, np.pi, 20001)


def brute_min(f):
    """Minimum of f(θ) (vectorised over θ) on a fine grid, refined by a golden search at its best point."""
    values = f(GRID)
    i = int(np.argmin(values))
    lo, hi = GRID[max(i - 1, 0)], GRID[min(i + 1, len(GRID) - 1)]
    g = (np.sqrt(5) - 1) / 2
    for _ in range(60):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if f(np.array(a)) < f(np.array(b)):
            hi = b
        else:
            lo = a
    return float(f(np.array(0.5 * (lo + hi))))


# ---------------------------------------------------------------- SP1
def test_sp1_recovers_the_angle(rng):
    k, p1 = unit(rng.normal(size=(N, 3))), rng.normal(size=(N, 3))
    t = rng.uniform(-np.pi, np.pi, N)
    s = spm.sp1(p1, apply(k, t, p1), k)
    assert s.theta.shape == (N,)
    assert np.all(s.exact) and not np.any(s.free)
    assert np.max(angle_diff(s.theta, t)) < 1e-9


def test_sp1_least_squares(rng):
    for _ in range(5):
        k, p1, p2 = unit(rng.normal(size=3)), rng.normal(size=3), rng.normal(size=3)
        s = spm.sp1(p1, p2, k)
        assert not s.exact
        ours = np.linalg.norm(apply(k, s.theta, p1) - p2)
        assert ours <= brute_min(lambda t: np.linalg.norm(apply(k, t, p1) - p2, axis=-1)) + 1e-12


def test_sp1_point_on_the_axis_is_free():
    k = np.array([0.0, 0.0, 1.0])
    s = spm.sp1([0, 0, 2.0], [0, 0, 2.0], k)
    assert s.free and s.exact and s.theta == 0.0
    s = spm.sp1([0, 0, 2.0], [1.0, 0, 2.0], k)
    assert s.free and not s.exact


# ---------------------------------------------------------------- SP4
def test_sp4_two_solutions_one_of_them_known(rng):
    k, h, p = unit(rng.normal(size=(N, 3))), rng.normal(size=(N, 3)), rng.normal(size=(N, 3))
    t = rng.uniform(-np.pi, np.pi, N)
    d = np.sum(h * apply(k, t, p), axis=1)
    s = spm.sp4(h, p, k, d)
    assert s.theta.shape == (N, 2) and np.all(s.count == 2) and np.all(s.exact)
    assert np.max(np.min(angle_diff(s.theta, t[:, None]), axis=1)) < 1e-7
    for j in range(2):  # both columns solve it
        assert np.max(np.abs(np.sum(h * apply(k, s.theta[:, j], p), axis=1) - d)) < 1e-12


def test_sp4_least_squares_and_tangent(rng):
    k, h, p = unit(rng.normal(size=3)), rng.normal(size=3), rng.normal(size=3)
    values = apply(k, GRID, p) @ h
    top = values.max() + 0.3  # beyond the reach of hᵀRp: no solution
    s = spm.sp4(h, p, k, top)
    assert s.count == 1 and not s.exact and np.isnan(s.theta[1])
    assert abs(h @ apply(k, s.theta[0], p) - top) <= brute_min(lambda t: np.abs(apply(k, t, p) @ h - top)) + 1e-12
    # tangent: d at the maximum exactly (max of x_s sin + x_c cos + const is r + const)
    kp = k @ p
    r = np.hypot(h @ np.cross(k, p), h @ p - (h @ k) * kp)
    s = spm.sp4(h, p, k, r + (h @ k) * kp)
    assert s.count == 1 and s.exact and np.isnan(s.theta[1])


def test_sp4_free_when_the_point_is_on_the_axis():
    k = np.array([0.0, 1.0, 0.0])
    s = spm.sp4([1.0, 2.0, 3.0], [0, 0.5, 0], k, 1.0)  # hᵀp = 1 for every θ
    assert s.free and s.exact and s.count == 1 and s.theta[0] == 0.0
    assert not spm.sp4([1.0, 2.0, 3.0], [0, 0.5, 0], k, 2.0).exact


# ---------------------------------------------------------------- SP3
def test_sp3_known_angle(rng):
    k, p1, p2 = unit(rng.normal(size=(N, 3))), rng.normal(size=(N, 3)), rng.normal(size=(N, 3))
    t = rng.uniform(-np.pi, np.pi, N)
    d = np.linalg.norm(apply(k, t, p1) - p2, axis=1)
    s = spm.sp3(p1, p2, k, d)
    assert np.all(s.count == 2) and np.all(s.exact)
    assert np.max(np.min(angle_diff(s.theta, t[:, None]), axis=1)) < 1e-7
    for j in range(2):
        assert np.max(np.abs(np.linalg.norm(apply(k, s.theta[:, j], p1) - p2, axis=1) - d)) < 1e-12


def test_sp3_least_squares_tangent_and_free(rng):
    k, p1, p2 = unit(rng.normal(size=3)), rng.normal(size=3), rng.normal(size=3)
    dist = np.linalg.norm(apply(k, GRID, p1) - p2, axis=-1)
    assert dist.min() > 0.05
    for d in (dist.max() + 0.5, dist.min() - 0.05):
        s = spm.sp3(p1, p2, k, d)
        assert s.count == 1 and not s.exact
        ours = abs(np.linalg.norm(apply(k, s.theta[0], p1) - p2) - d)
        assert ours <= brute_min(lambda t: np.abs(np.linalg.norm(apply(k, t, p1) - p2, axis=-1) - d)) + 1e-12
    # tangent: p1 and p2 perpendicular to k, d = ‖p1‖ + ‖p2‖ (p1 turned to point away from p2)
    k = np.array([0.0, 0.0, 1.0])
    s = spm.sp3([1.0, 0, 0], [0, 2.0, 0], k, 3.0)
    assert s.count == 1 and s.exact and angle_diff(s.theta[0], -np.pi / 2) < 1e-12
    s = spm.sp3([0, 0, 1.0], [0, 2.0, 0], k, np.sqrt(5.0))  # p1 on the axis: any θ
    assert s.free and s.exact


# ---------------------------------------------------------------- SP2
def test_sp2_known_angles(rng):
    k1, k2, p1 = unit(rng.normal(size=(N, 3))), unit(rng.normal(size=(N, 3))), rng.normal(size=(N, 3))
    t1, t2 = rng.uniform(-np.pi, np.pi, N), rng.uniform(-np.pi, np.pi, N)
    p2 = apply(k2, -t2, apply(k1, t1, p1))  # R(k1, t1) p1 = R(k2, t2) p2
    s = spm.sp2(p1, p2, k1, k2)
    assert s.theta1.shape == (N, 2) and np.all(s.count == 2) and np.all(s.exact)
    assert not np.any(s.free1 | s.free2)
    err = np.maximum(angle_diff(s.theta1, t1[:, None]), angle_diff(s.theta2, t2[:, None]))
    assert np.max(np.min(err, axis=1)) < 1e-7
    for j in range(2):  # both pairs solve it
        gap = apply(k1, s.theta1[:, j], p1) - apply(k2, s.theta2[:, j], p2)
        assert np.max(np.linalg.norm(gap, axis=1)) < 1e-12


def test_sp2_least_squares(rng):
    k1, k2 = np.array([0.0, 0.0, 1.0]), unit(np.array([1.0, 0.0, 0.2]))
    p1 = np.array([0.0, 0.1, 1.0])  # a narrow cone about k1 ...
    p2 = apply(k2, 0.0, np.array([0.05, 1.0, 0.0]))  # ... and a wide one about k2: they miss
    s = spm.sp2(p1, p2, k1, k2)
    assert s.count == 1 and not s.exact

    def gap(t1, t2):
        return np.linalg.norm(apply(k1, t1, p1) - apply(k2, t2, p2), axis=-1)

    ours = gap(s.theta1[0], s.theta2[0])
    a, b = np.meshgrid(GRID[::40], GRID[::40])
    best = gap(a.ravel(), b.ravel()).min()  # a 500 × 500 scan of both angles
    assert ours <= best + 1e-9
    s = spm.sp2(2 * p1, p2, k1, k2)  # different lengths: never exact
    assert not s.exact


def test_sp2_parallel_axes_and_tangent_circles():
    k = np.array([0.0, 0.0, 1.0])
    p1, p2 = np.array([1.0, 0.0, 0.5]), np.array([0.0, 1.0, 0.5])
    s = spm.sp2(p1, p2, k, k)
    assert s.free1 and s.free2 and s.exact and s.count == 1 and s.theta2[0] == 0.0
    assert angle_diff(s.theta1[0], np.pi / 2) < 1e-12
    # tangent: the common image x lies in the plane of k1, k2 (γ = 0)
    k1, k2 = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    x = unit(np.array([1.0, 0.0, 1.0]))
    p1, p2 = apply(k1, -0.7, x), apply(k2, 1.1, x)
    s = spm.sp2(p1, p2, k1, k2)
    assert s.count == 1 and s.exact and not (s.free1 or s.free2)
    assert angle_diff(s.theta1[0], 0.7) < 1e-6 and angle_diff(s.theta2[0], -1.1) < 1e-6
    # p2 on its axis: θ2 free
    s = spm.sp2(apply(k1, -0.3, k2), k2, k1, k2)
    assert s.free2 and not s.free1 and s.exact and angle_diff(s.theta1[0], 0.3) < 1e-9
