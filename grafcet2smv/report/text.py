"""Return the text report: a line per property, then each violation's trace.

Ids, names and messages come from user files: every line is passed through
``textsafe.visible``, so that no control character reaches the terminal raw.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..check.verdict import Status
from ..errors import EXIT_BAD_INPUT, EXIT_OK, EXIT_TOOL_ERROR, EXIT_VIOLATED
from ..textsafe import visible
from ..verify.model import Finding, Outcome, PlanReport, exit_code
from .located import count_files, model_kind
from .view import View

VERDICT = {
    EXIT_OK: "all properties hold",
    EXIT_VIOLATED: "some properties are violated",
    EXIT_BAD_INPUT: "some plans are bad input and were not checked",
    EXIT_TOOL_ERROR: "some verdicts are inconclusive",
}


LISTED = 12  # properties listed under a cause; the JSON report has them all


def _time(t: float) -> str:
    return f"{t * 1000:.0f} ms" if t < 1 else f"{t:.1f} s"  # as each property's line has it


def _one_line(formula: str) -> str:
    """Return a (YAML block) formula on one line: its line breaks are only spacing."""
    if formula.isprintable():  # no line boundary is printable: one line already
        return formula.strip()
    return " ".join(part.strip() for part in formula.splitlines())


def _cause(r: PlanReport, f: Finding, by_id: dict[str, Outcome], width: int) -> list[str]:
    """Return the block of one root cause: what it is, where, what it breaks, its fix, a trace."""
    out = [f"  {f.kind}: {f.message}"]
    if f.line is not None:
        col = f":{f.column}" if f.column is not None else ""
        out.append(f"    at {r.path}:{f.line}{col} ({f.path})")
    broken = [by_id[i] for i in f.breaks if i in by_id]
    if broken:
        out.append(f"    it breaks {len(broken)} propert{'y' if len(broken) == 1 else 'ies'}:")
        out.extend(f"      {o.status.value:<{width}}  {o.id}: {o.title}" for o in broken[:LISTED])
        if len(broken) > LISTED:
            out.append(f"      … and {len(broken) - LISTED} more")
    never = [g for g in r.findings if g.kind == "never-starts"]
    if f.kind == "deadlock" and len(never) == 1 and _deadlocks(r) == 1:
        out.append(f"    {never[0].message}")
    if f.fixes:
        out.append(f"    fix: {f.fixes[0]}")
        out.append(f"      {f.fix_check}")
        out.extend(f"    or:  {alt}" for alt in f.fixes[1:])
    elif f.fix_check:
        out.append(f"    no fix suggested: {f.fix_check}")
    shown = next((o for o in broken if o.kind == "static" and o.explanation), None) or next(
        (o for o in broken if o.explanation), None
    )
    if shown is not None:
        first, *rest = shown.explanation
        kind, sep, tail = first.partition(":")
        out.append(f"    {kind} of {shown.id}{sep}{tail}" if sep else f"    {first}")
        out.extend(f"    {line}" for line in rest)
    return out


def _deadlocks(r: PlanReport) -> int:
    return sum(1 for f in r.findings if f.kind == "deadlock")


def render_text(reports: Sequence[PlanReport], view: View | None = None) -> str:
    """Return the human-readable report of one or more plans (``only_failures``: without the
    properties that hold, and without the plans where everything holds).

    A violated property that a root cause explains (``verify.causes``) is listed
    under that cause, with one trace for all of them, instead of on its own.
    """
    only = (view or View()).only_failures
    out: list[str] = []
    clean: list[PlanReport] = []
    for r in reports:
        if only and not r.warnings and all(o.status == Status.HOLDS for o in r.outcomes):
            clean.append(r)
            continue
        out.append(f"{r.path}: {model_kind(r.path)} {r.name!r}, {len(r.outcomes)} properties")
        for w in r.warnings:
            out.append(f"  warning: {w}")
        statuses = [o.result.status.value for o in r.outcomes]  # an enum's value is slow to read
        width = max(map(len, statuses), default=5)
        pad = " " * (width + 4)
        holds = Status.HOLDS.value
        by_id = {o.id: o for o in r.outcomes}
        grouped = {i for f in r.findings for i in f.breaks}
        padded = {st: f"{st:<{width}}" for st in set(statuses)}
        add = out.append
        for o, status in zip(r.outcomes, statuses, strict=True):
            if (only and status == holds) or (grouped and o.id in grouped):
                continue
            # one line: verdict, title, the commands it is about (those the title does not
            # name, up to 3), engine, time; then a ctl formula on one line, cut at 160
            kind, title = o.kind, o.title
            shown = [c for c in o.commands if c not in title] if kind != "structural" else []
            about = f" [{', '.join(shown)}]" if 0 < len(shown) <= 3 else ""
            t = o.result.time_s
            took = f"{t * 1000:.0f} ms" if t < 1 else f"{t:.1f} s"
            add(f"  {padded[status]}  {title}{about}  ({o.engine}, {took})")
            if kind == "ctl":
                text = o.formula
                text = text.strip() if text.isprintable() else _one_line(text)
                add(f"  {pad}{text if len(text) <= 160 else text[:159] + '…'}")
        for f in r.findings:
            if f.kind == "never-starts" and _deadlocks(r) == 1:
                continue  # shown under its deadlock
            if f.kind == "never-starts" or not f.breaks and not f.fixes:
                out.append(f"  {f.kind}: {f.message}")
                continue
            out.extend(_cause(r, f, by_id, width))
        bad = [
            o
            for o, status in zip(r.outcomes, statuses, strict=True)
            if status != holds and o.id not in grouped
        ]
        for o in bad:
            out.append("")
            out.append(f"  {o.status.value}: {o.id}")
            if o.kind == "ctl":
                out.append(
                    f"    formula: {_one_line(o.formula)}   (assumption: {o.result.assumption})"
                )
            if o.result.message:  # one line: a line break in it may come from an id
                out.append(f"    {o.result.message}")
            out.extend(f"    {line}" for line in o.explanation)
        out.append(f"  {r.summary()} ({_time(r.time_s)})")
        out.append("")
    if clean:
        out.append(f"{count_files(clean, len(clean))} where every property holds, not shown")
    out.append(VERDICT[exit_code(list(reports))])
    if "".join(out).isprintable():  # then every line is, and ``visible`` keeps each as it is
        return "\n".join(out) + "\n"
    return "\n".join(map(visible, out)) + "\n"
