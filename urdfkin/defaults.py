"""Defaults shared by the Python API and the ``urdfkin`` command (no imports: the CLI reads them
before it loads Pinocchio)."""

VALIDATION_TOL = 1e-10
"""Largest FK / Jacobian error that validation accepts, relative to the chain's length scale L (its
reach at the sampled configurations): positions within 1e-10 · L meters, rotations within 1e-10."""
VALIDATION_SAMPLES = 100
"""Random configurations within the limits that validation compares."""
ANALYSIS_ROBOT = "pincher"
"""The robot ``urdfkin analyze`` reports on when none is named."""
ANALYSIS_OUT_DIR = "urdfkin-report"
"""Where ``urdfkin analyze`` writes its report."""
ANALYSIS_SAMPLES = 1000
"""Configurations sampled for manipulability and the workspace."""
ANALYSIS_MAP_SAMPLES = 20_000
"""Configurations behind the workspace point cloud in ``analyze``'s page (numpy, a second or so)."""
ANALYSIS_MAP_VOXELS_ACROSS = 40
"""Voxels across the reachable box of that cloud."""
