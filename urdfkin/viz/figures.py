"""``urdfkin figures OUTDIR``: one PNG per figure of the tutorial that depicts computed results.

:data:`FIGURES` maps the tutorial's figure number to the function that computes and draws it (see
:mod:`urdfkin.viz.figures_planar` and :mod:`urdfkin.viz.figures_3d`); :func:`write_figures` writes
``figure_<number>.png`` for each (``figure_2_1.png`` ... ``figure_B_1.png``), atomically.  The scripts
in ``examples/figures_*.py`` show how to make each one for another arm.
"""

from __future__ import annotations

from pathlib import Path

from urdfkin.errors import InvalidInputError

from urdfkin.viz import figures_3d as f3
from urdfkin.viz import figures_planar as fp
from urdfkin.viz.plot2d import save_png

FIGURES = {
    "2.1": fp.figure_2_1,
    "5.1": fp.figure_5_1,
    "6.1": fp.figure_6_1,
    "6.2": fp.figure_6_2,
    "7.1": fp.figure_7_1,
    "7.2": fp.figure_7_2,
    "7.3": fp.figure_7_3,
    "8.1": fp.figure_8_1,
    "9.1": fp.figure_9_1,
    "9.2": fp.figure_9_2,
    "10.1": f3.figure_10_1,
    "10.2": f3.figure_10_2,
    "B.1": fp.figure_b_1,
}
"""Tutorial figure number → function returning a :class:`~urdfkin.viz.figures_planar.Drawn`."""


def figure_filename(number: str) -> str:
    """``"7.2"`` → ``"figure_7_2.png"``."""
    return f"figure_{number.replace('.', '_')}.png"


def write_figures(out_dir, numbers=None) -> list[Path]:
    """Compute and write the tutorial's figures as PNGs into ``out_dir`` (created if missing).

    Args:
        out_dir: output directory.
        numbers: figure numbers to write (default: all of :data:`FIGURES`, in order).

    Returns:
        The paths written, in order.
    """
    numbers = list(FIGURES) if numbers is None else list(numbers)
    unknown = [n for n in numbers if n not in FIGURES]
    if unknown:
        raise InvalidInputError(f"unknown figure(s) {', '.join(unknown)}; the figures are {', '.join(FIGURES)}")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InvalidInputError(f"{out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for number in numbers:
        drawn = FIGURES[number]()
        paths.append(save_png(drawn.fig, out / figure_filename(number)))
    return paths
