"""Tests of the simulation: handover with and without guards, stopping, UAV rules, fail-safe."""

from __future__ import annotations

import math

from grafcet2smv.sim.report import report_data
from tests.sim.helpers import run


def test_guarded_handover_completes_without_entering_the_pylons() -> None:
    r = run()
    assert r.success and r.completed and r.delivered and r.safe
    assert r.metrics["ugv"]["pylons"].entries == 0
    assert r.metrics["ugv"]["pylons"].min_distance > 0.4  # the guarded buffer
    assert r.metrics["ugv"]["pylons"].pylon_contacts == 0
    assert len(r.impending_faults) >= 1 and r.faults == []
    assert r.replans["ugv"] >= 1
    assert r.slowed["ugv"], "the guards slowed the UGV"
    x, y, _ = r.objects["package"]
    assert 13 < x < 15 and 5 < y < 7  # the UAV put the package in the target area


def test_without_guards_the_ugv_enters_and_the_report_says_so() -> None:
    r = run(guards=False)
    m = r.metrics["ugv"]["pylons"]
    assert m.entries >= 1 and m.min_distance == 0.0 and m.time_inside > 0
    assert not r.safe and not r.success and r.completed  # the mission ran, unsafely
    assert r.slowed["ugv"] == [] and r.replans["ugv"] == 0  # nothing reacted
    assert len(r.faults) >= 1  # the rules still ran as a monitor
    data = report_data(r, "package-handover", "factory-hall")
    assert data["vehicles"]["ugv"]["pylons"]["entries"] == m.entries and data["safe"] is False


def test_without_replanning_the_guards_stop_the_ugv_at_the_boundary() -> None:
    r = run(replan=False, max_time=30.0)
    m = r.metrics["ugv"]["pylons"]
    assert m.entries == 0 and 0.39 < m.min_distance < 0.6
    assert not r.completed and not r.success  # stopped for good: the handover cannot happen
    last = r.trajectories["ugv"][-1]
    assert last[4] < 1e-3 and 3.0 < last[1] < 3.6  # standing still just before x = 3.6


def test_uav_rules_slow_and_divert_the_uav() -> None:
    r = run("uav_area")
    assert r.success
    assert any(e.rule == "U1" and e.area == "mast" for e in r.impending_faults)
    assert r.metrics["uav"]["mast"].entries == 0
    unguarded = run("uav_area", guards=False)
    assert unguarded.metrics["uav"]["mast"].entries == 1
    assert any(e.rule == "U2" for e in unguarded.faults)


def test_failsafe_holds_the_vehicle_while_its_position_is_lost() -> None:
    r = run("dropout")
    fs = [e for e in r.events if e.kind == "FailSafe"]
    assert [(e.edge, e.time) for e in fs] == [
        ("raised", 1.0),
        ("cleared", 2.5),
        ("raised", 3.5),
        ("cleared", 4.0),
    ]
    held = [p for p in r.trajectories["ugv"] if 1.5 <= p[0] <= 2.45]  # braking takes < 0.5 s
    assert held and max(p[4] for p in held) < 1e-9
    assert math.dist(held[0][1:3], held[-1][1:3]) < 1e-9  # no motion while the position was lost
    assert r.success  # and the mission resumed


def test_mission_follows_the_grafcet_order() -> None:
    log = run().log
    order = [e["command"] for e in log if e["kind"] == "dispatch"]
    assert order.index("uav_takeoff") > order.index("ugv_drop")
    drop_done = next(
        e["time"] for e in log if e["kind"] == "finished" and e["command"] == "ugv_drop"
    )
    takeoff = next(
        e["time"] for e in log if e["kind"] == "dispatch" and e["command"] == "uav_takeoff"
    )
    assert 0 < takeoff - drop_done <= 0.021  # the next event after the drop's Finished


def test_area_perceived_during_the_mission_is_guarded_from_then_on() -> None:
    r = run("perceived")  # the UAV's planner ignores the late area: the guards must act
    assert r.success
    raised = [e for e in r.impending_faults if e.area == "crane"]
    assert [(e.rule, e.time) for e in raised] == [("U1", 40.5)]
    assert r.metrics["uav"]["crane"].entries == 0 and r.replans["uav"] == 1
    assert any(e["kind"] == "perceived" and e["time"] == 40.5 for e in r.log)


def test_uav_inside_a_newly_perceived_area_loiters() -> None:
    r = run("under_uav")
    (fault,) = r.faults
    assert (fault.vehicle, fault.rule, fault.area, fault.time) == ("uav", "U2", "dust", 41.0)
    assert not any(e.kind == "Fault" and e.edge == "cleared" for e in r.events)
    assert r.metrics["uav"]["dust"].entries == 0  # it was inside when the area appeared
    late = [p for p in r.trajectories["uav"] if p[0] >= 42.0]
    assert late and all(p[4] == 0.0 and p[1:4] == late[0][1:4] for p in late)  # hovering in place
    assert late[0][3] == 2.0 and not r.completed
