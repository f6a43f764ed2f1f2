"""The compiled paths of Chain.fk / link_poses / jacobian (urdfkin.kernels.fk) against the numpy
reference (fk_reference, ...) and against Pinocchio computed here: every shape, single and batched,
serial and parallel blocks, the chunked path, mimic coupling, prismatic and helical joints, large and
non-finite angles. Correctness only: the benchmarks (urdfkin bench) are not tests."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from urdfkin import chain as chain_module
from urdfkin.kernels import fk as kb
from urdfkin.lie import se3
from urdfkin.chain import Chain, Coupling
from urdfkin.errors import InvalidInputError
from urdfkin.model.loading import load_robot
from urdfkin.lie.screws import pin_jacobian_to_ours
from urdfkin.model.validation import pinocchio_reference

CASES = Path(__file__).parent / "urdf_cases"
FRAMES = ("space", "body", "world_aligned")
TOL = 1e-12  # compiled vs reference (both double precision, same formulas up to rounding)
PIN_TOL = 1e-10


COMPILED = "compiled"  # every chain here computes with the compiled kernels, whatever the batch size


def pinocchio_chain(seed, types):
    """A random serial chain built twice: a Pinocchio model (unaligned revolute "R", prismatic "P" and
    helical "H" joints with pitch 0.05 m/rad, random placements) and the POE screw axes derived here
    from the same placements: ω = R a, v = p × ω + h ω (h = pitch; prismatic (0, R a))."""
    rng = np.random.default_rng(seed)
    model = pin.Model()
    parent, T, S = 0, np.eye(4), []
    for i, kind in enumerate(types):
        placement = se3.exp(np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 3)]))
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        pitch = 0.05 if kind == "H" else 0.0
        joint = {"R": lambda: pin.JointModelRevoluteUnaligned(axis), "P": lambda: pin.JointModelPrismaticUnaligned(axis),
                 "H": lambda: pin.JointModelHelicalUnaligned(axis, pitch)}[kind]()
        parent = model.addJoint(parent, joint, pin.SE3(placement[:3, :3], placement[:3, 3]), f"j{i}")
        T = T @ placement
        w = T[:3, :3] @ axis
        S.append(np.concatenate([np.zeros(3), w]) if kind == "P" else np.concatenate([w, np.cross(T[:3, 3], w) + pitch * w]))
    tool = se3.exp(rng.normal(size=6) * 0.5)
    fid = model.addFrame(pin.Frame("tool", parent, pin.SE3(tool[:3, :3], tool[:3, 3]), pin.FrameType.OP_FRAME))
    chain = Chain(np.array(S), T @ tool, joint_types=types.replace("H", "R"), backend=COMPILED)
    return chain, model, fid


def pinocchio_fk_jacobians(model, fid, q):
    """Pinocchio's T_world_tool and our three Jacobians (rows (ω; v)) at q (n,) of a model whose q is ours."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    T = data.oMf[fid].homogeneous
    J = {f: pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, q, fid, ref).reshape(6, model.nv))
         for f, ref in zip(FRAMES, (pin.WORLD, pin.LOCAL, pin.LOCAL_WORLD_ALIGNED))}
    return T, J


@pytest.mark.parametrize("types, seed", [("RRRRRRR", 1), ("RRPRRP", 2), ("PRHRP", 3), ("HH", 4), ("P", 5)])
def test_single_and_batched_match_pinocchio_and_reference(types, seed):
    chain, model, fid = pinocchio_chain(seed, types)
    Q = np.random.default_rng(seed).uniform(-3, 3, (300, chain.n))  # several sine quadrants
    T_batch = chain.fk(Q)
    J_batch = {f: chain.jacobian(Q, f) for f in FRAMES}
    np.testing.assert_allclose(T_batch, chain.fk_reference(Q), atol=TOL, rtol=0)
    for f in FRAMES:
        np.testing.assert_allclose(J_batch[f], chain.jacobian_reference(Q, f), atol=TOL, rtol=0)
    for k in range(0, len(Q), 37):
        T_pin, J_pin = pinocchio_fk_jacobians(model, fid, Q[k])
        T_one = chain.fk(Q[k])
        assert T_one.shape == (4, 4)
        np.testing.assert_allclose(T_one, T_pin, atol=PIN_TOL, rtol=0)
        np.testing.assert_allclose(T_batch[k], T_pin, atol=PIN_TOL, rtol=0)
        for f in FRAMES:
            J_one = chain.jacobian(Q[k], f)
            assert J_one.shape == (6, chain.n)
            np.testing.assert_allclose(J_one, J_pin[f], atol=PIN_TOL, rtol=0)
            np.testing.assert_allclose(J_batch[f][k], J_pin[f], atol=PIN_TOL, rtol=0)


