"""Traces built by the happens-before analysis replay through the reference semantics."""

from __future__ import annotations

import itertools

from grafcet2smv.check.verdict import Trace
from grafcet2smv.grafcet.semantics import State, initial_situation, successor
from grafcet2smv.static.happens_before import build
from grafcet2smv.static.witness import everything_live, trace_to
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet
from tests.static.plans import random_plan


def replay(pg, trace: Trace) -> list[State]:
    """Return the states the reference semantics reaches on a trace's events, checking each."""
    g = pg.grafcet
    state = State(initial_situation(g))
    first = trace.states[0]
    assert first.active == state.situation.active and dict(first.values) == state.situation.env
    states = [state]
    for ts in trace.states[1:]:
        state, _ = successor(g, state, dict(ts.inputs))
        assert state.error is None
        assert state.situation.active == ts.active, (ts, state)
        assert dict(state.situation.values) == dict(ts.values)
        states.append(state)
    return states


def test_overlap_witnesses_replay() -> None:
    checked = 0
    for seed in range(120):
        plan = random_plan(seed)
        pg = plan_to_grafcet(plan)
        hb = build(plan)
        for a, b in itertools.combinations(plan.commands, 2):
            if not hb.may_overlap(a, b):
                continue
            tr = trace_to(hb, pg, hb.closure([hb.start(a), hb.start(b)]), kind="witness")
            last = replay(pg, tr)[-1]
            sa, sb = pg.trace.command_step[a], pg.trace.command_step[b]
            assert {sa, sb} <= last.situation.active
            checked += 1
    assert checked > 50


def test_deadlock_lassos_replay_and_loop() -> None:
    checked = 0
    for seed in range(120):
        plan = random_plan(seed)
        hb = build(plan)
        if not hb.cycles():
            continue
        pg = plan_to_grafcet(plan)
        tr = trace_to(hb, pg, everything_live(hb), kind="counterexample", loop="all-true")
        states = replay(pg, tr)
        assert tr.loop_start == len(tr.states) - 1
        # every command reports finished, and still nothing moves: a fair deadlock
        assert states[-1].situation == states[-2].situation
        assert all(v for _, v in tr.states[-1].inputs)
        assert states[-1].situation.active, "a deadlocked plan has a mission that never ends"
        checked += 1
    assert checked >= 20


def test_every_static_trace_replays() -> None:
    import random

    from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION
    from grafcet2smv.check.explain import replay_problems
    from grafcet2smv.ctl.parser import parse_ctl
    from grafcet2smv.static.decide import Decider
    from tests.static.test_agreement import formulas

    traces = 0
    for seed in range(0, 240, 3):
        plan = random_plan(seed)
        pg = plan_to_grafcet(plan)
        decider = Decider(pg, build(plan))
        for text in formulas(pg, random.Random(seed)):
            for assumption in (COMMANDS_FINISH, NO_ASSUMPTION):
                r = decider.decide("q", parse_ctl(text), assumption)
                if r is not None and r.trace is not None:
                    assert replay_problems(r.trace, pg.grafcet) == [], (seed, text)
                    replay(pg, r.trace)
                    traces += 1
    assert traces > 300
