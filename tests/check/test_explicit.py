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


def test_above_the_input_limit_is_unsupported_not_guessed() -> None:
    t = Target.of_plan(plan_to_grafcet(load_plan("examples/package_handover.json").plan))
    (r,) = ExplicitChecker().check(t, [_q(t, "AG !error")])
    assert r.status is Status.UNSUPPORTED
    assert "14 relevant inputs" in r.message and "limit is 12" in r.message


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
    gr = build_graph(t.grafcet, js, max_inputs=12, max_states=100, max_events=10_000, deadline=None)
    k = next(i for i, j in enumerate(js) if j.input == "u_moveFinished")
    u = next(i for i, st in enumerate(gr.states) if st.situation.active == frozenset({"11", "20"}))
    assert u in gr.succ[u]
    assert not gr.edge_masks(u, u) & (1 << k)
    assert len(gr.states) == 6


def test_relevant_inputs_exclude_finished_missions() -> None:
    from grafcet2smv.check.explicit import relevant_inputs
    from grafcet2smv.grafcet.semantics import Situation, State

    g = target("mini_handover.json").grafcet
    st = State(Situation(frozenset({"21"}), (("u_dropDone", True),)))
    assert relevant_inputs(g, st, (), set()) == ["a_takeoffFinished", "a_flyFinished"]
    assert get_checker("explicit").available().found
