"""The figure examples (examples/figures_*.py) run as scripts, write their PNGs and print the tutorial's
numbers (errata values)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
NUMBER = r"-?\d+\.\d+(?:e[-+]\d+)?"


def run(name: str, out: Path) -> str:
    result = subprocess.run([sys.executable, str(EXAMPLES / name), str(out)], capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout


def values(out: str, start: str) -> list[list[float]]:
    return [[float(x) for x in re.findall(NUMBER, ln.split(":", 1)[1])] for ln in out.splitlines() if ln.startswith(start)]


def pngs(out: Path) -> list[str]:
    return sorted(p.name for p in out.glob("*.png") if p.read_bytes().startswith(b"\x89PNG"))


def test_figures_planar(tmp_path):
    out = run("figures_planar.py", tmp_path)
    assert pngs(tmp_path) == [f"figure_{n}.png" for n in ("2_1", "5_1", "6_1", "6_2", "7_2", "9_1", "B_1")]
    np.testing.assert_allclose(values(out, "Figure 5.1 tool pose")[0][-3:], [5.777788, 1.522141, -75.0], atol=1e-6)
    (left,), (right,) = values(out, "Figure 7.2 left"), values(out, "Figure 7.2 right")
    # Eq. 7.1 at q_left = (−90°, 90°, 0°) and q_right = (−90°, 90°, −90°), columns (vx, vy, ω)
    np.testing.assert_allclose(left, [-6, 3.5, 1, -6, 0, 1, -2.5, 0, 1], atol=1e-6)
    np.testing.assert_allclose(right, [-3.5, 6, 1, -3.5, 2.5, 1, 0, 2.5, 1], atol=1e-6)


def test_figures_motion(tmp_path):
    out = run("figures_motion.py", tmp_path)
    assert pngs(tmp_path) == [f"figure_{n}.png" for n in ("7_1", "7_3", "8_1", "9_2")]
    sols = sorted(values(out, "Figure 8.1 solution"))
    np.testing.assert_allclose(sols, [[-63.56884, 74.00758, -100.43874], [10.43874, -74.00758, -26.43116]], atol=1e-5)


@pytest.mark.parametrize("script", ["figures_pincher.py"])
def test_figures_pincher(tmp_path, script):
    out = run(script, tmp_path)
    assert pngs(tmp_path) == ["figure_10_1.png", "figure_10_2.png"]
    assert sorted(p.name for p in tmp_path.glob("*.html")) == ["figure_10_1.html", "figure_10_2.html"]
    np.testing.assert_allclose(values(out, "Figure 10.1 tool position")[0], [0, 0, 27.5], atol=1e-4)
    s = np.sqrt(0.5)
    np.testing.assert_allclose(values(out, "Figure 10.2 tool position")[0], [24.4246 * s, 24.4246 * s, 10.5 * s], atol=1e-4)
