"""Singularities found by urdfkin.workspace.singularities, checked against Pinocchio and the arms' geometry."""

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.workspace import workspace_map
from urdfkin.workspace.grid import sample_ranges
from urdfkin.workspace.measures import task_space
from urdfkin.workspace.singularities import find_singularities

from test_workspace_maps import planar_2r


@pytest.fixture(scope="module")
def ur5():
    chain = urdfkin.load("ur5", tip="tool0")
    lo, hi = sample_ranges(chain)
    return chain, find_singularities(chain, task_space(chain), lo, hi, starts=150, seed=0)


def _pinocchio_ur5(chain):
    model = pin.buildModelFromUrdf(str(chain.source.urdf_path))
    return model, model.createData()


def test_ur5_singular_sets_are_found_and_classified(ur5):
    chain, sing = ur5
    kinds = {str(k) for k in sing.kind}
    assert {"wrist", "elbow", "shoulder"} <= kinds
    assert len(sing.q) > 100  # most starts reach the singular set
    wrist, elbow = sing.kind == "wrist", sing.kind == "elbow"
    # wrist: θ5 = 0 (mod π), axes 4 and 6 parallel; elbow: θ3 = 0 (mod π), the arm stretched or folded
    assert np.all(np.abs(np.sin(sing.q[wrist, 4])) < 1e-6)
    assert set(sing.defined_by[wrist]) == {"wrist_2_joint"}
    assert np.all(np.abs(np.sin(sing.q[elbow, 2])) < 1e-6)
    assert set(sing.defined_by[elbow]) == {"elbow_joint"}


def test_ur5_singularities_are_singular_for_pinocchio_and_the_shoulder_ones_by_geometry(ur5):
    """Pinocchio's LOCAL_WORLD_ALIGNED Jacobian (velocity rows scaled by the same length) loses rank at
    every configuration found; at the shoulder ones — neither θ3 nor θ5 singular — the intersection of
    axes 5 and 6 (wrist_3_joint's origin) lies in the plane through axis 1 spanned by axes 1 and 2."""
    chain, sing = ur5
    model, data = _pinocchio_ur5(chain)
    tool = model.getFrameId("tool0")
    L = task_space(chain).length
    shoulder = 0
    for q, kind in zip(sing.q, sing.kind):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J = pin.getFrameJacobian(model, data, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)  # rows (v; ω)
        s = np.linalg.svd(np.vstack([J[3:], J[:3] / L]), compute_uv=False)
        assert s[-1] / s[0] < 1e-7
        if kind == "shoulder" and min(abs(np.sin(q[2])), abs(np.sin(q[4]))) > 1e-3:
            shoulder += 1
            axis1 = data.oMi[1].rotation[:, 2]  # shoulder_pan about its z, shoulder_lift about its y
            axis2 = data.oMi[2].rotation[:, 1]
            normal = np.cross(axis1, axis2)
            offset = data.oMi[6].translation - data.oMi[1].translation
            assert abs(normal @ offset) / np.linalg.norm(normal) < 1e-6
    assert shoulder > 10


def test_planar_2r_is_singular_at_theta2_0_and_pi_on_its_boundaries():
    """l1 = 1, l2 = 0.6: singular exactly at θ2 = 0 (stretched, r = 1.6) and θ2 = ±π (folded, r = 0.4),
    both on the edge of the reachable annulus; the null motion there turns joint 1 … and joint 2."""
    chain = planar_2r(1.0, 0.6)
    result = workspace_map(chain, 200_000, 0.05, singularity_starts=200, seed=3)
    sing = result.singularities
    theta2 = sing.q[:, 1]
    assert len(sing.q) > 150 and np.all(np.abs(np.sin(theta2)) < 1e-7)
    stretched, folded = np.abs(theta2) < 0.1, np.abs(np.abs(theta2) - np.pi) < 0.1
    assert stretched.sum() > 20 and folded.sum() > 20 and np.all(stretched | folded)
    radius = np.linalg.norm(sing.tip[:, :2], axis=1)
    np.testing.assert_allclose(radius[stretched], 1.6, atol=1e-9)
    np.testing.assert_allclose(radius[folded], 0.4, atol=1e-9)
    assert set(sing.kind) == {"elbow"} and set(sing.defined_by) == {"joint2"}
    assert sing.boundary.all()
    # the null motion: at θ2 = 0 both joints turn (dθ1 : dθ2 = −(l2) : (l1 + l2) keeps the tip still radially)
    np.testing.assert_allclose(np.abs(sing.null[stretched, 0] / sing.null[stretched, 1]), 0.6 / 1.6, rtol=1e-6)


def test_tutorial_planar_2r_has_its_singularities_at_theta2_0_and_pi():
    """The tutorial arm (l1 = l2 = 1): θ2 = 0 on the outer boundary, θ2 = π folded onto the base, inside."""
    chain = urdfkin.load("planar_2r")
    lo, hi = sample_ranges(chain)
    sing = find_singularities(chain, task_space(chain), lo, hi, starts=100, seed=0)
    theta2 = sing.q[:, 1]
    assert np.all(np.abs(np.sin(theta2)) < 1e-7)
    assert np.any(np.abs(theta2) < 0.1) and np.any(np.abs(np.abs(theta2) - np.pi) < 0.1)
