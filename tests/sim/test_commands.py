"""The simulator never replaces a bad parameter by a default (issue 10: vel 0 became 1.0)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from grafcet2smv.errors import ToolError
from grafcet2smv.plan.model import Command
from grafcet2smv.sim.commands import DEFAULT_SPEED, start_command


class _Recorder(SimpleNamespace):
    def go_to(self, goal, speed, z=None):
        self.went = (goal, speed, z)


@pytest.mark.parametrize("vel", [0, -1.0, "fast", True, float("nan")])
def test_a_bad_speed_that_bypassed_validation_fails_loudly(vel):
    # the plan layer refuses these (tests/verify/test_strict_inputs.py); model_construct
    # skips it, as a bug upstream would
    cmd = Command.model_construct(
        id="go", command="driveTo", params={"pos_x": 1.0, "pos_y": 2.0, "vel": vel}, conditions=()
    )
    veh = _Recorder()
    with pytest.raises(ToolError, match="parameter vel=.* reached the simulator unvalidated"):
        start_command(cmd, veh)
    assert not hasattr(veh, "went")


def test_a_given_speed_is_used_and_a_missing_one_is_the_documented_default():
    veh = _Recorder()
    start_command(
        Command(id="go", command="driveTo", params={"pos_x": 1, "pos_y": 2, "vel": 0.25}), veh
    )
    assert veh.went == ((1.0, 2.0), 0.25, None)
    start_command(Command(id="go", command="driveTo", params={"pos_x": 1, "pos_y": 2}), veh)
    assert veh.went == ((1.0, 2.0), DEFAULT_SPEED, None)
