"""``grafcet2smv verify``: check a plan against the property library and report each verdict."""

from __future__ import annotations

import sys
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path
from typing import Any

import typer

from .common import warn, write_output

FORMAT_NAMES = ("text", "json", "sarif", "junit")


def _progress() -> tuple[AbstractContextManager[Any], Any]:
    """Return a progress bar on stderr when it is a terminal (else nothing) and its callback."""
    if not sys.stderr.isatty():
        return nullcontext(), None
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    task = bar.add_task("model checking", total=None)

    def update(done: int, total: int, label: str) -> None:
        bar.update(task, completed=done, total=total, description=label)

    return bar, update


def verify(
    plans: list[str] = typer.Argument(
        ...,
        metavar="PLAN...",
        help="Mission plans (JSON or timepoint listing): files, folders or glob patterns.",
    ),
    prop: list[str] = typer.Option(
        [],
        "--property",
        "-p",
        help="Pattern or instance id to check (repeatable; default: the library's default set).",
    ),
    library: Path = typer.Option(
        None, "--library", help="Property library folder (default: the shipped properties/)."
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
        "text", "--format", "-f", help="Report format: text, json, sarif or junit."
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
    from ..check.base import ASSUMPTIONS
    from ..errors import InputError
    from ..plan.load import max_plan_bytes
    from ..report import FORMATS
    from ..verify import VerifyOptions, exit_code
    from ..verify.model import ENGINES
    from .common import use_binaries

    use_binaries(nusmv, nuxmv, its)
    max_plan_bytes()  # a bad $GRAFCET2SMV_MAX_PLAN_BYTES is one error, not one per plan

    if fmt not in FORMATS:
        raise InputError(f"--format must be one of {', '.join(FORMAT_NAMES)}, not {fmt!r}")
    if engine not in ENGINES:
        raise InputError(f"--engine must be one of {', '.join(ENGINES)}, not {engine!r}")
    if assume is not None and assume not in ASSUMPTIONS:
        raise InputError(f"--assume must be one of {', '.join(ASSUMPTIONS)}, not {assume!r}")
    opts = VerifyOptions(
        library=str(library) if library else None,
        properties=tuple(prop),
        backend=backend,
        engine=engine,
        cross_check=cross_check,
        assume=assume,
        timeout=timeout,
        jobs=jobs if jobs and len(plans) == 1 else 1,
        strict=strict,
    )
    from ..batch.changed import select_changed
    from ..batch.discover import discover
    from ..batch.run import BatchOptions, verify_many
    from ..batch.shard import parse_shard, select_shard

    paths = discover(plans)
    if changed_since:
        paths = select_changed(paths, changed_since)
    if shard:
        k, n = parse_shard(shard)
        paths = select_shard(paths, k, n)
    if not paths:
        warn("no plan to verify" + (" (none changed)" if changed_since else ""))
    batch = BatchOptions(
        verify=opts,
        jobs=jobs or 0,
        timeout=timeout,
        cache_dir=None if no_cache else cache,
        shard=parse_shard(shard) if shard else None,
        changed_since=changed_since,
    )
    single = len(paths) == 1 and timeout is None
    bar, update = _progress()
    with bar:
        result = verify_many(paths, batch, in_process=single, progress=update)
    reports = list(result.reports)
    if fmt != "text":
        for r in reports:
            for w in r.warnings:
                warn(w)
    write_output(FORMATS[fmt](reports), output)
    raise typer.Exit(exit_code(reports))


def register(app: typer.Typer) -> None:
    app.command("verify")(verify)
