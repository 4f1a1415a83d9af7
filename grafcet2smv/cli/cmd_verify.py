"""``grafcet2smv verify``: check a plan against the property library and report each verdict."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from .common import warn, write_report

if TYPE_CHECKING:
    from ..batch.run import BatchOptions, BatchResult

FORMAT_NAMES = ("text", "short", "json", "sarif", "junit", "github", "gitlab")


def verify(
    plans: list[str] = typer.Argument(
        ...,
        metavar="PLAN...",
        help="Mission plans (JSON or timepoint listing) or GRAFCET models (.grafcet.json, checked"
        " by the bare-GRAFCET analyses): files, folders or glob patterns.",
    ),
    exclusive: list[str] = typer.Option(
        [],
        "--exclusive",
        metavar="A,B[,C]",
        help="GRAFCET models: steps that must never be active together (repeatable; each group"
        " is a steps-exclusive property).",
    ),
    int_range: list[str] = typer.Option(
        [],
        "--int-range",
        metavar="NAME=LO..HI",
        help="AGRAFE .grafcet models: the range of an integer variable the model does not bound"
        " (repeatable).",
    ),
    prop: list[str] = typer.Option(
        [],
        "--property",
        "-p",
        help="Pattern or instance id to check (repeatable; default: the library's default set).",
    ),
    library: list[Path] = typer.Option(
        [],
        "--library",
        metavar="DIR",
        help="A property library folder whose patterns (and vocabulary) add to the shipped"
        " library (repeatable).",
    ),
    no_default_library: bool = typer.Option(
        False,
        "--no-default-library",
        help="Use only the --library folders, not the shipped library.",
    ),
    backend: str = typer.Option(
        "embedded", "--backend", help="Model checker for the ctl properties not decided statically."
    ),
    engine: str = typer.Option(
        "auto",
        "--engine",
        help="auto (static where exact, model checking for the rest), static, mc or both.",
    ),
    cross_check: bool = typer.Option(
        False, "--cross-check", help="Decide ctl properties with both engines and compare."
    ),
    assume: str = typer.Option(
        None, "--assume", help="Override the patterns' assumptions: commands-finish or none."
    ),
    fmt: str = typer.Option(
        "text",
        "--format",
        "-f",
        help="Report format: text, short (file:line:col: rule message), json, sarif, junit,"
        " github (workflow-command annotations and a job summary) or gitlab (Code Quality).",
    ),
    only_failures: bool = typer.Option(
        False,
        "--only-failures",
        help="Leave out the properties that hold (text, json, junit; the other formats list"
        " only findings anyway).",
    ),
    output: Path = typer.Option(
        None, "-o", "--output", help="Write the report here instead of stdout."
    ),
    jobs: int = typer.Option(
        None,
        "--jobs",
        "-j",
        min=1,
        help="Plans verified at once, each in its own worker process (default: the core count);"
        " with a single plan, the model-checking processes for it (default 1).",
    ),
    timeout: float = typer.Option(
        None,
        "--timeout",
        help="Seconds per plan: a worker still running then is killed and its plan gets TIMEOUT"
        " (also the budget of each model-checking call).",
    ),
    cache: Path = typer.Option(
        Path(".grafcet2smv-cache"),
        "--cache",
        help="Result cache folder: unchanged plans are not checked again.",
    ),
    no_cache: bool = typer.Option(
        False, "--no-cache", help="Neither read nor write the result cache."
    ),
    changed_since: str = typer.Option(
        None,
        "--changed-since",
        metavar="REV",
        help="Verify only the plans git says changed since REV.",
    ),
    shard: str = typer.Option(
        None,
        "--shard",
        metavar="K/N",
        help="Verify only shard K of N (deterministic split, for CI matrices).",
    ),
    progress: str = typer.Option(
        "auto",
        "--progress",
        help="auto (a bar when stderr is a terminal, else lines: one per plan of a batch, and"
        " now and then while one plan runs long), bar, lines or off.",
    ),
    strict: bool = typer.Option(
        False,
        "--strict",
        help="Every warning is an error (exit 2), and so is a property that cannot be checked.",
    ),
    nusmv: Path = typer.Option(
        None, "--nusmv", help="The NuSMV binary (else $GRAFCET2SMV_NUSMV, PATH)."
    ),
    nuxmv: Path = typer.Option(
        None, "--nuxmv", help="The nuXmv binary (else $GRAFCET2SMV_NUXMV, PATH)."
    ),
    its: Path = typer.Option(
        None,
        "--its",
        help="ITS-Tools: its-reach/its-ctl or their folder (else $GRAFCET2SMV_ITS, PATH).",
    ),
) -> None:
    """Verify plans against the property library (exit 0 hold, 1 violated, 2 input, 3 unknown)."""
    from .ending import pause_collector, skip_teardown

    # The collector stays paused until the run ends: the imports below make objects that
    # live on; verify_plan pauses it while the plan's model is built; resumed before the
    # report, its first collection would rescan every object made meanwhile. The process
    # ends without teardown.
    pause_collector()
    from ..plan.load import max_plan_bytes
    from ..verify import VerifyOptions, exit_code
    from .common import use_binaries

    use_binaries(nusmv, nuxmv, its)
    max_plan_bytes()  # a bad $GRAFCET2SMV_MAX_PLAN_BYTES is one error, not one per plan
    shard_k_n = _check_options(fmt, engine, assume, backend, timeout, shard, progress)
    if no_default_library and not library:
        from ..errors import InputError

        raise InputError("--no-default-library needs at least one --library DIR")
    opts = VerifyOptions(
        library=tuple(str(p) for p in library),
        default_library=not no_default_library,
        properties=tuple(prop),
        backend=backend,
        engine=engine,
        cross_check=cross_check,
        assume=assume,
        timeout=timeout,
        jobs=jobs if jobs and len(plans) == 1 else 1,
        strict=strict,
        exclusive=tuple(exclusive),
        int_ranges=tuple(int_range),
    )
    from ..batch.changed import select_changed
    from ..batch.discover import find_plans
    from ..batch.run import BatchOptions, not_a_plan
    from ..batch.shard import select_shard

    found = find_plans(plans)
    paths = list(found.plans)
    skipped = {s.path: s.reason for s in found.skipped}
    if changed_since is not None:
        paths = select_changed(paths, changed_since)
        skipped = {p: skipped[p] for p in select_changed(list(skipped), changed_since)}
    if shard_k_n:
        paths = select_shard(paths, *shard_k_n)
        skipped = {p: skipped[p] for p in select_shard(list(skipped), *shard_k_n)}
    for p, reason in skipped.items():  # never silently: a line each, an error with --strict
        line = f"{p}: skipped, not a plan: {reason}"
        if strict:
            typer.echo(f"error: {line}", err=True)
        else:
            warn(line)
    if not paths and not (strict and skipped):
        warn("no plan to verify" + (" (none changed)" if changed_since is not None else ""))
    batch = BatchOptions(
        verify=opts,
        jobs=jobs or 0,
        timeout=timeout,
        cache_dir=None if no_cache else cache,
        shard=shard_k_n,
        changed_since=changed_since,
    )
    single = len(paths) == 1 and timeout is None
    result = _run(
        paths, batch, single=single, report_bad_input=single and fmt != "text", progress=progress
    )
    for w in result.warnings:
        warn(w)
    reports = list(result.reports)
    if strict:  # a file that looks like a plan and was not verified is bad input
        reports.extend(not_a_plan(p, reason) for p, reason in skipped.items())
        reports.sort(key=lambda r: Path(r.path).as_posix())
    if fmt != "text":
        for r in reports:
            for w in r.warnings:
                warn(w)
    from ..report import View

    write_report(fmt, reports, View(only_failures, shard_k_n), output)
    skip_teardown(keep=reports)  # a large plan's report holds its model: millions of objects
    raise typer.Exit(exit_code(reports))


def _check_options(
    fmt: str,
    engine: str,
    assume: str | None,
    backend: str,
    timeout: float | None,
    shard: str | None,
    progress: str = "auto",
) -> tuple[int, int] | None:
    """Validate the option values once, before any work (InputError, exit 2); return the
    shard (K, N) if one is asked for."""
    import math

    from ..batch.shard import parse_shard
    from ..check.base import ASSUMPTIONS, REGISTRY
    from ..errors import InputError
    from ..report import FORMATS
    from ..verify.model import ENGINES
    from .progress import MODES

    if fmt not in FORMATS:
        raise InputError(f"--format must be one of {', '.join(FORMAT_NAMES)}, not {fmt!r}")
    if progress not in MODES:
        raise InputError(f"--progress must be one of {', '.join(MODES)}, not {progress!r}")
    if engine not in ENGINES:
        raise InputError(f"--engine must be one of {', '.join(ENGINES)}, not {engine!r}")
    if assume is not None and assume not in ASSUMPTIONS:
        raise InputError(f"--assume must be one of {', '.join(ASSUMPTIONS)}, not {assume!r}")
    if backend not in REGISTRY:
        raise InputError(f"--backend: unknown backend {backend!r}; known: {', '.join(REGISTRY)}")
    if timeout is not None and not (math.isfinite(timeout) and timeout > 0):
        raise InputError(f"--timeout must be a positive, finite number of seconds, not {timeout:g}")
    return parse_shard(shard) if shard is not None else None


def _run(
    paths: list[Path],
    batch: BatchOptions,
    single: bool,
    report_bad_input: bool = False,
    progress: str = "auto",
) -> BatchResult:
    """Return the batch's result; on Ctrl-C or SIGTERM, stop the workers at once, keep what
    finished in the cache, and exit 128 + the signal number.

    ``report_bad_input``: a single plan verified in this process that is bad input gets a
    report (its error on its line, for the machine formats) besides its ``error:`` line."""
    import signal
    import threading

    from ..batch.run import BatchInterrupted, BatchResult, bad_input_report, verify_many
    from ..errors import InputError

    def terminated(signum: int, frame: object) -> None:
        exc = KeyboardInterrupt()
        exc.signum = signum  # type: ignore[attr-defined]
        raise exc

    stops = (
        [s for s in (signal.SIGTERM, signal.SIGHUP) if signal.getsignal(s) is signal.SIG_DFL]
        if threading.current_thread() is threading.main_thread()
        else []
    )
    before = {s: signal.signal(s, terminated) for s in stops}
    from .progress import progress_for

    bar, update = progress_for(progress, batch=not single)
    try:
        with bar:
            try:
                return verify_many(paths, batch, in_process=single, progress=update)
            except InputError as exc:
                if not (report_bad_input and exc.source == str(paths[0])):
                    raise
                typer.echo(f"error: {exc}", err=True)
                return BatchResult((bad_input_report(paths[0], exc),), checked=1)
    except BatchInterrupted as exc:
        typer.echo(
            f"error: interrupted by {signal.Signals(exc.signum).name}: {exc.finished} of"
            f" {exc.total} plans finished, {exc.stored} kept in the cache; no report written",
            err=True,
        )
        raise typer.Exit(128 + exc.signum) from None
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)


def register(app: typer.Typer) -> None:
    app.command("verify")(verify)
