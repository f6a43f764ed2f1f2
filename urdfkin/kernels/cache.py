"""A numba cache that stays correct when the kernels span several files.

numba's on-disk cache (``cache=True``) checks only the source file of the function it loads: a kernel
in ``fk.py`` that calls one in ``sincos.py`` would load its stale machine code after ``sincos.py``
changed, since the callee is compiled into the caller. :class:`FolderStampMixin` replaces that check,
for every function defined in a registered folder, by one stamp over the *whole folder*: the SHA-256
of every ``.py`` file in it (names and contents, sorted). Any edit to any kernel file therefore
invalidates every kernel's cache entry (numba recompiles on next use and overwrites the index).

The locators are numba's own (``NUMBA_CACHE_DIR`` if set, else the folder's ``__pycache__``, else the
user-wide cache directory) with the stamp swapped; they are put first in numba's locator list by
:func:`install`, which returns False (and the caller then compiles without caching) if this numba has no
such list.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

_FOLDERS: set[str] = set()


def folder_stamp(folder) -> str:
    """SHA-256 (hex) over the names and bytes of every ``*.py`` file directly in ``folder``.

    Memoised on the files' (name, mtime_ns, size): every kernel's locator asks for it at import."""
    paths = sorted(Path(folder).glob("*.py"))
    return _hash_files(tuple((str(p), *_stat(p)) for p in paths))


def _stat(path: Path) -> tuple[int, int]:
    st = path.stat()
    return st.st_mtime_ns, st.st_size


@functools.lru_cache(maxsize=16)
def _hash_files(listing: tuple) -> str:
    h = hashlib.sha256()
    for name, _, _ in listing:
        path = Path(name)
        h.update(path.name.encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def _registered_folder(py_file: str) -> str | None:
    folder = os.path.dirname(os.path.abspath(py_file))
    return folder if folder in _FOLDERS else None


def install(folder) -> bool:
    """Cache every njit function defined in a ``.py`` file of ``folder`` under the folder-wide stamp.
    Call before the functions are decorated. Returns whether numba's locator list could be extended."""
    try:
        from numba.core import caching
    except ImportError:
        return False
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)  # numba ≥ 0.61 / older
    locators = getattr(impl, "_locator_classes", None)
    if not isinstance(locators, list):
        return False
    _FOLDERS.add(os.path.abspath(os.fspath(folder)))
    if not any(getattr(c, "_urdfkin_folder_stamp", False) for c in locators):
        bases = [getattr(caching, name, None) for name in ("UserProvidedCacheLocator", "InTreeCacheLocator",
                                                            "UserWideCacheLocator")]
        ours = [_with_folder_stamp(base) for base in bases if base is not None]
        locators[:0] = ours
    return True


def _with_folder_stamp(base):
    class FolderStampLocator(base):
        """``base`` (a numba locator), for functions in a registered folder, with the folder's stamp."""

        _urdfkin_folder_stamp = True

        def get_source_stamp(self):
            return ("urdfkin-folder-stamp", folder_stamp(self._stamp_folder))

        @classmethod
        def from_function(cls, py_func, py_file):
            folder = _registered_folder(py_file)
            if folder is None:
                return None
            self = super().from_function(py_func, py_file)
            if self is not None:
                self._stamp_folder = folder
            return self

    FolderStampLocator.__name__ = FolderStampLocator.__qualname__ = f"FolderStamp{base.__name__}"
    return FolderStampLocator
