"""Return the results of one worker process per plan, ``jobs`` at a time, each with a timeout.

Each plan is verified by its own process (started through ``check.runner.run``),
so a plan that hangs or crashes the checker takes only itself down: its worker
is killed with its whole process group at the timeout and the others go on.

Workers never outlive the batch: when the batch is interrupted (Ctrl-C, or the
SIGTERM of a CI cancellation turned into an exception by the CLI) every running
worker's group is killed at once and no further worker starts; when the batch
process dies without a chance to clean up (SIGKILL), each worker notices by
itself (``batch.worker``: parent-death signal, and a watch on its parent id).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from ..check.runner import RunResult, run

PARENT_ENV = "GRAFCET2SMV_BATCH_PARENT"  # the batch's pid, for the workers to watch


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
    """Return (plan, result) for every plan, in the order of ``plans``.

    ``on_done`` is called (from a pool thread) as each worker finishes, so that
    what finished is kept even if the batch is interrupted later. An exception
    in the calling thread (KeyboardInterrupt) kills the running workers, drops
    the queued ones, and is raised again once they are gone."""
    cancel = threading.Event()
    env = {PARENT_ENV: str(os.getpid())}

    def one(plan: Path) -> tuple[Path, RunResult]:
        if cancel.is_set():
            return plan, RunResult((), None, cancelled=True)
        res = run(
            argv_of(plan),
            timeout=timeout,
            stdin=stdin_of(plan) if stdin_of else None,
            env=env,
            cancel=cancel,
        )
        if on_done is not None and not res.cancelled:
            on_done(plan, res)
        return plan, res

    if not plans:
        return []
    pool = ThreadPoolExecutor(max_workers=max(1, min(jobs, len(plans))))
    futures: list[Future[tuple[Path, RunResult]]] = []
    try:
        futures = [pool.submit(one, p) for p in plans]
        results = [f.result() for f in futures]
    except BaseException:
        cancel.set()  # running workers: killed within a poll; queued ones: not started
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return results
