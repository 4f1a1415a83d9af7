"""Return cached per-plan reports, keyed by everything a verdict depends on.

The key is the SHA-256 of: the plan's bytes, the property library's files
(relative path and bytes of each, sorted), the backend's name and version,
grafcet2smv's version, and the options that change verdicts (selected
properties, assumption, engine, timeouts) and the plan's path (a report names
its file). An unchanged plan is not checked again; a changed library, backend
or option re-checks everything. Only conclusive reports are stored (a TIMEOUT
or TOOL_ERROR is tried again). Each entry carries a digest and is checked on
read (see ``ResultCache``).
"""

from __future__ import annotations

import errno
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


ENTRY_FORMAT = "grafcet2smv/cache-entry@2"
FOLDER_WIDE = {errno.EROFS, errno.ENOSPC, errno.EDQUOT, errno.EACCES}  # no entry will go in


def entry_digest(key: str, path: str, report: Mapping[str, Any]) -> str:
    """Return the SHA-256 an entry carries: of its key, the plan path and the report's JSON."""
    body = json.dumps(report, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    h = hashlib.sha256()
    for part in (ENTRY_FORMAT, key, path, body):
        h.update(part.encode("utf-8", errors="surrogatepass") + b"\0")
    return h.hexdigest()


class ResultCache:
    """A folder of JSON entries named by their key, each checked on read.

    An entry holds its key, the plan path it was computed for, the report and
    a digest of the three: an entry that is damaged, edited, moved to another
    key or made for another path is not used (the plan is verified again) and
    is reported. The digest detects damage and hand edits, not an attacker who
    can write the cache folder (who could as well edit grafcet2smv itself).

    A cache that cannot be used (its path is a file, a folder that cannot be
    written) never stops a run: the problem is reported once, in ``problems``,
    and the run goes on without it. Nothing here raises on a cache problem.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.problems: list[str] = []  # one line each, for the CLI to print as warnings
        self.readable = True
        self.writable = True
        if folder.exists() and not folder.is_dir():
            self._problem(f"the cache {folder} is not a folder; running without the cache")
            self.readable = self.writable = False

    def _problem(self, message: str) -> None:
        self.problems.append(message)

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def get(self, key: str, path: str) -> dict[str, Any] | None:
        """Return the report stored under ``key`` for the plan at ``path``, or None.

        None when there is no entry, and when the entry does not check out (then
        a problem is recorded and the entry will be replaced by the new result)."""
        if not self.readable:
            return None
        entry_path = self._path(key)
        try:
            if not entry_path.exists():
                return None
            if not entry_path.is_file():
                self._problem(f"cache entry {entry_path} is not a file; verifying {path} again")
                return None
            data = json.loads(entry_path.read_bytes())
        except OSError as exc:
            self._problem(
                f"cannot read cache entry {entry_path} ({exc.strerror or exc}); verifying {path}"
                " again"
            )
            return None
        except (ValueError, RecursionError):
            self._problem(f"cache entry {entry_path} is not JSON; verifying {path} again")
            return None
        why = _entry_problem(data, key, path)
        if why is not None:
            self._problem(f"cache entry {entry_path} {why}; verifying {path} again")
            return None
        report: dict[str, Any] = data["report"]
        return report

    def reject_all(self, why: str) -> None:
        """Record that no entry can be keyed (``why``): the run goes on without the cache."""
        self.readable = self.writable = False
        self._problem(f"{why}; running without the cache")

    def reject(self, key: str, path: str, why: str) -> None:
        """Record that the entry of ``key`` checked out but could not be used."""
        self._problem(f"cache entry {self._path(key)} {why}; verifying {path} again")

    def put(self, key: str, path: str, report: Mapping[str, Any]) -> bool:
        """Store ``report`` for the plan at ``path`` under ``key``, atomically (a concurrent
        reader sees all or nothing); return True if it was stored. A failure is recorded,
        never raised."""
        if not self.writable:
            return False
        entry = {
            "format": ENTRY_FORMAT,
            "key": key,
            "path": path,
            "digest": entry_digest(key, path, report),
            "report": report,
        }
        target = self._path(key)
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:  # the folder as a whole is unusable: say it once, stop trying
            self._unwritable(exc)
            return False
        tmp: str | None = None
        try:
            fd, tmp = tempfile.mkstemp(dir=target.parent, suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(entry, f, sort_keys=True)
            os.replace(tmp, target)
            tmp = None
            return True
        except OSError as exc:
            if isinstance(exc, PermissionError) or exc.errno in FOLDER_WIDE:
                self._unwritable(exc)
            else:  # this entry only (its path is a folder, say): the others may still go in
                what = exc.strerror or str(exc)
                self._problem(f"cannot store cache entry {target} ({what}); {path} is not cached")
            return False
        finally:
            if tmp is not None:
                try:
                    os.unlink(tmp)
                except OSError:
                    pass

    def _unwritable(self, exc: OSError) -> None:
        self.writable = False
        self._problem(
            f"cannot write to the cache {self.folder} ({exc.strerror or exc}); results are not"
            " stored"
        )


def _entry_problem(data: object, key: str, path: str) -> str | None:
    """Return what is wrong with a cache entry read for ``key`` and ``path``, or None."""
    if not isinstance(data, dict):
        return "is not an entry object"
    if data.get("format") != ENTRY_FORMAT:
        return f"is not a {ENTRY_FORMAT} entry"
    if data.get("key") != key:
        return "was stored under another key"
    report = data.get("report")
    digest = data.get("digest")
    stored_path = data.get("path")
    if (
        not isinstance(report, dict)
        or not isinstance(digest, str)
        or not isinstance(stored_path, str)
    ):
        return "lacks its report, path or digest"
    if digest != entry_digest(key, stored_path, report):
        return "does not match its digest (damaged or edited)"
    if stored_path != path:
        return f"was computed for {stored_path!r}, not {path!r}"
    return None
