"""method="analytic": every solution of 6R arms (UR3/5/10, Puma 560, ABB IRB 140), checked by FK and
against EAIK's exact solutions; known counts (8 for a generic UR5 pose, 4 at a shoulder-singular one);
wrist-singular and unreachable targets; 7R arms with a fixed joint, the Pincher, planar arms; the numpy
reference against the compiled kernels; bad input.

EAIK (pip install eaik) is a test-only peer: the tests that compare with it skip with that reason when it
is missing; every other test runs without it.
"""

import numpy as np
import pytest

import urdfkin
from urdfkin import ik
from urdfkin.chain import Chain
from urdfkin.dh import from_dh
from urdfkin.errors import InvalidInputError
from urdfkin.geometry import axis_lines, relate, robot_scale
from urdfkin.ik.targets import planar_pose
from urdfkin.ik.bench_analytic import eaik_available, eaik_exact, eaik_poses, eaik_robot, same_solutions
from urdfkin.lie import so3

needs_eaik = pytest.mark.skipif(not eaik_available(), reason="EAIK (pip install eaik) is not installed")

TOL = 1e-9  # solve and check every solution to 1e-9 m and 1e-9 rad
N_TARGETS = 2000
HALF_PI = np.pi / 2

# Puma 560, standard DH (θ, d, a, α), Corke's p560 (as tests/test_dh.py).
PUMA_560 = np.array([[0, 0, 0, HALF_PI], [0, 0, 0.4318, 0], [0, 0.15005, 0.0203, -HALF_PI],
                     [0, 0.4318, 0, HALF_PI], [0, 0, 0, -HALF_PI], [0, 0, 0, 0]])
# ABB IRB 140, standard DH (θ, d, a, α) from Corke's Robotics Toolbox, mdl_irb140.m ("IRB 140 data sheet",
# ABB Robotics): an industrial 6R with an offset shoulder (a1 = 0.07 m) and a spherical wrist.
IRB_140 = np.array([[0, 0.352, 0.070, -HALF_PI], [0, 0, 0.360, 0], [0, 0, 0, HALF_PI],
                    [0, 0.380, 0, -HALF_PI], [0, 0, 0, HALF_PI], [0, 0.065, 0, HALF_PI]])


def arm(name):
    if name == "puma560":
        return from_dh(PUMA_560, "standard", name="puma560", lower=[-np.pi] * 6, upper=[np.pi] * 6)
    if name == "irb140":
        return from_dh(IRB_140, "standard", name="irb140", lower=[-np.pi] * 6, upper=[np.pi] * 6)
    # example-robot-data 5.0.0's "ur3" loads the UR5 file: ur3_limited is a real UR3 (README)
    return urdfkin.load({"ur3": "ur3_limited"}.get(name, name), tip="tool0")


ARMS = ["ur3", "ur5", "ur10", "puma560", "irb140"]


