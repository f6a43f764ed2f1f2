"""Every URDF that intake accepts in the bad-input corpus also converts, for every tip, and agrees
with Pinocchio: intake accepting a file must never lead to a crash further down (e.g. one-joint models)."""

from pathlib import Path

import numpy as np
import pytest

import urdfkin
from urdfkin.errors import ChainError
from urdfkin.model.intake import ONE_DOF_TYPES, read_urdf
from urdfkin.model.validation import validate

CORPUS = Path(__file__).parent / "bad_urdf"
ACCEPTED = sorted(CORPUS.glob("ok_*.urdf"))


@pytest.mark.parametrize("path", ACCEPTED, ids=[p.stem for p in ACCEPTED])
def test_accepted_corpus_files_convert_and_validate(path):
    tips = urdfkin.list_tips(path)
    assert tips
    doc = read_urdf(path)
    for tip in tips:
        moving = [j for j in doc.path_to(tip) if j.type in ONE_DOF_TYPES]
        if not moving:  # a chain without a moving joint is refused, with that reason
            with pytest.raises(ChainError, match="no moving joint"):
                urdfkin.load(path, tip=tip)
            continue
        report = validate(path, tip=tip, samples=3, seed=1)
        assert report.to_dict()["passed"], (tip, report.to_dict())


def test_one_joint_model(tmp_path):
    urdf = tmp_path / "one.urdf"
    urdf.write_text(
        """<robot name="one"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    )
    chain = urdfkin.load(urdf)
    assert chain.n == 1 and chain.joint_types == "R"
    # rotation about y through (0, 0, 0.5): (ω, p × ω) = (0, 1, 0, −0.5, 0, 0)
    np.testing.assert_allclose(chain.screw_axes, [[0.0, 1.0, 0.0, -0.5, 0.0, 0.0]], atol=1e-15)
    assert validate(urdf, samples=5).to_dict()["passed"]
