"""Tutorial §10.5: the Pincher arm's unit twists and its forward kinematics at q = (−45°, −45°, −45°, 0).

Reads urdf/pincher.urdf with urdfkin.load("pincher") (meters; the tutorial works in cm), prints the
screw axes ξ̄_1 … ξ̄_4 and T_t^s(0), and the tool pose of Figure 10.2, which the errata gives exactly:
position (24.4246 √½, 24.4246 √½, 10.5 √½) cm, rotation [[√½, 0, √½], [−√½, 0, √½], [0, −1, 0]].
The same arm built from link frames (Eq. 10.2) is compared with it.

Run:  /work/venv/bin/python examples/pincher.py
"""

import numpy as np

import urdfkin
from urdfkin.lie import se3
from urdfkin.links import LinkChain

FIGURE_10_2_DEG = (-45.0, -45.0, -45.0, 0.0)
CM_PER_M = 100.0
RANDOM_CONFIGS = 1000


def fmt(values, decimals=6):
    """'(a, b, ...)' without '-0.000000'."""
    return "(" + ", ".join(f"{np.round(v, 9) + 0.0:.{decimals}f}" for v in values) + ")"


def pincher_link_frames():
    """Eq. 10.2: joint 1 about z, joints 2-4 about their local x axes, 10.5 cm apart; tool 6.5 cm above joint 4."""
    Tz = lambda h: se3.translation([0.0, 0.0, h])  # noqa: E731
    fixed = [np.eye(4), np.eye(4), Tz(0.105), Tz(0.105), Tz(0.065)]
    axes = [[0, 0, 1], [1, 0, 0], [1, 0, 0], [1, 0, 0]]
    return LinkChain(fixed, "RRRR", axes, name="pincher_link_frames")


def main():
    chain = urdfkin.load("pincher")
    print(f"{chain}: joints {', '.join(chain.joint_names)}")
    for j, xi in enumerate(chain.screw_axes):
        print(f"  xi_{j + 1} = {fmt(xi)}   (omega, v), meters")
    print("T_t^s(0) =")
    print(np.round(chain.home, 9) + 0.0)

    q = np.radians(FIGURE_10_2_DEG)
    T = chain.fk(q)
    print(f"Figure 10.2: q = {FIGURE_10_2_DEG} deg")
    print(f"  tool position = {fmt(T[:3, 3])} m = {fmt(T[:3, 3] * CM_PER_M, 2)} cm")
    print("  tool rotation =")
    print(np.round(T[:3, :3], 6) + 0.0)
    half = np.sqrt(0.5)
    exact_p = np.array([24.4246 * half, 24.4246 * half, 10.5 * half]) / CM_PER_M
    exact_R = np.array([[half, 0, half], [-half, 0, half], [0, -1, 0]])
    print(f"  |position - errata| = {np.abs(T[:3, 3] - exact_p).max():.3e} m (errata's 24.4246 is rounded)")
    print(f"  |rotation - errata| = {np.abs(T[:3, :3] - exact_R).max():.3e}")

    links = pincher_link_frames()
    Q = np.random.default_rng(0).uniform(-2.6, 2.6, size=(RANDOM_CONFIGS, 4))
    print(f"max |URDF - link frames| over {RANDOM_CONFIGS} random q: {np.abs(chain.fk(Q) - links.fk(Q)).max():.3e}")


if __name__ == "__main__":
    main()
