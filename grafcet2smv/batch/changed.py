"""Return the plans that git says changed since a revision (``--changed-since REV``).

The revision is user input handed to git: it is resolved first with
``git rev-parse --verify --end-of-options REV^{commit}`` (so ``--output=FILE``
or any other option-looking text is a revision that does not exist, never an
option) and only the commit id it names reaches ``git diff``, after
``--end-of-options`` too.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError


def resolve_commit(rev: str, root: Path, timeout: float = 60.0) -> str:
    """Return the commit id ``rev`` names in the checkout at ``root``; InputError if none."""
    from ..check.runner import run

    if not rev.strip():
        raise InputError("--changed-since needs a revision, e.g. origin/main")
    if "\0" in rev or "\n" in rev:
        raise InputError(f"--changed-since {rev!r}: not a revision")
    res = run(
        ["git", "rev-parse", "--verify", "--quiet", "--end-of-options", rev + "^{commit}"],
        timeout=timeout,
        cwd=root,
    )
    commit = res.stdout.strip()
    if not res.ok or not re.fullmatch(r"[0-9a-f]{40}([0-9a-f]{24})?", commit):
        raise InputError(f"--changed-since {rev!r}: no such commit in the git checkout at {root}")
    return commit


def changed_files(rev: str, cwd: Path | None = None, timeout: float = 60.0) -> set[Path]:
    """Return the resolved paths of files changed since ``rev`` (committed, staged or not)."""
    from ..check.runner import run

    top = run(["git", "rev-parse", "--show-toplevel"], timeout=timeout, cwd=cwd)
    if top.missing:
        raise InputError("--changed-since needs git, which is not on PATH")
    if top.returncode != 0:
        raise InputError(f"--changed-since: not a git checkout ({top.stderr.strip()})")
    root = Path(top.stdout.strip())
    commit = resolve_commit(rev, root, timeout)
    diff = run(
        ["git", "diff", "--name-only", "--no-renames", "--end-of-options", commit, "--"],
        timeout=timeout,
        cwd=root,
    )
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
