"""Return the JSON report (``grafcet2smv/verify@1``): every verdict and trace, as data."""

from __future__ import annotations

import json
from collections.abc import Sequence

from ..check.verdict import Result, Trace
from ..verify.codec import encode_report
from ..verify.model import PlanReport, exit_code

FORMAT = "grafcet2smv/verify@1"


def trace_data(t: Trace) -> dict[str, object]:
    """Return a trace as JSON data."""
    return {
        "kind": t.kind,
        "loop_start": t.loop_start,
        "states": [
            {
                "active": sorted(s.active),
                "values": dict(s.values),
                "error": s.error,
                "inputs": [n for n, v in s.inputs if v is True],
            }
            for s in t.states
        ],
    }


def result_data(r: Result) -> dict[str, object]:
    """Return a verdict as JSON data."""
    return {
        "status": r.status.value,
        "backend": r.backend,
        "assumption": r.assumption,
        "time_s": round(r.time_s, 6),
        "states": r.states,
        "message": r.message,
        "trace": trace_data(r.trace) if r.trace else None,
    }


def report_data(reports: Sequence[PlanReport]) -> dict[str, object]:
    """Return the whole report as JSON data."""
    return {
        "format": FORMAT,
        "exit_code": exit_code(list(reports)),
        "plans": [
            {
                "path": r.path,
                "name": r.name,
                "exit_code": r.exit_code,
                "bad_input": any(o.result.extra.get("bad_input") is True for o in r.outcomes),
                "time_s": round(r.time_s, 6),
                "warnings": list(r.warnings),
                "findings": [
                    {"kind": f.kind, "message": f.message, "commands": list(f.commands)}
                    for f in r.findings
                ],
                "properties": [
                    {
                        "id": o.id,
                        "pattern": o.rule,
                        "title": o.title,
                        "kind": o.kind,
                        "severity": o.severity,
                        "commands": list(o.commands),
                        "vehicles": list(o.vehicles),
                        "formula": o.formula,
                        "engine": o.engine,
                        **result_data(o.result),
                        "explanation": list(o.explanation),
                        "cross_check": result_data(o.cross) if o.cross else None,
                    }
                    for o in r.outcomes
                ],
                # the complete report, for 'grafcet2smv report merge' (lossless)
                "data": encode_report(r),
            }
            for r in reports
        ],
    }


def render_json(reports: Sequence[PlanReport]) -> str:
    """Return the JSON report text."""
    return json.dumps(report_data(reports), indent=2, ensure_ascii=False) + "\n"