@pytest.mark.parametrize("urdf, tip", [("axes.urdf", "tool"), ("mimic.urdf", "tool")])
def test_urdf_chains_with_mimic_continuous_prismatic_match_pinocchio(urdf, tip):
    """axes.urdf: unaligned, negative, continuous and prismatic joints; mimic.urdf: coupled factors (m > n),
    checked with Pinocchio's own mimic support through validation.pinocchio_reference."""
    loaded = load_robot(CASES / urdf, tip, backend=COMPILED)
    chain = loaded.chain
    Q = chain.sample(40, np.random.default_rng(7))
    if urdf == "mimic.urdf":
        assert chain.m > chain.n
    T = chain.fk(Q)
    L = chain.link_poses(Q)
    J = {f: chain.jacobian(Q, f) for f in FRAMES}
    np.testing.assert_allclose(L, chain.link_poses_reference(Q), atol=TOL, rtol=0)
    for k, q in enumerate(Q):
        ref = pinocchio_reference(loaded, loaded.pinocchio_q(q))
        np.testing.assert_allclose(T[k], ref["fk"], atol=PIN_TOL, rtol=0)
        np.testing.assert_allclose(chain.fk(q), ref["fk"], atol=PIN_TOL, rtol=0)
        for f in FRAMES:
            np.testing.assert_allclose(J[f][k], ref[f], atol=PIN_TOL, rtol=0)
            np.testing.assert_allclose(chain.jacobian(q, f), ref[f], atol=PIN_TOL, rtol=0)


def test_panda_link_poses_match_pinocchio_link_frames():
    loaded = load_robot("panda", "panda_hand_tcp", backend=COMPILED)
    chain = loaded.chain
    Q = chain.sample(20, np.random.default_rng(8))
    L = chain.link_poses(Q)
    model, data = loaded.model, loaded.data
    ids = [model.getFrameId(name, pin.FrameType.BODY) for name in chain.link_names]
    for k, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, loaded.pinocchio_q(q))
        T_base = data.oMf[loaded.base_frame_id].homogeneous
        for i, fid in enumerate(ids):
            np.testing.assert_allclose(L[k, i], np.linalg.inv(T_base) @ data.oMf[fid].homogeneous, atol=PIN_TOL)
        np.testing.assert_allclose(chain.link_poses(q), L[k], atol=TOL)


def test_coupling_with_multiplier_and_offset_is_the_chain_rule():
    """θ = (q0, q1, 2 q1 + 0.1, −0.5 q0): the compiled FK equals the uncoupled chain at the expanded angles,
    the compiled Jacobian the sum of the uncoupled columns weighted by the multipliers."""
    base, _, _ = pinocchio_chain(9, "RRPR")
    idx, mult, off = np.array([0, 1, 1, 0]), np.array([1.0, 1.0, 2.0, -0.5]), np.array([0.0, 0.0, 0.1, 0.0])
    coupled = Chain(base.screw_axes, base.home, coupling=Coupling(idx, mult, off), backend=COMPILED)
    Q = np.random.default_rng(9).uniform(-2, 2, (50, 2))
    theta = Q[:, idx] * mult + off
    np.testing.assert_allclose(coupled.fk(Q), base.fk_reference(theta), atol=TOL, rtol=0)
    for f in FRAMES:
        Jf = base.jacobian_reference(theta, f)
        expected = np.stack([Jf[..., 0] + -0.5 * Jf[..., 3], Jf[..., 1] + 2.0 * Jf[..., 2]], axis=-1)
        np.testing.assert_allclose(coupled.jacobian(Q, f), expected, atol=TOL, rtol=0)
        np.testing.assert_allclose(coupled.jacobian(Q[3], f), expected[3], atol=TOL, rtol=0)


