"""Tolerances and sizes shared across urdfkin, each named once with its reason (import-free, so kernels,
the CLI and the Lie groups can all read it).

Module-specific limits (URDF size caps, page budgets, IK step rules) stay beside the code they bound.
"""

# ---------------------------------------------------------------- joint kinds and screw axes
ZERO_ROTATION = 1e-9
"""A screw axis whose ‖ω‖ is below this is prismatic (ω = 0): URDF axes are normalised, so a revolute
joint has ‖ω‖ = 1 to round-off and nothing real lies in between."""

UNIT_TOLERANCE = 1e-6
"""How far from 1 the norm of a user-given screw axis' ω (or v, for prismatic joints) may be: admits
axes typed to 6-7 digits (e.g. (0.707107, 0.707107, 0))."""

CONVERTED_UNIT_TOLERANCE = 1e-9
"""The same check on screw axes urdfkin computed itself from Pinocchio (normalised URDF axes moved by
rigid transforms): only round-off may separate them from unit length."""

ZERO_PITCH = 1e-12
"""|ω·v| below this: a revolute joint without pitch (the exponential's pitch term is skipped)."""

MIN_AXIS_NORM = 1e-9
"""A URDF ``<axis xyz>`` (or link-frame axis) shorter than this has no direction and is refused."""

FIXED_TAIL_TOLERANCE = 1e-9
"""A trailing revolute joint whose axis passes within this [m] of the tip point and lies within this
[rad] of the approach axis (|v + ω × p|, |ω × a|) moves neither: positions-only workspace maps skip it
(``urdfkin.workspace.tail``). It then moves them by at most ~6e-9 (m, rad) over a turn, a millionth of
a millimetre voxel, so the map can differ from the full FK's only where a sample lies that close to a
voxel or bin boundary; URDF rpy angles typed to 9-10 digits (UR's 1.570796325) stay within it."""

# ---------------------------------------------------------------- series thresholds of the Lie groups
SMALL_ANGLE = 1e-3
"""Below this angle [rad] the SO(3) log uses its Taylor series (θ/sin θ ≈ 1 + θ²/6)."""

SERIES_ANGLE = 0.1
"""Below this angle [rad] Rodrigues' C = (θ − sin θ)/θ³ and the SE(3) log coefficient use their series
(the closed forms cancel there); five terms keep the error below 1e-17."""

NEAR_PI = 1e-2
"""Within this of π [rad] the SO(3) log reads its axis from the symmetric part of R (sin θ vanishes)."""

# ---------------------------------------------------------------- batch sizes
CHUNK_SIZE = 65536
"""Configurations per chunk where a batch must be converted (not C-contiguous float64) and in
``Chain.fk_chunks``: 8 MB of 4×4 poses, large enough that per-chunk overhead is negligible."""

IK_CHUNK_SIZE = 4096
"""Targets ``ik.solve`` solves together at once: bounds the per-iteration history it keeps
(targets × (max_iterations + 1) floats) and lets threads balance uneven targets."""

AUTO_COMPILE_BATCH = 2000
"""Backend "auto" computes a call of at least this many configurations with the compiled kernels (numba)
and a smaller one with numpy: numpy finishes 2,000 7-joint poses in about a millisecond, less than
importing numba and loading its cache costs a new process (~0.3-0.7 s). The choice depends on the
call's own size only (see ``Chain.backend_for``), never on what ran before."""

# ---------------------------------------------------------------- closed-form and analytic IK
LIMIT_SLACK = 1e-9
"""rad: a closed-form or analytic solution at most this far outside a joint limit (after its 2π shifts)
is put on the limit. A target made at a limit (a robot parked there) comes back ~1e-16 past it by
rounding and was "outside the joint limits"; moving it by ≤ 1e-9 rad moves the tip by ≤ 1e-9 × reach."""
