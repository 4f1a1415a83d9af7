"""``grafcet2smv render``: draw the GRAFCET of a plan or model as SVG (IEC 60848) or DOT."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .common import load_input, write_output

FORMATS = ("svg", "dot")


def _format_of(output: Path | None, fmt: str | None) -> str:
    """Return the output format: --format, else the output's suffix, else svg."""
    from ..errors import InputError

    if fmt is not None:
        if fmt not in FORMATS:
            raise InputError(f"--format must be svg or dot, not {fmt!r}")
        return fmt
    if output is not None and output.suffix.lower() in (".dot", ".gv"):
        return "dot"
    return "svg"


def render(
    model: Annotated[
        Path, typer.Argument(help="A plan (JSON or listing) or a GRAFCET model (.grafcet.json).")
    ],
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="Write here instead of stdout.")
    ] = None,
    fmt: Annotated[
        str | None,
        typer.Option(
            "--format", "-f", help="svg or dot (default: from the output suffix, else svg)."
        ),
    ] = None,
) -> None:
    """Draw the GRAFCET: steps, actions, transitions, one column per mission."""
    kind = _format_of(output, fmt)
    loaded = load_input(model)
    pg = loaded.plan_grafcet
    trace = pg.trace if pg is not None else None
    plan = pg.plan if pg is not None else None
    if kind == "svg":
        from ..render.svg import render_svg

        text = render_svg(loaded.grafcet, trace, plan=plan)
    else:
        from ..render.dot import render_dot

        text = render_dot(loaded.grafcet, trace, plan=plan)
    write_output(text, output)


def register(app: typer.Typer) -> None:
    app.command("render")(render)
