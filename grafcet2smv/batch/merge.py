"""Return the merge of the JSON reports of several shards (``grafcet2smv report merge``)."""

from __future__ import annotations

import json
from collections.abc import Sequence

from ..errors import InputError
from ..verify.codec import decode_report
from .run import BatchResult

JSON_FORMAT = "grafcet2smv/verify@1"


def merge_reports(texts: Sequence[tuple[str, str]]) -> BatchResult:
    """Return one BatchResult from (source, JSON text) pairs; a plan in two reports is an error."""
    reports = {}
    for source, text in texts:
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(
                f"malformed JSON: {exc.msg}", source=source, line=exc.lineno, column=exc.colno
            ) from None
        except RecursionError:  # arrays in arrays... deeper than the decoder recurses
            raise InputError("JSON nested too deeply to be a report", source=source) from None
        if not isinstance(doc, dict) or doc.get("format") != JSON_FORMAT:
            raise InputError(
                f"not a grafcet2smv verify report (format {JSON_FORMAT})", source=source
            )
        plans = doc.get("plans")
        if not isinstance(plans, list):
            raise InputError("'plans' must be a list of plan reports", source=source, path="plans")
        for i, plan in enumerate(plans):
            try:
                report = decode_report(plan["data"])
            except (KeyError, TypeError, ValueError, AttributeError):
                raise InputError(
                    "plan entry without its report data", source=source, path=f"plans[{i}]"
                ) from None
            if report.path in reports:
                raise InputError(
                    f"plan {report.path!r} is in two reports (shards overlap)",
                    source=source,
                    path=f"plans[{i}]",
                )
            reports[report.path] = report
    ordered = tuple(reports[p] for p in sorted(reports))
    return BatchResult(ordered)
