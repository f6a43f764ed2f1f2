"""Text helpers shared by the Markdown writers (report, DH tables, axis geometry)."""

from __future__ import annotations

_INERT = (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ("|", "\\|"), ("`", "\\`"), ("\n", " "))


def markdown_text(text) -> str:
    """URDF-supplied text (names, paths, messages) made inert in Markdown: no HTML, no table breaks."""
    text = str(text)
    for raw, safe in _INERT:
        text = text.replace(raw, safe)
    return text
