"""Return the merge of the JSON reports of several shards (``grafcet2smv report merge``)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from ..errors import InputError
from ..verify.codec import decode_report
from .run import BatchResult

JSON_FORMAT = "grafcet2smv/verify@1"


def _document(source: str, text: str | bytes) -> dict[str, Any]:
    """Return the report document of one file; InputError (exit 2) for anything else."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(
                f"not UTF-8 text (byte {exc.start}): not a grafcet2smv verify report",
                source=source,
            ) from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"malformed JSON: {exc.msg}", source=source, line=exc.lineno, column=exc.colno
        ) from None
    except RecursionError:
        raise InputError("JSON nested too deeply for a verify report", source=source) from None
    if not isinstance(doc, dict) or doc.get("format") != JSON_FORMAT:
        raise InputError(f"not a grafcet2smv verify report (format {JSON_FORMAT})", source=source)
    if not isinstance(doc.get("plans"), list):
        raise InputError("'plans' must be a list of plan reports", source=source, path="plans")
    return doc


def merge_reports(texts: Sequence[tuple[str, str | bytes]]) -> BatchResult:
    """Return one BatchResult from (source, JSON text or bytes) pairs; a plan in two reports is
    an error, and so is a file that is not a verify report."""
    reports = {}
    for source, text in texts:
        doc = _document(source, text)
        for i, plan in enumerate(doc["plans"]):
            try:
                report = decode_report(plan["data"])
            except (KeyError, TypeError, ValueError, AttributeError, IndexError, RecursionError):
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
