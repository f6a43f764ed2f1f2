"""Inverse kinematics (tutorial §8–§9): ``solve(chain, target, kind=..., method=...) -> IKResult``.

Iterative methods (``METHODS``): "lm" (default), "dls", "pinv", "newton", "transpose", "regularised";
"closed_form" for planar 2R / 3R arms (every solution); "analytic" for arms whose axes allow a
Paden–Kahan decomposition (urdfkin.ik.decompose: spherical wrists, three parallel axes, the Pincher,
7R arms with a fixed joint), every solution, with :class:`AnalyticIK` as the one-target fast path. urdfkin.ik.settings explains each step rule
and names its constants; urdfkin.ik.targets the target kinds (``KINDS``: "pose", "position",
"planar", "planar_position"). The numpy loop (urdfkin.ik.iterative) is the reference; urdfkin.kernels.ik_loop
runs the same loop compiled (numba) for "lm", "dls", "regularised" and "transpose" (not yet for
"planar_position" targets or a user ``objective``, which run in numpy). `urdfkin ik` (urdfkin.cli.ik) calls
solve; urdfkin.ik.bench.bench_ik measures against Pinocchio's CLIK.
"""

from urdfkin.ik.result import IKResult
from urdfkin.ik.settings import METHODS
from urdfkin.ik.solve import solve
from urdfkin.ik.targets import KINDS

__all__ = ["solve", "IKResult", "METHODS", "KINDS", "AnalyticIK"]


def __getattr__(name):
    if name == "AnalyticIK":  # loaded on first use, with the subproblems and decompositions
        from urdfkin.ik.analytic_solve import AnalyticIK

        return AnalyticIK
    raise AttributeError(f"module 'urdfkin.ik' has no attribute {name!r}")
