"""Return GitHub Actions annotations (workflow commands) and a Markdown job summary.

One ``::error file=…,line=…,endLine=…,col=…,endColumn=…,title=…::message``
line per finding, for repositories without code scanning and for pull requests
from forks (which cannot upload SARIF). Escaping follows the Actions toolkit:
in the message ``%``, CR and LF become ``%25``, ``%0D``, ``%0A``; in a property
also ``:`` and ``,`` (``%3A``, ``%2C``).

GitHub shows at most 10 annotations of each level per step (50 per job); the
job summary (``job_summary``, written to ``$GITHUB_STEP_SUMMARY`` by the CLI)
lists every finding, within GitHub's 1 MiB limit per step.
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence

from ..check.verdict import Status
from ..verify.model import PlanReport, exit_code
from .located import (
    Located,
    bad_input,
    count_files,
    files_noun,
    located,
    one_line,
    status_label,
)
from .text import VERDICT
from .view import View

LEVEL = {"error": "error", "warning": "warning", "note": "notice"}
EXPLANATION_LINES = 40  # of a trace in an annotation; the rest is in the text report
SUMMARY_BYTES = 1_000_000  # GitHub refuses a step summary above 1 MiB


def escape_data(text: str) -> str:
    """Return ``text`` as workflow-command data."""
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text: str) -> str:
    """Return ``text`` as a workflow-command property value."""
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def level(f: Located) -> str:
    """Return ``error``, ``warning`` or ``notice``: a violation has its pattern's severity, bad
    input is an error, an inconclusive or skipped verdict a warning (it does not pass)."""
    o = f.outcome
    if bad_input(o):
        return "error"
    if o.status == Status.VIOLATED:
        return LEVEL[o.severity]
    return "warning"


def annotation(f: Located) -> str:
    """Return the workflow command of one finding."""
    o, w = f.outcome, f.where
    props = {
        "file": f.report.path,
        "line": str(w.line),
        "endLine": str(w.end_line),
        "title": f"{o.rule}: {status_label(o)}",
    }
    if w.end_line == w.line:  # columns only on a one-line region, as GitHub asks
        props |= {"col": str(w.column), "endColumn": str(w.end_column)}
    lines = [f.summary]
    lines += [f"  line {s.line}:{s.column}: {s.label or s.path}" for s in f.related]
    expl = list(o.explanation)
    if len(expl) > EXPLANATION_LINES:
        more = len(expl) - EXPLANATION_LINES
        expl = expl[:EXPLANATION_LINES] + [f"… {more} more lines in the text report"]
    lines += expl
    head = ",".join(f"{k}={escape_property(v)}" for k, v in props.items())
    return f"::{level(f)} {head}::{escape_data(chr(10).join(lines))}"


def render_github(reports: Sequence[PlanReport], view: View | None = None) -> str:
    """Return one workflow-command line per finding."""
    return "".join(annotation(f) + "\n" for f in located(reports))


def md(text: str) -> str:
    """Return ``text`` safe inside Markdown (and a table cell): no markup, no HTML, one line."""
    return re.sub(r"([\\`*_{}\[\]()#+!|~<>])", r"\\\1", html.escape(one_line(text), quote=False))


def job_summary(reports: Sequence[PlanReport], view: View | None = None) -> str:
    """Return the Markdown job summary: the verdict, a row per plan that has findings, and
    every finding at its file:line."""
    counts = {"holds": 0, "violated": 0, "other": 0}
    rows = []
    for rep in reports:
        held = sum(o.status == Status.HOLDS for o in rep.outcomes)
        violated = sum(o.status == Status.VIOLATED for o in rep.outcomes)
        other = len(rep.outcomes) - held - violated
        counts["holds"] += held
        counts["violated"] += violated
        counts["other"] += other
        if violated or other:
            rows.append(f"| {md(rep.path)} | {len(rep.outcomes)} | {held} | {violated} | {other} |")
    total = sum(counts.values())
    out = [
        f"## grafcet2smv verify: {VERDICT[exit_code(list(reports))]}",
        "",
        f"{count_files(reports, len(reports))}, {total} properties:"
        f" {counts['holds']} hold, {counts['violated']} violated,"
        f" {counts['other']} inconclusive, skipped or bad input.",
        "",
    ]
    if rows:
        out += [
            f"| {files_noun(reports)} | properties | hold | violated | inconclusive |",
            "| --- | ---: | ---: | ---: | ---: |",
            *rows,
            "",
            "### Findings",
            "",
        ]
    size = sum(len(line.encode()) + 1 for line in out)
    listed = list(located(reports))
    for i, f in enumerate(listed):
        w = f.where
        line = (
            f"- **{md(f.report.path)}:{w.line}:{w.column}** {md(f.outcome.rule)}"
            f" **{status_label(f.outcome)}**: {md(f.summary)}"
        )
        if size + len(line.encode()) + 200 > SUMMARY_BYTES:
            out.append(f"- … {len(listed) - i} more findings: see the report")
            break
        out.append(line)
        size += len(line.encode()) + 1
    return "\n".join(out) + "\n"