# ---------------------------------------------------------------------------------------------- shapes
def test_every_shape_and_dtype():
    chain, _, _ = pinocchio_chain(10, "RRPR")
    rng = np.random.default_rng(10)
    Q = rng.uniform(-1, 1, (2, 3, chain.n))
    cases = [Q, Q[0], Q[0, 0], Q[:, :0], np.asfortranarray(Q[0]), Q[:, ::2], Q.astype(np.float32),
             np.array([[1, 0, 2, -1]]), Q[0].tolist(), Q[0, 0].tolist(), np.zeros((0, chain.n))]
    for q in cases:
        ref_q = np.asarray(q, dtype=float)
        lead = ref_q.shape[:-1]
        T = chain.fk(q)
        assert T.shape == lead + (4, 4)
        np.testing.assert_allclose(T, chain.fk_reference(ref_q), atol=TOL, rtol=0)
        assert chain.link_poses(q).shape == lead + (chain.m, 4, 4)
        np.testing.assert_allclose(chain.link_poses(q), chain.link_poses_reference(ref_q), atol=TOL, rtol=0)
        for f in FRAMES:
            J = chain.jacobian(q, f)
            assert J.shape == lead + (6, chain.n)
            np.testing.assert_allclose(J, chain.jacobian_reference(ref_q, f), atol=TOL, rtol=0)


def test_serial_parallel_and_chunked_paths_agree(monkeypatch):
    """Batches above PARALLEL_MIN use prange; inputs that need converting go chunk by chunk. Shrink both
    thresholds so one small batch takes every path, uneven block and chunk ends included."""
    chain, _, _ = pinocchio_chain(11, "RPRRH")
    Q = np.random.default_rng(11).uniform(-3, 3, (3 * kb.BLOCK + 5, chain.n))
    inputs = (Q, Q.astype(np.float32), np.asfortranarray(Q), np.repeat(Q, 2, axis=0)[::2])
    expected = [(chain.fk_reference(q), chain.jacobian_reference(q, "body")) for q in inputs]
    for parallel_min in (10**9, 1):
        monkeypatch.setattr(kb, "PARALLEL_MIN", parallel_min)
        for chunk in (chain_module.CHUNK_SIZE, 100, 1):
            monkeypatch.setattr(chain_module, "CHUNK_SIZE", chunk)
            for q, (T, J) in zip(inputs, expected):
                np.testing.assert_allclose(chain.fk(q), T, atol=TOL, rtol=0)
                np.testing.assert_allclose(chain.jacobian(q, "body"), J, atol=TOL, rtol=0)
    expected_T = expected[0][0]
    coef = chain.packed
    T1, T2 = np.empty_like(expected_T), np.empty_like(expected_T)
    no_links = np.empty((0, chain.m, 4, 4))
    assert kb.fk_batch(coef, Q, T1, no_links) == 0 and kb.fk_batch_parallel(coef, Q, T2, no_links) == 0
    np.testing.assert_array_equal(T1, T2)


def test_out_argument_and_fk_chunks():
    chain, _, _ = pinocchio_chain(12, "RRPR")
    Q = np.random.default_rng(12).uniform(-2, 2, (1000, chain.n))
    out = np.full((1000, 4, 4), np.nan)
    assert chain.fk(Q, out=out) is out
    np.testing.assert_allclose(out, chain.fk_reference(Q), atol=TOL, rtol=0)
    J = np.empty((1000, 6, chain.n))
    assert chain.jacobian(Q, "world_aligned", out=J) is J
    np.testing.assert_allclose(J, chain.jacobian_reference(Q, "world_aligned"), atol=TOL, rtol=0)
    one = np.empty((4, 4))
    np.testing.assert_allclose(chain.fk(Q[0], out=one), chain.fk_reference(Q[0]), atol=TOL)
    pieces = list(chain.fk_chunks(Q, chunk_size=333))
    assert [s for s, _ in pieces] == [0, 333, 666, 999]
    np.testing.assert_allclose(np.concatenate([T for _, T in pieces]), chain.fk_reference(Q), atol=TOL, rtol=0)
    assert list(chain.fk_chunks(Q[:0])) == []
    for bad in (np.empty((999, 4, 4)), np.empty((1000, 4, 4), dtype=np.float32), np.empty((1000, 4, 4, 2))[..., 0]):
        with pytest.raises(InvalidInputError, match="out:"):
            chain.fk(Q, out=bad)
    for bad_size in (0, -3, 2.5):
        with pytest.raises(InvalidInputError, match="chunk_size"):
            list(chain.fk_chunks(Q, chunk_size=bad_size))
    with pytest.raises(InvalidInputError, match="4 joint variables"):
        list(chain.fk_chunks(np.zeros((10, 3))))


