"""xacro input: expansion in a limited, confined child (urdfkin.model.xacro), then the usual intake.

The xacro files are written here; the expected chain is derived by hand from them."""

from __future__ import annotations

import json
import os
import sys

import numpy as np
import pytest

import urdfkin
from urdfkin import errors as E
from urdfkin.cli import main
from urdfkin.model.robots import KIND_XACRO, resolve_robot
from urdfkin.model.validation import validate
from urdfkin.model.xacro import XacroLimits, expand_xacro

XACRO_NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
PARTS = f"""<?xml version="1.0"?>
<robot {XACRO_NS}>
  <xacro:macro name="segment" params="name parent length">
    <link name="${{name}}"/>
    <joint name="${{name}}_joint" type="revolute">
      <parent link="${{parent}}"/><child link="${{name}}"/>
      <origin xyz="0 0 ${{length}}"/><axis xyz="0 1 0"/>
      <limit lower="${{-pi/2}}" upper="${{pi/2}}" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
"""
TOOL = f"""<?xml version="1.0"?>
<robot {XACRO_NS}>
  <link name="tool"/>
  <joint name="tool_mount" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0 0 ${{tool_length}}"/></joint>
</robot>
"""
ROBOT = f"""<?xml version="1.0"?>
<robot name="arm" {XACRO_NS}>
  <xacro:arg name="length" default="0.5"/>
  <xacro:property name="tool_length" value="0.1"/>
  <xacro:include filename="$(find arm_description)/urdf/parts.xacro"/>
  <link name="base"/>
  <xacro:segment name="upper" parent="base" length="$(arg length)"/>
  <xacro:segment name="fore" parent="upper" length="${{2 * $(arg length)}}"/>
  <xacro:include filename="inc/tool.xacro"/>
</robot>
"""
FAST = XacroLimits(cpu_seconds=2, wall_seconds=30, memory_bytes=256 << 20)


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def tree(tmp_path):
    """robot/arm.urdf.xacro including robot/inc/tool.xacro and $(find arm_description) from pkgs/."""
    write(tmp_path / "pkgs" / "arm_description" / "urdf" / "parts.xacro", PARTS)
    write(tmp_path / "robot" / "inc" / "tool.xacro", TOOL)
    robot = write(tmp_path / "robot" / "arm.urdf.xacro", ROBOT)
    return {"robot": robot, "pkgs": tmp_path / "pkgs", "root": tmp_path}


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("urdfkin: error: "), err
    return err[0]


