"""Module attributes imported on first use: what keeps ``import urdfkin`` (and its subpackages) cheap."""

from __future__ import annotations

from importlib import import_module


def lazy_getattr(package: str, names: dict[str, str], submodules: tuple[str, ...] = ()):
    """A module ``__getattr__`` for ``package``: ``names`` maps a public name to the submodule (relative
    to the package) that defines it; ``submodules`` are reachable as attributes themselves. The value is
    cached in the package's namespace, so each is imported once."""
    import sys

    def __getattr__(name):
        if name in names:
            value = getattr(import_module(f".{names[name]}", package), name)
        elif name in submodules:
            value = import_module(f".{name}", package)
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        setattr(sys.modules[package], name, value)
        return value

    return __getattr__
