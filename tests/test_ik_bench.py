"""urdfkin.ik.bench: the benchmark's Pinocchio side and the shape of its report (a tiny run, not a timing)."""

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.ik import bench

from test_ik_robots import robot


@pytest.mark.parametrize("name", ["panda", "kinova", "scara", "planar_3r"])
def test_pinocchio_model_built_from_a_chain_has_its_kinematics(name):
    chain = urdfkin.load(name) if name in ("scara", "planar_3r") else robot(name).chain
    model, fid = bench.pinocchio_model_from_chain(chain)
    data = model.createData()
    assert model.nq == chain.n
    for q in chain.sample(5, np.random.default_rng(0)):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[fid].homogeneous, chain.fk(q), atol=1e-12)


def test_clik_loop_converges_on_a_target_near_neutral():
    r = robot("ur5")
    T_d = r.pin_fk(np.full(6, 0.2))
    q, it, stopped = bench.clik(r.model, r.frame_id, T_d)
    assert stopped and 0 < it < bench.CLIK_IT_MAX
    np.testing.assert_allclose(r.pin_fk(q), T_d, atol=1e-6)


def test_bench_report_side_by_side():
    b = bench.bench_ik(robot("panda").chain, n_targets=30, n_single=3, n_clik=3)
    assert b["batched"]["targets"] == 30 and b["single"]["targets"] == 3 and b["clik"]["targets"] == 3
    assert b["batched"]["success_rate"] == 1.0
    assert 0.0 <= b["clik"]["success_rate"] <= b["clik"]["converged_rate"] <= 1.0
    text = bench.format_bench(b)
    assert "Pinocchio CLIK" in text and "success within limits" in text and "throughput" in text


def test_bench_has_the_analytic_solver_beside_eaik():
    from urdfkin.ik.bench_analytic import eaik_available

    b = bench.bench_ik(robot("ur5").chain, n_targets=30, n_single=3, n_clik=3)
    a = b["analytic"]
    assert a["urdfkin"]["targets"] == 300 and a["urdfkin"]["success_rate"] == 1.0
    assert 6.0 <= a["urdfkin"]["mean_solutions"] <= 8.0 and a["urdfkin"]["single_us"] > 0
    if eaik_available():
        assert a["agreement"] == {"targets": 30, "same": 30} and a["eaik"]["batched_targets_per_s"] > 0
        assert a["eaik"]["ratio_median"] > 0 and a["eaik"]["single_ratio_median"] > 0
        assert "× EAIK" in bench.format_bench(b) and "(paired calls)" in bench.format_bench(b)
    text = bench.format_bench(b)
    assert "Analytic IK: ur5" in text and "EAIK" in text
    b = bench.bench_ik(urdfkin.load("scara"), n_targets=10, n_single=2, n_clik=2)
    assert "no known decomposition" in b["analytic"]["unavailable"]
    assert "analytic IK: not available" in bench.format_bench(b)
