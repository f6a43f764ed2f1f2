"""What the README says ``result.q`` is, checked against what the solvers do."""

from pathlib import Path

import numpy as np

import urdfkin
from urdfkin.ik import solve

README = Path(__file__).resolve().parents[1] / "README.md"
# Figure 8.1: both elbows of the tutorial's 3R arm reaching (5, 5, 0) (errata.md, degrees)
FIG_8_1 = np.radians([[-63.56884, 74.00758, -100.43874], [10.43874, -74.00758, -26.43116]])


def test_closed_form_q_is_the_in_limits_solution_nearest_q0():
    arm = urdfkin.load("planar_3r")
    for k in (0, 1):
        r = solve(arm, [5.0, 5.0, 0.0], kind="planar", method="closed_form", q0=FIG_8_1[k] + 0.2)
        np.testing.assert_allclose(r.q, FIG_8_1[k], atol=1e-6)
    # the solution nearest q0 outside the limits: q is the other one
    from test_ik_closed_form import TUTORIAL_3R, planar_chain

    lower = np.array([-np.pi, -np.pi, -np.pi])
    upper = np.array([np.pi, 0.0, np.pi])  # elbow + (θ2 = 74°) is out
    limited = planar_chain(**TUTORIAL_3R, lower=lower, upper=upper)
    r = solve(limited, [5.0, 5.0, 0.0], kind="planar", method="closed_form", q0=FIG_8_1[0])
    np.testing.assert_allclose(r.q, FIG_8_1[1], atol=1e-6)
    assert r.success


def test_readme_says_what_q_is():
    """It said "the first solution found"; the closed form returns the in-limits one nearest q0."""
    text = " ".join(README.read_text(encoding="utf-8").split())
    assert "first solution found" not in text
    assert "exact solution within the joint limits nearest `q0`" in text
    assert "first attempt that converges" in text
