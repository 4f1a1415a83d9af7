"""Return the plans that git says changed since a revision (``--changed-since REV``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError


def changed_files(rev: str, cwd: Path | None = None, timeout: float = 60.0) -> set[Path]:
    """Return the resolved paths of files changed since ``rev`` (committed, staged or not)."""
    from ..check.runner import run

    top = run(["git", "rev-parse", "--show-toplevel"], timeout=timeout, cwd=cwd)
    if top.missing:
        raise InputError("--changed-since needs git, which is not on PATH")
    if top.returncode != 0:
        raise InputError(f"--changed-since: not a git checkout ({top.stderr.strip()})")
    root = Path(top.stdout.strip())
    diff = run(["git", "diff", "--name-only", "--no-renames", rev, "--"], timeout=timeout, cwd=root)
    if diff.returncode != 0:
        raise InputError(f"--changed-since {rev}: {diff.stderr.strip() or 'git diff failed'}")
    untracked = run(
        ["git", "ls-files", "--others", "--exclude-standard"], timeout=timeout, cwd=root
    )
    names = diff.stdout.splitlines() + (
        untracked.stdout.splitlines() if untracked.returncode == 0 else []
    )
    return {(root / n).resolve() for n in names if n.strip()}


def select_changed(paths: Sequence[Path], rev: str, cwd: Path | None = None) -> list[Path]:
    """Return the paths among ``paths`` that changed since ``rev``."""
    changed = changed_files(rev, cwd)
    return [p for p in paths if p.resolve() in changed]
