"""The backend is chosen explicitly, never by history (urdfkin.backends): the same call on the same
backend gives identical bits whatever ran before in the process, for Chain and for ik.solve."""

import subprocess
import sys

import numpy as np
import pytest

import urdfkin
from urdfkin import backends, ik
from urdfkin.constants import AUTO_COMPILE_BATCH
from urdfkin.errors import InvalidInputError


def test_fk_and_jacobian_give_identical_bits_200_times_with_other_work_in_between():
    chain = urdfkin.load("panda", tip="panda_hand")
    other = urdfkin.load("ur5", tip="tool0")
    q = chain.sample(1, 7)[0]
    batch = chain.sample(AUTO_COMPILE_BATCH + 5, 8)
    first = {b: (chain.fk(q, backend=b), chain.jacobian(q, "body", backend=b)) for b in ("numpy", "compiled")}
    first_auto = chain.fk(q)
    targets = other.fk(other.sample(3, 9))
    for k in range(200):
        if k % 50 == 0:
            ik.solve(other, targets)  # compiled IK
            chain.fk(batch)  # auto: compiled (numba loaded from here on)
            other.jacobian(other.sample(10, k), "space", backend="compiled")
        for b, (T0, J0) in first.items():
            assert np.array_equal(chain.fk(q, backend=b), T0)
            assert np.array_equal(chain.jacobian(q, "body", backend=b), J0)
        assert np.array_equal(chain.fk(q), first_auto)
    assert chain.backend_for(1) == "numpy" and chain.backend_for(AUTO_COMPILE_BATCH) == "compiled"


SOLVE = """
import sys
import numpy as np
import urdfkin
chain = urdfkin.load("panda", tip="panda_hand")
if sys.argv[1] == "busy":
    other = urdfkin.load("ur5", tip="tool0")
    urdfkin.ik.solve(other, other.fk(other.sample(20, 1)))
    chain.fk(chain.sample(50_000, 2)); chain.jacobian(chain.sample(50_000, 3), "body")
    for q in chain.sample(300, 4):
        chain.fk(q, backend="compiled"); chain.jacobian(q, backend="numpy")
targets = chain.fk(chain.sample(8, 5))
r = urdfkin.ik.solve(chain, targets)
one = urdfkin.ik.solve(chain, targets[3], backend="numpy")
print(r.backend, one.backend, r.q.tobytes().hex(), r.history.tobytes().hex(), one.q.tobytes().hex())
"""


def test_ik_solve_gives_identical_bits_whether_or_not_other_kinematics_ran_first():
    runs = []
    for mode in ("fresh", "busy"):
        out = subprocess.run([sys.executable, "-c", SOLVE, mode], capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, out.stderr[-3000:]
        runs.append(out.stdout.split())
    assert runs[0][:2] == ["compiled", "numpy"]
    assert runs[0] == runs[1]


def test_a_chains_backend_and_a_calls_backend():
    chain = urdfkin.load("pincher", backend="numpy")
    assert chain.backend == "numpy" and chain.backend_for(10**6) == "numpy"
    assert chain.backend_for(1, "compiled") == "compiled"
    chain.backend = "auto"
    assert chain.backend_for(AUTO_COMPILE_BATCH - 1) == "numpy"
    for bad in ("fast", None, 3):
        with pytest.raises(InvalidInputError, match="backend"):
            chain.backend = bad
    with pytest.raises(InvalidInputError, match="backend"):
        urdfkin.load("pincher", backend="gpu")
    target = chain.fk(np.array([0.1, 0.2, 0.3, 0.4]))
    assert ik.solve(chain, target, backend="numpy").backend == "numpy"
    chain.backend = "numpy"
    assert ik.solve(chain, target).backend == "numpy"  # the chain's backend is the default
    with pytest.raises(InvalidInputError, match="no kernel"):
        ik.solve(chain, target, method="pinv", backend="compiled")


def test_compiled_without_numba_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(backends, "_NUMBA_INSTALLED", False)
    chain = urdfkin.load("pincher")
    assert chain.backend_for(10**6) == "numpy"
    with pytest.raises(ImportError, match="numba"):
        chain.fk(np.zeros(4), backend="compiled")

