"""``grafcet2smv schema``: print the JSON Schema of the plan format."""

from __future__ import annotations

import json

import typer


def schema() -> None:
    """Print the JSON Schema of the mission-plan format (grafcet2smv/plan@1)."""
    from ..plan.model import Plan

    doc = Plan.model_json_schema()
    doc = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "grafcet2smv/plan@1",
        **doc,
    }
    typer.echo(json.dumps(doc, indent=2))


def register(app: typer.Typer) -> None:
    app.command("schema")(schema)
