"""Inverse kinematics (tutorial §8–§9): ``solve(chain, target, kind=..., method=...) -> IKResult``.

Iterative methods (``METHODS``): "lm" (default), "dls", "pinv", "newton", "transpose", "regularised";
"closed_form" for planar 2R / 3R arms (every solution). urdfkin.ik.settings explains each step rule
and names its constants; urdfkin.ik.targets the target kinds (``KINDS``: "pose", "position",
"planar"). The numpy loop (urdfkin.ik.iterative) is the reference; urdfkin.kernels runs the same loop
compiled (numba) for "lm", "dls", "regularised" and "transpose". `urdfkin ik` runs
urdfkin.ik.cli_support.run_ik_command; urdfkin.ik.bench.bench_ik measures against Pinocchio's CLIK.
"""

from .result import IKResult
from .settings import METHODS
from .solve import solve
from .targets import KINDS

__all__ = ["solve", "IKResult", "METHODS", "KINDS"]
