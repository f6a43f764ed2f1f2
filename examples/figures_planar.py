"""Tutorial figures 2.1, 5.1, 6.1, 6.2, 7.2, 9.1 and B.1, computed with urdfkin, as PNGs.

How each is made (see urdfkin/viz/figures_planar.py for the drawing):
- 2.1, 5.1, 9.1: the arm at q from ``PlanarView(chain)``: joint points ``joint_points(q)`` (where each
  joint axis pierces the plane), tool pose ``transform(q)`` (Eq. 5.3), link frames ``chain.link_poses(q)``.
- 6.1, 6.2: the rest pose's points moved by products of twist exponentials
  ``se2.exp(ξ̄_j θ_j)`` of the unit twists ``PlanarView.unit_twists()`` (Eq. 6.3), not by FK.
- 7.2: the columns of ``PlanarView.jacobian(q)`` (Eq. 7.1) drawn as velocities at the tool.
- B.1: ``se2.exp(ξ̇ t)`` of a constant twist for t in [0, T]: a circle of radius ‖v‖/ω about v⊥/ω.

For your own planar arm pass its URDF (or a name) and pick configurations that suit it:

    python examples/figures_planar.py OUTDIR [ROBOT]

Run:  /work/venv/bin/python examples/figures_planar.py /tmp/figures
"""

import sys
from pathlib import Path

import numpy as np

import urdfkin
from urdfkin.viz import figures_planar as fp
from urdfkin.viz.plot2d import save_png


def main(out_dir: Path, robot: str = "planar_3r") -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    arm = urdfkin.load(robot)  # any planar chain; the defaults below are the tutorial's
    n = arm.n
    made = {
        "2.1": fp.figure_2_1(arm, angle_deg=30.0),
        "5.1": fp.figure_5_1(arm, q_deg=(-30.0, -45.0, -90.0)[:n] + (0.0,) * max(n - 3, 0)),
        "6.1": fp.figure_6_1(arm, angles_deg=(0.0, 45.0, 90.0)),
        "6.2": fp.figure_6_2(arm, angles_deg=(0.0, 45.0, 90.0), theta3_deg=45.0),
        "7.2": fp.figure_7_2(arm, configs_deg={"left": (-90.0, 90.0, 0.0), "right": (-90.0, 90.0, -90.0)}),
        "9.1": fp.figure_9_1(urdfkin.load("planar_redundant"), joint_deg=15.0),
        "B.1": fp.figure_b_1(twist=(1.0, 0.0, 0.5), duration=1.5 * np.pi / 0.5),
    }
    for number, drawn in made.items():
        path = save_png(drawn.fig, out_dir / f"figure_{number.replace('.', '_')}.png")
        print(f"Figure {number}: {path}")
    pose = made["5.1"].data["tool_pose"]
    print(f"Figure 5.1 tool pose (x, y, theta_deg): ({pose[0]:.6f}, {pose[1]:.6f}, {np.degrees(pose[2]):.6f})")
    for side, J in made["7.2"].data["jacobians"].items():
        print(f"Figure 7.2 {side} J(q) columns (vx, vy, w): " + "; ".join(
            "(" + ", ".join(f"{v:.6f}" for v in col) + ")" for col in J.T))
    print(f"Figure B.1 radius ||v||/w: {made['B.1'].data['radius']:.6f}, centre: {made['B.1'].data['centre']}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("figures"), *sys.argv[2:3])
