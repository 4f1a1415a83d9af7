"""Return cached per-plan reports, keyed by everything a verdict depends on.

The key is the SHA-256 of: the plan's bytes, the property library's files
(relative path and bytes of each, sorted), the backend's name and version,
grafcet2smv's version, and the options that change verdicts (selected
properties, assumption, engine, timeouts). An unchanged plan is not checked
again; a changed library, backend or option re-checks everything. Only
conclusive reports are stored (a TIMEOUT or TOOL_ERROR is tried again).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import __version__

DEFAULT_CACHE_DIR = ".grafcet2smv-cache"


def tree_digest(folder: Path) -> str:
    """Return the SHA-256 of a folder's files: relative paths and contents, sorted."""
    h = hashlib.sha256()
    for p in sorted(q for q in folder.rglob("*") if q.is_file() and "__pycache__" not in q.parts):
        h.update(p.relative_to(folder).as_posix().encode("utf-8") + b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def cache_key(
    plan_bytes: bytes,
    library_digest: str,
    backend: str,
    backend_version: str,
    options: Mapping[str, Any],
) -> str:
    """Return the cache key of one plan's verification."""
    h = hashlib.sha256()
    for part in (
        b"grafcet2smv-cache-v1",
        __version__.encode(),
        hashlib.sha256(plan_bytes).digest(),
        library_digest.encode(),
        backend.encode(),
        backend_version.encode(),
        json.dumps(options, sort_keys=True, default=str).encode(),
    ):
        h.update(part + b"\0")
    return h.hexdigest()


class ResultCache:
    """A folder of JSON reports named by their key."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        """Return the stored report of ``key``, or None (a damaged entry counts as absent)."""
        try:
            data = json.loads(self._path(key).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) else None

    def put(self, key: str, report: Mapping[str, Any]) -> None:
        """Store ``report`` under ``key`` atomically (a concurrent reader sees all or nothing)."""
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(report, f, sort_keys=True)
        os.replace(tmp, path)
