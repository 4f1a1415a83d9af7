"""``grafcet2smv convert``: plan JSON <-> timepoint listing."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from .common import write_output


def convert(
    plan: Path = typer.Argument(..., help="The plan to convert (JSON or timepoint listing)."),
    to: str = typer.Option(
        None, "--to", help="Target form: json or text (default: the other form of the input)."
    ),
    output: Path = typer.Option(None, "-o", "--output", help="Write here instead of stdout."),
) -> None:
    """Convert a plan between JSON and the timepoint listing, losslessly."""
    from ..errors import InputError
    from ..plan.load import load_plan
    from ..plan.text import to_listing

    lp = load_plan(plan)
    target = to or ("text" if lp.form == "json" else "json")
    if target not in ("json", "text"):
        raise InputError(f"--to must be json or text, not {target!r}")
    if target == "json":
        text = json.dumps(lp.plan.to_json_data(), indent=2, ensure_ascii=False) + "\n"
    else:
        text = to_listing(lp.plan)
    write_output(text, output)


def register(app: typer.Typer) -> None:
    app.command("convert")(convert)
