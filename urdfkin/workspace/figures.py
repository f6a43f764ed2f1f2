"""PNG sections of a map (matplotlib): the XY layer and the XZ layer through the base origin.

Each figure has one panel per quantity: samples per voxel (log scale), dexterity (fraction of the
orientation bins reached) and, for maps with Jacobians, the best manipulability. Unreached voxels are
white. A map one voxel thick along z (a planar arm) has no XZ figure.
"""

from __future__ import annotations

import io

import numpy as np

PLANES = {"xy": (0, 1, 2), "xz": (0, 2, 1)}
"""Plane → (horizontal axis, vertical axis, the axis cut)."""
DPI = 110
PANEL_INCHES = 4.2


def _layer(grid, axis: int) -> int:
    """Index of the layer along ``axis`` holding the base origin (clipped into the grid)."""
    k = int(np.floor((0.0 - grid.origin[axis]) / grid.voxel))
    return min(max(k, 0), grid.shape[axis] - 1)


def section(vmap, values: np.ndarray, plane: str) -> tuple[np.ndarray, float]:
    """The values (V,) on the layer of ``plane`` through the base origin, as a 2-D array indexed
    [horizontal, vertical], and the layer's centre coordinate along the cut axis (m)."""
    h, v, cut = PLANES[plane]
    grid = vmap.grid
    k = _layer(grid, cut)
    cube = values.reshape(grid.shape)
    layer = np.take(cube, k, axis=cut)  # remaining axes in order (h, v) since h < v in both planes
    return layer, float(grid.axis_centres(cut)[k])


def figure_png(vmap, plane: str, title: str) -> bytes:
    """The PNG of one plane's sections (see the module docstring)."""
    from matplotlib import colors as mcolors
    from matplotlib.figure import Figure

    panels = [("samples per voxel", vmap.counts.astype(float), "log")]
    attainable = vmap.attainable_bins / vmap.bins.count  # the largest dexterity any voxel can show
    panels.append((f"dexterity ({vmap.attainable_bins} of {vmap.bins.count} bins reachable)",
                   vmap.dexterity, (0.0, max(attainable, 1e-9))))
    if np.any(vmap.best_w > 0):
        panels.append(("best manipulability", vmap.best_w, None))
    h, v, cut = PLANES[plane]
    grid = vmap.grid
    fig = Figure(figsize=(PANEL_INCHES * len(panels), PANEL_INCHES * 0.95), dpi=DPI, layout="constrained")
    reached, where = section(vmap, vmap.counts, plane)
    extent = [grid.origin[h], grid.origin[h] + grid.shape[h] * grid.voxel,
              grid.origin[v], grid.origin[v] + grid.shape[v] * grid.voxel]
    for i, (label, values, scale) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), i + 1)
        layer, _ = section(vmap, values, plane)
        data = np.ma.masked_where(reached == 0, layer).T
        if scale == "log":
            norm = mcolors.LogNorm(vmin=1, vmax=max(float(data.max()) if data.count() else 1.0, 2.0))
        elif scale is None:
            norm = mcolors.Normalize(vmin=0.0, vmax=float(data.max()) if data.count() else 1.0)
        else:
            norm = mcolors.Normalize(*scale)
        image = ax.imshow(data, origin="lower", extent=extent, norm=norm, cmap="viridis", interpolation="nearest")
        ax.set_title(label, fontsize=10)
        ax.set_xlabel(f"{'xyz'[h]} (m)")
        ax.set_ylabel(f"{'xyz'[v]} (m)")
        ax.set_aspect("equal")
        fig.colorbar(image, ax=ax, shrink=0.8)
    fig.suptitle(f"{title}: {plane.upper()} section at {'xyz'[cut]} = {where:.3f} m (voxel {grid.voxel:g} m)",
                 fontsize=11)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def planes_for(grid) -> list[str]:
    """The planes worth drawing: XZ only when the map has more than one layer in z."""
    return ["xy"] + (["xz"] if grid.shape[2] > 1 else [])
