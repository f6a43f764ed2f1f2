"""The map as a coloured point cloud in a self-contained Meshcat page (and in ``analyze``'s report.html).

One point per reached voxel, at its centre (base frame), coloured by the best manipulability seen
there (viridis, from 0 to the map's largest value), or by dexterity for maps made without Jacobians.
Above MAX_CLOUD_POINTS reached voxels every k-th one is drawn (k the smallest stride that fits).
"""

from __future__ import annotations

import numpy as np

MAX_CLOUD_POINTS = 200_000
"""Points in a page: 24 bytes each, ~5 MB of page at most (base64 adds a third)."""
CLOUD_PATH = "workspace"
POINT_SIZE = 0.5
"""Points are this fraction of the voxel edge, and see-through (CLOUD_OPACITY), so that a 3-D cloud
shows its inside and the robot in it."""
CLOUD_OPACITY = 0.5
IDS_OFFSET = 1 << 40
"""The cloud's element ids start here, clear of the robot scene's (which count from 1)."""


def cloud_values(vmap, by: str | None = None) -> tuple[np.ndarray, np.ndarray, str]:
    """Flat indices of the voxels drawn, their values, and what the values are."""
    if by is None:
        by = "manipulability" if np.any(vmap.best_w > 0) else "dexterity"
    flat = np.flatnonzero(vmap.counts)
    stride = -(-len(flat) // MAX_CLOUD_POINTS) if len(flat) > MAX_CLOUD_POINTS else 1
    flat = flat[::stride]
    values = {"manipulability": vmap.best_w, "dexterity": None, "inverse_condition": vmap.best_ic}[by]
    if values is None:
        values = vmap.dexterity
    return flat, values[flat], by


def cloud_commands(vmap, by: str | None = None) -> list[dict]:
    """Meshcat commands drawing the map's reached voxels under the scene root (base frame)."""
    from matplotlib import colormaps

    from urdfkin.viz import scene_parts as parts
    from urdfkin.viz.meshcat_scene import ROOT

    flat, values, _ = cloud_values(vmap, by)
    if len(flat) == 0:
        return []
    top = float(values.max())
    colors = colormaps["viridis"](values / top if top > 0 else np.zeros_like(values))[:, :3]
    ids = parts.Ids()
    ids.count = IDS_OFFSET
    flat_map = min(vmap.grid.shape) == 1  # a planar arm's map: nothing to see through
    return [parts.point_cloud(f"{ROOT}/{CLOUD_PATH}", vmap.grid.centres(flat), colors,
                              vmap.grid.voxel * (1.0 if flat_map else POINT_SIZE), ids,
                              opacity=1.0 if flat_map else CLOUD_OPACITY)]


def write_page(chain, vmap, path, title: str | None = None):
    """The robot at rest with the map's cloud, as a self-contained page at ``path`` (atomic)."""
    from urdfkin.viz.html_export import export_html

    return export_html(chain, path, on_mesh_error="skip", overlay=cloud_commands(vmap),
                       frame_points=frame_points(vmap), title=title or f"{chain.name}: workspace of {chain.tip}")


def frame_points(vmap) -> np.ndarray:
    """Two corners (2, 3) of the box around the reached voxels (for the camera), or (0, 3)."""
    flat = np.flatnonzero(vmap.counts)
    if len(flat) == 0:
        return np.zeros((0, 3))
    centres = vmap.grid.centres(flat)
    return np.stack([centres.min(axis=0), centres.max(axis=0)])