def wrapped(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def pose_errors(chain, Q, T):
    """Position and rotation errors of configurations Q (k, n) against a target T (4, 4) or targets
    (k, 4, 4), by the numpy FK."""
    F = chain.fk_reference(Q)
    pe = np.linalg.norm(F[:, :3, 3] - T[..., :3, 3], axis=1)
    re = np.linalg.norm(so3.log(np.swapaxes(F[:, :3, :3], 1, 2) @ T[..., :3, :3]), axis=1)
    return pe, re


@pytest.fixture(scope="module", params=ARMS)
def solved(request):
    chain = arm(request.param)
    Q = chain.sample(N_TARGETS, np.random.default_rng(7))
    T = chain.fk_reference(Q)
    r = ik.solve(chain, T, method="analytic", position_tolerance=TOL, rotation_tolerance=TOL)
    return chain, Q, T, r


def check_solutions(chain, r, Q, T):
    """Solutions first and NaN-padded, each reaching its target by FK to TOL, the source configuration Q
    among them (modulo 2π)."""
    K = r.solutions.shape[1]
    valid = np.isfinite(r.solutions[..., 0])
    assert np.array_equal(valid, np.arange(K) < r.n_solutions[:, None])
    assert np.all(np.isfinite(r.solutions[valid]))
    rows = np.nonzero(valid)[0]
    pe, re = pose_errors(chain, r.solutions[valid], T[rows])
    assert pe.max() <= TOL and re.max() <= TOL
    gap = np.max(np.abs(wrapped(r.solutions - Q[:, None, :])), axis=-1)
    assert np.nanmin(np.where(valid, gap, np.inf), axis=1).max() <= 1e-7


def test_every_solution_reaches_the_target_and_the_source_is_among_them(solved):
    chain, Q, T, r = solved
    assert r.solutions.shape == (N_TARGETS, 8, chain.n) and r.n_solutions.shape == (N_TARGETS,)
    assert np.all(r.success) and np.all(r.n_solutions >= 1)
    check_solutions(chain, r, Q, T)
    assert np.array_equal(r.solutions_within_limits, np.isfinite(r.solutions[..., 0])
                          & np.all((r.solutions >= chain.lower) & (r.solutions <= chain.upper), axis=-1))


@needs_eaik
def test_solution_sets_equal_eaik(solved):
    chain, Q, T, r = solved
    bot = eaik_robot(chain)
    res = bot.IK_batched(eaik_poses(chain, T), 2)
    differ = [i for i in range(N_TARGETS)
              if not same_solutions(r.solutions[i, : r.n_solutions[i]], eaik_exact(res[i], chain.n))]
    assert differ == [], f"{len(differ)} targets differ, e.g. {differ[:5]}"


def test_numpy_reference_equals_the_compiled_kernels(solved):
    chain, Q, T, r = solved
    a = ik.solve(chain, T[:300], method="analytic", position_tolerance=TOL, rotation_tolerance=TOL, backend="numpy")
    b = ik.solve(chain, T[:300], method="analytic", position_tolerance=TOL, rotation_tolerance=TOL, backend="compiled")
    assert np.array_equal(a.n_solutions, b.n_solutions) and np.array_equal(a.n_solutions, r.n_solutions[:300])
    assert np.array_equal(np.isnan(a.solutions), np.isnan(b.solutions))
    assert np.nanmax(np.abs(a.solutions - b.solutions)) <= 1e-9
    assert np.max(np.abs(a.q - b.q)) <= 1e-9 and list(a.message) == list(b.message)
    one = ik.AnalyticIK(chain, position_tolerance=TOL, rotation_tolerance=TOL)  # the one-target kernel
    for i in range(20):
        np.testing.assert_allclose(one.solutions(T[i]), a.solutions[i, : a.n_solutions[i]], atol=1e-9)


# ---------------------------------------------------------------------------------------- known counts
def test_a_generic_ur5_pose_has_eight_solutions():
    chain = arm("ur5")
    T = chain.fk(np.array([0.3, -1.1, 1.2, -0.7, 1.3, 0.4]))
    r = ik.solve(chain, T, method="analytic")
    assert r.n_solutions == 8 and r.solutions.shape == (8, 6) and r.success
    assert np.all(r.solutions_within_limits)
    pe, re = pose_errors(chain, r.solutions, T)
    assert pe.max() < 1e-9 and re.max() < 1e-9
    gaps = np.max(np.abs(wrapped(r.solutions[:, None] - r.solutions[None])), axis=-1) + np.eye(8)
    assert gaps.min() > 1e-3  # eight different configurations
    assert "8 solutions" in r.message


def test_a_shoulder_singular_ur5_pose_has_four():
    """The wrist point (axes 5 ∩ 6) at the distance d of the shoulder offset from axis 1: the two shoulder
    solutions merge, leaving 1 shoulder × 2 wrists × 2 elbows. With axes 2–4 along y at rest and the arm
    along +x, the wrist point's horizontal reach from axis 1 is ρ = a2 cos q2 + a3 cos(q2 + q3) when
    q2 + q3 + q4 = 0 (the last link vertical); ρ = 0 for tan q2 = (a2 + a3 cos q3) / (a3 sin q3). The elbow
    is folded (q3 = 2) so that the flipped wrist, which moves axis 4, keeps it within reach (with q3 = 1
    that branch has no exact solution and the pose has only 2)."""
    chain = arm("ur5")
    lines = axis_lines(chain)
    a2 = lines[2].point[0] - lines[1].point[0]
    a3 = lines[3].point[0] - lines[2].point[0]
    q3 = 2.0
    q2 = np.arctan((a2 + a3 * np.cos(q3)) / (a3 * np.sin(q3)))
    q = np.array([0.4, q2, q3, -q2 - q3, 0.9, -0.3])
    T = chain.fk(q)
    c = relate(lines[4], lines[5], scale=robot_scale(chain)).point  # the wrist point at rest
    wrist = T @ np.linalg.inv(chain.home) @ np.append(c, 1.0)
    d = abs(np.dot(lines[1].direction, c - lines[0].point))  # the shoulder offset along the parallel axes
    assert abs(np.hypot(wrist[0], wrist[1]) - d) < 1e-12  # the construction is shoulder-singular
    r = ik.solve(chain, T, method="analytic")
    assert r.n_solutions == 4 and r.success
    pe, re = pose_errors(chain, r.solutions, T)
    assert pe.max() < 1e-9 and re.max() < 1e-9
    assert np.allclose(wrapped(r.solutions[:, 0] - 0.4), 0.0, atol=1e-6)  # one shoulder: q1 of the source


# ---------------------------------------------------------------------------------------- singular, unreachable
@pytest.mark.parametrize("name, free_joint", [("ur5", 5), ("puma560", 3)])
def test_wrist_singular_target_gives_a_representative_set(name, free_joint):
    """q5 = 0 lines up axes 4 and 6: in the source's branch only a combination of angles is fixed and the
    free one (UR: q6, Puma: q4) is taken from q0; the other branches stay regular."""
    chain = arm(name)
    T = chain.fk(np.array([0.5, -0.8, 0.7, 0.3, 0.0, -0.6]))
    for value in (0.7, 1.3):
        q0 = np.zeros(6)
        q0[free_joint] = value
        r = ik.solve(chain, T, method="analytic", q0=q0)
        assert r.success and r.n_solutions >= 2 and "singular" in r.message and "infinitely many" in r.message
        pe, re = pose_errors(chain, r.solutions, T)
        # the double root q5 = 0 is known to ~√ε ≈ 1.5e-8 rad (rounding of the target): a representative
        # whose free angle moved far from the source's value misses by about that much
        assert pe.max() < 1e-7 and re.max() < 1e-7
        assert np.any(np.abs(wrapped(r.solutions[:, free_joint] - value)) < 1e-12)  # the representative


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_wrist_singular_and_nearly_singular_ur_targets_are_solved(name):
    """θ5 at 0 or π (or within 1e-7 of 0): θ6 is free or ill-conditioned, and axis 6 is offset from axis
    4, so θ6 moves o4; it must be picked where the elbow reaches o4. Before, 2-4 % of these reachable
    targets were "out of reach" (q0's θ6 put o4 beyond the elbow). Every target gets a solution, every
    solution reaches it by FK, on both backends and on one target."""
    chain = arm(name)
    rng = np.random.default_rng(11)
    Q = chain.sample(300, rng)
    Q[:, 4] = rng.choice([0.0, np.pi, 1e-12, 1e-9, -1e-7], 300)
    T = chain.fk_reference(Q)
    for backend in ("numpy", "compiled"):
        r = ik.solve(chain, T, method="analytic", backend=backend)
        assert np.all(r.n_solutions >= 1), (backend, int(np.sum(r.n_solutions == 0)))
        valid = np.isfinite(r.solutions[..., 0])
        pe, re = pose_errors(chain, r.solutions[valid], T[np.nonzero(valid)[0]])
        assert pe.max() <= 1e-6 and re.max() <= 1e-6  # the solve's default tolerances
    for i in range(0, 300, 30):
        one = ik.solve(chain, T[i], method="analytic")
        assert one.n_solutions >= 1 and np.allclose(one.solutions, r.solutions[i, : r.n_solutions[i]], atol=1e-9)


@pytest.mark.parametrize("name", ["pincher", "panda"])
def test_a_target_made_at_the_joint_limits_is_solved_within_them(name):
    """A configuration with every joint at its lower (or upper) limit: its solution comes back ~1e-16 past
    the limit by rounding and was flagged outside ("none within the joint limits", success False); within
    constants.LIMIT_SLACK it is put on the limit. Both backends. (Limits spanning 2π, as the UR arms',
    never showed it: the 2π shift brings such a value back inside.)"""
    chain = urdfkin.load("pincher") if name == "pincher" else urdfkin.load("panda", tip="panda_hand")
    for q in (chain.lower, chain.upper):
        fixed = {"panda_joint7": float(q[6])} if name == "panda" else None
        T = chain.fk(q)
        for backend in ("numpy", "compiled"):
            r = ik.solve(chain, T, method="analytic", fixed=fixed, backend=backend)
            assert r.success and r.within_limits, (backend, r.message)
            at = np.flatnonzero(np.max(np.abs(wrapped(r.solutions - q)), axis=1) <= 1e-9)  # ur3: ±π alike
            assert at.size == 1 and r.solutions_within_limits[at[0]]
            assert chain.within_limits(r.solutions[at[0]])  # on the limits, not past them


def test_unreachable_target_least_squares_answer():
    chain = arm("ur5")
    T = chain.fk(np.array([0.3, -1.1, 1.2, -0.7, 1.3, 0.4]))
    T[:3, 3] += [0.0, 0.0, 2.0]
    for backend in ("numpy", "compiled"):
        r = ik.solve(chain, T, method="analytic", backend=backend)
        assert not r.success and r.n_solutions == 0 and r.solutions.shape == (0, 6)
        assert r.iterations == 0 and r.message.startswith("out of reach")
        assert np.all(np.isfinite(r.q)) and 1.0 < r.position_error < 2.0
        F = chain.fk(r.q)
        assert abs(np.linalg.norm(F[:3, 3] - T[:3, 3]) - r.position_error) < 1e-12
    batch = ik.solve(chain, np.stack([T, chain.fk(np.zeros(6))]), method="analytic")
    assert list(batch.success) == [False, True] and list(batch.n_solutions[:1]) == [0]


# ---------------------------------------------------------------------------------------- other families
@pytest.mark.parametrize("joint", ["panda_joint7", "panda_joint4"])
def test_panda_with_a_joint_fixed(joint):
    chain = urdfkin.load("panda", tip="panda_hand")
    j = chain.joint_names.index(joint)
    Q = chain.sample(300, np.random.default_rng(1))
    Q[:, j] = 0.4
    T = chain.fk(Q)
    fixed = {joint: 0.4}
    r = ik.solve(chain, T, method="analytic", fixed=fixed, position_tolerance=TOL, rotation_tolerance=TOL)
    assert r.solutions.shape == (300, 8, 7) and np.all(r.n_solutions >= 1)
    valid = np.isfinite(r.solutions[..., 0])
    assert np.all(r.solutions[valid][:, j] == 0.4)
    check_solutions(chain, r, Q, T)
    if eaik_available():
        res = eaik_robot(chain, fixed).IK_batched(eaik_poses(chain, T), 2)
        assert all(same_solutions(r.solutions[i, : r.n_solutions[i]], eaik_exact(res[i], 7)) for i in range(300))


def test_pincher_position_and_pitch():
    chain = urdfkin.load("pincher")
    Q = chain.sample(200, np.random.default_rng(2))
    T = chain.fk(Q)
    r = ik.solve(chain, T, method="analytic")
    assert r.solutions.shape == (200, 4, 4) and np.all(r.success) and np.all(r.n_solutions <= 4)
    check_solutions(chain, r, Q, T)
    rolled = T[0] @ np.block([[so3.rotation_about("z", 0.3), np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]])
    r = ik.solve(chain, rolled, method="analytic")  # a roll about the tool axis: not a Pincher pose
    assert not r.success and r.n_solutions == 0


def test_pincher_upright_and_near_it():
    """The tool on axis 1 (the arm upright, as at home) leaves θ1 free in the position but not in the
    rotation: the source configuration must be found whatever q0 says (once reported out of reach unless
    θ1 equalled q0's), also 1e-8 rad and 1e-5 rad away from upright, on both backends and on one target."""
    chain = urdfkin.load("pincher")
    yaw = np.array([-2.5, -0.7, 0.3, 1.1, 2.6])  # within the limits (±150°)
    Q = np.concatenate([np.stack([yaw, np.zeros(5), np.zeros(5), np.zeros(5)], axis=1),
                        np.stack([yaw, np.full(5, 1e-8), np.full(5, -2e-8), np.full(5, 1e-8)], axis=1),
                        np.stack([yaw, np.full(5, 1e-5), np.full(5, 0.3), np.full(5, -0.2)], axis=1)])
    T = chain.fk(Q)
    o1, w1 = chain.screw_axes[0, 3:], chain.screw_axes[0, :3]
    assert np.allclose(np.cross(w1, T[:5, :3, 3]), 0.0, atol=1e-15)  # upright: the tool point on axis 1 (o1 = 0)
    assert np.allclose(o1, 0.0)
    for backend in ("numpy", "compiled"):
        r = ik.solve(chain, T, method="analytic", position_tolerance=TOL, rotation_tolerance=TOL, backend=backend)
        assert np.all(r.success) and np.all(r.n_solutions >= 1), (backend, r.message)
        check_solutions(chain, r, Q, T)
        assert not any("singular" in m for m in r.message)
    for i in range(len(Q)):
        one = ik.solve(chain, T[i], method="analytic", q0=[0.5, 0.2, 0.1, 0.0], position_tolerance=TOL,
                       rotation_tolerance=TOL)
        assert one.success and np.max(np.abs(wrapped(one.q - Q[i]))) <= 1e-7, (i, one.message)


@pytest.mark.parametrize("name, kind", [("planar_3r", "planar"), ("planar_2r", "planar"), ("planar_2r", "position")])
def test_planar_arms_as_the_closed_form(name, kind):
    chain = urdfkin.load(name)
    T = chain.fk(chain.sample(50, np.random.default_rng(3)))
    target = T[:, :3, 3] if kind == "position" else np.stack(
        [T[:, 0, 3], T[:, 1, 3], np.arctan2(T[:, 1, 0], T[:, 0, 0])], axis=1)
    a = ik.solve(chain, target, kind=kind, method="analytic")
    c = ik.solve(chain, target, kind=kind, method="closed_form")
    assert np.array_equal(a.n_solutions, c.n_solutions) and np.all(a.success == c.success)
    for i in range(50):
        assert same_solutions(a.solutions[i, : a.n_solutions[i]], c.solutions[i][np.isfinite(c.solutions[i, :, 0])])


def test_solutions_shifted_into_the_limits():
    ur5 = arm("ur5")
    lower = np.array([0.0, -np.pi, -np.pi, -np.pi, -np.pi, -np.pi])
    upper = np.array([2 * np.pi, np.pi, np.pi, np.pi, np.pi, np.pi])
    chain = Chain(ur5.screw_axes, ur5.home, lower=lower, upper=upper)
    T = chain.fk(np.array([-2.0, -1.1, 1.2, -0.7, 1.3, 0.4]))  # q1 = −2 is outside, −2 + 2π inside
    r = ik.solve(chain, T, method="analytic")
    assert r.success and r.n_solutions == 8 and np.all(r.solutions_within_limits)
    assert np.all((r.solutions[:, 0] >= 0) & (r.solutions[:, 0] <= 2 * np.pi))
    source = np.array([-2.0 + 2 * np.pi, -1.1, 1.2, -0.7, 1.3, 0.4])
    assert np.min(np.max(np.abs(r.solutions - source), axis=1)) < 1e-9  # shifted by 2π, not wrapped


def test_q_is_the_solution_nearest_q0():
    chain = arm("ur5")
    T = chain.fk(np.array([0.3, -1.1, 1.2, -0.7, 1.3, 0.4]))
    every = ik.solve(chain, T, method="analytic").solutions
    for k in (0, 3, 6):
        r = ik.solve(chain, T, method="analytic", q0=every[k] + 0.05)
        np.testing.assert_allclose(r.q, every[k], atol=1e-9)
    assert r.to_dict()["n_solutions"] == 8 and len(r.to_dict()["solutions_within_limits"]) == 8


def test_planar_pose_targets_and_kinds():
    chain = urdfkin.load("planar_3r")
    T = chain.fk(np.array([0.3, 0.5, -0.4]))
    r = ik.solve(chain, T, method="analytic")  # a pose in the arm's plane
    assert r.success and r.n_solutions == 2
    np.testing.assert_allclose(planar_pose(chain.fk(r.q)), planar_pose(T), atol=1e-12)


# ---------------------------------------------------------------------------------------- bad input
def test_unknown_family_and_bad_input_errors():
    with pytest.raises(InvalidInputError, match=r"no known decomposition for scara .*iterative"):
        ik.solve(urdfkin.load("scara"), np.eye(4), method="analytic")
    panda = urdfkin.load("panda", tip="panda_hand")
    with pytest.raises(InvalidInputError, match=r"fixed=\{name: value\}"):
        ik.solve(panda, np.eye(4), method="analytic")
    with pytest.raises(InvalidInputError, match="has no joint 'elbow'"):
        ik.solve(panda, np.eye(4), method="analytic", fixed={"elbow": 0.0})
    with pytest.raises(InvalidInputError, match="must be finite"):
        ik.solve(panda, np.eye(4), method="analytic", fixed={"panda_joint7": float("nan")})
    ur5 = arm("ur5")
    with pytest.raises(InvalidInputError, match="takes pose targets"):
        ik.solve(ur5, [0.3, 0.1, 0.4], kind="position", method="analytic")
    with pytest.raises(InvalidInputError, match="only method 'analytic'"):
        ik.solve(ur5, np.eye(4), method="lm", fixed={"shoulder_pan_joint": 0.0})
    with pytest.raises(InvalidInputError, match="position_tolerance"):
        ik.solve(ur5, np.eye(4), method="analytic", position_tolerance=-1.0)


def test_approximate_axes_are_refined_by_newton_steps():
    """xarm7's URDF writes rpy 1.5708: its axes meet only to ~2e-6 of its size, so the subproblems' answers
    miss by ~1e-6 m; Newton steps bring them to rounding."""
    from urdfkin.ik.decompose import decompose

    chain = urdfkin.load("xarm7")
    fixed = {"joint7": 0.5}
    dec = decompose(chain, fixed)
    assert dec.approximate and "Newton" in dec.description
    Q = chain.sample(300, np.random.default_rng(4))
    Q[:, 6] = 0.5
    T = chain.fk(Q)
    r = ik.solve(chain, T, method="analytic", fixed=fixed, position_tolerance=TOL, rotation_tolerance=TOL)
    valid = np.isfinite(r.solutions[..., 0])
    pe, re = pose_errors(chain, r.solutions[valid], T[np.nonzero(valid)[0]])
    assert pe.max() <= TOL and re.max() <= TOL
    gap = np.where(valid, np.max(np.abs(wrapped(r.solutions - Q[:, None, :])), axis=-1), np.inf)
    assert np.mean(gap.min(axis=1) <= 1e-7) >= 0.98  # the source, but near singular poses


def test_analytic_ik_object_checks_its_input():
    solver = ik.AnalyticIK(arm("ur5"))
    with pytest.raises(InvalidInputError, match="NaN or inf"):
        solver.solutions(np.full((4, 4), np.nan))
    with pytest.raises(InvalidInputError, match=r"\(4, 4\)"):
        solver.solutions(np.eye(3))
    xarm = ik.AnalyticIK(urdfkin.load("xarm7"), fixed={"joint7": 0.5})  # approximate axes: refined in numpy
    q = np.array([0.3, -0.4, 0.2, 0.9, -0.3, 1.0, 0.5])
    S = xarm.solutions(xarm.chain.fk(q))
    assert np.min(np.max(np.abs(wrapped(S - q)), axis=1)) < 1e-7
