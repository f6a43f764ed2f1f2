"""Tutorial figures 7.1, 7.3, 8.1 and 9.2 (motion control and inverse kinematics) as PNGs.

How each is made (drawing in urdfkin/viz/figures_planar.py):
- 7.1: ``urdfkin.control.joint_control(chain, q_start, q_goal)``: q_{t+1} = q_t + K_p (q_d − q_t);
  the joint path is a straight line in q, the tool's path (``traj.poses``) is curved.
- 7.3: ``urdfkin.control.cartesian_path(chain, q_start, waypoints, kind="planar")``: the setpoint slides
  along straight segments and q_{t+1} = q_t + K_p J(q_t)⁻¹ (ξ_d − ξ(q_t)) follows it (Eq. 7.2).
- 8.1: ``urdfkin.ik.solve(chain, (x, y, θ), kind="planar", method="closed_form")``: both solutions
  (``result.solutions``) of Eq. 8.2–8.3 (as corrected in the errata).
- 9.2: ``urdfkin.ik.solve(..., method="transpose", step_size=α, record_path=True, backend="numpy")``:
  the transpose-Jacobian iteration of Eq. 8.10; ``result.path`` (q per iteration), ``result.history``.

For your own planar arm: ``python examples/figures_motion.py OUTDIR [ROBOT]`` and adapt the
configurations, waypoints and targets below to its workspace.

Run:  /work/venv/bin/python examples/figures_motion.py /tmp/figures
"""

import sys
from pathlib import Path

import numpy as np

import urdfkin
from urdfkin.viz import figures_planar as fp
from urdfkin.viz.plot2d import save_png


def main(out_dir: Path, robot: str = "planar_3r") -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    arm = urdfkin.load(robot)
    made = {
        "7.1": fp.figure_7_1(arm, start_deg=(-30.0, -45.0, -90.0), goal_deg=(60.0, 30.0, -30.0)),
        "7.3": fp.figure_7_3(arm, start_deg=(10.0, -60.0, -60.0),
                             waypoints=[(4.0, 4.0, 0.0), (-2.0, 6.0, np.pi / 2), (2.0, 7.0, np.pi / 4)]),
        "8.1": fp.figure_8_1(arm, target=(5.0, 5.0, 0.0)),
        "9.2": fp.figure_9_2(urdfkin.load("planar_redundant"), target=(2.0, 3.0, 0.0), step=0.01),
    }
    for number, drawn in made.items():
        path = save_png(drawn.fig, out_dir / f"figure_{number.replace('.', '_')}.png")
        print(f"Figure {number}: {path}")
    for q in made["8.1"].data["solutions"]:
        print("Figure 8.1 solution (deg): (" + ", ".join(f"{a:.5f}" for a in np.degrees(q)) + ")")
    history = made["9.2"].data["history"]
    print(f"Figure 9.2 transpose iterations: {len(history) - 1}, error {history[0]:.6f} -> {history[-1]:.3e} m")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("figures"), *sys.argv[2:3])
