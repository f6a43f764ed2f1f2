"""How a computation chooses between the numpy reference and the compiled kernels — one rule for
:class:`~urdfkin.chain.Chain` and :func:`urdfkin.ik.solve`.

A chain carries a backend (``chain.backend``, default "auto"); a call may override it
(``backend=``). "numpy" and "compiled" are what they say; "auto" is decided by :func:`resolve` from the
call's own arguments only — whether the compiled kernel pays for itself on this call (its size, its
method) and whether numba is installed — never from what ran before in the process, so the same call
with the same backend gives identical bits whatever else ran.
"""

from __future__ import annotations

import importlib.util

from urdfkin.errors import InvalidInputError

BACKENDS = ("auto", "numpy", "compiled")
NUMPY, COMPILED = "numpy", "compiled"

_NUMBA_INSTALLED = importlib.util.find_spec("numba") is not None  # fixed for the process: no import


def numba_installed() -> bool:
    """Whether numba can be imported here (looked up once, without importing it)."""
    return _NUMBA_INSTALLED


def check(name) -> str:
    """``name`` if it is one of BACKENDS, else InvalidInputError."""
    if name not in BACKENDS:
        raise InvalidInputError(f"backend: must be one of {', '.join(BACKENDS)}, got {name!r}")
    return name


def resolve(requested, default: str, *, compiled_pays: bool, compiled_exists: bool = True) -> str:
    """The backend a call runs on: ``requested`` (None = the chain's ``default``), with "auto" →
    "compiled" when ``compiled_pays`` (the call is large enough, or its method costly enough) and the
    kernel exists (``compiled_exists``) and numba is installed, else "numpy".

    "compiled" asked for explicitly without numba is an ImportError; for a computation without a
    kernel (``compiled_exists`` False) an InvalidInputError.
    """
    name = check(default if requested is None else requested)
    if name == "auto":
        return COMPILED if (compiled_pays and compiled_exists and _NUMBA_INSTALLED) else NUMPY
    if name == COMPILED:
        if not _NUMBA_INSTALLED:
            raise ImportError("backend 'compiled' needs numba (pip install numba); use backend='numpy'")
        if not compiled_exists:
            raise InvalidInputError("backend 'compiled': this computation has no compiled kernel; use 'numpy' or 'auto'")
    return name
