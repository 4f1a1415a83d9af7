"""Return the results of one worker process per plan, ``jobs`` at a time, each with a timeout.

Each plan is verified by its own process (started through ``check.runner.run``),
so a plan that hangs or crashes the checker takes only itself down: its worker
is killed with its whole process group at the timeout and the others go on.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ..check.runner import RunResult, run


def default_jobs() -> int:
    """Return the number of worker processes to run at once: the usable core count."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def run_workers(
    plans: Sequence[Path],
    argv_of: Callable[[Path], list[str]],
    *,
    jobs: int,
    timeout: float,
    stdin_of: Callable[[Path], str] | None = None,
    on_done: Callable[[Path, RunResult], None] | None = None,
) -> list[tuple[Path, RunResult]]:
    """Return (plan, result) for every plan, in the order of ``plans``."""

    def one(plan: Path) -> tuple[Path, RunResult]:
        res = run(argv_of(plan), timeout=timeout, stdin=stdin_of(plan) if stdin_of else None)
        if on_done is not None:
            on_done(plan, res)
        return plan, res

    if not plans:
        return []
    with ThreadPoolExecutor(max_workers=max(1, min(jobs, len(plans)))) as pool:
        return list(pool.map(one, plans))
