"""Tutorial §7 (Figure 7.2) and App. C: the columns of the planar RRR arm's Jacobian J(q).

Column j of J(q) is the velocity (dx/dq_j, dy/dq_j, dθ/dq_j) of the tool pose when joint j turns; it is
perpendicular to the line from joint j to the tool and proportional to its length. Printed for the two
configurations of Figure 7.2, beside Eq. 7.1 (the analytic J) and App. C's twists ξ̄'_j = (p_y, −p_x, 1).

Run:  /work/venv/bin/python examples/jacobian_columns.py
"""

import numpy as np

import urdfkin
from urdfkin.planar import PlanarView

FIGURE_7_2_DEG = {"left": (-90.0, 90.0, 0.0), "right": (-90.0, 90.0, -90.0)}
JOINT_COLOURS = ("red", "green", "blue")  # as in Figure 7.2


def eq_7_1(q):
    """Eq. 7.1: the analytic Jacobian of the planar RRR arm."""
    t1, a, b = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array(
        [
            [-3.5 * np.cos(t1) - 3.5 * np.cos(a) - 2.5 * np.cos(b), -3.5 * np.cos(a) - 2.5 * np.cos(b), -2.5 * np.cos(b)],
            [-3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b), -3.5 * np.sin(a) - 2.5 * np.sin(b), -2.5 * np.sin(b)],
            [1.0, 1.0, 1.0],
        ]
    )


def fmt(values):
    """'(a, b, ...)' with 6 decimals and no '-0.000000'."""
    return "(" + ", ".join(f"{np.round(v, 9) + 0.0:.6f}" for v in values) + ")"


def main():
    view = PlanarView(urdfkin.load("planar_3r"))
    for side, q_deg in FIGURE_7_2_DEG.items():
        q = np.radians(q_deg)
        x, y, theta = view.pose(q)
        J = view.jacobian(q)
        points = view.joint_points(q)
        twists = view.unit_twists_at(q)
        print(f"Figure 7.2 {side}: q = {q_deg} deg, tool at {fmt((x, y))}, theta = {np.round(np.degrees(theta), 9) + 0.0:.6f} deg")
        for j in range(view.n):
            print(
                f"  J column {j + 1} ({JOINT_COLOURS[j]}): {fmt(J[:, j])}"
                f"   joint at {fmt(points[j])}, twist xi'_{j + 1} = {fmt(twists[j])}"
            )
        print(f"  max |J - Eq. 7.1| = {np.abs(J - eq_7_1(q)).max():.3e}")


if __name__ == "__main__":
    main()
