"""Return the example plans a pattern file carries, loaded and located in the pattern file."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..plan.load import LoadedPlan, load_plan, plan_from_data
from ..transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet
from .load import LoadedPattern
from .model import Example


@dataclass(frozen=True)
class LoadedExample:
    """One example of a pattern: the plan, its GRAFCET and the verdicts it must give."""

    pattern: LoadedPattern
    index: int
    example: Example
    plan: LoadedPlan
    grafcet: PlanGrafcet


def load_example(lp: LoadedPattern, index: int) -> LoadedExample:
    """Return example ``index`` of a pattern; errors name the pattern file and line."""
    ex = lp.pattern.examples[index]
    if isinstance(ex.plan, str):
        plan = load_plan(lp.path.parent / ex.plan)
    else:
        base: tuple[str | int, ...] = ("examples", index, "plan")

        def locator(path: Sequence[str | int]) -> tuple[int, int] | None:
            return lp.locator((*base, *path))

        p, warnings = plan_from_data(ex.plan, locator, str(lp.path))
        plan = LoadedPlan(p, str(lp.path), "", "json", locator, tuple(warnings))
    return LoadedExample(lp, index, ex, plan, plan_to_grafcet(plan.plan))


def load_examples(lp: LoadedPattern) -> list[LoadedExample]:
    """Return every example of a pattern."""
    return [load_example(lp, i) for i in range(len(lp.pattern.examples))]
