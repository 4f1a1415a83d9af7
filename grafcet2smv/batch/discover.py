"""Return the plan files named by paths, folders and glob patterns, in a stable order."""

from __future__ import annotations

import glob
import json
from collections.abc import Iterable
from pathlib import Path

from ..errors import InputError

PLAN_SUFFIXES = (".json", ".plan", ".tp", ".txt")
SKIP_SUFFIXES = (".grafcet.json", ".sarif", ".sarif.json")
SKIP_DIRS = {".git", ".venv", "node_modules", "__pycache__", ".grafcet2smv-cache"}


def _is_plan_file(p: Path) -> bool:
    name = p.name
    if name.endswith(SKIP_SUFFIXES) or name.startswith("."):
        return False
    if not name.endswith(PLAN_SUFFIXES):
        return False
    if name.endswith(".json"):
        # a folder may hold other JSON files (reports, configs): those are valid JSON without
        # missions; a file that does not even parse is taken, so that its error is reported
        try:
            data = json.loads(p.read_bytes())
        except (OSError, ValueError):
            return True
        return (
            not isinstance(data, dict)
            or "missions" in data
            or data.get("format") == "grafcet2smv/plan@1"
        )
    return name.endswith((".plan", ".tp"))


def _walk(folder: Path) -> list[Path]:
    found = []
    for p in sorted(folder.rglob("*")):
        if any(part in SKIP_DIRS for part in p.relative_to(folder).parts):
            continue
        if p.is_file() and _is_plan_file(p):
            found.append(p)
    return found


def discover(args: Iterable[str]) -> list[Path]:
    """Return the plans: files as given, plan files below folders, glob matches; no duplicates.

    A named file is always taken (whatever its suffix); a folder contributes the
    files that look like plans (``.json`` with missions, ``.plan``, ``.tp``); a
    pattern that matches nothing, or a path that does not exist, is an error.
    """
    out: list[Path] = []
    seen: set[Path] = set()

    def add(p: Path) -> None:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            out.append(p)

    for arg in args:
        if any(ch in arg for ch in "*?["):
            matches = sorted(glob.glob(arg, recursive=True))
            if not matches:
                raise InputError(f"the pattern {arg!r} matches no file")
            for m in matches:
                mp = Path(m)
                if mp.is_dir():
                    for q in _walk(mp):
                        add(q)
                elif _is_plan_file(mp) or not mp.name.endswith(".json"):
                    add(mp)
            continue
        p = Path(arg)
        if p.is_dir():
            plans = _walk(p)
            if not plans:
                raise InputError("the folder holds no plan files", source=arg)
            for q in plans:
                add(q)
        elif p.exists():
            add(p)
        else:
            raise InputError("no such file or folder", source=arg)
    return out
