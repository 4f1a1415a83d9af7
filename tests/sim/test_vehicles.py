"""Tests of the kinematic vehicles: reaching goals, the guards' latched speed, hold and loiter."""

from __future__ import annotations

import math

from grafcet2smv.sim.scenario import VehicleSetup
from grafcet2smv.sim.vehicles import Vehicle


def _drive(v: Vehicle, seconds: float, dt: float = 0.02) -> None:
    for _ in range(round(seconds / dt)):
        v.step(dt)


def test_ugv_reaches_its_goal_and_stops() -> None:
    v = Vehicle.create("ugv", "UGV", VehicleSetup(id="ugv", heading=math.pi), {}, 0.4)
    v.go_to((3.0, 4.0), 1.0)
    _drive(v, 10)
    assert v.arrived and (v.x, v.y) == (3.0, 4.0)


def test_guard_speed_latches_until_a_new_command() -> None:
    v = Vehicle.create("ugv", "UGV", VehicleSetup(id="ugv"), {}, 0.4)
    v.go_to((20.0, 0.0), 1.0)
    _drive(v, 2)
    v.set_guard_speed(0.5)
    v.set_guard_speed(0.8)  # a higher setpoint never raises the latch
    _drive(v, 1)
    assert abs(v.speed - 0.5) < 1e-9
    v.go_to((30.0, 0.0), 1.0)
    _drive(v, 1)
    assert v.speed > 0.9


def test_hold_and_loiter_keep_a_uav_in_place() -> None:
    v = Vehicle.create("uav", "UAV", VehicleSetup(id="uav"), {}, 0.4)
    v.goal_z = 2.0
    _drive(v, 3)
    v.go_to((10.0, 0.0), 2.0, 2.0)
    _drive(v, 2)
    v.loiter = True
    _drive(v, 2)
    x = v.x
    _drive(v, 1)
    assert v.speed == 0.0 and v.x == x and v.z == 2.0
