"""Return verify reports as text, JSON, SARIF 2.1.0 or JUnit XML.

Each writer is a pure function of a list of PlanReports."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..verify.model import PlanReport
from .json_report import render_json
from .junit import render_junit
from .sarif import render_sarif
from .text import render_text

FORMATS: dict[str, Callable[[Sequence[PlanReport]], str]] = {
    "text": render_text,
    "json": render_json,
    "sarif": render_sarif,
    "junit": render_junit,
}

__all__ = ["FORMATS", "render_json", "render_junit", "render_sarif", "render_text"]