# ---------------------------------------------------------------------------------------------- angles and errors
def test_sine_and_versine_polynomials():
    """fdlibm's reduction and polynomials against math.sin / math.cos: quadrant edges, tiny and large angles;
    the versine of tiny angles keeps its relative accuracy (1 − cos x would round to 0)."""
    x = np.concatenate([np.linspace(-20, 20, 4001), np.arange(-8, 9) * np.pi / 4, np.arange(-8, 9) * np.pi / 2 + 1e-12,
                        np.geomspace(1e-12, 1, 200), -np.geomspace(1e-12, 1, 50), np.linspace(-kb.FAST_SINCOS_LIMIT,
                        kb.FAST_SINCOS_LIMIT, 1001)])
    for xi in x:
        s, v = kb._sin_versine(float(xi))
        assert abs(s - math.sin(xi)) <= 4e-16
        assert abs(v - (1.0 - math.cos(xi))) <= 4e-16
    for xi in np.geomspace(1e-9, 1e-3, 30):
        assert abs(kb._sin_versine(float(xi))[1] - 2 * math.sin(xi / 2) ** 2) <= 1e-15 * (xi * xi / 2)


def test_large_and_tiny_angles():
    chain, model, fid = pinocchio_chain(13, "RPRH")
    Q = np.array([[1e6, 0.3, -2e5, 1e-12], [3e5 + 0.5, -0.7, 1e7, -7.0], [1e-300, 0.0, -0.0, 5e-8]])
    # the reference's angle is ‖ω θ‖, which equals θ only to an ulp of θ (2e-9 at 1e7)
    tol = {"atol": 1e-8, "rtol": 0}
    np.testing.assert_allclose(chain.fk(Q), chain.fk_reference(Q), **tol)
    for q in Q:
        np.testing.assert_allclose(chain.fk(q), chain.fk_reference(q), **tol)
        np.testing.assert_allclose(chain.jacobian(q, "body"), chain.jacobian_reference(q, "body"), **tol)
    np.testing.assert_allclose(chain.fk(Q[2]), pinocchio_fk_jacobians(model, fid, Q[2])[0], atol=PIN_TOL)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_q_is_refused_like_the_reference(bad):
    chain, _, _ = pinocchio_chain(14, "RRP")
    q = np.array([0.1, bad, 0.2])
    Q = np.zeros((kb.BLOCK * 2 + 3, 3))
    Q[kb.BLOCK + 7, 2] = bad
    for args in ((q,), (Q,), (Q.astype(np.float32),), (q.tolist(),)):
        with pytest.raises(InvalidInputError) as expected:
            chain.fk_reference(*args)
        for call in (chain.fk, chain.link_poses, lambda a: chain.jacobian(a, "body"), lambda a: chain.fk(a, out=None)):
            with pytest.raises(InvalidInputError) as got:
                call(*args)
            assert str(got.value) == str(expected.value)


def test_a_variable_that_drives_no_joint_is_refused():
    """A coupling with a gap (variable 1 moves nothing) would make a variable whose NaN no kernel reads."""
    base, _, _ = pinocchio_chain(20, "RR")
    with pytest.raises(InvalidInputError, match="every variable"):
        Chain(base.screw_axes, base.home, coupling=Coupling(np.array([0, 2]), np.ones(2), np.zeros(2)))


def test_angle_overflow_from_a_huge_multiplier_is_refused():
    base, _, _ = pinocchio_chain(15, "RR")
    chain = Chain(base.screw_axes, base.home, coupling=Coupling(np.array([0, 1]), np.array([1.0, 1e308]), np.zeros(2)),
                  backend=COMPILED)
    with pytest.raises(InvalidInputError, match="not finite"):
        chain.fk(np.array([[0.0, 10.0]]))


def test_wrong_shapes_are_refused_with_the_reference_messages():
    chain, _, _ = pinocchio_chain(16, "RRP")
    for q in (np.zeros(2), np.zeros((4, 2)), 3.0, "x", np.zeros((2, 4))[:, :2], [[0.0, 1.0, 2.0], [1.0]]):
        with pytest.raises(InvalidInputError) as expected:
            chain.check_q(q)
        with pytest.raises(InvalidInputError) as got:
            chain.fk(q)
        assert str(got.value) == str(expected.value)
    with pytest.raises(InvalidInputError, match="frame"):
        chain.jacobian(np.zeros(3), "tool")


