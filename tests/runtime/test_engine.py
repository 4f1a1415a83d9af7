"""Tests of the engine: each geofence rule, join order, fixpoint, failure isolation, no feedback."""

from __future__ import annotations

import pytest

from grafcet2smv.runtime.engine import Engine, join_order
from grafcet2smv.runtime.parser import load_rules, parse_rules
from tests.runtime.helpers import DATA, geofence, tick_kb

OUT = (1.0, 3.0)  # outside the square (4..6 x 1..5)
IN = (5.0, 3.0)


def _facts(
    kb_args: list[tuple[str, str, tuple[float, float], tuple[float, float], float]],
) -> set[tuple[str, str, str, object]]:
    res = Engine(geofence()).run(tick_kb(kb_args))
    assert res.failures == []
    return {(c.rule, c.predicate, c.subject, c.value) for c in res.conclusions}


def test_r1_impending_ugv_is_slowed_by_half() -> None:
    assert _facts([("ugv", "UGV", OUT, IN, 0.8)]) == {
        ("R1", "ImpendingFault", "ugv", "The UGV may enter a restricted area"),
        ("R1", "Velocity", "ugv", 0.4),
    }


def test_r2_ugv_inside_is_stopped() -> None:
    got = _facts([("ugv", "UGV", IN, IN, 0.8)])
    assert ("R2", "Fault", "ugv", "The UGV is inside a restricted area") in got
    assert ("R2", "Velocity", "ugv", 0.0) in got


def test_u1_impending_uav_is_slowed() -> None:
    assert _facts([("uav", "UAV", OUT, IN, 2.0)]) == {
        ("U1", "ImpendingFault", "uav", "The UAV may enter a restricted area"),
        ("U1", "Velocity", "uav", 1.0),
    }


def test_u2_uav_inside_loiters() -> None:
    got = _facts([("uav", "UAV", IN, OUT, 2.0)])
    assert got == {
        ("U2", "Fault", "uav", "The UAV is inside a restricted area"),
        ("U2", "Loiter", "uav", True),
    }


def test_no_conclusion_outside_and_each_vehicle_separately() -> None:
    assert _facts([("ugv", "UGV", OUT, OUT, 1.0), ("uav", "UAV", OUT, OUT, 1.0)]) == set()
    got = _facts([("a", "UGV", OUT, OUT, 1.0), ("b", "UGV", OUT, IN, 1.0)])
    assert {s for _, _, s, _ in got} == {"b"}


def test_actuator_conclusions_do_not_feed_back_within_a_tick() -> None:
    kb = tick_kb([("ugv", "UGV", OUT, IN, 1.0)])
    res = Engine(geofence()).run(kb)
    assert [c.value for c in res.conclusions if c.predicate == "Velocity"] == [0.5]
    assert kb.data["Velocity"]["ugv"] == [1.0]  # the measured value is untouched
    assert kb.data["ImpendingFault"]["ugv"] == ["The UGV may enter a restricted area"]


def test_join_order_binds_before_it_tests() -> None:
    rs = geofence()
    order = [a.predicate for a in join_order(rs.rule("R1"), rs.vocabulary.kinds)]
    assert order == [
        "UGV",
        "hasImpendingPosition",
        "Velocity",
        "swrlb:multiply",
        "RestrictedArea",
        "iswithin",
    ]
    assert order.index("iswithin") > order.index("RestrictedArea")


def test_forward_chaining_reaches_a_fixpoint() -> None:
    rs = load_rules(DATA / "chain.swrl")
    engine = Engine(rs)
    assert engine.needs_fixpoint
    res = engine.run(tick_kb([("ugv", "UGV", IN, IN, 0.7)]))
    got = {(c.rule, c.predicate, c.value) for c in res.conclusions}
    assert ("stopped", "Stopped", None) in got
    assert ("fast", "Fault", "moving while stopped") in got
    assert not any(c.subject != "ugv" for c in res.conclusions)


def test_a_failing_rule_is_reported_and_the_others_run() -> None:
    rs = load_rules(DATA / "broken.swrl")
    kb = tick_kb([("still", "UGV", OUT, OUT, 0.0), ("moving", "UGV", OUT, OUT, 2.0)])
    res = Engine(rs).run(kb)
    assert [(f.rule, f.message) for f in res.failures] == [("ratio", "divide: division by zero")]
    got = {(c.rule, c.subject, c.value) for c in res.conclusions}
    assert ("ratio", "moving", 0.5) in got  # the same rule still serves the other vehicle
    assert {("always", "still", "always"), ("always", "moving", "always")} <= got


def test_a_crashing_builtin_lookup_is_isolated() -> None:
    rs = parse_rules(
        "class V, A\nobjectproperty at\ndataproperty Fault\nbuiltin iswithin\n"
        'geo: V(?v) ^ at(?v, ?p) ^ A(?a) ^ iswithin(?p, ?a) -> Fault(?v, "in")\n'
        'plain: V(?v) -> Fault(?v, "seen")\n'
    )
    from grafcet2smv.runtime.kb import KnowledgeBase

    kb = KnowledgeBase()
    kb.add_class("V", "v")
    kb.add_class("A", "a")
    kb.add_object("at", "v", "nowhere")  # no geometry: the builtin raises
    res = Engine(rs).run(kb)
    assert (
        res.failures and res.failures[0].rule == "geo" and "no geometry" in res.failures[0].message
    )
    assert [c.value for c in res.conclusions] == ["seen"]


@pytest.mark.parametrize("speed", [0.0, 0.3, 1.7])
def test_r1_result_is_half_the_measured_speed(speed: float) -> None:
    res = Engine(geofence()).run(tick_kb([("ugv", "UGV", OUT, IN, speed)]))
    assert [c.value for c in res.conclusions if c.predicate == "Velocity"] == [speed * 0.5]
