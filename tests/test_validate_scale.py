"""Validation whose tolerance scales with the robot: a mobile base with ±999,999 m virtual joints passes
(its round-off is ~1e-10 m at 10⁶ m), a millimetre arm is held to 1e-13 m, and real errors are caught
at both sizes; the report states the tolerance."""

from __future__ import annotations

import json

import numpy as np
import pytest

import urdfkin
from urdfkin.cli import main
from urdfkin.model.validation import validate
from urdfkin.report import analyze

from test_validate import _copy  # a UrdfChain with some numbers changed

OLD_ABSOLUTE_TOL = 1e-10
VIRTUAL_RANGE = 999_999.0


def arm_urdf(scale: float, mobile: bool) -> str:
    """A 3-joint arm (links 0.3, 0.4, 0.25 m times ``scale``), on x, y prismatic (±999,999 m) and yaw
    continuous virtual joints when ``mobile``; every origin also rotated (rpy 0.1 0.2 0.3)."""
    links = (["world", "base_x", "base_y"] if mobile else []) + ["base", "upper", "fore", "tool"]
    joints = []
    if mobile:
        lim = f'<limit lower="{-VIRTUAL_RANGE}" upper="{VIRTUAL_RANGE}" effort="1" velocity="1"/>'
        joints += [("x", "prismatic", "world", "base_x", "0 0 0", "1 0 0", lim),
                   ("y", "prismatic", "base_x", "base_y", "0 0 0", "0 1 0", lim),
                   ("yaw", "continuous", "base_y", "base", "0 0 0", "0 0 1", "")]
    lim = '<limit lower="-2" upper="2" effort="1" velocity="1"/>'
    joints += [("shoulder", "revolute", "base", "upper", f"0 0 {0.3 * scale!r}", "0 1 0", lim),
               ("elbow", "revolute", "upper", "fore", f"{0.4 * scale!r} 0 0", "0 1 0", lim),
               ("wrist", "revolute", "fore", "tool", f"{0.25 * scale!r} {0.05 * scale!r} 0", "1 0 0", lim)]
    body = "".join(f'<link name="{n}"/>' for n in links) + "".join(
        f'<joint name="{n}" type="{t}"><parent link="{p}"/><child link="{c}"/><origin xyz="{xyz}" rpy="0.1 0.2 0.3"/>'
        f'<axis xyz="{a}"/>{lim}</joint>' for n, t, p, c, xyz, a, lim in joints)
    return f'<?xml version="1.0"?>\n<robot name="{"mobile" if mobile else "tiny"}">{body}</robot>\n'


@pytest.fixture(scope="module")
def huge(tmp_path_factory):
    path = tmp_path_factory.mktemp("scale") / "mobile.urdf"
    path.write_text(arm_urdf(1.0, mobile=True))
    return path


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    path = tmp_path_factory.mktemp("scale") / "tiny.urdf"
    path.write_text(arm_urdf(1e-3, mobile=False))
    return path


def test_huge_mobile_base_passes_relative_to_its_reach(huge):
    report = validate(huge, samples=50, seed=0)
    d = report.to_dict()
    # the reach: the virtual joints are sampled within ±999,999 m, so the base wanders ~10⁶ m
    assert 1e5 < report.length_scale < 2 * np.sqrt(2) * VIRTUAL_RANGE
    # round-off alone exceeds the old absolute 1e-10 here (the reason for the change) ...
    assert report.max_error > OLD_ABSOLUTE_TOL
    # ... and stays far below 1e-10 relative to the reach
    assert report.passed, d
    assert report.max_relative_error < 1e-13
    assert d["tol_kind"] == "relative" and d["position_tol"] == pytest.approx(1e-10 * report.length_scale)


def test_huge_mobile_base_still_catches_a_millimetre(huge):
    chain = urdfkin.load(huge)
    M = chain.home.copy()
    M[1, 3] += 1e-3  # the tip 1 mm off: 1e-9 of the reach, 10x the tolerance
    report = validate(_copy(chain, home=M), samples=20)
    assert not report.passed
    # the tip moves by P(q)·(0, 1e-3, 0): a rotated 1 mm shift, largest component at most 1 mm
    assert 1e-4 < report.fk_position_max_error <= 1e-3 + 1e-9


def test_tiny_arm_passes_and_a_tenth_of_a_nanometre_on_it_is_caught(tiny):
    report = validate(tiny, samples=50)
    assert report.passed, report.to_dict()
    assert 1e-4 < report.length_scale < 1e-3  # the arm is < 1 mm long
    chain = urdfkin.load(tiny)
    M = chain.home.copy()
    M[0, 3] += 1e-11  # 1e-8 of the arm's size; an absolute 1e-10 would let it pass
    wrong = validate(_copy(chain, home=M), samples=10)
    assert wrong.max_error < OLD_ABSOLUTE_TOL
    assert not wrong.passed and wrong.max_relative_error > 1e-9
    assert any("home pose" in p for p in wrong.yourdfpy_problems)


def test_tiny_arm_jacobian_error_is_caught(tiny):
    chain = urdfkin.load(tiny)
    S = chain.screw_axes.copy()
    S[1, 3] += 1e-12  # a revolute axis moved by 1e-12 m on a sub-millimetre arm (1e-9 relative)
    report = validate(_copy(chain, screw_axes=S), samples=10)
    assert report.jacobian_space_max_error < OLD_ABSOLUTE_TOL
    assert not report.passed


def test_cli_text_and_json_state_the_tolerance(huge, capsys):
    assert main(["validate", str(huge), "--samples", "5"]) == 0
    text = capsys.readouterr().out
    assert "tolerance 1e-10 relative to the length scale L = " in text and "positions within" in text
    assert "max_relative_error" in text and text.rstrip().endswith("passed")
    assert main(["validate", str(huge), "--samples", "5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["tol"] == 1e-10 and data["tol_kind"] == "relative"
    assert data["position_tol"] == pytest.approx(data["tol"] * data["length_scale"])
    assert data["length_scale"] > 1e5 and data["passed"] is True


def test_analyze_report_states_the_tolerance(tiny, tmp_path):
    report = analyze(tiny, out_dir=tmp_path, samples=5, validation_samples=5, html=False)
    v = report["validation"]
    assert v["tol_kind"] == "relative" and v["passed"] is True and v["length_scale"] < 1e-3
    md = (tmp_path / "report.md").read_text()
    assert "relative to the chain's length scale L = " in md and "positions within" in md
