"""Tests of the Pellet cross-check: the OWL translation, agreement on recorded handover ticks."""

from __future__ import annotations

import pytest

from grafcet2smv.errors import ExportError
from grafcet2smv.runtime.kb import kb_from_json
from grafcet2smv.runtime.owl import (
    compare_tick,
    pellet_conclusions,
    precomputed_relations,
    rule_text,
)
from grafcet2smv.runtime.parser import parse_rules
from tests.runtime.helpers import geofence, tick_kb
from tests.sim.helpers import run


def test_rule_text_for_owlready2() -> None:
    text = rule_text(geofence(), 0)
    assert text == (
        "UGV(?v), hasImpendingPosition(?v, ?p), RestrictedArea(?a), iswithin(?p, ?a), Velocity(?v, ?s),"  # noqa: E501
        ' multiply(?n, 0.5, ?s) -> ImpendingFault(?v, "The UGV may enter a restricted area"), Velocity_setpoint(?v, ?n)'  # noqa: E501
    )
    assert rule_text(geofence(), 3).endswith("Loiter_setpoint(?v, true)")


def test_distance_has_no_owl_translation() -> None:
    rs = parse_rules(
        "class V\nobjectproperty at\ndataproperty d\nbuiltin distance\n"
        "V(?v) ^ at(?v, ?p) ^ distance(?x, ?v, ?p) -> d(?v, ?x)\n"
    )
    with pytest.raises(ExportError, match="no OWL translation"):
        rule_text(rs, 0)


def test_iswithin_is_precomputed_from_the_geometry() -> None:
    kb = tick_kb(
        [("a", "UGV", (5.0, 3.0), (1.0, 1.0), 1.0), ("b", "UGV", (1.0, 1.0), (5.0, 2.0), 1.0)]
    )
    assert precomputed_relations(kb) == [
        ("iswithin", "a.position", "pylons"),
        ("iswithin", "b.impending", "pylons"),
    ]


def test_pellet_infers_the_faults_of_vehicles_inside() -> None:
    kb = tick_kb(
        [
            ("ugv", "UGV", (5.0, 3.0), (5.5, 3.0), 0.8),
            ("uav", "UAV", (4.5, 2.0), (7.0, 2.0), 2.0),
            ("far", "UAV", (1.0, 1.0), (1.5, 1.0), 2.0),
        ]
    )
    got = pellet_conclusions(geofence(), kb)
    assert got == {
        ("Fault", "ugv", "The UGV is inside a restricted area"),
        ("Velocity", "ugv", 0.0),
        ("ImpendingFault", "ugv", "The UGV may enter a restricted area"),
        ("Velocity", "ugv", 0.4),
        ("Fault", "uav", "The UAV is inside a restricted area"),
        ("Loiter", "uav", True),
    }
    from grafcet2smv.runtime.owl import engine_conclusions

    assert engine_conclusions(geofence(), kb) == got


def test_engine_agrees_with_pellet_on_recorded_handover_ticks() -> None:
    ticks = run(guards=False, record=True).ticks
    assert len(ticks) >= 5

    def first(pred: object) -> dict[str, object]:
        return next(t for t in ticks if pred(t))  # type: ignore[operator]

    quiet = first(lambda t: not t["conclusions"] and t["time"] > 1)
    impending = first(lambda t: {c[1] for c in t["conclusions"]} == {"ImpendingFault", "Velocity"})
    inside = first(lambda t: "Fault" in {c[1] for c in t["conclusions"]})
    results = [
        compare_tick(geofence(), kb_from_json(t["facts"]), float(t["time"]))
        for t in (quiet, impending, inside)
    ]
    assert all(r.agree for r in results), [(r.engine, r.pellet) for r in results]
    assert results[0].engine == frozenset()
    assert ("ImpendingFault", "ugv", "The UGV may enter a restricted area") in results[1].pellet
    assert ("Fault", "ugv", "The UGV is inside a restricted area") in results[2].pellet
