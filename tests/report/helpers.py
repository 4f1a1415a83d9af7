"""Return PlanReports of the test plans for the writer tests (computed once per session)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from grafcet2smv.verify import PlanReport, verify_plan

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "verify"


@cache
def reports() -> tuple[PlanReport, ...]:
    """Return the reports of a plan that holds, a mutual wait and an unguarded same place."""
    return tuple(
        verify_plan(str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(p))
        for p in (
            ROOT / "examples" / "package_handover.json",
            DATA / "mutual_wait.json",
            DATA / "same_place.json",
        )
    )
