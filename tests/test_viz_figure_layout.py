"""How the tutorial's figures are laid out (measured on the rendered figures, not on the code):
arrows and labels inside the limits, no colliding tick labels, panels that fill the figure, a legend
for 7.2's Jacobian columns, mathtext subscripts, and 3D axis labels inside the figure."""

import re

import numpy as np
import pytest
from matplotlib.text import Annotation, Text

from urdfkin.viz.figures import FIGURES

PLANAR = [n for n in FIGURES if not n.startswith("10.")]
MIN_FILL = 0.55  # panels cover at least this fraction of the figure (5.1 was 0.20: half white space)


@pytest.fixture(scope="module")
def drawn():
    out = {}
    for number in FIGURES:
        fig = FIGURES[number]().fig
        fig.canvas.draw()
        out[number] = fig
    return out


def _arrows(ax):
    return [a for a in ax.get_children() if isinstance(a, Annotation) and a.arrow_patch is not None]


def _inside(ax, p) -> bool:
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    return x0 <= p[0] <= x1 and y0 <= p[1] <= y1


@pytest.mark.parametrize("number", PLANAR)
def test_arrows_and_frame_labels_lie_inside_the_limits(drawn, number):
    """An annotation whose tip leaves the limits is not drawn at all (the T frame of 8.1, 5.1's y arrow)."""
    for ax in drawn[number].axes:
        for a in _arrows(ax):
            assert _inside(ax, a.xy) and _inside(ax, a.xyann), (number, a.xy, a.xyann)
        for t in ax.texts:
            if not isinstance(t, Annotation) and t.get_transform() == ax.transData:
                assert _inside(ax, t.get_position()), (number, t.get_text())


@pytest.mark.parametrize("number", PLANAR)
def test_tick_labels_do_not_collide_and_panels_fill_the_figure(drawn, number):
    fig = drawn[number]
    renderer = fig.canvas.get_renderer()
    area = 0.0
    for ax in fig.axes:
        boxes = sorted((t.get_window_extent(renderer) for t in ax.get_xticklabels() if t.get_text()), key=lambda b: b.x0)
        assert all(a.x1 <= b.x0 for a, b in zip(boxes, boxes[1:])), (number, [t.get_text() for t in ax.get_xticklabels()])
        box = ax.get_window_extent(renderer)
        area += box.width * box.height
    assert area / (fig.bbox.width * fig.bbox.height) >= MIN_FILL, number


def test_figure_7_2_has_a_legend_and_no_column_hides_another(drawn):
    fig = drawn["7.2"]
    assert len(fig.legends) == 1
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert [s.split(":")[0] for s in labels] == ["column 1", "column 2", "column 3"]
    for ax in fig.axes:
        arrows = sorted(_arrows(ax), key=lambda a: -np.linalg.norm(np.subtract(a.xy, a.xyann)))
        assert len(arrows) == 3
        widths = [a.arrow_patch.get_linewidth() for a in arrows]
        orders = [a.get_zorder() for a in arrows]
        assert widths == sorted(widths, reverse=True) and len(set(widths)) == 3  # longest widest, underneath
        assert orders == sorted(orders) and len(set(orders)) == 3


def test_subscripts_are_mathtext(drawn):
    """K_p, p_d, v_x, q_left ... are typeset ($K_p$), never printed with a raw underscore."""
    raw = []
    for number, fig in drawn.items():
        for t in fig.findobj(Text):
            plain = re.sub(r"\$[^$]*\$", "", t.get_text())
            if "_" in plain:
                raw.append((number, t.get_text()))
    assert raw == []
    titles = " ".join(ax.get_title() for ax in drawn["7.1"].axes)
    assert "$K_p$" in titles


@pytest.mark.parametrize("number", ["10.1", "10.2"])
def test_3d_axis_labels_are_inside_the_figure(drawn, number):
    fig = drawn[number]
    ax = fig.axes[0]
    renderer, box = fig.canvas.get_renderer(), fig.bbox
    for label in (ax.xaxis.label, ax.yaxis.label, ax.zaxis.label, ax.title):  # 10.1 cut x and y, 10.2 z
        b = label.get_window_extent(renderer)
        assert box.x0 <= b.x0 and box.y0 <= b.y0 and b.x1 <= box.x1 and b.y1 <= box.y1, (number, label.get_text())
    frame_labels = [t for t in ax.texts if t.get_text() in ("S", "T")]
    assert len(frame_labels) == 2
    faces = max(c.get_zorder() for c in ax.collections)
    assert all(t.get_zorder() > faces for t in frame_labels)  # not hidden behind the links
