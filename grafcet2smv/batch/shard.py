"""Return the share of plans one CI machine verifies: ``--shard K/N``.

Plans are assigned by a hash of their path (relative, with forward slashes),
so a plan stays on its shard when others are added or removed, and the N
shards together cover every plan exactly once.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError


def parse_shard(text: str) -> tuple[int, int]:
    """Return (K, N) of ``K/N`` with 1 <= K <= N."""
    m = re.fullmatch(r"([0-9]{1,9})/([0-9]{1,9})", text)  # no signs, spaces or other digits
    if m is None:
        raise InputError(f"--shard takes K/N with whole numbers, e.g. 1/4, not {text!r}")
    k, n = int(m.group(1)), int(m.group(2))
    if not 1 <= k <= n:
        raise InputError(f"--shard {text}: K must be between 1 and N")
    return k, n


def shard_of(path: Path, n: int, root: Path | None = None) -> int:
    """Return the shard (1..n) of a plan path."""
    p = path.resolve()
    try:
        rel = p.relative_to((root or Path.cwd()).resolve())
    except ValueError:
        rel = p
    digest = hashlib.sha256(rel.as_posix().encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") % n + 1


def select_shard(paths: Sequence[Path], k: int, n: int, root: Path | None = None) -> list[Path]:
    """Return the paths of shard ``k`` of ``n``, in their given order."""
    return [p for p in paths if shard_of(p, n, root) == k]
