"""Tests of the mission interpreter against the reference semantics."""

from __future__ import annotations

from grafcet2smv.grafcet.semantics import event, initial_situation
from grafcet2smv.sim.mission import MissionRunner
from tests.sim.helpers import handover


def test_first_event_dispatches_the_first_commands_only() -> None:
    m = MissionRunner(handover())
    assert m.step() == ["ugv_start"]  # the UAV's takeOff waits for ugv_drop
    assert m.step() == []


def test_takeoff_waits_for_the_drop_and_matches_semantics() -> None:
    pg = handover()
    m = MissionRunner(pg)
    ugv = [c.id for c in pg.plan.missions[0].commands]
    m.step()
    ref = event(pg.grafcet, initial_situation(pg.grafcet), m.previous or {}).situation
    for cid in ugv[:5]:  # start .. drop
        m.finish(cid)
        new = m.step()
        ref = event(pg.grafcet, ref, m.inputs, None).situation
        assert m.situation == ref
        if cid == "ugv_drop":
            assert set(new) == {"ugv_home", "uav_takeoff"}
        else:
            assert "uav_takeoff" not in new
    assert not m.ended("ugv") and not m.all_ended


def test_missions_end_after_their_last_command() -> None:
    pg = handover()
    m = MissionRunner(pg)
    m.step()
    for c in pg.plan.commands:
        m.finish(c)
        m.step()
    assert m.all_ended and m.error is None
