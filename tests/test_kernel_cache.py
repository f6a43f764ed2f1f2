"""numba's on-disk cache stays correct across the kernel folder's files (urdfkin.kernels.cache): a kernel
whose callee in *another* file changed must not load its stale compiled version."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from urdfkin.kernels import cache

pytest.importorskip("numba")

CALLER = """
import sys
from urdfkin.kernels import cache
if sys.argv[1] == "stamped":
    cache.install(__import__("os").path.dirname(__file__))
from numba import njit
from callee import bump

@njit(cache=True)
def caller(x):
    return bump(x) * 10
"""

CALLEE = """
from numba import njit

@njit(cache=True)
def bump(x):
    return x + {step}
"""

RUN = "import sys; sys.path.insert(0, sys.argv[2]); import caller; print(caller.caller(1))"


def _run(folder: Path, mode: str) -> int:
    """caller(1) in a fresh process, numba caching beside the sources (in folder/__pycache__, where the
    test looks), whatever NUMBA_CACHE_DIR the test run itself has."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run([sys.executable, "-c", RUN, mode, str(folder)], capture_output=True, text=True,
                         timeout=240, cwd=folder, env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    return int(out.stdout.split()[-1])


def _write(folder: Path, step: int) -> None:
    (folder / "caller.py").write_text(textwrap.dedent(CALLER))
    callee = folder / "callee.py"
    callee.write_text(textwrap.dedent(CALLEE.format(step=step)) + "#" * step)  # size changes too


def test_a_changed_callee_in_another_file_is_recompiled(tmp_path):
    """Two processes: the first compiles and caches caller(1) = (1 + 1) * 10; the callee's file is then
    edited; the second must see (1 + 2) * 10. Plain numba (no folder stamp) shows the stale 20, which is
    why the kernels register their folder."""
    for mode, folder in (("stamped", tmp_path / "stamped"), ("plain", tmp_path / "plain")):
        folder.mkdir()
        _write(folder, 1)
        assert _run(folder, mode) == 20
        assert any((folder / "__pycache__").glob("caller.caller-*.nbi")), "nothing was cached"
        _write(folder, 2)
        fresh = _run(folder, mode)
        if mode == "stamped":
            assert fresh == 30
        else:
            assert fresh == 20  # numba alone checks only caller.py: the mechanism under test is needed


def test_the_folder_stamp_covers_every_kernel_file(tmp_path):
    kernels = Path(cache.__file__).parent
    copy = tmp_path / "kernels"
    copy.mkdir()
    for f in kernels.glob("*.py"):
        (copy / f.name).write_bytes(f.read_bytes())
    before = cache.folder_stamp(copy)
    assert before == cache.folder_stamp(kernels)
    for f in sorted(copy.glob("*.py")):
        original = f.read_bytes()
        f.write_bytes(original + b"\n# edited\n")
        assert cache.folder_stamp(copy) != before, f.name
        f.write_bytes(original)
    assert cache.folder_stamp(copy) == before


def test_the_kernels_are_cached_under_the_folder_stamp():
    from urdfkin.kernels import fk, jit

    assert jit.CACHING, "this numba has no locator list: the kernels would compile without caching"
    impl = fk.fk_batch._cache._impl
    assert type(impl.locator).__name__.startswith("FolderStamp")
    assert impl.locator.get_source_stamp() == ("urdfkin-folder-stamp", cache.folder_stamp(Path(fk.__file__).parent))
