"""Counted nouns in messages: "1 joint", "1 robot", "1 attempt" — never "1 joints"."""

import numpy as np

from urdfkin.chain import Chain
from urdfkin.ik import solve
from urdfkin.model.sweep import RobotSweep, markdown_table
from urdfkin.wording import counted


def test_counted():
    assert [counted(k, "joint") for k in (0, 1, 2)] == ["0 joints", "1 joint", "2 joints"]
    assert counted(1, "leaf") == "1 leaf" and counted(3, "leaf") == "3 leaves"
    assert counted(2, "joint variable") == "2 joint variables"


def test_one_joint_chain_and_one_attempt():
    home = np.eye(4)
    home[:3, 3] = (1.0, 0.0, 0.0)  # tip on a unit circle about z
    chain = Chain(np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]), home, lower=[-1.0], upper=[1.0])
    assert "1 joint R" in repr(chain)
    # inside the reach bound (so it is attempted) but off the circle: no solution after one attempt
    r = solve(chain, [0.5, 0.0, 0.0], kind="position", method="dls", max_restarts=0, max_iterations=3,
              backend="numpy")
    assert not r.success and r.attempts == 1
    assert "after 1 attempt (3 iterations)" in r.message, r.message


def test_sweep_summary_of_one_robot():
    one = RobotSweep(robot="r", chains=1, passed=1, max_dof=1)
    text = markdown_table([one], samples=1, seed=0, tol=1e-10)
    assert "**1 robot read, 1 chain, 1 agree" in text and "0 robots and 0 chains refused" in text
