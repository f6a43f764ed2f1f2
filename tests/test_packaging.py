"""What ``pip install .`` resolves: the pyproject pins must let pip pick one version of each package."""

from __future__ import annotations

import tomllib
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.version import Version

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"
DATA, LOADERS = "example-robot-data", "example-robot-data-loaders"


def _our_requirements() -> dict[str, Requirement]:
    with PYPROJECT.open("rb") as f:
        deps = tomllib.load(f)["project"]["dependencies"]
    return {Requirement(d).name: Requirement(d) for d in deps}


def _loaders_data_requirement() -> Requirement:
    """The installed loaders' requirement on the data package (5.0.0: ``example-robot-data == 5.0.0``)."""
    for text in metadata.requires(LOADERS) or []:
        req = Requirement(text)
        if req.name == DATA and req.marker is None:
            return req
    raise AssertionError(f"{LOADERS} {metadata.version(LOADERS)} does not require {DATA}")


def test_the_data_pin_admits_only_what_the_loaders_accept():
    """Unpinned, pip downloaded example-robot-data 6.0.0 (131 MB), then met the loaders' ``== 5.0.0`` and
    downloaded 5.0.0 too. Our range must hold no release the loaders refuse (so pip never fetches one)
    and must hold the loaders' own (the newest data they support)."""
    ours = _our_requirements()
    theirs = _loaders_data_requirement()
    assert LOADERS in ours and DATA in ours
    assert ours[LOADERS].specifier.contains(metadata.version(LOADERS))
    pinned = [Version(s.version) for s in theirs.specifier if s.operator in ("==", "===", "~=", ">=")]
    assert pinned, theirs
    newest_supported = max(pinned)
    assert ours[DATA].specifier.contains(newest_supported), (ours[DATA], theirs)
    # releases around the supported one, 6.0.0 among them (it exists on PyPI and the loaders refuse it)
    around = {Version("6.0.0"), Version(f"{newest_supported.major + 1}.0.0"),
              Version(f"{newest_supported.major}.{newest_supported.minor + 1}.0"),
              Version(f"{newest_supported.major}.{newest_supported.minor}.{newest_supported.micro + 1}")}
    for v in sorted(around):
        if not theirs.specifier.contains(v):
            assert not ours[DATA].specifier.contains(v), f"{ours[DATA]} admits {v}, which {theirs} refuses"


def test_every_subpackage_is_installed():
    """Every subpackage in the source tree is listed in pyproject.toml's packages, so that a plain
    ``pip install .`` (not editable) ships it: a missing entry leaves a command or a layer out of the wheel."""
    with PYPROJECT.open("rb") as f:
        listed = set(tomllib.load(f)["tool"]["setuptools"]["packages"])
    root = PYPROJECT.parent
    found = {".".join(p.parent.relative_to(root).parts) for p in (root / "urdfkin").rglob("__init__.py")}
    assert found <= listed, f"not in pyproject.toml's packages: {sorted(found - listed)}"
