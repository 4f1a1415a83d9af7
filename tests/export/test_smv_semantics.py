"""The exported SMV, run by a small interpreter, has the reference semantics' stable states."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import Target

from .models import GRAFCETS, PLANS, plan_target
from .run import SmvRun, reference_projections


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_plan_stable_states_equal_reference(plan: str) -> None:
    target = plan_target(plan)
    run = SmvRun(target, [], "commands-finish")
    assert run.stable_projections() == reference_projections(target)


@pytest.mark.parametrize("name", sorted(GRAFCETS))
def test_grafcet_stable_states_equal_reference(name: str) -> None:
    target = Target(GRAFCETS[name]())
    run = SmvRun(target, [], "none")
    ref = reference_projections(target)
    assert run.stable_projections() == ref
    if name in ("conflict", "unstable", "selection"):
        assert any(p[2] is not None for p in ref), "the model must reach an error sink"


@pytest.mark.parametrize("name", ["conflict", "unstable", "selection"])
def test_error_sinks_are_self_loops(name: str) -> None:
    run = SmvRun(Target(GRAFCETS[name]()), [], "none")
    sinks = [s for s in run.seen if dict(s).get("aux_err", 0) != 0]
    assert sinks
    assert all(run.edges[s] == [s] for s in sinks)
