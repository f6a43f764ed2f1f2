"""Counted nouns in messages: ``counted(1, "joint")`` is "1 joint", ``counted(2, "joint")`` "2 joints"
(import-free, for the library's messages and the CLI alike)."""

from __future__ import annotations

IRREGULAR = {"leaf": "leaves", "vertex": "vertices", "matrix": "matrices"}


def plural(noun: str) -> str:
    """The plural of an English noun as urdfkin's messages use them (joint → joints, leaf → leaves)."""
    if noun in IRREGULAR:
        return IRREGULAR[noun]
    if noun.endswith(("s", "x", "ch", "sh")):
        return noun + "es"
    return noun + "s"


def counted(count, noun: str, plural_form: str | None = None) -> str:
    """``count`` and ``noun``, plural unless ``count`` is 1: "1 robot", "0 robots", "3 leaves"."""
    return f"{count} {noun if count == 1 else (plural_form or plural(noun))}"
