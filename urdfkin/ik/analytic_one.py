"""One pose target of ``urdfkin.ik.solve(method="analytic")`` on the compiled one-target kernel.

The batch route (:func:`urdfkin.ik.analytic_solve.solve_chain`, then ``solve._assemble``) spends on a
batch of one ~100 µs in numpy calls on one-row arrays and in numba's dispatch of 21 arguments. This route
runs :func:`urdfkin.kernels.analytic_ik.solve_one` (the same stages on four arguments) on a copy of the
decomposition's packed arrays and builds the :class:`IKResult` on Python scalars. What does not change
from call to call (the packed arrays with the default q0 written in, the offsets of the outputs, the
messages) is a :class:`OnePlan`, made once per decomposition and tolerances; each call copies its arrays
(~1 µs), so calls from several threads never share outputs. Same kernel, same selection: the result
equals row 0 of the batch route's.
"""

from __future__ import annotations

import numpy as np

from urdfkin.errors import InvalidInputError
from urdfkin.ik.analytic_solve import message_table, one_target_arrays, out_of_reach_message
from urdfkin.ik.decompose import decompose
from urdfkin.ik.result import IKResult
from urdfkin.ik.targets import check_q0
from urdfkin.kernels import analytic_ik as kern

_NO_HISTORY = np.zeros(0)
_NO_HISTORY.flags.writeable = False  # shared by every result: an analytic solve has no iterations


class OnePlan:
    """The per-call constants of one chain's one-target solve: the kernel's packed (codes, data, flags)
    with the default q0 (:func:`urdfkin.ik.targets.check_q0` of None) written into data, the (start, stop)
    offsets of q0, q, info and sols in data, K and n, the messages of a solved target as a list, and the
    limits as lists of floats [rad or m]."""

    __slots__ = ("tolerances", "codes", "data", "flags", "q0", "q", "info", "sols", "K", "n", "messages",
                 "lower", "upper")

    def __init__(self, chain, dec, ptol: float, rtol: float):
        codes, data, flags, at = one_target_arrays(chain, dec, ptol, rtol)
        self.tolerances = (ptol, rtol)
        self.codes, self.data, self.flags = codes.copy(), data.copy(), flags.copy()
        self.q0, self.q, self.info, self.sols = ((at[k].start, at[k].stop) for k in ("q0", "q", "info", "sols"))
        self.data[self.q0[0]:self.q0[1]] = check_q0(chain, None, 1)[0]
        self.K, self.n = dec.max_solutions, chain.n
        self.messages = message_table(dec).tolist()
        self.lower, self.upper = chain.lower.tolist(), chain.upper.tolist()


def plan(chain, dec, ptol: float, rtol: float) -> OnePlan:
    """The :class:`OnePlan` of this decomposition, kept on it for the last tolerances used."""
    p = dec.cache.get("one_plan")
    if p is None or p.tolerances != (ptol, rtol):
        p = dec.cache["one_plan"] = OnePlan(chain, dec, ptol, rtol)
    return p


def solve(chain, T_d, q0, position_tolerance: float, rotation_tolerance: float, fixed=None) -> IKResult | None:
    """The IKResult of one checked pose T_d (4, 4) [base frame, m], C-contiguous float64, from q0 (n,)
    [rad], unchecked, or None for the default (see urdfkin.ik.solve); or None when the kernel does not run
    the chain's decomposition (planar arms, or axes that only nearly meet: their branches are refined in
    numpy) and the caller takes the batch route. Raises InvalidInputError when the chain has no
    decomposition or q0 is not valid."""
    dec = decompose(chain, fixed)
    if dec.family == "planar" or dec.approximate:
        return None  # every other family takes pose targets (check_kind)
    p = plan(chain, dec, float(position_tolerance), float(rotation_tolerance))
    codes, data, flags = p.codes.copy(), p.data.copy(), p.flags.copy()
    if q0 is not None:
        data[p.q0[0]:p.q0[1]] = check_q0(chain, q0, 1)[0]
    count = kern.solve_one(codes, data, flags, T_d)
    if count < 0:  # T_d was checked finite: only the FK can refuse (a non-finite joint value)
        raise InvalidInputError("analytic IK: a branch has a non-finite joint value")
    q = data[p.q[0]:p.q[1]]
    _, pe, re, any_inside, singular = data[p.info[0]:p.info[1]].tolist()
    if count > 0:  # q is the solution inside nearest q0 if any is inside, else the first (outside)
        within = any_inside > 0
        message = p.messages[4 * min(count, p.K) + 2 * within + (singular > 0)]
    else:  # the least-squares answer
        within = all(lo <= v <= up for v, lo, up in zip(q.tolist(), p.lower, p.upper))
        message = out_of_reach_message(dec, "pose", pe, re)
    return IKResult(
        q=q, success=count > 0 and within, position_error=pe, rotation_error=re, iterations=0, attempts=1,
        within_limits=within, method="analytic", kind="pose", history=_NO_HISTORY, message=message,
        solutions=data[p.sols[0]:p.sols[1]].reshape(p.K, p.n)[:count], n_solutions=count,
        solutions_within_limits=flags[:count], backend="compiled",
    )
