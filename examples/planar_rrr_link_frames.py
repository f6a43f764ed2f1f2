"""Tutorial §5-§6: the planar RRR arm in link-frame form (Eq. 5.1) equals its product of exponentials (Eq. 6.3).

Builds the arm three ways and shows they agree:
  1. link frames (§5): X_1^s turns by 90°, X_2^1 = X_3^2 move 3.5 m along x, X_t^3 moves 2.5 m along x;
  2. POE from those link frames (LinkChain.to_chain): unit twists read off the frames at rest;
  3. the URDF urdf/planar_3r.urdf, read by urdfkin.load("planar_3r") (Pinocchio underneath).
Then evaluates the tutorial's numbers: T_t^s(0), the unit twists, Figure 5.1 and Eq. 5.3 (errata-corrected).

Run:  /work/venv/bin/python examples/planar_rrr_link_frames.py
"""

import numpy as np

import urdfkin
from urdfkin.links import planar_link_chain
from urdfkin.planar import PlanarView, embed_se2

LINK_1, LINK_2, TOOL = 3.5, 3.5, 2.5  # meters
FIGURE_5_1_DEG = (-30.0, -45.0, -90.0)
RANDOM_CONFIGS = 1000


def planar_T(theta, x, y):
    """SE(2) matrix: rotation by theta (radians), then translation (x, y)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def fmt(values):
    """'(a, b, ...)' with 6 decimals and no '-0.000000'."""
    return "(" + ", ".join(f"{np.round(v, 9) + 0.0:.6f}" for v in values) + ")"


def eq_5_3(q):
    """Eq. 5.3 with the errata's fix (2.5 cos β in row 2): T_t^s(q) as a 3×3 matrix."""
    t1, a, b = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array(
        [
            [-np.sin(b), -np.cos(b), -3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b)],
            [np.cos(b), -np.sin(b), 3.5 * np.cos(t1) + 3.5 * np.cos(a) + 2.5 * np.cos(b)],
            [0.0, 0.0, 1.0],
        ]
    )


def main():
    np.set_printoptions(precision=6, suppress=True, floatmode="fixed")
    links = planar_link_chain(
        [planar_T(np.pi / 2, 0, 0), planar_T(0, LINK_1, 0), planar_T(0, LINK_2, 0), planar_T(0, TOOL, 0)],
        name="planar_3r_link_frames",
    )
    poe = links.to_chain()
    urdf = urdfkin.load("planar_3r")
    view = PlanarView(poe)

    print("Link-frame form (Eq. 5.1) -> product of exponentials (Eq. 6.3)")
    print("T_t^s(0) =")
    print(view.transform(np.zeros(3)) + 0.0)
    print("joint points at rest:", " ".join(map(fmt, view.joint_points(np.zeros(3)))))
    print("unit twists at rest (v_x, v_y, omega):", " ".join(map(fmt, view.unit_twists())))

    q = np.radians(FIGURE_5_1_DEG)
    x, y, theta = view.pose(q)
    print(f"Figure 5.1: q = {FIGURE_5_1_DEG} deg -> x = {x:.6f}, y = {y:.6f}, theta = {np.degrees(theta):.6f} deg")

    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, size=(RANDOM_CONFIGS, 3))
    T_links, T_poe, T_urdf = links.fk(Q), poe.fk(Q), urdf.fk(Q)
    T_eq = embed_se2(np.stack([eq_5_3(qi) for qi in Q]))
    print(f"max |link frames - POE|     over {RANDOM_CONFIGS} random q: {np.abs(T_links - T_poe).max():.3e}")
    print(f"max |link frames - URDF|    over {RANDOM_CONFIGS} random q: {np.abs(T_links - T_urdf).max():.3e}")
    print(f"max |link frames - Eq. 5.3| over {RANDOM_CONFIGS} random q: {np.abs(T_links - T_eq).max():.3e}")


if __name__ == "__main__":
    main()
