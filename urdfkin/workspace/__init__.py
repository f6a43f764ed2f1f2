"""Workspace, manipulability and singularity maps of a chain, from 10³ to 10¹⁰ sampled configurations.

    >>> import urdfkin
    >>> from urdfkin.workspace import workspace_map
    >>> chain = urdfkin.load("ur5", tip="tool0")
    >>> result = workspace_map(chain, samples=10**7, voxel=0.02, out_dir="ur5-workspace")
    >>> result.map.counts.reshape(result.map.grid.shape)        # samples per voxel, [ix, iy, iz]

and on a Dask cluster, the same map bit for bit: ``workspace_map(..., client=dask.distributed.Client(...))``.

Modules (each imported on first use; only :mod:`.dask_driver` imports dask, and only when called):

- :mod:`.grid`: the box that holds every tip position (interval FK ∩ reach ball), the voxel grid, MAX_VOXELS;
- :mod:`.sampling`: chunks with their own seeds (the unit of work, seeding and resuming);
- :mod:`.measures`: what one sample contributes (voxel, orientation bin, manipulability, inverse
  condition number) and the numpy reference of :mod:`urdfkin.kernels.workspace`;
- :mod:`.voxelmap`: the map and its associative merge; :mod:`.compute`: chunks → map (any process);
- :mod:`.singularities`: singular configurations found, refined and classified;
- :mod:`.run`: the driver (single process or Dask, checkpoints, --resume); :mod:`.dask_driver`;
- :mod:`.outputs` (workspace.npz keys, workspace.md), :mod:`.figures` (PNG sections), :mod:`.page`
  (Meshcat point cloud), :mod:`.progress` (the progress bar).
"""

from urdfkin.lazy import lazy_getattr

_LAZY = {
    "workspace_map": "run",
    "prepare": "run",
    "WorkspaceResult": "run",
    "VoxelMap": "voxelmap",
    "VoxelGrid": "grid",
    "make_grid": "grid",
    "MAX_VOXELS": "grid",
    "find_singularities": "singularities",
    "task_space": "measures",
    "ProgressBar": "progress",
}

__all__ = list(_LAZY)


__getattr__ = lazy_getattr(__name__, _LAZY)
