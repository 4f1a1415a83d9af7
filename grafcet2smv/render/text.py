"""Return text measures and line breaks for the monospace font the diagrams use.

The diagrams use a monospace font (DejaVu Sans Mono first), so the width of a
label is its number of character cells times one advance; East Asian wide
characters take two cells. Measuring this way keeps the layout pure and
deterministic (no font files read at render time).
"""

from __future__ import annotations

import re
import unicodedata

from ..textsafe import xml_chars

ADVANCE = 0.61
"""Advance of one character cell, in font sizes (DejaVu Sans Mono: 0.602)."""

_BREAKS = re.compile(r"(?<=, )|(?=·)|(?= \+ )|(?<=\()")


def cells(text: str) -> int:
    """Return the number of character cells ``text`` takes."""
    return sum(2 if unicodedata.east_asian_width(ch) in "WF" else 1 for ch in text)


def width(text: str, size: float) -> float:
    """Return the drawn width of ``text`` at font size ``size``."""
    return cells(text) * size * ADVANCE


def printable(text: str) -> str:
    """Return ``text`` with breaks and tabs as spaces, characters XML 1.0 forbids as U+FFFD."""
    flat = text.replace("\r\n", " ").replace("\n", " ").replace("\r", " ").replace("\t", " ")
    return xml_chars(flat)


def wrap(text: str, limit: int) -> tuple[str, ...]:
    """Return ``text`` broken into lines of at most ``limit`` cells, at ", ", "·", " + " or "("."""
    pieces = [p for p in _BREAKS.split(text) if p]
    chunks: list[str] = []
    for p in pieces:  # a piece longer than a line is cut where it must be
        while cells(p) > limit:
            cut = _cut(p, limit)
            chunks.append(p[:cut])
            p = p[cut:]
        chunks.append(p)
    lines: list[str] = []
    line = ""
    for c in chunks:
        if line and cells(line + c) > limit:
            lines.append(line.rstrip(" "))
            line = c.lstrip(" ")
        else:
            line += c
    if line or not lines:
        lines.append(line.rstrip(" "))
    return tuple(lines)


def _cut(text: str, limit: int) -> int:
    n = 0
    for i, ch in enumerate(text):
        n += cells(ch)
        if n > limit:
            return max(i, 1)
    return len(text)
