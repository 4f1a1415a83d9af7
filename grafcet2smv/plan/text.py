"""Return the plan data of a timepoint listing, and the listing of a plan.

The listing is the planner's form of a plan (the paper's listing): one
timepoint per line, parallel actions on indented continuation lines::

    plan package-handover          # optional header: name, safety distance,
    safety_distance 0.5            # vehicles and restricted areas
    vehicle ugv UGV
    area pylons 4.0,1.0 6.0,1.0 6.0,5.0 4.0,5.0
    0: start ugv
    1: driveTo ugv pos_x=2.0 pos_y=3.0 vel=1.0
       takeOff uav after=ugv_drop

An action is ``COMMAND VEHICLE key=value ...``; ``id=`` names it (default
``<vehicle>_<timepoint>_<command>``), ``after=`` adds a condition (repeatable).
Values are JSON numbers, ``true``/``false``, bare words or JSON strings.
JSON -> listing -> JSON gives back the same plan.
"""

from __future__ import annotations

import json
import math
import re
from functools import cache
from typing import Any

from lark import Lark, Token, Transformer, UnexpectedInput, UnexpectedToken, v_args

from ..errors import PlanSyntaxError
from .model import Plan

GRAMMAR = r"""
tp_line: INT ":" action
cont_line: action
directive: "plan" value                 -> plan_name
         | "safety_distance" value      -> safety
         | "vehicle" value value        -> vehicle
         | "area" value point point point point*  -> area

action: value value param*
param: (BARE | STRING) "=" value
point: BARE "," BARE
value: BARE | STRING

INT: /[0-9]+/
BARE: /[^\s="#,]+/
STRING: /"(?:[^"\\]|\\.)*"/
COMMENT: /#[^\n]*/
%ignore COMMENT
%import common.WS_INLINE
%ignore WS_INLINE
"""


@cache
def _parser() -> Lark:
    """Return the listing parser, built on first use."""
    return Lark(
        GRAMMAR,
        start=["tp_line", "cont_line", "directive"],
        parser="lalr",
        propagate_positions=True,
    )


_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?\Z")
_BARE_OK = re.compile(r'[^\s="#,]+\Z')
_KNOWN_TYPES = ("UGV", "UAV", "USV", "UUV")


def _value(tok: Token) -> Any:
    text = str(tok)
    if tok.type == "STRING":
        return json.loads(text)
    if text in ("true", "false"):
        return text == "true"
    if _NUMBER.match(text):
        num = json.loads(text)
        if isinstance(num, float) and num != num:  # pragma: no cover - JSON has no NaN
            raise ValueError
        return num
    return text


class _Tree(Transformer):
    @v_args(inline=True)
    def value(self, tok: Token) -> Token:
        return tok

    @v_args(inline=True)
    def param(self, key: Token, val: Token) -> tuple[Token, Token]:
        return key, val

    @v_args(inline=True)
    def point(self, x: Token, y: Token) -> tuple[Token, Token]:
        return x, y


def _strings_checked(tree: Any, lineno: int, source: str | None) -> Any:
    """Return ``tree`` once each of its quoted strings is known to decode (JSON escapes)."""
    for tok in tree.scan_values(lambda v: isinstance(v, Token) and v.type == "STRING"):
        try:
            json.loads(str(tok))
        except json.JSONDecodeError as exc:
            raise PlanSyntaxError(
                f"bad string {str(tok)!r}: {exc.msg}",
                source=source,
                line=lineno,
                column=tok.column + exc.colno - 1,
            ) from None
    return tree


def _parse(text: str, start: str, lineno: int, source: str | None) -> Any:
    try:
        raw = _parser().parse(text, start=start)
    except UnexpectedInput as exc:
        at_end = isinstance(exc, UnexpectedToken) and exc.token.type == "$END"
        pos = exc.pos_in_stream
        got = "" if at_end or pos is None else text[pos : pos + 12]
        what = f"unexpected {got.split()[0]!r}" if got.strip() else "unexpected end of line"
        column = len(text.rstrip()) + 1 if at_end else exc.column
        hint = {
            "tp_line": "expected 'TIMEPOINT: COMMAND VEHICLE key=value ...'",
            "cont_line": "expected 'COMMAND VEHICLE key=value ...'",
            "directive": "expected a header line (plan, safety_distance, vehicle, area)"
            " or 'TIMEPOINT: COMMAND VEHICLE ...'",
        }[start]
        raise PlanSyntaxError(
            f"{what}; {hint}", source=source, line=lineno, column=column
        ) from None
    return _Tree().transform(_strings_checked(raw, lineno, source))


NON_FINITE = frozenset({"nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"})


def _checked(tok: Token, lineno: int, source: str | None) -> Any:
    """Return the value of ``tok``, refusing non-finite numbers (bare NaN, inf, 1e999)."""
    if tok.type == "BARE" and str(tok).lower() in NON_FINITE:
        raise PlanSyntaxError(
            f"non-finite number {str(tok)!r} is not allowed (quote it to mean a string)",
            source=source,
            line=lineno,
            column=tok.column,
        )
    val = _value(tok)
    if isinstance(val, float) and not math.isfinite(val):
        raise PlanSyntaxError(
            f"number {str(tok)} is out of range (not finite)",
            source=source,
            line=lineno,
            column=tok.column,
        )
    return val


