"""``grafcet2smv backends``: list every registered model-checking backend and whether it runs."""

from __future__ import annotations

import json
from dataclasses import dataclass

import typer


@dataclass(frozen=True)
class BackendRow:
    """What ``backends`` reports for one registry entry."""

    name: str
    found: bool
    version: str
    path: str
    capabilities: tuple[str, ...]
    message: str


def backend_rows(
    nusmv: str | None = None, nuxmv: str | None = None, its: str | None = None
) -> list[BackendRow]:
    """Return one row per registered backend, found or not, in registry order."""
    from ..check.base import REGISTRY, get_checker
    from ..check.crosscheck import binary_options

    rows = []
    for name in REGISTRY:
        try:
            checker = get_checker(name, **binary_options(name, nusmv=nusmv, nuxmv=nuxmv, its=its))
        except ImportError as exc:
            rows.append(BackendRow(name, False, "", "", (), f"not installed here ({exc})"))
            continue
        av = checker.available()
        caps = tuple(sorted(c.value for c in checker.capabilities))
        rows.append(BackendRow(name, av.found, av.version, av.path, caps, av.message))
    return rows


def rows_text(rows: list[BackendRow]) -> str:
    """Return the rows as an aligned table, with the reason under a backend that is not found."""
    head = ("backend", "found", "version", "path", "capabilities")
    table = [head] + [
        (
            r.name,
            "yes" if r.found else "no",
            r.version or "-",
            r.path or "-",
            ", ".join(r.capabilities),
        )
        for r in rows
    ]
    widths = [max(len(row[i]) for row in table) for i in range(len(head) - 1)]
    lines = []
    for row, r in zip(table, [None, *rows], strict=True):
        lines.append(
            "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=False)) + "  " + row[-1]
        )
        if r is not None and r.message:
            lines.extend(f"    {m}" for m in r.message.splitlines()[:6])
    return "\n".join(line.rstrip() for line in lines) + "\n"


def rows_json(rows: list[BackendRow]) -> str:
    """Return the rows as a JSON array."""
    data = [
        {
            "name": r.name,
            "found": r.found,
            "version": r.version,
            "path": r.path,
            "capabilities": list(r.capabilities),
            "message": r.message,
        }
        for r in rows
    ]
    return json.dumps(data, indent=2) + "\n"


def backends(
    fmt: str = typer.Option("text", "--format", help="Output format: text or json."),
    nusmv: str = typer.Option(
        None, "--nusmv", help="The NuSMV binary (else $GRAFCET2SMV_NUSMV, PATH)."
    ),
    nuxmv: str = typer.Option(
        None, "--nuxmv", help="The nuXmv binary (else $GRAFCET2SMV_NUXMV, PATH)."
    ),
    its: str = typer.Option(
        None,
        "--its",
        help="ITS-Tools: a folder with its-reach/its-ctl, or one of them"
        " (else $GRAFCET2SMV_ITS, PATH).",
    ),
) -> None:
    """List the model-checking backends: found or not, version, path and capabilities."""
    from ..errors import InputError

    if fmt not in ("text", "json"):
        raise InputError(f"--format must be text or json, not {fmt!r}")
    rows = backend_rows(nusmv, nuxmv, its)
    typer.echo(rows_json(rows) if fmt == "json" else rows_text(rows), nl=False)


def register(app: typer.Typer) -> None:
    app.command("backends")(backends)
