"""POE (urdfkin.load) = link-frame form (Eq. 5.1/10.2) = DH (App. A) = Pinocchio, for the tutorial arms.

The link-frame and DH descriptions are written here by hand from the tutorial's geometry (§5, §10.5),
independently of the URDF files; Pinocchio reads the URDF files itself.
"""

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.lie import se3
from urdfkin.links import LinkChain
from urdfkin.model.robots import tutorial_urdf_path

HALF_PI = np.pi / 2


def Rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def T(x=0.0, y=0.0, z=0.0):
    return se3.translation(np.array([x, y, z]))


def pinocchio_tool(name, joint_names, q):
    model = pin.buildModelFromUrdf(str(tutorial_urdf_path(name)))
    data = model.createData()
    qp = pin.neutral(model)
    for jname, value in zip(joint_names, q):
        qp[model.joints[model.getJointId(jname)].idx_q] = value
    pin.framesForwardKinematics(model, data, qp)
    return data.oMf[model.getFrameId("tool")].homogeneous


# planar_3r (§5): X_1^s = Rz(90°), X_2^1 = X_3^2 = Tx(3.5), X_t^3 = Tx(2.5); all joints about z
PLANAR_3R_LINKS = LinkChain(np.array([Rz(HALF_PI), T(3.5), T(3.5), T(2.5)]), "RRR")
PLANAR_3R_DH_STANDARD = dict(params=[[0, 0, 3.5, 0], [0, 0, 3.5, 0], [0, 0, 2.5, 0]], convention="standard", base=Rz(HALF_PI))
PLANAR_3R_DH_MODIFIED = dict(params=[[HALF_PI, 0, 0, 0], [0, 0, 3.5, 0], [0, 0, 3.5, 0]], convention="modified", tool=T(2.5))

# pincher (§10.5, meters): joint 1 about z, joints 2-4 about x at heights 0, 0.105, 0.21; tool at 0.275
PINCHER_LINKS = LinkChain(
    np.array([np.eye(4), np.eye(4), T(z=0.105), T(z=0.105), T(z=0.065)]), "RRRR",
    axes=np.array([[0, 0, 1], [1, 0, 0], [1, 0, 0], [1, 0, 0.0]]),
)
# standard DH: frame 1 (θ = 90°, α = 90°) has z along base x; frame 2 (θ = 90°) has x pointing up;
# frame 4's axes are (x, y, z) = (base z, −base y, base x), so the tool rotation is that matrix's transpose
_R4 = np.array([[0, 0, 1, 0], [0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1.0]])
PINCHER_DH_STANDARD = dict(
    params=[[HALF_PI, 0, 0, HALF_PI], [HALF_PI, 0, 0.105, 0], [0, 0, 0.105, 0], [0, 0, 0.065, 0]],
    convention="standard", tool=_R4.T,
)

CASES = {
    "planar_3r": (PLANAR_3R_LINKS, [PLANAR_3R_DH_STANDARD, PLANAR_3R_DH_MODIFIED]),
    "pincher": (PINCHER_LINKS, [PINCHER_DH_STANDARD]),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_poe_equals_link_frames_equals_dh_equals_pinocchio(name):
    links, dh_tables = CASES[name]
    chain = urdfkin.load(name)
    forms = [links, links.to_chain()] + [urdfkin.from_dh(joint_types="R" * chain.n, **t) for t in dh_tables]
    rng = np.random.default_rng(7)
    for q in [np.zeros(chain.n), *rng.uniform(-2.5, 2.5, (20, chain.n))]:
        expected = pinocchio_tool(name, chain.joint_names, q)
        np.testing.assert_allclose(chain.fk(q), expected, atol=1e-12)
        for form in forms:
            np.testing.assert_allclose(form.fk(q), expected, atol=1e-12)
    # and the screw axes of the link-frame form are the URDF's
    np.testing.assert_allclose(links.to_chain().screw_axes, chain.screw_axes, atol=1e-12)


@pytest.mark.parametrize("name", ["planar_2r", "planar_redundant", "scara"])
def test_poe_equals_pinocchio_for_the_other_arms(name):
    chain = urdfkin.load(name)
    rng = np.random.default_rng(3)
    for q in chain.sample(20, rng):
        np.testing.assert_allclose(chain.fk(q), pinocchio_tool(name, chain.joint_names, q), atol=1e-12)
