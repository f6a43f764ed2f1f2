"""numba for the kernel folder: ``njit``, ``prange`` and ``AVAILABLE``, with stand-ins when numba is missing.

Every compiled function of urdfkin lives in a module of :mod:`urdfkin.kernels` and imports its decorator
from here, so that one cache rule covers them all (see :mod:`urdfkin.kernels.cache`).
"""

from __future__ import annotations

try:
    from numba import njit, prange

    AVAILABLE = True
except ImportError:  # numba is optional: callers then use the numpy reference
    AVAILABLE = False
    prange = range

    def njit(*args, **kwargs):
        """Stand-in decorator so kernel modules import without numba (the functions then run as Python)."""
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

FASTMATH = {"contract"}
"""fastmath flags of the FK/Jacobian kernels: fused multiply-add allowed, no reassociation."""