def test_include_args_and_find(tree):
    source = resolve_robot(tree["robot"], package_dirs=[tree["pkgs"]], xacro_args={"length": "0.25"})
    assert source.kind == KIND_XACRO and source.name == "arm"
    chain = urdfkin.load(source)
    L = 0.25
    assert chain.joint_names == ["upper_joint", "fore_joint"] and chain.tip == "tool"
    # revolute about y through (0, 0, z): ξ = (ω, p × ω) = (0, 1, 0, -z, 0, 0); z = L, then L + 2 L
    np.testing.assert_allclose(chain.screw_axes, [[0, 1, 0, -L, 0, 0], [0, 1, 0, -3 * L, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(chain.home[:3, 3], [0, 0, 3 * L + 0.1], atol=1e-15)
    np.testing.assert_allclose(chain.upper, [np.pi / 2] * 2, atol=1e-15)
    assert validate(chain, samples=3).passed
    default = urdfkin.load(resolve_robot(tree["robot"], package_dirs=[tree["pkgs"]]))  # length's default 0.5
    np.testing.assert_allclose(default.home[:3, 3], [0, 0, 1.6], atol=1e-15)


def test_cli_info_fk_validate(tree, capsys):
    common = [str(tree["robot"]), "--package-dir", str(tree["pkgs"]), "--xacro-arg", "length:=0.25"]
    assert main(["fk", *common, "0", "0", "--json"]) == 0
    pose = np.array(json.loads(capsys.readouterr().out)["pose"])
    np.testing.assert_allclose(pose[:3, 3], [0, 0, 0.85], atol=1e-15)
    assert main(["info", *common]) == 0
    assert "upper_joint" in capsys.readouterr().out
    assert main(["validate", *common, "--samples", "3"]) == 0
    assert capsys.readouterr().out.rstrip().endswith("passed")


def test_cli_analyze_and_export_html(tree, tmp_path, capsys):
    common = [str(tree["robot"]), "--package-dir", str(tree["pkgs"])]
    page = tmp_path / "arm.html"
    assert main(["export-html", *common, str(page)]) == 0
    assert page.stat().st_size > 1000
    out = tmp_path / "report"
    assert main(["analyze", *common, "--out", str(out), "--samples", "5"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["kind"] == "xacro" and report["validation"]["passed"] and report["n"] == 2


def test_include_outside_the_roots_is_refused(tree, capsys):
    write(tree["root"] / "secret" / "stolen.xacro", f'<robot {XACRO_NS}><link name="stolen"/></robot>')
    escape = write(tree["root"] / "robot" / "escape.urdf.xacro",
                   f'<robot name="arm" {XACRO_NS}><xacro:include filename="../secret/stolen.xacro"/>'
                   '<link name="base"/></robot>')
    with pytest.raises(E.XacroOutsideRootsError, match=r"stolen.xacro\) is outside the file.s folder"):
        expand_xacro(escape, package_dirs=[tree["pkgs"]], limits=FAST)
    assert main(["info", str(escape)]) == 2
    assert "is outside the file's folder and the package directories" in one_line_error(capsys)


def test_include_through_a_symlink_out_of_the_roots_is_refused(tree):
    secret = write(tree["root"] / "secret" / "stolen.xacro", f'<robot {XACRO_NS}><link name="stolen"/></robot>')
    (tree["root"] / "robot" / "link.xacro").symlink_to(secret)
    robot = write(tree["root"] / "robot" / "sym.urdf.xacro",
                  f'<robot name="arm" {XACRO_NS}><xacro:include filename="link.xacro"/><link name="base"/></robot>')
    with pytest.raises(E.XacroOutsideRootsError, match="resolves to"):
        expand_xacro(robot, limits=FAST)


def test_globbed_include_outside_the_roots_is_refused(tree):
    write(tree["root"] / "secret" / "stolen.xacro", f'<robot {XACRO_NS}><link name="stolen"/></robot>')
    robot = write(tree["root"] / "robot" / "glob.urdf.xacro",
                  f'<robot name="arm" {XACRO_NS}><xacro:include filename="../secret/*.xacro"/><link name="base"/></robot>')
    with pytest.raises(E.XacroOutsideRootsError, match="is outside the file's folder"):
        expand_xacro(robot, limits=FAST)


def test_optional_include_outside_the_roots_is_refused_too(tree):
    secret = write(tree["root"] / "secret" / "stolen.xacro", f'<robot {XACRO_NS}><link name="stolen"/></robot>')
    robot = write(tree["root"] / "robot" / "opt.urdf.xacro",
                  f'<robot name="arm" {XACRO_NS}><xacro:include filename="{secret}" optional="true"/>'
                  '<link name="base"/></robot>')
    with pytest.raises(E.XacroOutsideRootsError):
        expand_xacro(robot, limits=FAST)


def test_unknown_package(tree):
    with pytest.raises(E.XacroPackageNotFoundError, match="package 'arm_description' is in none of the package "
                                                          "directories.*--package-dir"):
        expand_xacro(tree["robot"], limits=FAST, use_ros_package_path=False)


def test_runaway_expansion_hits_the_time_limit(tmp_path):
    """Each macro calls the one below twice: 2^40 links (a xacro billion laughs)."""
    lines = [f'<robot name="bomb" {XACRO_NS}>', '<xacro:macro name="m0" params="p"><link name="${p}"/></xacro:macro>']
    lines += [f'<xacro:macro name="m{k}" params="p"><xacro:m{k - 1} p="${{p}}a"/><xacro:m{k - 1} p="${{p}}b"/>'
              '</xacro:macro>' for k in range(1, 41)]
    bomb = write(tmp_path / "bomb.urdf.xacro", "\n".join(lines + ['<xacro:m40 p="l"/>', "</robot>"]))
    with pytest.raises(E.XacroLimitError, match="CPU time limit of 1 s"):
        expand_xacro(bomb, limits=XacroLimits(cpu_seconds=1, wall_seconds=60, memory_bytes=256 << 20))


def test_runaway_expansion_hits_the_memory_limit(tmp_path):
    big = write(tmp_path / "big.urdf.xacro", f'<robot name="m" {XACRO_NS}><xacro:property name="s" '
                                             "value=\"${'x' * 4000000000}\"/><link name=\"${s[:3]}\"/></robot>")
    with pytest.raises(E.XacroLimitError, match="memory limit of 268435456 bytes"):
        expand_xacro(big, limits=FAST)


def test_a_blocked_expansion_hits_the_wall_clock_limit(tmp_path):
    os.mkfifo(tmp_path / "pipe.xacro")  # opening it blocks: no CPU used, only wall-clock time
    robot = write(tmp_path / "wait.urdf.xacro", f'<robot name="w" {XACRO_NS}><xacro:include filename="pipe.xacro"/></robot>')
    with pytest.raises(E.XacroLimitError, match="ran longer than the limit of 2 s"):
        expand_xacro(robot, limits=XacroLimits(cpu_seconds=2, wall_seconds=2, memory_bytes=256 << 20))


def test_environment_is_not_passed_on(tmp_path, monkeypatch):
    monkeypatch.setenv("URDFKIN_SECRET", "s3cret")
    robot = write(tmp_path / "env.urdf.xacro", f'<robot name="e" {XACRO_NS}><link name="$(env URDFKIN_SECRET)"/></robot>')
    with pytest.raises(E.XacroExpansionError, match="URDFKIN_SECRET"):
        expand_xacro(robot, limits=FAST)


def test_missing_xacrodoc_is_a_clear_error(tree, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "xacrodoc", None)  # as if not installed
    with pytest.raises(E.XacroUnavailableError, match=r"needs xacrodoc: pip install 'urdfkin\[xacro\]'"):
        expand_xacro(tree["robot"])
    assert main(["info", str(tree["robot"])]) == 2
    assert "needs xacrodoc" in one_line_error(capsys)


def test_xacro_errors_and_intake_errors_name_the_file(tree, capsys):
    bad = write(tree["root"] / "robot" / "bad.urdf.xacro", f'<robot name="b" {XACRO_NS}><link name="${{nope}}"/></robot>')
    with pytest.raises(E.XacroExpansionError, match="nope"):
        expand_xacro(bad, limits=FAST)
    no_limit = write(tree["root"] / "robot" / "nolimit.urdf.xacro",
                     f'<robot name="n" {XACRO_NS}><link name="a"/><link name="b"/><joint name="j" type="revolute">'
                     '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>')
    with pytest.raises(E.MissingLimitError, match=r"nolimit.urdf.xacro \(expanded by xacro\): joint 'j'"):
        urdfkin.load(no_limit)
    assert main(["fk", str(no_limit), "0"]) == 2
    assert "revolute joint needs <limit>" in one_line_error(capsys)


def test_xacro_arg_usage(tree, tmp_path, capsys):
    assert main(["info", str(tree["robot"]), "--xacro-arg", "length=0.3"]) == 2
    assert "expected NAME:=VALUE" in one_line_error(capsys)
    assert main(["info", "pincher", "--xacro-arg", "a:=1"]) == 2
    assert "applies only to a .xacro robot" in one_line_error(capsys)
    with pytest.raises(E.InvalidInputError, match="only to a .xacro file"):
        resolve_robot("pincher", xacro_args={"a": "1"})
