"""Return safe, unique, deterministic identifiers for GRAFCET names, and safe comment text.

An identifier is a kind prefix (``x_`` step, ``i_`` input, ``v_`` internal, ...)
followed by the name with every character outside ``[A-Za-z0-9_]`` replaced by
``_``; names that needed no change are placed first, and a clash gets ``_2``,
``_3``... in model order. Auxiliary identifiers start with ``aux_``, which no
prefixed name can produce. User text only ever reaches an exported file
through ``comment`` (printable ASCII, no line break) or XML escaping.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from ..textsafe import xml_chars
from .base import Element

_UNSAFE = re.compile(r"[^A-Za-z0-9_]")
MAX_LEN = 48


def comment(text: str) -> str:
    """Return ``text`` as printable ASCII on one line (other characters as \\uXXXX)."""
    out = []
    for ch in text:
        code = ord(ch)
        if 0x20 <= code < 0x7F and ch != "\\":
            out.append(ch)
        elif ch == "\\":
            out.append("\\\\")
        else:
            out.append(f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}")
    return "".join(out)


def xml_text(text: str) -> str:
    """Return ``text`` without the characters XML 1.0 cannot hold (escaping is Jinja's)."""
    return xml_chars(text)


def mangle(prefix: str, name: str) -> tuple[str, bool]:
    """Return ``prefix`` + the safe form of ``name``, and whether the name was changed."""
    safe = _UNSAFE.sub("_", name)[:MAX_LEN]
    return prefix + safe, safe != name


class Namer:
    """Assigns identifiers to (prefix, name, element) requests, unique over one export."""

    def __init__(self) -> None:
        self.backmap: dict[str, Element] = {}

    def reserve(self, ident: str, element: Element) -> str:
        """Return ``ident`` (an ``aux_`` name) recorded in the back-map."""
        assert ident not in self.backmap, ident
        self.backmap[ident] = element
        return ident

    def assign(self, requests: Iterable[tuple[str, str, Element]]) -> dict[tuple[str, str], str]:
        """Return {(prefix, name): identifier} for every request, unchanged names first."""
        reqs = list(requests)
        result: dict[tuple[str, str], str] = {}
        mangled = [(r, *mangle(r[0], r[1])) for r in reqs]
        for changed_pass in (False, True):
            for (prefix, name, element), base, changed in mangled:
                if changed != changed_pass or (prefix, name) in result:
                    continue
                ident, k = base, 1
                while ident in self.backmap:
                    k += 1
                    ident = f"{base}_{k}"
                self.backmap[ident] = element
                result[(prefix, name)] = ident
        return result
