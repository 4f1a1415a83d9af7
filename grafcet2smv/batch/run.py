"""Return the verification of many plans: discover, filter, shard, use the cache, run workers.

Each plan not found in the cache is verified in its own worker process
(``batch.worker``) with a wall-clock timeout; a worker that hangs is killed and
its plan gets TIMEOUT, a worker that crashes gets TOOL_ERROR, a plan that is
bad input is reported with its message — the other plans are not affected.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from .. import __version__
from ..check.runner import RunResult
from ..check.verdict import Result, Status
from ..errors import EXIT_BAD_INPUT, InputError
from ..plan.load import read_plan_bytes
from ..verify.codec import decode_report, encode_report
from ..verify.model import Outcome, PlanReport, Rule, VerifyOptions, exit_code
from .cache import ResultCache, cache_key, tree_digest
from .pool import default_jobs, run_workers
from .worker import job

PLAN_RULE = Rule(
    "plan-verification",
    "the plan can be verified",
    "grafcet2smv read the plan and finished every check within the time allowed",
    "a plan that cannot be read, or whose verification does not finish, is not verified",
    "error",
    "batch",
    "",
)


@dataclass(frozen=True)
class BatchOptions:
    """How to verify many plans."""

    verify: VerifyOptions = field(default_factory=VerifyOptions)
    jobs: int = 0  # 0: the core count
    timeout: float | None = None  # per plan, wall clock (the worker is killed)
    cache_dir: Path | None = None  # None: no cache
    changed_since: str | None = None
    shard: tuple[int, int] | None = None


def is_bad_input(report: PlanReport) -> bool:
    """Return True if the plan of ``report`` could not be read (bad input)."""
    return any(o.result.extra.get("bad_input") is True for o in report.outcomes)


@dataclass(frozen=True)
class BatchResult:
    """The reports of every plan (sorted by path) and what the batch did."""

    reports: tuple[PlanReport, ...]
    cached: int = 0
    checked: int = 0

    @property
    def bad_input(self) -> tuple[str, ...]:
        return tuple(r.path for r in self.reports if is_bad_input(r))

    @property
    def exit_code(self) -> int:
        return exit_code(list(self.reports))


def code_digest() -> str:
    """Return the SHA-256 of grafcet2smv's own code and templates (verdicts depend on them)."""
    from ..resources import asset_dir

    pkg = Path(__file__).resolve().parents[1]
    h = hashlib.sha256(__version__.encode())
    for p in sorted(pkg.rglob("*.py")):
        h.update(
            p.relative_to(pkg).as_posix().encode() + b"\0" + hashlib.sha256(p.read_bytes()).digest()
        )
    h.update(tree_digest(asset_dir("templates")).encode())
    return h.hexdigest()


def _failure(
    path: Path, status: Status, message: str, elapsed: float, bad_input: bool = False
) -> PlanReport:
    extra: dict[str, object] = {"bad_input": True} if bad_input else {}
    res = Result(
        "plan-verification", "", status, "batch", "none", elapsed, message=message, extra=extra
    )
    outcome = Outcome(
        "plan-verification",
        PLAN_RULE.id,
        PLAN_RULE.title,
        "batch",
        "error",
        (),
        (),
        "",
        "batch",
        res,
    )
    return PlanReport(str(path), path.stem, (outcome,), (PLAN_RULE,), time_s=elapsed)


def _from_worker(path: Path, res: RunResult, timeout: float | None) -> PlanReport:
    """Return the report of a worker's run."""
    if res.timed_out:
        return _failure(
            path,
            Status.TIMEOUT,
            f"verification did not finish within {timeout:g} s; the worker was killed",
            res.time_s,
        )
    try:
        answer = (
            json.loads(res.stdout.strip().splitlines()[-1])
            if res.ok and res.stdout.strip()
            else None
        )
    except ValueError:
        answer = None
    if isinstance(answer, dict) and "report" in answer:
        try:
            return decode_report(answer["report"])
        except (ValueError, KeyError, TypeError):
            pass
    if isinstance(answer, dict) and "error" in answer:
        err = answer["error"]
        bad = err.get("exit_code") == EXIT_BAD_INPUT
        return _failure(path, Status.TOOL_ERROR, str(err.get("message")), res.time_s, bad)
    return _failure(
        path, Status.TOOL_ERROR, "the worker process failed:\n" + res.describe(), res.time_s
    )


def _conclusive(r: PlanReport) -> bool:
    return all(o.status.conclusive or o.status == Status.UNSUPPORTED for o in r.outcomes)


def verify_many(
    plans: Sequence[Path],
    options: BatchOptions,
    *,
    in_process: bool = False,
    progress: Callable[[int, int, str], None] | None = None,
) -> BatchResult:
    """Return the reports of ``plans`` (already discovered and filtered), sorted by path.

    ``in_process`` verifies in this process instead of workers (one plan, no
    wall-clock timeout: the CLI's fast path); bad input is then raised, not reported.
    """
    from ..check.base import get_checker
    from ..resources import asset_dir

    vopts = options.verify if in_process else replace(options.verify, jobs=1)
    cache = ResultCache(options.cache_dir) if options.cache_dir else None
    keys: dict[Path, str] = {}
    if cache is not None:
        library = Path(vopts.library) if vopts.library else asset_dir("properties")
        lib_digest = tree_digest(library) + code_digest()
        try:
            version = get_checker(vopts.backend).available().version
        except Exception:  # an unknown backend is reported by the workers
            version = "?"
        opts_key = {k: v for k, v in vars(vopts).items() if k not in ("library", "jobs")}
        for p in plans:
            try:
                raw = read_plan_bytes(p)  # bounded, regular files only (no /dev/zero, no FIFO)
                keys[p] = cache_key(raw, lib_digest, vopts.backend, version, opts_key)
            except (OSError, InputError):
                pass  # unreadable: the worker reports it
    reports: dict[Path, PlanReport] = {}
    todo: list[Path] = []
    for p in plans:
        hit = cache.get(keys[p]) if cache is not None and p in keys else None
        if hit is not None:
            try:
                reports[p] = replace(decode_report(hit), path=str(p))
                continue
            except (ValueError, KeyError, TypeError):
                pass
        todo.append(p)
    cached = len(reports)
    done = [0]

    def finished(p: Path, res: RunResult) -> None:
        done[0] += 1
        if progress:
            progress(done[0], len(todo), f"verified {p}")

    worker_opts = replace(vopts, timeout=vopts.timeout or options.timeout)
    if todo and not in_process:
        from ..library.load import load_library

        load_library(Path(vopts.library) if vopts.library else None)  # one error, not one per plan
    if in_process:
        from ..verify import verify_plan

        results = []
        for p in todo:
            report = verify_plan(p, vopts, progress=progress)
            results.append((p, report))
    else:
        runs = run_workers(
            todo,
            lambda _: [sys.executable, "-m", "grafcet2smv.batch.worker"],
            jobs=options.jobs or default_jobs(),
            timeout=options.timeout or 24 * 3600.0,
            stdin_of=lambda p: job(str(p), worker_opts),
            on_done=finished,
        )
        results = [(p, _from_worker(p, res, options.timeout)) for p, res in runs]
    for p, report in results:
        report = replace(report, path=str(p))
        reports[p] = report
        if cache is not None and p in keys and not is_bad_input(report) and _conclusive(report):
            cache.put(keys[p], encode_report(report))
    ordered = tuple(reports[p] for p in sorted(reports, key=lambda q: q.as_posix()))
    return BatchResult(ordered, cached, len(todo))
