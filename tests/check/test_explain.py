"""Tests of traces in the plan's words (check/explain.py)."""

from __future__ import annotations

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target, get_checker
from grafcet2smv.check.explain import (
    existential_form,
    explain,
    render_text,
    replay_problems,
    to_json,
)
from grafcet2smv.check.verdict import Trace, TraceState
from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from tests.check.corpus import target


def _q(t: Target, text: str) -> Query:
    return Query(text, resolve(parse_ctl(text), t.grafcet, t.trace), text)


def _trace(model: str, text: str, assumption: str = COMMANDS_FINISH) -> tuple[Target, Trace]:
    t = target(model)
    (r,) = get_checker("embedded").check(t, [_q(t, text)], assumption=assumption)
    assert r.trace is not None
    return t, r.trace


def test_mutual_wait_counterexample_reads_in_plan_words() -> None:
    t, tr = _trace("mutual_wait.json", "AF done(u0)")
    text = render_text(tr, t.grafcet, t.trace)
    assert "counterexample" in text and "loop" in text
    assert "u0, a0 started" in text
    assert "u0, a0 reported finished but cannot move on" in text
    assert "next u1 waits for a1" in text and "next a1 waits for u1" in text
    assert "X11" not in text and "t11" not in text  # no GRAFCET names in plan traces


def test_events_name_finished_started_passed_and_conditions() -> None:
    t = target("mini_handover.json")
    # one event finishing everything: u_move and u_drop passed, u_dropDone set, uav ends too
    tr = Trace(
        "witness",
        (
            TraceState(frozenset({"10", "20"}), (("u_dropDone", False),)),
            TraceState(
                frozenset(),
                (("u_dropDone", True),),
                None,
                tuple((v.name, True) for v in t.grafcet.inputs),
            ),
        ),
    )
    ev = explain(tr, t.grafcet, t.trace)
    assert ev[1].passed == ("u_move", "u_drop", "a_takeoff", "a_fly")
    assert ev[1].conditions == ("u_dropDone (u_drop done)",)
    assert ev[1].status == ("ugv: ended", "uav: ended")
    assert set(ev[1].inputs) == {
        "u_moveFinished",
        "u_dropFinished",
        "a_takeoffFinished",
        "a_flyFinished",
    }
    assert replay_problems(tr, t.grafcet) == []


def test_compact_inputs_show_only_what_mattered() -> None:
    t = target("mini_handover.json")
    everything = tuple((v.name, True) for v in t.grafcet.inputs)
    tr = Trace(
        "witness",
        (
            TraceState(frozenset({"10", "20"}), (("u_dropDone", False),)),
            TraceState(
                frozenset({"11", "20"}), (("u_dropDone", False),), None, (("a_flyFinished", True),)
            ),
        ),
    )
    ev = explain(tr, t.grafcet, t.trace)
    assert ev[1].inputs == ()  # a_flyFinished was true but a_fly was not running
    assert ev[1].started == ("u_move",) and ev[1].finished == ()
    assert everything  # the full vector stays in the raw states


def test_replay_flags_a_trace_the_semantics_does_not_produce() -> None:
    t = target("mini_handover.json")
    bogus = Trace(
        "counterexample",
        (
            TraceState(frozenset({"10", "20"}), (("u_dropDone", False),)),
            TraceState(frozenset({"12", "21"}), (("u_dropDone", False),), None, ()),
        ),
    )
    assert replay_problems(bogus, t.grafcet) == [
        "event 1: the reference semantics does not reproduce this state"
    ]


def test_bare_grafcet_traces_use_step_and_variable_names() -> None:
    t, tr = _trace("counter.grafcet.json", "EF conflict", NO_ASSUMPTION)
    text = render_text(tr, t.grafcet, None)
    assert "ERROR (range)" in text and "n=" in text
    data = to_json(tr, t.grafcet, None)
    assert data["kind"] == "witness"
    assert data["states"][-1]["error"] == "range"  # type: ignore[index]
    assert [e["index"] for e in data["events"]] == list(range(len(tr.states)))  # type: ignore[union-attr,index]


def test_error_sink_events_say_nothing_happens() -> None:
    t = target("conflict.grafcet.json")
    st0 = TraceState(frozenset({"1"}), (("v", False),))
    sink = TraceState(frozenset({"1"}), (("v", False),), "conflict", (("a", True),))
    tr = Trace(
        "counterexample", (st0, sink, TraceState(sink.active, sink.values, "conflict", ())), 1
    )
    ev = explain(tr, t.grafcet, None)
    assert ev[1].error == "conflict" and "conflict" in ev[1].detail
    assert ev[2].sink and ev[2].loop_start is False and ev[1].loop_start is True
    assert replay_problems(tr, t.grafcet) == []


def test_existential_form_pushes_negations() -> None:
    p, q = s.Name("p"), s.Name("q")
    assert existential_form(s.Not(s.AG(p))) == s.EF(s.Not(p))
    assert existential_form(s.Not(s.AF(p))) == s.EG(s.Not(p))
    assert existential_form(s.Not(s.AX(p))) == s.EX(s.Not(p))
    assert existential_form(s.Not(s.AU(p, q))) == s.Or(
        s.EU(s.Not(q), s.And(s.Not(p), s.Not(q))), s.EG(s.Not(q))
    )
    assert existential_form(s.Implies(p, q)) == s.Or(s.Not(p), q)
    assert existential_form(s.Not(s.Not(s.EF(p)))) == s.EF(p)
