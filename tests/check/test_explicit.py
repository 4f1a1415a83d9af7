"""Tests of the explicit reference checker: limits, timeouts, edge-labelled fairness."""

from __future__ import annotations

from grafcet2smv.check.base import COMMANDS_FINISH, Query, Target, get_checker
from grafcet2smv.check.explicit import ExplicitChecker, build_graph
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet
from tests.check.corpus import target


def _q(t: Target, text: str) -> Query:
    return Query(text, resolve(parse_ctl(text), t.grafcet, t.trace), text)


def test_handover_example_agrees_with_the_embedded_checker() -> None:
    t = Target.of_plan(plan_to_grafcet(load_plan("examples/package_handover.json").plan))
    texts = [
        "AG !(active(ugv_to_handover) & active(uav_to_handover))",
        "EF ugv_dropDone",
        "AG EF (ended(ugv) & ended(uav))",
        "AF (ended(ugv) & ended(uav))",
        "AG !active(uav_grab)",
    ]
    qs = [_q(t, x) for x in texts]
    ref = ExplicitChecker().check(t, qs)
    emb = get_checker("embedded").check(t, qs)
    assert [r.status for r in ref] == [r.status for r in emb]
    assert [r.status for r in ref] == [Status.HOLDS] * 4 + [Status.VIOLATED]
    assert ref[0].states == 30


def test_above_the_branch_limit_is_unsupported_not_guessed() -> None:
    t = Target.of_plan(plan_to_grafcet(load_plan("examples/package_handover.json").plan))
    (r,) = ExplicitChecker(max_branches=8).check(t, [_q(t, "AG !error")])
    assert r.status is Status.UNSUPPORTED
    assert "more than 8 distinct events from one state" in r.message


def test_state_limit() -> None:
    t = target("mini_handover.json")
    (r,) = ExplicitChecker(max_states=3).check(t, [_q(t, "AG !error")])
    assert r.status is Status.UNSUPPORTED and "3 states" in r.message


def test_timeout() -> None:
    t = target("mini_handover.json")
    (r,) = ExplicitChecker().check(t, [_q(t, "AG !error")], timeout=1e-9)
    assert r.status is Status.TIMEOUT


def test_edges_carry_justice_masks() -> None:
    # in mini_handover the self-loop of u_move's state exists with u_moveFinished false
    # (justice for u_move violated) but not with it true (the step is left): the mask of
    # that edge must not contain u_move's constraint.
    t = target("mini_handover.json")
    from grafcet2smv.check.base import justice_for

    js = justice_for(t, COMMANDS_FINISH)
    gr = build_graph(
        t.grafcet, js, max_branches=4096, max_states=100, max_events=10_000, deadline=None
    )
    k = next(i for i, j in enumerate(js) if j.input == "u_moveFinished")
    u = next(i for i, st in enumerate(gr.states) if st.situation.active == frozenset({"11", "20"}))
    assert u in gr.succ[u]
    assert not gr.edge_masks(u, u) & (1 << k)
    assert len(gr.states) == 6


def test_events_are_split_only_on_the_inputs_read() -> None:
    # From the handover's initial state: the ugv's cascade stops in one of its 7 command
    # steps or ends (it always leaves its initial step, receptivity 1). Only when it
    # passes ugv_drop (stopping at ugv_home, ugv_stop, or ending: 3 ways) is ugv_dropDone
    # set and the uav's cascade starts, stopping in one of its 7 steps or ending (8 ways):
    # 5 + 3 * 8 = 29 distinct events, not 2^14.
    from grafcet2smv.check.explicit import events_from
    from grafcet2smv.grafcet.semantics import State, initial_situation

    g = plan_to_grafcet(load_plan("examples/package_handover.json").plan).grafcet
    names = [v.name for v in g.inputs]
    evs = events_from(g, State(initial_situation(g)), [], names, 4096)
    assert len(evs) == 29
    assert len({nxt for _, nxt in evs}) == 29
    first, nxt = evs[0]
    assert first == {"ugv_startFinished": False}  # false inputs first
    assert nxt.situation.active == frozenset({"11", "20"})
    assert get_checker("explicit").available().found
