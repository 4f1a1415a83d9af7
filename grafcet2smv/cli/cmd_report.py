"""``grafcet2smv report merge``: one report from the JSON reports of several shards."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import write_output

report_app = typer.Typer(
    help="Work with verify reports (merge the reports of CI shards).", no_args_is_help=True
)


@report_app.command("merge")
def merge(
    reports: list[Path] = typer.Argument(
        ..., metavar="REPORT.json...", help="JSON reports written by 'verify --format json'."
    ),
    fmt: str = typer.Option(
        "json", "--format", "-f", help="Format of the merged report: text, json, sarif or junit."
    ),
    output: Path = typer.Option(
        None, "-o", "--output", help="Write the merged report here instead of stdout."
    ),
) -> None:
    """Merge the JSON reports of shards into one report; exit with the merged verdict (0, 1, 2 or 3)."""
    from ..batch.merge import merge_reports
    from ..errors import InputError
    from ..report import FORMATS

    if fmt not in FORMATS:
        raise InputError(f"--format must be one of {', '.join(FORMATS)}, not {fmt!r}")
    texts = []
    for p in reports:
        try:
            texts.append((str(p), p.read_bytes()))  # merge_reports decodes and says why not
        except OSError as exc:
            raise InputError(f"cannot read: {exc.strerror}", source=str(p)) from None
    merged = merge_reports(texts)
    write_output(FORMATS[fmt](list(merged.reports)), output)
    raise typer.Exit(merged.exit_code)


def register(app: typer.Typer) -> None:
    app.add_typer(report_app, name="report")
