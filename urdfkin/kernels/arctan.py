"""atan2 for the compiled kernels: fdlibm's ``s_atan.c`` / ``e_atan2.c`` as plain arithmetic.

numba's ``math.atan2`` calls the C library's correctly rounded atan2, which on this project's machines
costs ~60 ns a call, about three times numpy's; the analytic IK calls it ~45 times per target. This is
fdlibm's polynomial (odd, degree 21, error < 1 ulp on |x| ≤ 7/16) with a reduction about π/4 that
needs no branches (:func:`atan2`): within 2 ulp of ``math.atan2`` for finite arguments
(tests/test_kernels.py), the same signs of zero and quadrants. Non-finite arguments and (±0, ±0) go to
``math.atan2``.
"""

from __future__ import annotations

import math

from urdfkin.kernels.jit import njit

# fdlibm s_atan.c: atan(0.5), atan(1), atan(1.5), atan(inf) as hi + lo (only π/4 and π/2 used), the polynomial.
ATAN_HI = (4.63647609000806093515e-01, 7.85398163397448278999e-01, 9.82793723247329054082e-01,
           1.57079632679489655800e00)
ATAN_LO = (2.26987774529616870924e-17, 3.06161699786838301793e-17, 1.39033110312309984516e-17,
           6.12323399573676603587e-17)
AT0, AT1, AT2, AT3 = 3.33333333333329318027e-01, -1.99999999998764832476e-01, 1.42857142725034663711e-01, \
    -1.11111104054623557880e-01
AT4, AT5, AT6, AT7 = 9.09088713343650656196e-02, -7.69187620504482999495e-02, 6.66107313738753120669e-02, \
    -5.83357013379057348645e-02
AT8, AT9, AT10 = 4.97687799461593236017e-02, -3.65315727442169155270e-02, 1.62858201153657823623e-02
PI = 3.1415926535897931160e00
PI_LO = 1.2246467991473531772e-16  # π − PI
TAN_PI_8 = 0.41421356237309503  # tan(π/8) = √2 − 1


@njit(cache=True)
def _atan_poly(x):
    """atan x for |x| ≤ 7/16 (fdlibm's polynomial, degree 21, error < 1 ulp)."""
    z = x * x
    w = z * z
    s1 = z * (AT0 + w * (AT2 + w * (AT4 + w * (AT6 + w * (AT8 + w * AT10)))))
    s2 = w * (AT1 + w * (AT3 + w * (AT5 + w * (AT7 + w * AT9))))
    return x - x * (s1 + s2)


@njit(cache=True)
def atan2(y, x):
    """The angle [rad] in [−π, π] of the point (x, y), as ``math.atan2(y, x)``: t = min / max of |x|, |y|
    in [0, 1]; above tan(π/8) atan t = π/4 + atan((t − 1) / (t + 1)) (|argument| ≤ tan(π/8) < 7/16, the
    polynomial's range); then π/2 − a when |y| > |x|, π − a when x < 0, the sign of y. Selects rather than
    branches, so the data do not mispredict."""
    if not _regular(y, x):
        return math.atan2(y, x)  # inf, NaN, (±0, ±0)
    return _atan2_regular(y, x)


@njit(cache=True)
def _regular(y, x):
    """Whether (x, y) is finite and not (±0, ±0): the arguments :func:`_atan2_regular` takes."""
    ax, ay = abs(x), abs(y)
    return ax < math.inf and ay < math.inf and not (ax == 0.0 and ay == 0.0)


@njit(cache=True, error_model="numpy")
def _atan2_regular(y, x):
    """:func:`atan2` for a regular (x, y) (:func:`_regular`), without a branch, so a loop over it vectorises
    (error_model "numpy": no zero-divisor test, whose branch would stop that; the divisors are ≥ |x|, |y| > 0)."""
    ax, ay = abs(x), abs(y)
    swap = ay > ax
    t = (ax if swap else ay) / (ay if swap else ax)
    big = t > TAN_PI_8
    u = (t - 1.0) / (t + 1.0)
    a = _atan_poly(u if big else t)
    a = (ATAN_HI[1] + (a + ATAN_LO[1])) if big else a
    a = (ATAN_HI[3] - a) + ATAN_LO[3] if swap else a
    a = (PI - a) + PI_LO if math.copysign(1.0, x) < 0.0 else a
    return -a if math.copysign(1.0, y) < 0.0 else a


DEFERRED = math.inf
"""An angle slot holding this is atan2(y, x) of its (y, x), computed later by :func:`resolve_deferred`."""


@njit(cache=True)
def resolve_deferred(t):
    """t (3, M): t[0, m] ← atan2(t[1, m], t[2, m]) where t[0, m] is DEFERRED; other entries stay.

    The kernels compute with an angle's cosine and sine and need most angles only as output: collecting
    their arc tangents into this one loop lets it run vectorised (one call per angle in the middle of
    scalar code costs its whole latency, ~40 ns). Same bits as :func:`atan2` on each pair."""
    M = t.shape[1]
    irregular = False
    for m in range(M):
        irregular |= t[0, m] == DEFERRED and not _regular(t[1, m], t[2, m])
    if irregular:
        for m in range(M):
            if t[0, m] == DEFERRED:
                t[0, m] = atan2(t[1, m], t[2, m])
        return
    for m in range(M):
        a = _atan2_regular(t[1, m], t[2, m])
        t[0, m] = a if t[0, m] == DEFERRED else t[0, m]
