"""Return what the finding-per-line formats share: which outcomes are findings, and where.

A finding is every outcome that is not HOLDS (a violation, an inconclusive
verdict, a skipped property, a plan that is bad input): nothing unchecked
passes silently. Each is placed on the first span of its outcome.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from ..check.verdict import Status
from ..verify.model import Outcome, PlanReport, Span

TOP = Span(1, 1, 1, 2, "the plan")


def bad_input(o: Outcome) -> bool:
    """Return True if the outcome stands for a plan that could not be read."""
    return o.result.extra.get("bad_input") is True


def status_label(o: Outcome) -> str:
    """Return ``BAD_INPUT`` for a plan that could not be read, else the verdict."""
    return "BAD_INPUT" if bad_input(o) else o.status.value


def model_kind(path: str) -> str:
    """Return what a report's file is, as the reports name it: ``GRAFCET`` or ``plan``."""
    from ..verify.grafcet_input import is_grafcet_model

    return "GRAFCET" if is_grafcet_model(path) else "plan"


def files_noun(reports: Sequence[PlanReport]) -> str:
    """Return what the reports' files are, singular: plan, GRAFCET model, or file (a mix)."""
    kinds = {model_kind(r.path) for r in reports}
    if len(kinds) != 1:
        return "file"
    return "plan" if kinds == {"plan"} else "GRAFCET model"


def count_files(reports: Sequence[PlanReport], count: int) -> str:
    """Return ``count`` files of ``reports``' kind: ``2 plans``, ``1 GRAFCET model``."""
    return f"{count} {files_noun(reports)}{'s' if count != 1 else ''}"


def one_line(text: str) -> str:
    """Return ``text`` on one line: its line breaks become spaces."""
    return " ".join(text.split())


@dataclass(frozen=True)
class Located:
    """An outcome that is not HOLDS (a finding), with its plan and where it is placed."""

    report: PlanReport
    outcome: Outcome

    @property
    def where(self) -> Span:
        return self.outcome.locations[0] if self.outcome.locations else TOP

    @property
    def related(self) -> tuple[Span, ...]:
        return tuple(self.outcome.locations[1:])

    @property
    def summary(self) -> str:
        """Return ``title: message`` on one line (the message of a bad input is the error)."""
        o = self.outcome
        if bad_input(o):
            w = self.where
            text = f"{w.path}: {w.label}" if w.path and w.label else w.label or o.result.message
            return one_line(text) or "bad input"
        text = o.title
        if o.result.message:
            text += f": {o.result.message}"
        return one_line(text)


def located(reports: Sequence[PlanReport]) -> Iterator[Located]:
    """Return every outcome that is not HOLDS, plan by plan, in report order."""
    for rep in reports:
        for o in rep.outcomes:
            if o.status != Status.HOLDS:
                yield Located(rep, o)
