"""One pose target of ``urdfkin.ik.solve(method="analytic")`` on the compiled one-target kernel.

The batch route (:func:`urdfkin.ik.analytic_solve.solve_chain`, then ``solve._assemble``) spends on a
batch of one ~100 µs in numpy calls on one-row arrays and in numba's dispatch of 21 arguments. This route
runs :func:`urdfkin.kernels.analytic_ik.solve_one` (the same stages on four arguments) on a copy of the
decomposition's packed arrays and builds the :class:`IKResult` on Python scalars. The packed arrays are
made once per decomposition and tolerances; each call copies them (~1 µs), so calls from several
threads never share outputs. Same kernel, same selection: the result equals row 0 of the batch route's.
"""

from __future__ import annotations

import numpy as np

from urdfkin.errors import InvalidInputError
from urdfkin.ik.analytic_solve import message_table, one_target_arrays, out_of_reach_message
from urdfkin.ik.decompose import decompose
from urdfkin.ik.result import IKResult

_NO_HISTORY = np.zeros(0)
_NO_HISTORY.flags.writeable = False  # shared by every result: an analytic solve has no iterations


def solve(chain, T_d, q0, position_tolerance: float, rotation_tolerance: float, fixed=None) -> IKResult | None:
    """The IKResult of one checked pose T_d (4, 4) [base frame, m], C-contiguous float64, from q0 (n,)
    [rad] (see urdfkin.ik.solve), or None when the kernel does not run the chain's decomposition (planar
    arms, or axes that only nearly meet: their branches are refined in numpy) and the caller takes the
    batch route. Raises InvalidInputError when the chain has no decomposition."""
    from urdfkin.kernels import analytic_ik as kern

    dec = decompose(chain, fixed)
    if dec.family == "planar" or dec.approximate:
        return None  # every other family takes pose targets (check_kind)
    codes, data, flags, at = one_target_arrays(chain, dec, float(position_tolerance), float(rotation_tolerance))
    codes, data, flags = codes.copy(), data.copy(), flags.copy()
    data[at["q0"]] = q0
    count = kern.solve_one(codes, data, flags, T_d)
    if count < 0:  # T_d was checked finite: only the FK can refuse (a non-finite joint value)
        raise InvalidInputError("analytic IK: a branch has a non-finite joint value")
    K, n = dec.max_solutions, chain.n
    q = data[at["q"]]
    _, pe, re, any_inside, singular = data[at["info"]].tolist()
    if count > 0:  # q is the solution inside nearest q0 if any is inside, else the first (outside)
        within = any_inside > 0
        message = message_table(dec)[4 * min(count, K) + 2 * within + (singular > 0)]
    else:  # the least-squares answer
        within = all(lo <= v <= up for v, lo, up in zip(q.tolist(), chain.lower.tolist(), chain.upper.tolist()))
        message = out_of_reach_message(dec, "pose", pe, re)
    return IKResult(
        q=q, success=count > 0 and within, position_error=pe, rotation_error=re, iterations=0, attempts=1,
        within_limits=within, method="analytic", kind="pose", history=_NO_HISTORY, message=message,
        solutions=data[at["sols"]].reshape(K, n)[:count], n_solutions=count,
        solutions_within_limits=flags[:count], backend="compiled",
    )

