"""numba for the kernel folder: ``njit``, ``prange``, ``AVAILABLE`` and :func:`serial_and_parallel`.

Every compiled function of urdfkin lives in a module of :mod:`urdfkin.kernels` and imports its decorator
from here. Importing this module registers the folder with :mod:`urdfkin.kernels.cache`, so that the
on-disk cache of every kernel is keyed on all the folder's sources, not only its own file; without
that (an unknown numba) ``njit`` compiles without caching rather than risk stale code.
"""

from __future__ import annotations

import os
import types

try:
    import numba

    from urdfkin.kernels import cache as _cache

    AVAILABLE = True
    CACHING = _cache.install(os.path.dirname(os.path.abspath(__file__)))
    prange = numba.prange

    def njit(*args, **kwargs):
        """numba.njit; ``cache=True`` is honoured only where the folder-wide cache stamp is installed."""
        if not CACHING:
            kwargs["cache"] = False
        return numba.njit(*args, **kwargs)

except ImportError:  # numba is optional: callers then use the numpy reference
    AVAILABLE = False
    CACHING = False
    prange = range

    def njit(*args, **kwargs):
        """Stand-in decorator so kernel modules import without numba (the functions then run as Python)."""
        if args and callable(args[0]):
            return args[0]
        return lambda f: f


FASTMATH = {"contract"}
"""fastmath flags of the kinematics kernels: fused multiply-add allowed, no reassociation."""


def serial_and_parallel(body):
    """One driver body compiled twice: (serial, parallel). ``body`` loops with ``prange``; the serial
    version runs that loop on the calling thread, the parallel one spreads it over numba's threads.

    The parallel copy is a clone of ``body`` under the name ``<name>_parallel``, because numba's cache
    names its files by function name and line, and two compilations of one function would share them.
    """
    clone = types.FunctionType(body.__code__, body.__globals__, body.__name__ + "_parallel",
                               body.__defaults__, body.__closure__)
    clone.__qualname__ = body.__qualname__ + "_parallel"
    clone.__doc__ = body.__doc__
    clone.__module__ = body.__module__
    return njit(cache=True)(body), njit(cache=True, parallel=True)(clone)
