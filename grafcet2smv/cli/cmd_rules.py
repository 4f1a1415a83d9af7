"""``grafcet2smv rules``: check a SWRL rule file; cross-check the engine against Pellet."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from ..errors import EXIT_OK, EXIT_VIOLATED, InputError
from ..resources import asset_dir

rules_app = typer.Typer(
    name="rules",
    help="Check runtime guard rules (SWRL syntax) and cross-check the engine against Pellet.",
    no_args_is_help=True,
    add_completion=False,
)


def _rules_path(path: Path | None) -> Path:
    return path or asset_dir("runtime") / "rules" / "geofence.swrl"


@rules_app.command("check")
def check(
    rules: Annotated[
        Path | None, typer.Argument(help="Rule file (default: the shipped geofence rules).")
    ] = None,
) -> None:
    """Parse and check a rule file; print each rule with the join order the engine uses."""
    from ..runtime.engine import join_order
    from ..runtime.parser import load_rules

    rs = load_rules(_rules_path(rules))
    v = rs.vocabulary
    typer.echo(f"{rs.source}: {len(rs.rules)} rule(s), vocabulary: {len(v.kinds)} names")
    for kind in ("class", "objectproperty", "dataproperty", "builtin"):
        names = [n for n, k in v.kinds.items() if k.value == kind]
        typer.echo(f"  {kind}: {', '.join(names) or '-'}")
    typer.echo(
        f"  actuator: {', '.join(sorted(v.actuators)) or '-'};"
        f" fault: {', '.join(sorted(v.faults)) or '-'}"
    )
    for r in rs.rules:
        typer.echo(f"{r.name} (line {r.line}): {r}")
        typer.echo(f"  join order: {', '.join(a.predicate for a in join_order(r, v.kinds))}")


def _select(ticks: list[dict[str, Any]], limit: int) -> list[dict[str, Any]]:
    if len(ticks) <= limit:
        return ticks
    busy = [t for t in ticks if t.get("conclusions")]
    quiet = [t for t in ticks if not t.get("conclusions")]
    chosen = busy[:limit]
    room = limit - len(chosen)
    if room > 0 and quiet:
        step = max(1, len(quiet) // room)
        chosen += quiet[::step][:room]
    return sorted(chosen, key=lambda t: t["time"])


def _load_ticks(path: Path) -> list[dict[str, Any]]:
    from ..textfile import read_text

    lines = read_text(path, "ticks").splitlines()
    out = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(
                f"malformed JSON: {exc.msg}", source=str(path), line=n, column=exc.colno
            ) from None
        if not isinstance(data, dict) or "facts" not in data or "time" not in data:
            raise InputError("a tick needs 'time' and 'facts'", source=str(path), line=n)
        out.append(data)
    return out


@rules_app.command("crosscheck")
def crosscheck(
    ticks: Annotated[
        Path, typer.Argument(help="ticks.jsonl written by `grafcet2smv simulate --record-ticks`.")
    ],
    rules: Annotated[
        Path | None, typer.Option("--rules", help="Rule file (default: the geofence rules).")
    ] = None,
    limit: Annotated[
        int, typer.Option("--limit", min=1, help="At most this many ticks (one Pellet run each).")
    ] = 20,
) -> None:
    """Run Pellet on each recorded tick; compare its faults and setpoints with the engine's."""
    from ..runtime.kb import kb_from_json
    from ..runtime.owl import compare_tick
    from ..runtime.parser import load_rules

    rs = load_rules(_rules_path(rules))
    all_ticks = _load_ticks(ticks)
    if not all_ticks:
        raise InputError("no ticks to cross-check", source=str(ticks))
    chosen = _select(all_ticks, limit)
    disagree = 0
    for t in chosen:
        try:
            kb = kb_from_json(t["facts"])
        except Exception as exc:
            raise InputError(
                f"tick at t={t['time']}: bad facts ({exc})", source=str(ticks)
            ) from None
        cmp = compare_tick(rs, kb, float(t["time"]))
        recorded = {(c[1], c[2], c[3]) for c in t.get("conclusions", [])}
        replay = {(p, s, v) for p, s, v in cmp.engine}
        status = "agree" if cmp.agree else "DISAGREE"
        if recorded and recorded != replay:
            status += " (replay differs from the recorded run)"
        disagree += not cmp.agree
        facts = ", ".join(
            f"{p}({s}, {v!r})" if v is not None else f"{p}({s})" for p, s, v in sorted(cmp.engine)
        )
        typer.echo(f"t={t['time']:8.2f}s {status}: {len(cmp.engine)} conclusion(s) {facts}")
        if not cmp.agree:
            typer.echo(f"    engine only: {sorted(cmp.engine - cmp.pellet)}")
            typer.echo(f"    Pellet only: {sorted(cmp.pellet - cmp.engine)}")
    typer.echo(f"{len(chosen) - disagree}/{len(chosen)} ticks agree with Pellet")
    raise typer.Exit(EXIT_OK if disagree == 0 else EXIT_VIOLATED)


def register(app: typer.Typer) -> None:
    app.add_typer(rules_app, name="rules")
