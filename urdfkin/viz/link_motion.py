"""How every link of a robot moves with the chain's variables q: the data an interactive page poses
its link nodes with.

A page moves each URDF link's node to its pose in the base frame.  Three kinds of link:

- **chain links** (``chain.link_names[i]``, the child of factor i): P_i(q) · link_homes[i], with
  P_i = exp(ξ̄_1 θ_1) ⋯ exp(ξ̄_i θ_i) the POE prefix product (exactly :meth:`Chain.link_poses`);
- **driven links**: the child of a joint *off* the chain that still follows a chain variable through
  ``<mimic>`` (θ = a · q[k] + b, e.g. the Panda's right finger when the chain ends at the left one);
  such a link rides on the frame of its parent link F and turns (or slides) about its own joint axis:
  T(q) = F(q) · C · exp(ξ a q[k]), ξ the joint's unit twist in the child link frame ((axis, 0) for a
  revolute joint, (0, axis) for a prismatic one, the URDF axis through the child origin);
- **every other link** is rigid in the frame of its nearest chain or driven ancestor (or in the base
  frame when it has none): T(q) = F(q) · offset.  Joints off the chain that follow no chain variable
  keep the values of the scene (Pinocchio's neutral configuration, locked joints at their values).

The constants (offsets, C) are computed from the link poses of the scene at the configuration
``q_shown`` (Pinocchio's forward kinematics of the whole tree, :func:`urdfkin.viz.meshcat_scene.pose_robot`),
so every link is drawn where Pinocchio puts it there, and offsets that do not depend on q are exact
at every q.  Limitation: a mimic joint *above* the base that follows a chain variable would move the
base itself; it is held at its value at ``q_shown``.

Frames are numbered: 0 = the base frame (identity), 1 … m = the chain links, m + 1 … = driven frames
(in tree order, so a driven frame's parent frame comes first).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from urdfkin.lie import se3

ONE_DOF = ("revolute", "continuous", "prismatic")
IDENTITY_TOL = 1e-15
"""An offset this close to the identity is written as none (the page then skips a product)."""


@dataclass
class DrivenFrame:
    """A link off the chain moved by a mimic of chain variable ``index``: T = F[parent] · C · exp(ξ a q[index])."""

    link: str
    parent: int  # frame number
    C: np.ndarray  # (4, 4)
    twist: np.ndarray  # (6,) (ω, v) in the link's frame
    index: int
    multiplier: float


@dataclass
class LinkMotion:
    """``nodes``: (link, frame number, offset (4, 4) or None for the identity), one per drawn link;
    ``driven``: the driven frames, numbered m + 1 … in order."""

    nodes: list = field(default_factory=list)
    driven: list = field(default_factory=list)


def _joint_drives(chain, document) -> dict:
    """joint name → (variable k, a, b) with θ_joint = a q[k] + b, for every joint that follows q: the
    chain's factors, its variables, and the mimic followers of those (intake refuses chains of mimics)."""
    from urdfkin.model import convert

    c = chain.coupling
    drives = {name: (int(k), float(a), float(b)) for name, k, a, b in
              zip(chain.factor_names, c.variable_index, c.multiplier, c.offset)}
    for k, name in enumerate(chain.joint_names):
        drives.setdefault(name, (k, 1.0, 0.0))
    for follower, (leader, mu, off) in convert.mimic_table(document).items():
        if follower not in drives and leader in drives:
            k, a, b = drives[leader]
            drives[follower] = (k, mu * a, mu * b + off)
    return drives


def _twist(joint) -> np.ndarray:
    a = np.asarray(joint.axis, float)
    a = a / np.linalg.norm(a)
    return np.concatenate([np.zeros(3), a]) if joint.type == "prismatic" else np.concatenate([a, np.zeros(3)])


def _offset(F: np.ndarray, P: np.ndarray):
    """F⁻¹ P, or None when it is the identity."""
    X = se3.inverse(F) @ P
    return None if np.max(np.abs(X - np.eye(4))) <= IDENTITY_TOL else X


def plan_link_motion(chain, document, poses: dict, q_shown) -> LinkMotion:
    """How each link in ``poses`` moves (see the module docstring).

    Args:
        chain: the :class:`~urdfkin.chain.Chain` whose variables move the page.
        document: the URDF's :class:`~urdfkin.model.intake.UrdfDocument`, or None for a bare chain
            (only its own links are drawn then).
        poses: link name → (4, 4) or (N, 4, 4) pose in the base frame at ``q_shown`` (the first row is used).
        q_shown: (n,) the configuration of ``poses``.
    """
    q_shown = np.asarray(q_shown, float)
    first = {link: np.asarray(P, float).reshape(-1, 4, 4)[0] for link, P in poses.items()}
    link_poses = chain.link_poses(q_shown)
    chain_index = {name: i for i, name in enumerate(chain.link_names)}
    frames = [np.eye(4)] + list(link_poses)  # frame poses at q_shown
    motion = LinkMotion()
    if document is None:
        motion.nodes = [(link, 1 + chain_index[link], None) for link in first if link in chain_index]
        return motion
    drives = _joint_drives(chain, document)
    above_base = {chain.base} | {j.parent for j in document.path_to(chain.base)}
    frame_of = {}
    todo = [document.root]
    while todo:
        link = todo.pop(0)
        todo.extend(document.children[link])
        joint = document.parent_joint.get(link)
        if link in chain_index:
            frame_of[link] = 1 + chain_index[link]
        elif (joint is not None and joint.type in ONE_DOF and joint.name in drives and link not in above_base
              and link in first):
            k, a, _ = drives[joint.name]
            parent = frame_of[document.parent[link]]
            xi = _twist(joint)
            C = se3.inverse(frames[parent]) @ first[link] @ se3.exp(-xi * a * q_shown[k])
            motion.driven.append(DrivenFrame(link, parent, C, xi, k, a))
            frames.append(first[link])
            frame_of[link] = len(frames) - 1
        else:
            frame_of[link] = 0 if joint is None else frame_of[document.parent[link]]
        if link in first:
            motion.nodes.append((link, frame_of[link], _offset(frames[frame_of[link]], first[link])))
    return motion


def _rows(T) -> list:
    return [[float(x) for x in row] for row in np.asarray(T)]


def motion_data(motion: LinkMotion, node_path) -> dict:
    """The JSON-ready form the page reads: ``nodes`` [path, frame, offset rows | null] and ``driven``
    [parent frame, C rows, twist, variable, multiplier]."""
    return {
        "nodes": [[node_path(link), frame, None if X is None else _rows(X)] for link, frame, X in motion.nodes],
        "driven": [[d.parent, _rows(d.C), [float(x) for x in d.twist], d.index, d.multiplier] for d in motion.driven],
    }
