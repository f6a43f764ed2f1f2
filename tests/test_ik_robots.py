"""Real arms for the IK / kernel tests: the chain from ``urdfkin.load`` and, to cross-check against,
the robot's Pinocchio model built here straight from the example-robot-data URDF.

``robot(name)`` returns a :class:`Robot` with ``chain`` (urdfkin.load(name, tip)), the Pinocchio model,
data and tip frame id, and helpers for Pinocchio's FK / Jacobian at our joint values. The tests in this
file check the loaded chain against a second construction made here without urdfkin's converter
(screw axes = Pinocchio's WORLD joint-Jacobian columns at neutral, converted (v, ω) → (ω, v)).
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.chain import Chain
from urdfkin.lie.screws import pin_jacobian_to_ours

# name: (urdf path under robots/, tip frame)
ARMS = {
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", "link_eef"),
    "kinova": ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
}


def _robots_dir() -> str:
    from example_robot_data.robots_loader import getModelPath

    return getModelPath(ARMS["panda"][0])


@dataclass
class Robot:
    chain: Chain
    model: pin.Model
    data: pin.Data
    frame_id: int
    joint_ids: list  # Pinocchio joint ids on the chain, base → tip

    def pin_q(self, q) -> np.ndarray:
        """Pinocchio configuration for our angles q (n,): continuous joints as (cos, sin)."""
        x = pin.neutral(self.model)
        for k, j in enumerate(self.joint_ids):
            jm = self.model.joints[j]
            if jm.nq == 2:
                x[jm.idx_q], x[jm.idx_q + 1] = np.cos(q[k]), np.sin(q[k])
            else:
                x[jm.idx_q] = q[k]
        return x

    def pin_fk(self, q) -> np.ndarray:
        """T_base_tip (4, 4) computed by Pinocchio."""
        pin.framesForwardKinematics(self.model, self.data, self.pin_q(q))
        return self.data.oMf[self.frame_id].homogeneous.copy()

    def pin_jacobian(self, q, reference=pin.WORLD) -> np.ndarray:
        """Pinocchio frame Jacobian restricted to the chain's joints, converted to rows (ω; v)."""
        x = self.pin_q(q)
        pin.computeJointJacobians(self.model, self.data, x)
        pin.updateFramePlacements(self.model, self.data)
        J = pin.getFrameJacobian(self.model, self.data, self.frame_id, reference)
        cols = [self.model.joints[j].idx_v for j in self.joint_ids]
        return pin_jacobian_to_ours(J[:, cols])


@functools.lru_cache(maxsize=None)
def robot(name: str) -> Robot:
    """The arm ``name`` of ARMS: urdfkin.load's chain with its independently built Pinocchio model."""
    import urdfkin

    r = _robot_from_pinocchio(name)
    r.chain = urdfkin.load(name, ARMS[name][1])
    return r


def _robot_from_pinocchio(name: str) -> Robot:
    """Chain and Pinocchio model built here from the URDF, without urdfkin's converter."""
    path, tip = ARMS[name]
    model = pin.buildModelFromUrdf(os.path.join(_robots_dir(), path))
    data = model.createData()
    fid = model.getFrameId(tip)
    assert fid < len(model.frames), f"{name}: no frame {tip}"
    joints = []
    j = model.frames[fid].parentJoint
    while j > 0:
        joints.append(j)
        j = model.parents[j]
    joints.reverse()
    x0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, x0)
    pin.framesForwardKinematics(model, data, x0)
    J = pin_jacobian_to_ours(pin.getFrameJacobian(model, data, fid, pin.WORLD))
    S = np.array([J[:, model.joints[j].idx_v] for j in joints])
    lower, upper, continuous, types = [], [], [], ""
    for j in joints:
        jm = model.joints[j]
        if jm.nq == 2:
            lower.append(-np.inf), upper.append(np.inf), continuous.append(True)
        else:
            lower.append(model.lowerPositionLimit[jm.idx_q]), upper.append(model.upperPositionLimit[jm.idx_q])
            continuous.append(False)
        types += "P" if "Prismatic" in jm.shortname() or jm.shortname().startswith("JointModelP") else "R"
    chain = Chain(
        S,
        data.oMf[fid].homogeneous.copy(),
        [model.names[j] for j in joints],
        types,
        lower,
        upper,
        name=name,
        base=model.frames[1].name,
        tip=tip,
        link_names=[model.names[j] for j in joints],
        link_homes=np.array([data.oMi[j].homogeneous for j in joints]),
        continuous=continuous,
    )
    return Robot(chain, model, data, fid, joints)


@pytest.mark.parametrize("name", sorted(ARMS))
def test_loaded_chain_matches_pinocchio_and_a_second_construction(name):
    r, own = robot(name), _robot_from_pinocchio(name)
    assert r.chain.joint_names == own.chain.joint_names
    np.testing.assert_array_equal(r.chain.continuous, own.chain.continuous)
    np.testing.assert_allclose(r.chain.lower, own.chain.lower)
    np.testing.assert_allclose(r.chain.upper, own.chain.upper)
    rng = np.random.default_rng(1)
    for q in r.chain.sample(5, rng):
        np.testing.assert_allclose(r.chain.fk(q), r.pin_fk(q), atol=1e-12)
        np.testing.assert_allclose(own.chain.fk(q), r.pin_fk(q), atol=1e-12)
        np.testing.assert_allclose(r.chain.jacobian(q, "space"), r.pin_jacobian(q, pin.WORLD), atol=1e-12)


def test_arm_sizes_and_limits():
    assert robot("panda").chain.n == 7 and np.all(np.isfinite(robot("panda").chain.lower))
    assert robot("ur5").chain.n == 6
    assert robot("xarm7").chain.n == 7
    k = robot("kinova").chain
    assert k.n == 6 and k.continuous.sum() == 3
