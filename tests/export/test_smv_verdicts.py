"""The exported SMV's specs, decided by explicit fair CTL, agree with the embedded checker."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import Target, get_checker
from grafcet2smv.check.verdict import Status

from .models import GRAFCETS, PLANS, plan_target
from .queries import GRAFCET_CTL, PLAN_EXTRA, queries_for
from .run import SmvRun


def _compare(
    target: Target, texts: list[str], assumption: str, plan: str | None = None
) -> dict[str, bool]:
    qs = queries_for(target, plan, texts)
    run = SmvRun(target, qs, assumption)
    mine = run.verdicts()
    results = get_checker("embedded").check(target, qs, assumption=assumption)
    names = [p.name for p in run.export.properties]
    assert len(names) == len(qs) == len(mine)
    for q, name, r in zip(qs, names, results, strict=True):
        assert r.status in (Status.HOLDS, Status.VIOLATED), r
        assert mine[name] == (r.status is Status.HOLDS), (
            f"{q.text}: SMV {mine[name]}, embedded {r.status}"
        )
    return mine


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_plan_verdicts_agree(plan: str) -> None:
    target = plan_target(plan)
    fair = _compare(target, PLAN_EXTRA[plan], "commands-finish", plan)
    unfair = _compare(target, PLAN_EXTRA[plan], "none", plan)
    assert True in fair.values() and False in unfair.values()
    if plan == "handover":
        assert fair != unfair, "fairness must change some verdict (AF under commands-finish)"


@pytest.mark.parametrize("name", sorted(GRAFCETS))
def test_grafcet_verdicts_agree(name: str) -> None:
    verdicts = _compare(Target(GRAFCETS[name]()), GRAFCET_CTL[name], "none")
    assert len(set(verdicts.values())) == 2, "each model has true and false formulas"


def test_nuxmv_flavour_uses_justice() -> None:
    run = SmvRun(plan_target("mutual_wait"), [], "commands-finish", flavour="nuxmv")
    assert "\nJUSTICE " in run.export.text and "\nFAIRNESS " not in run.export.text
    assert len(run.model.fairness) == 6