def _number(tok: Token, what: str, lineno: int, source: str | None) -> float:
    val = _checked(tok, lineno, source)
    if isinstance(val, bool) or not isinstance(val, int | float):
        raise PlanSyntaxError(
            f"{what} must be a number, not {str(tok)!r}",
            source=source,
            line=lineno,
            column=tok.column,
        )
    return val


def parse_listing(
    text: str, source: str | None = None
) -> tuple[dict[str, Any], dict[tuple[str | int, ...], tuple[int, int]]]:
    """Return (plan data as JSON would give it, positions of its parts by JSON path)."""
    data: dict[str, Any] = {"format": "grafcet2smv/plan@1"}
    vehicles: list[dict[str, str]] = []
    vpos: dict[str, tuple[int, int]] = {}
    areas: list[dict[str, Any]] = []
    apos: list[tuple[int, int]] = []
    actions: list[tuple[int, int, dict[str, Any], dict[tuple[Any, ...], tuple[int, int]]]] = []
    current_tp: int | None = None
    seen_action = False
    # only "\n" ends a line: the other characters str.splitlines() breaks at are text here
    for lineno, raw_line in enumerate(text.split("\n"), start=1):
        line = raw_line[:-1] if raw_line.endswith("\r") else raw_line
        body = line.split("#", 1)[0] if '"' not in line else line
        if not body.strip() or body.strip().startswith("#"):
            continue
        indented = line[:1] in (" ", "\t")
        if indented:
            if current_tp is None:
                raise PlanSyntaxError(
                    "continuation line before any timepoint", source=source, line=lineno, column=1
                )
            tree = _parse(line, "cont_line", lineno, source)
            act = tree.children[0]
            tp = current_tp
        elif re.match(r"\s*[0-9]+\s*:", line):
            tree = _parse(line, "tp_line", lineno, source)
            tp_tok, act = tree.children
            tp = int(tp_tok)
            if current_tp is not None and tp < current_tp:
                raise PlanSyntaxError(
                    f"timepoint {tp} comes after timepoint {current_tp}; timepoints must not decrease",
                    source=source,
                    line=lineno,
                    column=tp_tok.column,
                )
            current_tp = tp
        else:
            if seen_action:
                raise PlanSyntaxError(
                    "header lines (plan, safety_distance, vehicle, area) go before the timepoints",
                    source=source,
                    line=lineno,
                    column=1,
                )
            tree = _parse(line, "directive", lineno, source)
            kind = tree.data
            args = tree.children
            if kind == "plan_name":
                data["name"] = str(_value(args[0]))
            elif kind == "safety":
                data["safety_distance"] = _number(args[0], "safety_distance", lineno, source)
            elif kind == "vehicle":
                vid, vtype = str(_value(args[0])), str(_value(args[1]))
                vpos.setdefault(vid, (lineno, args[0].column))
                vehicles.append({"id": vid, "type": vtype})
            else:  # area
                aid = str(_value(args[0]))
                pts = [
                    [
                        _number(x, "a coordinate", lineno, source),
                        _number(y, "a coordinate", lineno, source),
                    ]
                    for x, y in args[1:]
                ]
                areas.append({"id": aid, "kind": "restricted", "polygon": pts})
                apos.append((lineno, args[0].column))
            continue
        seen_action = True
        name_tok, veh_tok, *params = act.children
        cmd_name, vehicle = str(_value(name_tok)), str(_value(veh_tok))
        command: dict[str, Any] = {"command": cmd_name}
        cid: str | None = None
        conditions: list[str] = []
        pars: dict[str, Any] = {}
        pos: dict[tuple[Any, ...], tuple[int, int]] = {(): (lineno, name_tok.column)}
        for key_tok, val_tok in params:
            quoted = key_tok.type == "STRING"  # "id"=... is a parameter named id
            key = str(_value(key_tok)) if quoted else str(key_tok)
            if key == "id" and not quoted:
                if cid is not None:
                    raise PlanSyntaxError(
                        "id given twice", source=source, line=lineno, column=key_tok.column
                    )
                cid = str(_value(val_tok))
                pos[("id",)] = (lineno, key_tok.column)
            elif key == "after" and not quoted:
                pos[("conditions", len(conditions))] = (lineno, key_tok.column)
                conditions.append(str(_value(val_tok)))
            else:
                if key in pars:
                    raise PlanSyntaxError(
                        f"parameter {key!r} given twice",
                        source=source,
                        line=lineno,
                        column=key_tok.column,
                    )
                pars[key] = _checked(val_tok, lineno, source)
                pos[("params", key)] = (lineno, key_tok.column)
        command["id"] = cid if cid is not None else f"{vehicle}_{tp}_{cmd_name}"
        command = {"id": command["id"], "command": cmd_name}
        if pars:
            command["params"] = pars
        if conditions:
            command["conditions"] = conditions
        actions.append((tp, lineno, {"vehicle": vehicle, **command}, pos))
        if vehicle not in vpos and not any(v["id"] == vehicle for v in vehicles):
            inferred = _infer_type(vehicle)
            if inferred is None:
                raise PlanSyntaxError(
                    f"vehicle {vehicle!r} is not declared; add a header line 'vehicle {vehicle} TYPE'",
                    source=source,
                    line=lineno,
                    column=veh_tok.column,
                )
            vehicles.append({"id": vehicle, "type": inferred})
            vpos[vehicle] = (lineno, veh_tok.column)
    if not actions:
        raise PlanSyntaxError("the listing has no timepoint lines", source=source, line=1, column=1)
    order = list(dict.fromkeys(v["id"] for v in vehicles))
    missions: dict[str, list[Any]] = {}
    for _tp, _lineno, act, pos in actions:
        missions.setdefault(act["vehicle"], []).append((act, pos))
    positions: dict[tuple[str | int, ...], tuple[int, int]] = {}
    data["vehicles"] = vehicles
    for i, v in enumerate(vehicles):
        positions[("vehicles", i)] = vpos.get(v["id"], (1, 1))
    data["missions"] = []
    for vid in [v for v in order if v in missions]:
        i = len(data["missions"])
        cmds = []
        for j, (act, pos) in enumerate(missions[vid]):
            cmd = {k: v for k, v in act.items() if k != "vehicle"}
            cmds.append(cmd)
            for sub, where in pos.items():
                positions[("missions", i, "commands", j, *sub)] = where
        positions[("missions", i)] = missions[vid][0][1][()]
        data["missions"].append({"vehicle": vid, "commands": cmds})
    if areas:
        data["areas"] = areas
        for k, where in enumerate(apos):
            positions[("areas", k)] = where
    return data, positions


