"""Return the line and column of a JSON path in a JSON text.

Used on the error path and for report locations (SARIF), never in a hot loop:
it walks the text to the wanted value and skips siblings with the C decoder.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from json.decoder import scanstring  # type: ignore[attr-defined]

_WS = " \t\r\n"
_decoder = json.JSONDecoder()


def _skip_ws(text: str, i: int) -> int:
    n = len(text)
    while i < n and text[i] in _WS:
        i += 1
    return i


def offset_of(text: str, path: Sequence[str | int]) -> int | None:
    """Return the offset where the value at ``path`` starts, or of its deepest existing parent."""
    i = _skip_ws(text, 0)
    best: int | None = i if i < len(text) else None
    try:
        for key in path:
            i = _skip_ws(text, i)
            if i >= len(text):
                return best
            ch = text[i]
            if ch == "{" and isinstance(key, str):
                i = _skip_ws(text, i + 1)
                found = False
                while i < len(text) and text[i] == '"':
                    name, i = scanstring(text, i + 1)
                    i = _skip_ws(text, i)
                    i = _skip_ws(text, i + 1)  # the ':'
                    if name == key:
                        found = True
                        break
                    _, i = _decoder.raw_decode(text, i)
                    i = _skip_ws(text, i)
                    if i < len(text) and text[i] == ",":
                        i = _skip_ws(text, i + 1)
                if not found:
                    return best
            elif ch == "[" and isinstance(key, int):
                i = _skip_ws(text, i + 1)
                for _ in range(key):
                    if i >= len(text) or text[i] == "]":
                        return best
                    _, i = _decoder.raw_decode(text, i)
                    i = _skip_ws(text, i)
                    if i < len(text) and text[i] == ",":
                        i = _skip_ws(text, i + 1)
                if i >= len(text) or text[i] == "]":
                    return best
            else:
                return best
            best = i
    except (ValueError, IndexError):
        return best
    return best


def line_col(text: str, offset: int) -> tuple[int, int]:
    """Return the 1-based line and column of ``offset``."""
    line = text.count("\n", 0, offset) + 1
    start = text.rfind("\n", 0, offset) + 1
    return line, offset - start + 1


def locate(text: str, path: Sequence[str | int]) -> tuple[int, int] | None:
    """Return (line, column) of the value at ``path`` (or its deepest existing parent)."""
    off = offset_of(text, path)
    return None if off is None else line_col(text, off)


def format_path(path: Sequence[str | int]) -> str:
    """Return ``missions[1].commands[0]`` for ('missions', 1, 'commands', 0)."""
    out = ""
    for key in path:
        if isinstance(key, int):
            out += f"[{key}]"
        else:
            out += ("." if out else "") + str(key)
    return out


_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?")
_CONSTANTS = ("-Infinity", "Infinity", "NaN")
_MAX_INT_DIGITS = 4300  # Python's default int/str conversion limit


def find_problem(text: str) -> tuple[tuple[str | int, ...], int, str] | None:
    """Return (path, offset, message) of the first duplicate key or non-finite number, if any.

    Run on the error path only, after ``json.loads`` refused such a value without
    saying where: it walks the (otherwise well-formed) text in document order.
    """
    try:
        return _walk(text, _skip_ws(text, 0), ())[1]
    except (ValueError, IndexError, RecursionError):
        return None


def _walk(
    text: str, i: int, path: tuple[str | int, ...]
) -> tuple[int, tuple[tuple[str | int, ...], int, str] | None]:
    ch = text[i]
    if ch == "{":
        i = _skip_ws(text, i + 1)
        seen: set[str] = set()
        while text[i] == '"':
            start = i
            key, i = scanstring(text, i + 1)
            if key in seen:
                return i, ((*path, key), start, f"duplicate key {key!r}")
            seen.add(key)
            i = _skip_ws(text, _skip_ws(text, i) + 1)  # the ':'
            i, problem = _walk(text, i, (*path, key))
            if problem:
                return i, problem
            i = _skip_ws(text, i)
            if text[i] == ",":
                i = _skip_ws(text, i + 1)
        return i + 1, None
    if ch == "[":
        i = _skip_ws(text, i + 1)
        k = 0
        while text[i] != "]":
            i, problem = _walk(text, i, (*path, k))
            if problem:
                return i, problem
            i = _skip_ws(text, i)
            if text[i] == ",":
                i = _skip_ws(text, i + 1)
            k += 1
        return i + 1, None
    for name in _CONSTANTS:
        if text.startswith(name, i):
            return i + len(name), (path, i, f"non-finite number {name} is not allowed")
    m = _NUMBER.match(text, i)
    if m:
        literal = m.group(0)
        if m.group(1) or m.group(2):
            if not math.isfinite(float(literal)):
                return m.end(), (path, i, f"number {literal} is out of range (not finite)")
        elif len(literal.lstrip("-")) > _MAX_INT_DIGITS:
            return m.end(), (path, i, f"integer of {len(literal)} digits is too long")
        return m.end(), None
    _, end = _decoder.raw_decode(text, i)
    return end, None
