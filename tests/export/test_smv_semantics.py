"""The exported SMV, run by a small interpreter, has the reference semantics' stable states."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import Target

from .models import GRAFCETS, PLANS, plan_target
from .run import SmvRun, reference_projections
from .smv_subset import STABLE_MARK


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
    if name in ("conflict", "unstable", "unstable_tail", "selection"):
        assert any(p[2] is not None for p in ref), "the model must reach an error sink"


@pytest.mark.parametrize("name", ["conflict", "selection"])
def test_error_sinks_are_self_loops(name: str) -> None:
    run = SmvRun(Target(GRAFCETS[name]()), [], "none")
    sinks = [s for s in run.seen if dict(s).get("aux_err", 0) != 0]
    assert sinks
    assert all(run.edges[s] == [s] for s in sinks)


@pytest.mark.parametrize("name", ["unstable", "unstable_tail"])
def test_instability_is_a_guess_checked_by_fairness(name: str) -> None:
    """No counter: an event guesses aux_hu; a wrong guess dies where its evolution
    stabilises (INVAR), and from a fair guessed state no stable state is reachable."""
    from .ctl_explicit import FairCTL

    run = SmvRun(Target(GRAFCETS[name]()), [], "none")
    assert "aux_cnt" not in run.model.vars
    assert ("aux_err" in run.model.vars) == (name == "unstable_tail")  # its conflict only
    assert all(dict(s).get("aux_err", 0) in (0, 1) for s in run.seen)
    ctl = FairCTL(run.seen, run.edges, run._label, run.model.fairness)
    guessed = {s for s in run.seen if dict(s)["aux_hu"] is True}
    dead = {s for s in guessed if not run.edges[s]}
    if name == "unstable_tail":  # in "unstable" every event that fires is unstable
        assert dead, "some guess is wrong: its evolution stabilises, and the path dies"
    assert not any(dict(s)[STABLE_MARK] for s in guessed)
    sinks = {s for s in guessed & ctl.fair if run._label(s, ("var", "aux_unstable"))}
    assert sinks
    stable = ctl.states(("var", "aux_stable"))
    assert not (ctl.eu(ctl.nodes, stable) & sinks), "a fair guessed evolution never stabilises"
