"""Happens-before graph: liveness, cycles named as commands, precedence and overlap."""

from __future__ import annotations

from grafcet2smv.plan.model import Plan
from grafcet2smv.static.happens_before import build, describe_cycle


def plan(*missions: list[tuple[str, list[str]]]) -> Plan:
    return Plan.model_validate(
        {
            "vehicles": [{"id": f"v{i}", "type": "UGV"} for i in range(len(missions))],
            "missions": [
                {
                    "vehicle": f"v{i}",
                    "commands": [
                        {"id": c, "command": "wait", "conditions": conds} for c, conds in cmds
                    ],
                }
                for i, cmds in enumerate(missions)
            ],
        }
    )


def test_mutual_wait_is_a_named_cycle() -> None:
    hb = build(plan([("a1", []), ("a2", ["b2"])], [("b1", []), ("b2", ["a2"])]))
    cycles = hb.cycles()
    assert len(cycles) == 1
    assert {(w.waiter, w.awaited) for w in cycles[0]} == {("a2", "b2"), ("b2", "a2")}
    text = describe_cycle(cycles[0], hb)
    assert "a2 waits for b2" in text and "b2 waits for a2" in text
    assert hb.is_live(hb.start("a1")) and not hb.is_live(hb.end("a1"))  # a1 is left only into a2
    assert not hb.is_live(hb.start("a2")) and not hb.is_live(hb.start("b2"))


def test_waiting_for_the_previous_own_command_deadlocks() -> None:
    # c2's transition needs c1Done, which is only set when c1's step is left through that transition
    hb = build(plan([("c1", []), ("c2", ["c1"])]))
    assert not hb.is_live(hb.start("c2"))
    assert hb.cycles() and hb.cycles()[0][0].waiter == "c2"


def test_waiting_for_an_earlier_own_command_is_fine() -> None:
    hb = build(plan([("c1", []), ("c2", []), ("c3", ["c1"])]))
    assert hb.cycles() == [] and all(hb.live)


def test_chain_through_three_missions_orders_everything() -> None:
    hb = build(plan([("a", [])], [("b", ["a"])], [("c", ["b"])]))
    assert hb.precedes(hb.end("a"), hb.start("c"))
    assert not hb.precedes(hb.end("c"), hb.start("a"))
    assert not hb.may_overlap("a", "c") and not hb.may_overlap("b", "c")


def test_fan_in_leaves_the_sources_concurrent() -> None:
    hb = build(plan([("a", [])], [("b", [])], [("c", ["a", "b"])]))
    assert hb.may_overlap("a", "b")
    assert not hb.may_overlap("a", "c")
    closure = hb.closure([hb.start("a"), hb.start("b")])
    assert closure == {0: 1, 1: 1}  # c has not started: a and b have not finished


def test_urgent_first_commands_are_in_the_closure() -> None:
    # once a finishes, b starts in the same event (its initial step needs no input)
    hb = build(plan([("a", []), ("a2", [])], [("b", ["a"])]))
    assert hb.closure([hb.start("a2")]) == {0: 2, 1: 1}


def test_pruned_precedence_equals_full_ancestor_search() -> None:
    from tests.static.plans import random_plan

    for seed in range(150):
        p = random_plan(seed, max_missions=4, max_len=4, max_total=12)
        hb = build(p)
        for x in range(hb.size):
            for y in range(hb.size):
                m, k = hb.mission_of_node[x], hb.k_of(x)
                full = hb.ancestors([y]).get(m, 0) >= k
                assert hb.precedes(x, y) == full, (seed, x, y)