# ---------------------------------------------------------------------------------------------- backend and packing
def test_numpy_backend_is_the_reference_bit_for_bit():
    chain, _, _ = pinocchio_chain(17, "RRPR")
    Q = np.random.default_rng(17).uniform(-1, 1, (3000, chain.n))
    chain.backend = "numpy"
    assert np.array_equal(chain.fk(Q), chain.fk_reference(Q))
    assert np.array_equal(chain.fk(Q[0]), chain.fk_reference(Q[0]))
    assert np.array_equal(chain.jacobian(Q[:5], "body"), chain.jacobian_reference(Q[:5], "body"))
    with pytest.raises(InvalidInputError, match="backend"):
        chain.backend = "fast"
    with pytest.raises(InvalidInputError, match="backend"):
        chain.fk(Q[0], backend="fast")


def test_kinematic_arrays_are_read_only_and_replacing_them_repacks():
    chain, _, _ = pinocchio_chain(18, "RRR")
    q = np.array([0.3, -0.2, 0.9])
    before = chain.fk(q)
    for a in (chain.screw_axes, chain.home, chain.link_homes, chain.coupling.multiplier):
        with pytest.raises(ValueError):
            a[..., 0] = 1.0
    shift = se3.translation([0.0, 0.0, 0.25])
    chain.home = chain.home @ shift  # a new array: the kernels must see it
    np.testing.assert_allclose(chain.fk(q), before @ shift, atol=TOL)
    np.testing.assert_allclose(chain.fk(q[None])[0], before @ shift, atol=TOL)


def test_constructor_does_not_freeze_the_callers_arrays():
    base, _, _ = pinocchio_chain(19, "RR")
    S, M, idx = np.array(base.screw_axes), np.array(base.home), np.array([0, 1])
    Chain(S, M, coupling=Coupling(idx, np.ones(2), np.zeros(2)))
    assert S.flags.writeable and M.flags.writeable and idx.flags.writeable


AUTO_SCRIPT = """
import sys
import numpy as np
import urdfkin
from urdfkin.constants import AUTO_COMPILE_BATCH
chain = urdfkin.load("pincher")
for _ in range(200):
    chain.fk(np.zeros(chain.n)); chain.jacobian(np.zeros((3, chain.n)), "body")
print("numba" in sys.modules, chain.backend_for(1), chain.backend_for(AUTO_COMPILE_BATCH))
chain.fk(np.zeros((AUTO_COMPILE_BATCH, chain.n)))
print("numba" in sys.modules)
"""


def test_auto_backend_leaves_numba_alone_for_one_off_calls():
    """Small calls, however many, must not pay for importing numba; a large batch loads the kernels."""
    out = subprocess.run([sys.executable, "-c", AUTO_SCRIPT], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.split() == ["False", "numpy", "compiled", "True"]


# ---------------------------------------------------------------------------------------------- the benchmark's other side
@pytest.mark.parametrize("robot, tip, reduced", [("panda", "panda_hand_tcp", True), (CASES / "mimic.urdf", "tool", False)])
def test_bench_pinocchio_side_computes_the_same_kinematics(robot, tip, reduced):
    """urdfkin bench compares against Pinocchio loops: their model (reduced to the chain's joints when there is
    no mimic joint) and q map must give the chain's poses and Jacobians, or the ratios compare different work."""
    from urdfkin.bench import PinocchioSide, markdown_table, _row

    loaded = load_robot(robot, tip)
    chain = loaded.chain
    side = PinocchioSide(loaded)
    assert side.reduced is reduced and side.base_is_world
    Q = chain.sample(6, np.random.default_rng(21))
    Qp = side.q(Q)
    T = np.empty((6, 4, 4))
    side.fk_loop(Qp, T)
    np.testing.assert_allclose(T, chain.fk_reference(Q), atol=PIN_TOL)
    if reduced:  # the Jacobian columns are the chain's variables
        for frame in ("space", "body"):
            J = np.empty((6, 6, side.model.nv))
            side.jacobian_loop(Qp, frame, J)
            np.testing.assert_allclose(pin_jacobian_to_ours(J), chain.jacobian_reference(Q, frame), atol=PIN_TOL)
    row = _row("fk", "batched", 1000, 0.002, 0.05, 1.5)
    assert (row["throughput_per_s"], row["pinocchio_throughput_per_s"], row["ratio"]) == (5e5, 2e4, 25.0)
    assert "| fk | batched |" in markdown_table({"machine": {"cpu": "x"}, "rows": [row]})
