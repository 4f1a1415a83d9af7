"""Return the text of a user file (rules, scenario, report, ticks), or a located InputError.

A file that is not UTF-8 is named with the line and column of its first bad
byte; a file larger than ``MAX_TEXT_BYTES`` (``/dev/zero``, a stray log) is
refused after reading that many bytes, not after filling the memory.
"""

from __future__ import annotations

from pathlib import Path

from .errors import InputError

MAX_TEXT_BYTES = 64 * 1024 * 1024


def decode_utf8(raw: bytes, source: str) -> str:
    """Return ``raw`` decoded (a BOM is dropped); an InputError names the first bad byte."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InputError(
            f"not UTF-8 text (byte 0x{raw[exc.start]:02x})", source=source, line=line, column=col
        ) from None


def read_text(path: Path, what: str) -> str:
    """Return the text of the ``what`` file at ``path`` (``what`` names it in errors)."""
    source = str(path)
    try:
        if path.is_dir():
            raise InputError(f"is a folder, not a {what} file", source=source)
        with path.open("rb") as f:
            raw = f.read(MAX_TEXT_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", source=source) from None
    if len(raw) > MAX_TEXT_BYTES:
        raise InputError(
            f"{what} file is larger than {MAX_TEXT_BYTES // (1024 * 1024)} MiB", source=source
        )
    return decode_utf8(raw, source)
