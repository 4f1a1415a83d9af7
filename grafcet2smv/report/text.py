"""Return the text report: a line per property, then each violation's trace."""

from __future__ import annotations

from collections.abc import Sequence

from ..check.verdict import Status
from ..verify.model import PlanReport, exit_code


def _time(t: float) -> str:
    return f"{t * 1000:.0f} ms" if t < 1 else f"{t:.1f} s"


def _short(formula: str, limit: int = 160) -> str:
    return formula if len(formula) <= limit else formula[: limit - 1] + "…"


def render_text(reports: Sequence[PlanReport]) -> str:
    """Return the human-readable report of one or more plans."""
    out: list[str] = []
    for r in reports:
        out.append(f"{r.path}: plan {r.name!r}, {len(r.outcomes)} properties")
        for w in r.warnings:
            out.append(f"  warning: {w}")
        width = max((len(o.status.value) for o in r.outcomes), default=5)
        for o in r.outcomes:
            shown = [c for c in o.commands if c not in o.title] if o.kind != "structural" else []
            about = f" [{', '.join(shown)}]" if 0 < len(shown) <= 3 else ""
            out.append(
                f"  {o.status.value:<{width}}  {o.title}{about}"
                f"  ({o.engine}, {_time(o.result.time_s)})"
            )
            if o.kind == "ctl":
                out.append(f"  {'':<{width}}    {_short(o.formula)}")
        for f in r.findings:
            out.append(f"  {f.kind}: {f.message}")
        bad = [o for o in r.outcomes if o.status != Status.HOLDS]
        for o in bad:
            out.append("")
            out.append(f"  {o.status.value}: {o.id}")
            if o.kind == "ctl":
                out.append(f"    formula: {o.formula}   (assumption: {o.result.assumption})")
            if o.result.message:
                out.append(f"    {o.result.message}")
            out.extend(f"    {line}" for line in o.explanation)
        counts: dict[str, int] = {}
        for o in r.outcomes:
            counts[o.status.value] = counts.get(o.status.value, 0) + 1
        summary = ", ".join(f"{n} {s.lower()}" for s, n in sorted(counts.items()))
        out.append(f"  {summary or 'no properties'} ({_time(r.time_s)})")
        out.append("")
    code = exit_code(list(reports))
    out.append(
        {
            0: "all properties hold",
            1: "some properties are violated",
            3: "some verdicts are inconclusive",
        }[code]
    )
    return "\n".join(out) + "\n"
