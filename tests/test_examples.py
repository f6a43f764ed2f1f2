"""Run each example in examples/ as a script and check the numbers it prints against the tutorial/errata."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TIMEOUT_S = 120
NUMBER = r"-?\d+\.\d*(?:e[-+]\d+)?"


def run(name):
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / name)], capture_output=True, text=True, timeout=TIMEOUT_S, check=False
    )
    assert result.returncode == 0, result.stderr
    return result.stdout


def numbers(text):
    return [float(x) for x in re.findall(NUMBER, text)]


def line(out, start):
    hits = [ln for ln in out.splitlines() if ln.strip().startswith(start)]
    assert len(hits) == 1, f"expected one line starting {start!r} in:\n{out}"
    return hits[0]


def agreement(out, label):
    """The residual printed at the end of a 'max |…|' line."""
    return numbers(line(out, label).split(":")[-1])[-1]


def test_planar_rrr_link_frames():
    out = run("planar_rrr_link_frames.py")
    matrix = out.split("T_t^s(0) =")[1].split("joint points")[0]
    np.testing.assert_allclose(np.reshape(numbers(matrix), (3, 3)), [[0, -1, 0], [1, 0, 9.5], [0, 0, 1]], atol=1e-6)
    np.testing.assert_allclose(numbers(line(out, "joint points at rest")), [0, 0, 0, 3.5, 0, 7], atol=1e-6)
    np.testing.assert_allclose(numbers(line(out, "unit twists at rest").split(":")[1]), [0, 0, 1, 3.5, 0, 1, 7, 0, 1], atol=1e-6)
    fig = numbers(line(out, "Figure 5.1").split("->")[1])
    np.testing.assert_allclose(fig, [5.777788, 1.522141, -75.0], atol=1e-6)
    for label in ("max |link frames - POE|", "max |link frames - URDF|", "max |link frames - Eq. 5.3|"):
        assert agreement(out, label) < 1e-12


# Eq. 7.1 evaluated by hand at Figure 7.2's configurations: columns per joint.
FIG_7_2 = {
    "left": [[-6, 3.5, 1], [-6, 0, 1], [-2.5, 0, 1]],
    "right": [[-3.5, 6, 1], [-3.5, 2.5, 1], [0, 2.5, 1]],
}


def test_jacobian_columns():
    out = run("jacobian_columns.py")
    blocks = out.split("Figure 7.2 ")[1:]
    assert [b.split(":")[0] for b in blocks] == ["left", "right"]
    for block in blocks:
        side = block.split(":")[0]
        for j in range(3):
            col = numbers(line(block, f"J column {j + 1}").split(":")[1].split("joint")[0])
            np.testing.assert_allclose(col, FIG_7_2[side][j], atol=1e-6)
        assert agreement(block, "max |J - Eq. 7.1|") < 1e-12


def test_pincher():
    out = run("pincher.py")
    xi = [numbers(line(out, f"xi_{j} =").split("=")[1].split("(omega")[0]) for j in range(1, 5)]
    np.testing.assert_allclose(xi, [[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0.105, 0], [1, 0, 0, 0, 0.21, 0]], atol=1e-6)
    half = np.sqrt(0.5)
    pos = line(out, "tool position")
    metres, cm = pos.split("=")[1], pos.split("=")[2]
    np.testing.assert_allclose(numbers(metres), [0.244246 * half, 0.244246 * half, 0.105 * half], atol=1e-6)
    np.testing.assert_allclose(numbers(cm), [17.27, 17.27, 7.42], atol=1e-9)
    rot = out.split("tool rotation =")[1].split("|position")[0]
    np.testing.assert_allclose(np.reshape(numbers(rot), (3, 3)), [[half, 0, half], [-half, 0, half], [0, -1, 0]], atol=1e-6)
    assert agreement(out, "max |URDF - link frames|") < 1e-12

