"""The SE(2) view of planar chains (tutorial §2-§9, App. C).

A chain is planar when every joint moves within planes z = const of the base frame: revolute joints
turn about axes parallel to base z, prismatic joints slide in the xy plane, and the tool at rest is
rotated about z only. Its 3D screw axes (ω, v) then have ω = (0, 0, ω_z), v = (v_x, v_y, 0), which is
the 2D twist (v_x, v_y, ω_z) of the tutorial (§6.1: linear part first, ω last), and the tool pose is
the planar pose (x, y, θ) in the plane z = const.

- :func:`is_planar` tests a :class:`~urdfkin.chain.Chain`; :class:`PlanarView` reads it in 2D.
- :func:`embed_se2` / :func:`embed_twist2` put SE(2) transforms (3×3) and 2D twists into 3D.
- :func:`planar_chain` builds a Chain from 2D unit twists and a 3×3 home pose (Eq. 6.3).

Units: meters, radians. Closed-form planar IK lives in :mod:`urdfkin.ik`, not here.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie import screws, se3, so2
from urdfkin.lie._arrays import as_float_array
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError

# Default tolerance of is_planar on the out-of-plane components of unit twists and rotations.
PLANAR_TOL = 1e-9

# Rows of a 3D (ω; v) Jacobian or twist that make up the 2D twist (v_x, v_y, ω_z).
PLANAR_ROWS = (3, 4, 2)

# 3×3 transforms whose last row differs from (0, 0, 1) by more than this are rejected.
SE2_TOL = 1e-6


def embed_se2(T2) -> np.ndarray:
    """SE(2) transform (..., 3, 3) → the same motion of the plane z = 0 in SE(3), (..., 4, 4)."""
    T2 = as_float_array(T2, (3, 3), "T")
    if not np.all(np.isfinite(T2)):
        raise InvalidInputError("T: contains NaN or inf")
    if np.any(np.abs(T2[..., 2, :] - np.array([0.0, 0.0, 1.0])) > SE2_TOL):
        raise InvalidInputError("T: not a planar rigid transform (last row must be 0 0 1)")
    T = np.zeros(T2.shape[:-2] + (4, 4))
    T[..., :2, :2] = T2[..., :2, :2]
    T[..., :2, 3] = T2[..., :2, 2]
    T[..., 2, 2] = 1.0
    T[..., 3, 3] = 1.0
    return T


def embed_twist2(xi2) -> np.ndarray:
    """2D twist (v_x, v_y, ω) (..., 3) → 3D twist (ω, v) = (0, 0, ω, v_x, v_y, 0), (..., 6)."""
    xi2 = as_float_array(xi2, (3,), "xi")
    out = np.zeros(xi2.shape[:-1] + (6,))
    out[..., 2] = xi2[..., 2]
    out[..., 3] = xi2[..., 0]
    out[..., 4] = xi2[..., 1]
    return out


def planar_twist(xi) -> np.ndarray:
    """3D twist (ω, v) (..., 6) → its planar part (v_x, v_y, ω_z), (..., 3) (drops ω_x, ω_y, v_z)."""
    xi = as_float_array(xi, (6,), "xi")
    return xi[..., list(PLANAR_ROWS)]


def planar_chain(unit_twists, home, joint_names=None, joint_types=None, lower=None, upper=None, **kwargs) -> Chain:
    """A planar :class:`Chain` from 2D unit twists and the tool pose at rest (Eq. 6.3).

    Args:
        unit_twists: (n, 3) twists (v_x, v_y, ω) at rest: (p_y, −p_x, 1) for a revolute joint about the
            point p (§6.1), (v̄_x, v̄_y, 0) with a unit direction v̄ for a prismatic joint.
        home: (3, 3) planar tool pose at rest T_t^s(0), embedded in the plane z = 0.
        joint_names, joint_types, lower, upper, **kwargs: passed to :class:`Chain`.
    """
    S2 = as_float_array(unit_twists, (3,), "unit_twists")
    if S2.ndim != 2:
        raise InvalidInputError(f"unit_twists: expected shape (n, 3), got {S2.shape}")
    return Chain(embed_twist2(S2), embed_se2(home), joint_names, joint_types, lower, upper, **kwargs)


def _planar_violation(chain: Chain) -> tuple[float, str]:
    """The largest out-of-plane component of the chain's twists and home rotation, and where it is."""
    S = chain.screw_axes
    R = chain.home[:3, :3]
    parts = {
        "joint axes tilted out of base z (ω_x, ω_y)": np.abs(S[:, :2]),
        "motion along base z (v_z)": np.abs(S[:, 5]),
        "home rotation not about z": np.abs(np.array([R[0, 2], R[1, 2], R[2, 0], R[2, 1], R[2, 2] - 1.0])),
    }
    worst = max(parts, key=lambda k: float(np.max(parts[k], initial=0.0)))
    return float(np.max(parts[worst], initial=0.0)), worst


