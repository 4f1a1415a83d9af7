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


@pytest.mark.parametrize("name", ["conflict", "unstable", "unstable_tail", "selection"])
def test_error_sinks_are_self_loops(name: str) -> None:
    """A sink has one successor; it is itself, or (an unstable sink entered with the mark's
    copy still set) the same GRAFCET state with the copy cleared, which loops."""
    run = SmvRun(Target(GRAFCETS[name]()), [], "none")
    sinks = [s for s in run.seen if dict(s).get("aux_err", 0) != 0]
    assert sinks

    def plain(s: object) -> dict[str, object]:
        return {k: v for k, v in dict(s).items() if not k.startswith("mx_") and k[:3] != "mv_"}  # type: ignore[call-overload]

    for s in sinks:
        (nxt,) = run.edges[s]
        assert plain(nxt) == plain(s) and run.edges[nxt] == [nxt]
        assert nxt == s or name in ("unstable", "unstable_tail")


@pytest.mark.parametrize("name", ["unstable", "unstable_tail"])
def test_instability_is_a_mark_not_a_counter(name: str) -> None:
    """No counter: a transient state may become the mark; only an evolution back in its
    marked situation reaches the unstable sink, a mark whose evolution stabilises dies
    there (INVAR), and fairness drops the evolutions that never end."""
    from .ctl_explicit import FairCTL

    run = SmvRun(Target(GRAFCETS[name]()), [], "none")
    assert "aux_cnt" not in run.model.vars and "aux_mark" in run.model.vars
    assert run.model.fairness == [("var", STABLE_MARK.replace("__stable__", "aux_stable"))]
    ctl = FairCTL(run.seen, run.edges, run._label, run.model.fairness)
    sinks = {s for s in run.seen if dict(s).get("aux_err") == 3}
    assert sinks and sinks <= ctl.fair
    marked = {s for s in run.seen if dict(s)["aux_mark"] != 0}
    assert marked and not any(dict(s)[STABLE_MARK] for s in marked)
    transient = frozenset(s for s in run.seen if not dict(s)[STABLE_MARK])
    unfair = FairCTL(run.seen, run.edges, run._label)
    assert unfair.eg(transient), "an evolution can go on for ever (the mark missed)"
    assert not ctl.eg(transient), "but no such path is fair"
