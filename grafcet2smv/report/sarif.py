"""Return a SARIF 2.1.0 log for code scanning: a rule per property pattern, a result per violation.

Location: the plan file and the line of the (first) command the property is
about. Inconclusive verdicts are results of kind ``open`` (level ``note``) so
that nothing unchecked looks like a pass.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence

from .. import __version__
from ..check.verdict import Status
from ..verify.model import Outcome, PlanReport, Rule

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
LEVEL = {"error": "error", "warning": "warning", "note": "note"}


def generic(title: str) -> str:
    """Return a title template with placeholders as ``<name>`` (a rule's text)."""
    return re.sub(r"\{\{\s*([A-Za-z_]+)[^}]*\}\}", r"<\1>", title)


def _rule(r: Rule) -> dict[str, object]:
    return {
        "id": r.id,
        "name": "".join(w.capitalize() for w in r.id.replace(".", "-").split("-")),
        "shortDescription": {"text": generic(r.title)},
        "fullDescription": {"text": r.description or r.title},
        "help": {"text": r.rationale},
        "defaultConfiguration": {"level": LEVEL[r.severity]},
        "properties": {"kind": r.kind, "source": r.source},
    }


def _result(o: Outcome, report: PlanReport, rule_index: int) -> dict[str, object]:
    violated = o.status == Status.VIOLATED
    text = f"{o.title}: {o.status.value}"
    if o.result.message:
        text += f" — {o.result.message}"
    if o.explanation:
        text += "\n" + "\n".join(o.explanation)
    region: dict[str, int] = {}
    line = next((report.command_lines[c] for c in o.commands if c in report.command_lines), None)
    if line is not None:
        region = {"startLine": line}
    physical: dict[str, object] = {"artifactLocation": {"uri": report.path}}
    if region:
        physical["region"] = region
    res: dict[str, object] = {
        "ruleId": o.rule,
        "ruleIndex": rule_index,
        "kind": "fail" if violated else "open",
        "level": LEVEL[o.severity] if violated else "note",
        "message": {"text": text},
        "locations": [{"physicalLocation": physical}],
        "partialFingerprints": {"propertyInstance": o.id},
        "properties": {
            "instance": o.id,
            "status": o.status.value,
            "engine": o.engine,
            "formula": o.formula,
        },
    }
    if o.commands:
        res["relatedLocations"] = [
            {
                "id": i,
                "message": {"text": c},
                "physicalLocation": {
                    "artifactLocation": {"uri": report.path},
                    "region": {"startLine": report.command_lines[c]},
                },
            }
            for i, c in enumerate(o.commands)
            if c in report.command_lines
        ]
    return res


def render_sarif(reports: Sequence[PlanReport]) -> str:
    """Return the SARIF 2.1.0 log of the reports (one run, every plan an artifact)."""
    rules: dict[str, Rule] = {}
    for rep in reports:
        for r in rep.rules:
            rules.setdefault(r.id, r)
    order = sorted(rules)
    index = {rid: i for i, rid in enumerate(order)}
    results = [
        _result(o, rep, index[o.rule])
        for rep in reports
        for o in rep.outcomes
        if o.status != Status.HOLDS
    ]
    log = {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "grafcet2smv",
                        "version": __version__,
                        "rules": [_rule(rules[rid]) for rid in order],
                    }
                },
                "artifacts": [{"location": {"uri": rep.path}} for rep in reports],
                "results": results,
                "columnKind": "utf16CodeUnits",
            }
        ],
    }
    return json.dumps(log, indent=2, ensure_ascii=False) + "\n"
