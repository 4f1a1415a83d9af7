"""The exported GAL, run by a small interpreter, has the reference semantics and its verdicts."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import Target, get_checker
from grafcet2smv.check.verdict import Status
from grafcet2smv.export.gal import FAIRNESS_REFUSAL

from .models import GRAFCETS, PLANS, plan_target
from .queries import GRAFCET_CTL, PLAN_EXTRA, queries_for
from .run import GalRun, reference_projections


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_plan_stable_states_equal_reference(plan: str) -> None:
    target = plan_target(plan)
    assert GalRun(target, [], "none").stable_projections() == reference_projections(target)


@pytest.mark.parametrize("name", sorted(GRAFCETS))
def test_grafcet_stable_states_equal_reference(name: str) -> None:
    target = Target(GRAFCETS[name]())
    run = GalRun(target, [], "none")
    assert run.stable_projections() == reference_projections(target)
    assert all(run.edges[s] for s in run.seen), "no dead state (its-ctl would stutter on it)"


def _compare(target: Target, texts: list[str], assumption: str, plan: str | None = None) -> int:
    qs = queries_for(target, plan, texts)
    run = GalRun(target, qs, assumption)
    mine = run.verdicts()
    results = dict(
        zip(
            [q.id for q in qs],
            get_checker("embedded").check(target, qs, assumption=assumption),
            strict=True,
        )
    )
    compared = 0
    for p in run.export.properties:
        if p.refused:
            assert assumption == "commands-finish" and p.refused == FAIRNESS_REFUSAL
            continue
        r = results[p.query_id]
        assert r.status in (Status.HOLDS, Status.VIOLATED)
        assert mine[p.name] == (r.status is Status.HOLDS), (
            f"{p.query_id}: GAL {mine[p.name]}, embedded {r.status}"
        )
        compared += 1
    return compared


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_plan_verdicts_agree(plan: str) -> None:
    target = plan_target(plan)
    n = len(queries_for(target, plan, PLAN_EXTRA[plan]))
    assert _compare(target, PLAN_EXTRA[plan], "none", plan) == n
    assert 0 < _compare(target, PLAN_EXTRA[plan], "commands-finish", plan) < n


@pytest.mark.parametrize("name", sorted(GRAFCETS))
def test_grafcet_verdicts_agree(name: str) -> None:
    target = Target(GRAFCETS[name]())
    assert _compare(target, GRAFCET_CTL[name], "none") == len(GRAFCET_CTL[name])


@pytest.mark.parametrize("name", ["conflict", "selection"])
def test_error_sinks_are_self_loops(name: str) -> None:
    run = GalRun(Target(GRAFCETS[name]()), [], "none")
    sinks = [s for s in run.seen if dict(s).get("aux_err", 0) != 0]
    assert sinks
    assert all(run.edges[s] == [s] for s in sinks)


@pytest.mark.parametrize("name", ["unstable", "unstable_tail"])
def test_instability_has_no_counter_and_no_sink(name: str) -> None:
    """An unstable event's first state stands for its sink: from it no stable state is
    reachable, and the model has neither a counter nor an error code."""
    run = GalRun(Target(GRAFCETS[name]()), [], "none")
    assert "aux_cnt" not in run.model.vars
    assert ("aux_err" in run.model.vars) == (name == "unstable_tail")  # its conflict only
    assert all(dict(s).get("aux_err", 0) in (0, 1) for s in run.seen)
    ref = reference_projections(Target(GRAFCETS[name]()))
    assert any(p[2] == "unstable" for p in ref)
    unstable = {p for p in run.stable_projections() if p[2] == "unstable"}
    assert unstable == {p for p in ref if p[2] == "unstable"}
