"""report.md as text: round-off printed as 0, no "-0.000000", no repeated joint names, units, plurals."""

import re

import pytest

from urdfkin.report import analyze

CASES = __import__("pathlib").Path(__file__).parent / "urdf_cases"
E_NUMBER = re.compile(r"-?\d\.\d+e-(\d+)")


def _section(md: str, heading: str) -> str:
    start = md.index(heading)
    end = md.find("\n## ", start + 1)
    return md[start:end if end > 0 else None]


@pytest.fixture(scope="module")
def panda_md(tmp_path_factory):
    out = tmp_path_factory.mktemp("panda")
    analyze("panda", "panda_hand", out_dir=out, samples=20, validation_samples=2, html=False)
    return (out / "report.md").read_text()


def test_round_off_is_printed_as_zero(panda_md):
    """panda's screw axes hold 2.22e-16, 4.44e-16 and 1.97e-31 from the rpy products: geometry 0."""
    for heading in ("## Screw axes", "## Home pose", "## Sampled workspace"):
        text = _section(panda_md, heading)
        tiny = [m.group(0) for m in E_NUMBER.finditer(text) if int(m.group(1)) >= 13]
        assert tiny == [], (heading, tiny)
        assert "-0.0000" not in text
    assert "(0.0880, 0.0000, 0.0000)" in _section(panda_md, "## Screw axes")  # joint 7's axis point


def test_a_real_small_value_is_kept(tmp_path):
    """ur5's wrist axis is off z by 9.8e-12 in the URDF's own numbers: above round-off, still shown."""
    analyze("ur5", "tool0", out_dir=tmp_path, samples=5, validation_samples=2, html=False)
    text = _section((tmp_path / "report.md").read_text(), "## Screw axes")
    assert re.search(r"9\.\d\de-12", text)


def test_no_joint_name_repeated_on_a_row(panda_md):
    for heading in ("## Joints", "## Screw axes"):
        rows = [line for line in _section(panda_md, heading).splitlines() if line.startswith("| panda_joint")]
        assert len(rows) == 7
        for row in rows:
            name = row.split("|")[1].strip()
            assert row.count(name) == 1, row
    assert "-3.0718 rad | -0.0698 rad" in _section(panda_md, "## Joints")


def test_mimic_chains_keep_the_factor_map_and_prismatic_limits_are_metres(tmp_path):
    analyze(CASES / "mimic.urdf", "tool", out_dir=tmp_path, samples=5, validation_samples=2, html=False)
    md = (tmp_path / "report.md").read_text()
    assert "| j2 | j1 | -0.500·q + 0.200 |" in _section(md, "## Screw axes")
    assert "| j3 | prismatic | P | 0.0000 m | 0.2000 m |" in _section(md, "## Joints")


def test_one_sample_is_singular(tmp_path):
    analyze("planar_2r", out_dir=tmp_path, samples=1, validation_samples=1, html=False)
    md = (tmp_path / "report.md").read_text()
    assert "1 random configuration (seed" in md and "over 1 sample |" in md and "over 1 configuration within" in md
    assert "1 samples" not in md and "1 configurations" not in md