def _infer_type(vehicle: str) -> str | None:
    m = re.match(r"(ugv|uav|usv|uuv)(?:[_\-]?[0-9A-Za-z]*)?\Z", vehicle, re.IGNORECASE)
    return m.group(1).upper() if m else None


def _fmt_key(key: str) -> str:
    """Return a parameter name as the listing writes it: quoted when bare would misread it."""
    if _BARE_OK.match(key) and key not in ("id", "after"):
        return key
    return json.dumps(key, ensure_ascii=False)


def _fmt(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return json.dumps(value)
    text = str(value)
    if (
        _BARE_OK.match(text)
        and not _NUMBER.match(text)
        and text not in ("true", "false")
        and text.lower() not in NON_FINITE
    ):
        return text
    return json.dumps(text, ensure_ascii=False)


def schedule(plan: Plan) -> dict[str, int]:
    """Return each command's timepoint: its earliest start given mission order and conditions.

    With a cycle of conditions (a deadlock) the conditions are left out of the schedule.
    """
    tp: dict[str, int] = {}
    for _round in range(len(plan.commands) + 1):
        changed = False
        for m in plan.missions:
            prev = -1
            for c in m.commands:
                t = max([prev + 1] + [tp.get(d, 0) + 1 for d in c.conditions])
                if tp.get(c.id) != t:
                    tp[c.id] = t
                    changed = True
                prev = t
        if not changed:
            return tp
    return {c.id: j for m in plan.missions for j, c in enumerate(m.commands)}


def to_listing(plan: Plan) -> str:
    """Return the timepoint listing of ``plan``."""
    out: list[str] = []
    if plan.name is not None:
        out.append(f"plan {_fmt(plan.name)}")
    if plan.safety_distance:
        out.append(f"safety_distance {_fmt(plan.safety_distance)}")
    for v in plan.vehicles:
        out.append(f"vehicle {_fmt(v.id)} {_fmt(v.type)}")
    for a in plan.areas:
        pts = " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in a.polygon)
        out.append(f"area {_fmt(a.id)} {pts}")
    tp = schedule(plan)
    rows: dict[int, list[str]] = {}
    for m in plan.missions:
        last = -1
        for c in m.commands:
            t = max(tp[c.id], last)  # keep mission order even in the fallback schedule
            last = t
            parts = [_fmt(c.command), _fmt(m.vehicle)]
            if c.id != f"{m.vehicle}_{t}_{c.command}":
                parts.append(f"id={_fmt(c.id)}")
            parts += [f"{_fmt_key(k)}={_fmt(v)}" for k, v in c.params.items()]
            parts += [f"after={_fmt(d)}" for d in c.conditions]
            rows.setdefault(t, []).append(" ".join(parts))
    width = len(str(max(rows))) if rows else 1
    for t in sorted(rows):
        head = f"{t}:".ljust(width + 1)
        for k, row in enumerate(rows[t]):
            out.append(f"{head} {row}" if k == 0 else f"{' ' * (width + 1)} {row}")
    return "\n".join(out) + "\n"
