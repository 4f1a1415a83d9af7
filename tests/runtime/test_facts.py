"""Tests of the impending-position prediction and the per-tick facts."""

from __future__ import annotations

import math

import pytest

from grafcet2smv.runtime.facts import AreaShape, FactBuilder, VehicleState, impending_position
from tests.runtime.helpers import SQUARE


def test_prediction_follows_the_known_waypoints() -> None:
    st = VehicleState("v", "UGV", (0.0, 0.0, 0.0), 0.0, 1.0, 0.0, ((1.0, 0.0), (1.0, 5.0)))
    assert impending_position(st, 2.0) == pytest.approx((1.0, 1.0))  # 1 m to the corner, 1 m up


def test_prediction_stops_at_the_last_waypoint() -> None:
    st = VehicleState("v", "UGV", (0.0, 0.0, 0.0), 0.0, 3.0, 0.0, ((1.0, 0.0),))
    assert impending_position(st, 2.0) == pytest.approx((1.0, 0.0))


def test_dead_reckoning_without_a_waypoint() -> None:
    st = VehicleState("v", "UAV", (1.0, 1.0, 2.0), math.pi / 2, 0.5, 0.0)
    assert impending_position(st, 4.0) == pytest.approx((1.0, 3.0))


def test_facts_of_a_tick() -> None:
    fb = FactBuilder([AreaShape("pylons", SQUARE)], horizon=2.0)
    kb = fb.build([VehicleState("ugv", "UGV", (3.0, 3.0, 0.0), 0.0, 1.0, 0.0, ((8.0, 3.0),))])
    assert kb.classes["UGV"] == {"ugv"} and kb.classes["RestrictedArea"] == {"pylons"}
    assert kb.objects["hasImpendingPosition"]["ugv"] == ["ugv.impending"]
    assert kb.data["Velocity"]["ugv"] == [1.0]
    assert (kb.geometry["ugv.impending"].x, kb.geometry["ugv.impending"].y) == (5.0, 3.0)
    again = fb.build([])
    assert "UGV" not in again.classes or not again.classes["UGV"]  # facts are rebuilt each tick
