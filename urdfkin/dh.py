"""Denavit-Hartenberg tables → chains (tutorial App. A), in both conventions.

A table ``params`` has one row per joint, columns (θ, d, a, α): meters and radians. The joint variable
q_j is added to θ_j (revolute "R") or to d_j (prismatic "P"), so q = 0 is the configuration the table
describes, and the full pose is  T_base_tool(q) = base · A_1(q_1) · … · A_n(q_n) · tool.

- "standard" (distal, Corke's ``DH``): A_j = Rz(θ_j) Tz(d_j) Tx(a_j) Rx(α_j); DH frame j sits on joint
  axis j + 1.
- "modified" (proximal, Craig; Corke's ``MDH``): A_j = Rx(α_{j-1}) Tx(a_{j-1}) Rz(θ_j) Tz(d_j), where
  row j holds a_{j-1} and α_{j-1} (row 1 holds a_0, α_0); DH frame j sits on joint axis j.

Both are built as a :class:`~urdfkin.links.LinkChain` (Eq. 10.2). The joint motion Z_j(q) = Rz(q) or
Tz(q) separates from each link because Rz and Tz commute:
    standard:  Rz(θ + q) Tz(d) Tx(a) Rx(α) = Rz(q) · [Rz(θ) Tz(d) Tx(a) Rx(α)]
               Rz(θ) Tz(d + q) Tx(a) Rx(α) = Tz(q) · [Rz(θ) Tz(d) Tx(a) Rx(α)]
    modified:  Rx(α) Tx(a) Rz(θ + q) Tz(d) = [Rx(α) Tx(a) Rz(θ) Tz(d)] · Rz(q)      (and Tz(q) for "P")
so the fixed transforms are (base, A_1(0), …, A_{n-1}(0), A_n(0) · tool) for "standard" and
(base · A_1(0), A_2(0), …, A_n(0), tool) for "modified". The chain's link frames are the DH frames.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie import se3, so3
from urdfkin.lie._arrays import as_float_array
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.links import LinkChain, check_joint_types

# Convention names, with the tutorial's words for them (App. A) as aliases.
CONVENTIONS = {"standard": "standard", "distal": "standard", "modified": "modified", "proximal": "modified"}

# Columns of a DH table.
THETA, D, A, ALPHA = range(4)


def _check_convention(convention: str) -> str:
    try:
        return CONVENTIONS[convention]
    except (KeyError, TypeError):
        raise InvalidInputError(
            f"convention: must be one of {', '.join(map(repr, CONVENTIONS))}, got {convention!r}"
        ) from None


def _rot(axis: str, angle) -> np.ndarray:
    """Rotation about a coordinate axis as a 4×4 transform, (..., 4, 4)."""
    R = so3.rotation_about(axis, angle)
    return se3.from_rotation_translation(R, np.zeros(R.shape[:-2] + (3,)))


def _trans(axis: str, dist) -> np.ndarray:
    """Translation along a coordinate axis, (..., 4, 4)."""
    e = {"x": (1.0, 0.0, 0.0), "z": (0.0, 0.0, 1.0)}[axis]
    return se3.translation(np.asarray(dist, dtype=float)[..., None] * np.asarray(e))


def dh_link_transform(theta, d, a, alpha, convention: str = "standard") -> np.ndarray:
    """The 4×4 transform of one DH link (batched: arguments broadcast, result (..., 4, 4)).

    standard: Rz(θ) Tz(d) Tx(a) Rx(α);  modified: Rx(α) Tx(a) Rz(θ) Tz(d) (here a = a_{j-1}, α = α_{j-1}).
    Meters and radians.
    """
    convention = _check_convention(convention)
    theta, d, a, alpha = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (theta, d, a, alpha)))
    if not all(np.all(np.isfinite(x)) for x in (theta, d, a, alpha)):
        raise InvalidInputError("dh_link_transform: θ, d, a, α must be finite")
    if convention == "standard":
        return _rot("z", theta) @ _trans("z", d) @ _trans("x", a) @ _rot("x", alpha)
    return _rot("x", alpha) @ _trans("x", a) @ _rot("z", theta) @ _trans("z", d)


def check_dh_params(params) -> np.ndarray:
    """``params`` as a float (n, 4) table (θ, d, a, α), n ≥ 1, finite; else InvalidInputError."""
    P = as_float_array(params, (4,), "params")
    if P.ndim != 2 or P.shape[0] < 1:
        raise InvalidInputError(f"params: expected an (n, 4) table with columns (theta, d, a, alpha), got {P.shape}")
    bad = np.argwhere(~np.isfinite(P))
    if bad.size:
        row, col = bad[0]
        raise InvalidInputError(f"params: row {row + 1}, column {'theta d a alpha'.split()[col]} is not finite")
    return P


def dh_link_chain(
    params,
    convention: str = "standard",
    joint_types=None,
    base=None,
    tool=None,
    joint_names=None,
    lower=None,
    upper=None,
    name: str = "dh",
) -> LinkChain:
    """The DH table as a :class:`LinkChain` (Eq. 10.2): see the module docstring for the split.

    Args: as :func:`from_dh`. Joint axes are the local z axes.
    """
    convention = _check_convention(convention)
    P = check_dh_params(params)
    n = P.shape[0]
    joint_types = check_joint_types(joint_types, n)
    base = np.eye(4) if base is None else se3.check_rigid_transform(base, "base")
    tool = np.eye(4) if tool is None else se3.check_rigid_transform(tool, "tool")
    links = dh_link_transform(P[:, THETA], P[:, D], P[:, A], P[:, ALPHA], convention)  # (n, 4, 4) at q = 0
    if convention == "standard":
        fixed = np.concatenate([base[None], links[:-1], (links[-1] @ tool)[None]])
    else:
        fixed = np.concatenate([(base @ links[0])[None], links[1:], tool[None]])
    return LinkChain(
        fixed,
        joint_types,
        joint_names=joint_names,
        lower=lower,
        upper=upper,
        name=name,
        link_names=[f"dh_frame{j + 1}" for j in range(n)],
    )


def dh_frames_at_rest(params, convention: str = "standard", base=None) -> np.ndarray:
    """DH frames j = 1..n at q = 0 in the base frame: base · A_1(0) … A_j(0), (n, 4, 4)."""
    P = check_dh_params(params)
    base = np.eye(4) if base is None else se3.check_rigid_transform(base, "base")
    links = dh_link_transform(P[:, THETA], P[:, D], P[:, A], P[:, ALPHA], convention)
    out = np.empty(links.shape)
    T = base
    for j in range(P.shape[0]):
        T = T @ links[j]
        out[j] = T
    return out


def from_dh(
    params,
    convention: str = "standard",
    joint_types=None,
    base=None,
    tool=None,
    joint_names=None,
    lower=None,
    upper=None,
    name: str = "dh",
) -> Chain:
    """A :class:`~urdfkin.chain.Chain` (POE form) from a DH table.

    Args:
        params: (n, 4) rows (θ, d, a, α), meters and radians; q_j adds to θ_j ("R") or d_j ("P").
        convention: "standard" (distal) or "modified" (proximal, Craig); "distal"/"proximal" also accepted.
        joint_types: n letters "R"/"P" (default all revolute).
        base, tool: (4, 4) fixed transforms before the first and after the last link (default identity).
        joint_names, lower, upper, name: passed to the Chain.

    The chain's ``link_homes``/``link_poses`` are the DH frames 1..n (for "standard" frame j lies on
    joint axis j + 1 and frame n is the last link's frame before ``tool``).
    """
    link_chain = dh_link_chain(params, convention, joint_types, base, tool, joint_names, lower, upper, name)
    return link_chain.to_chain(link_homes=dh_frames_at_rest(params, convention, base))
