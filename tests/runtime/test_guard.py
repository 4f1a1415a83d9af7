"""Tests of the guard: setpoints, rising/falling notifications, sinks, fail-safe, rule errors."""

from __future__ import annotations

import io
import json
import math

from grafcet2smv.runtime.facts import AreaShape, VehicleState
from grafcet2smv.runtime.guard import Guard
from grafcet2smv.runtime.notify import ConsoleSink, Event, JsonlSink, Notifier
from grafcet2smv.runtime.parser import load_rules
from tests.runtime.helpers import DATA, SQUARE, geofence

PATH = ((8.0, 3.0),)


def _ugv(
    x: float, speed: float, t: float, path: tuple[tuple[float, float], ...] = PATH
) -> VehicleState:
    return VehicleState("ugv", "UGV", (x, 3.0, 0.0), 0.0, speed, t, path)


def _guard(notifier: Notifier | None = None) -> Guard:
    return Guard(
        geofence(), [AreaShape("pylons", SQUARE)], horizon=2.0, stale_after=0.5, notifier=notifier
    )


def test_impending_fault_rises_once_and_falls() -> None:
    seen: list[Event] = []
    g = _guard(Notifier([seen.append]))
    t0 = g.tick(0.0, [_ugv(3.0, 1.0, 0.0)])  # 2 m ahead is inside the area
    assert t0.setpoints["ugv"].speed == 0.5
    g.tick(0.02, [_ugv(3.0, 0.9, 0.02)])  # still impending: no new event
    t2 = g.tick(0.04, [_ugv(3.0, 0.1, 0.04)])  # 0.2 m ahead: outside
    assert "ugv" not in t2.setpoints
    assert [(e.kind, e.edge, e.rule, e.area) for e in seen] == [
        ("ImpendingFault", "raised", "R1", "pylons"),
        ("ImpendingFault", "cleared", "R1", "pylons"),
    ]
    assert seen[0].position == (3.0, 3.0, 0.0) and seen[0].time == 0.0 and seen[1].time == 0.04


def test_inside_wins_with_the_lowest_speed() -> None:
    g = _guard()
    tick = g.tick(0.0, [_ugv(4.5, 0.5, 0.0)])
    assert tick.setpoints["ugv"].speed == 0.0  # R1 says 0.25, R2 says 0: the lowest wins
    kinds = {e.kind for e in tick.events}
    assert kinds == {"Fault", "ImpendingFault"}


def test_uav_inside_loiters() -> None:
    g = _guard()
    tick = g.tick(0.0, [VehicleState("uav", "UAV", (5.0, 3.0, 2.0), 0.0, 2.0, 0.0)])
    assert tick.setpoints["uav"].loiter


def test_failsafe_missing_stale_and_nan() -> None:
    seen: list[Event] = []
    g = _guard(Notifier([seen.append]))
    lost = VehicleState("ugv", "UGV", None, stamp=1.0)
    tick = g.tick(1.0, [lost, VehicleState("uav", "UAV", (1.0, 1.0, 2.0), 0.0, 1.0, 0.2)])
    assert tick.setpoints["ugv"].speed == 0.0 and tick.setpoints["ugv"].failsafe
    assert tick.setpoints["uav"].loiter and tick.setpoints["uav"].failsafe  # stale: 0.8 s old
    assert {(e.vehicle, e.kind, e.message.split(" (")[0]) for e in seen} == {
        ("ugv", "FailSafe", "position missing"),
        ("uav", "FailSafe", "position stale"),
    }
    nan = VehicleState("ugv", "UGV", (math.nan, 3.0, 0.0), 0.0, 1.0, 1.1)
    tick = g.tick(1.1, [nan])
    assert tick.failsafe["ugv"] == "position, speed or heading not finite"
    tick = g.tick(1.2, [_ugv(1.0, 0.0, 1.2)])
    assert tick.setpoints == {} and tick.failsafe == {}
    assert [e.edge for e in seen if e.vehicle == "ugv"][-1] == "cleared"


def test_failsafe_vehicle_is_kept_out_of_the_facts() -> None:
    g = _guard()
    tick = g.tick(0.0, [VehicleState("ugv", "UGV", (5.0, 3.0, 0.0), 0.0, math.inf, 0.0)])
    assert tick.result.conclusions == []
    assert tick.setpoints["ugv"].failsafe


def test_rule_error_is_notified_once() -> None:
    seen: list[Event] = []
    g = Guard(load_rules(DATA / "broken.swrl"), [], notifier=Notifier([seen.append]))
    g.tick(0.0, [_ugv(1.0, 0.0, 0.0)])
    g.tick(0.02, [_ugv(1.0, 0.0, 0.02)])
    errors = [e for e in seen if e.kind == "RuleError"]
    assert [(e.rule, e.edge) for e in errors] == [("ratio", "raised")]
    assert any(e.kind == "Fault" and e.message == "always" for e in seen)


def test_sinks_console_jsonl_and_a_failing_callback() -> None:
    console, lines = io.StringIO(), io.StringIO()

    def broken(_: Event) -> None:
        raise RuntimeError("integration down")

    n = Notifier([ConsoleSink(console), broken, JsonlSink(lines)])
    g = _guard(n)
    g.tick(0.0, [_ugv(3.0, 1.0, 0.0)])
    assert console.getvalue().startswith("t=   0.00s ugv: ImpendingFault raised by R1 [pylons]")
    rec = json.loads(lines.getvalue().splitlines()[0])
    assert rec["vehicle"] == "ugv" and rec["rule"] == "R1" and rec["position"] == [3.0, 3.0, 0.0]
    assert any(e.kind == "SinkError" and "integration down" in e.message for e in n.history)