def is_planar(chain: Chain, tol: float = PLANAR_TOL) -> bool:
    """Whether ``chain`` moves its tool in a plane z = const of the base frame.

    True when every screw axis has ω parallel to base z (ω_x = ω_y = 0: revolute about ±z, or
    prismatic) and no motion along z (v_z = 0), and the home rotation is about z, all within ``tol``.
    """
    return _planar_violation(chain)[0] <= tol


class PlanarView:
    """A planar :class:`Chain` seen in SE(2): poses (x, y, θ), the 3×n Jacobian J(q) of §7, 2D twists.

    Raises :class:`InvalidInputError` if the chain is not planar (see :func:`is_planar`).
    Attributes: ``chain``, ``n``, ``height`` (the z of the plane the tool moves in, meters).
    """

    def __init__(self, chain: Chain, tol: float = PLANAR_TOL):
        worst, where = _planar_violation(chain)
        if worst > tol:
            raise InvalidInputError(f"{chain.name}: not a planar chain: {where} (by {worst:.3g} > tol {tol:g})")
        self.chain = chain
        self.n = chain.n
        self.height = float(chain.home[2, 3])

    def transform(self, q) -> np.ndarray:
        """Tool pose as a 3×3 SE(2) matrix T_t^s(q) (Eq. 5.3): q (..., n) → (..., 3, 3)."""
        T = self.chain.fk(q)
        out = np.zeros(T.shape[:-2] + (3, 3))
        out[..., :2, :2] = T[..., :2, :2]
        out[..., :2, 2] = T[..., :2, 3]
        out[..., 2, 2] = 1.0
        return out

    def pose(self, q) -> np.ndarray:
        """Tool pose (x, y, θ) (..., 3), meters and radians, with θ in (−π, π]."""
        T = self.chain.fk(q)
        theta = so2.log(T[..., :2, :2])
        theta = np.where(theta <= -np.pi, theta + 2.0 * np.pi, theta)
        return np.concatenate([T[..., :2, 3], theta[..., None]], axis=-1)

    def jacobian(self, q) -> np.ndarray:
        """J(q) of Eq. 7.1, (..., 3, n): rows ∂x/∂q, ∂y/∂q, ∂θ/∂q of the tool pose (x, y, θ).

        Read from ``chain.jacobian(q, "world_aligned")`` (velocity of the tool origin in base axes):
        rows v_x, v_y, ω_z.
        """
        J = self.chain.jacobian(q, "world_aligned")
        return J[..., list(PLANAR_ROWS), :]

    def unit_twists(self) -> np.ndarray:
        """2D unit twists (v_x, v_y, ω) of the joints at rest, (m, 3): (p_y, −p_x, 1) for a revolute
        joint about p (§6.1). m = n unless the chain has mimic joints (one row per factor)."""
        return planar_twist(self.chain.screw_axes)

    def unit_twists_at(self, q) -> np.ndarray:
        """The twists ξ̄'_j at configuration q (App. C), (..., n, 3): the columns of the space Jacobian
        ``chain.jacobian(q, "space")`` as 2D twists (v_x, v_y, ω). For a revolute joint about the point
        p(q) this is (p_y, −p_x, 1). (With mimic joints a column sums the twists of its factors.)"""
        Js = self.chain.jacobian(q, "space")
        return np.swapaxes(Js[..., list(PLANAR_ROWS), :], -1, -2)

    def joint_points(self, q) -> np.ndarray:
        """Where each joint on the chain is at configuration q, (..., m, 2), meters, base xy; one row per
        factor (mimic joints included; m = n without them).

        A revolute joint: its rest axis point moved by the joints before it, P_{i−1}(q) p_i (App. C);
        a prismatic joint has no axis point: the origin of its link frame (``chain.link_poses``) is used.
        """
        q = self.chain.check_q(q)
        S = self.chain.screw_axes
        revolute = np.linalg.norm(S[:, :3], axis=1) > 0.5
        rest = np.where(revolute[:, None], screws.axis_point(np.where(revolute[:, None], S, [0, 0, 1, 0, 0, 0])), 0.0)
        before = self.chain._prefix_products(q)[..., :-1, :, :]  # P_0 … P_{m−1}
        points = se3.act(before, rest)[..., :2]
        if not np.all(revolute):
            origins = self.chain.link_poses(q)[..., :2, 3]
            points = np.where(revolute[:, None], points, origins)
        return points

    def __repr__(self) -> str:
        return f"PlanarView({self.chain!r}, plane z = {self.height:g})"
