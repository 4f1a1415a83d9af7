"""The timepoint listing: what each line means, and how a plan is written back."""

from __future__ import annotations

import pytest

from grafcet2smv.errors import PlanSyntaxError
from grafcet2smv.plan.load import parse_plan_listing
from grafcet2smv.plan.model import Plan
from grafcet2smv.plan.text import parse_listing, schedule, to_listing

PAPER = """\
0: start ugv
1: driveTo ugv pos_x=2.0 pos_y=3.0 vel=1.0
   takeOff uav after=ugv_1_driveTo
2: land uav   # a comment
"""


def test_the_papers_listing():
    data, positions = parse_listing(PAPER)
    assert data["vehicles"] == [{"id": "ugv", "type": "UGV"}, {"id": "uav", "type": "UAV"}]
    ugv, uav = data["missions"]
    assert ugv["commands"] == [
        {"id": "ugv_0_start", "command": "start"},
        {
            "id": "ugv_1_driveTo",
            "command": "driveTo",
            "params": {"pos_x": 2.0, "pos_y": 3.0, "vel": 1.0},
        },
    ]
    assert uav["commands"] == [
        {"id": "uav_1_takeOff", "command": "takeOff", "conditions": ["ugv_1_driveTo"]},
        {"id": "uav_2_land", "command": "land"},
    ]
    assert positions[("missions", 1, "commands", 0, "conditions", 0)] == (3, 16)


def test_values_numbers_booleans_words_and_strings():
    data, _ = parse_listing(
        'vehicle r UGV\n0: grab r a=1 b=1.5 c=true d=box e="two words" f="1" g=-2e3\n'
    )
    assert data["missions"][0]["commands"][0]["params"] == {
        "a": 1,
        "b": 1.5,
        "c": True,
        "d": "box",
        "e": "two words",
        "f": "1",
        "g": -2000.0,
    }


def test_quoted_parameter_names():
    data, _ = parse_listing('vehicle r UGV\n0: grab r "id"=7 "after"=x "a b"=1 id=g1\n')
    cmd = data["missions"][0]["commands"][0]
    assert cmd["id"] == "g1" and cmd["params"] == {"id": 7, "after": "x", "a b": 1}
    assert "conditions" not in cmd


def test_header_lines():
    text = (
        'plan "my plan"\nsafety_distance 1.5\nvehicle "rover 1" UGV\n'
        'area zone 0,0 1,0 1,1\n0: start "rover 1"\n'
    )
    plan = parse_plan_listing(text).plan
    assert plan.name == "my plan" and plan.safety_distance == 1.5
    assert plan.vehicles[0].id == "rover 1" and plan.areas[0].polygon == ((0, 0), (1, 0), (1, 1))


def test_parameter_given_twice():
    with pytest.raises(PlanSyntaxError) as info:
        parse_listing("vehicle r UGV\n0: grab r a=1 a=2\n")
    assert (info.value.line, info.value.column, info.value.message) == (
        2,
        15,
        "parameter 'a' given twice",
    )


def test_schedule_is_the_earliest_start():
    plan = parse_plan_listing(PAPER).plan
    assert schedule(plan) == {
        "ugv_0_start": 0,
        "ugv_1_driveTo": 1,
        "uav_1_takeOff": 2,
        "uav_2_land": 3,
    }


def test_writing_quotes_what_bare_words_would_misread():
    plan = Plan.model_validate(
        {
            "vehicles": [{"id": "ugv", "type": "UGV"}],
            "missions": [
                {
                    "vehicle": "ugv",
                    "commands": [
                        {
                            "id": "a b",
                            "command": "wait",
                            "params": {"n": "NaN", "t": "true", "x": "1.5", "#": "=", "id": 1},
                        }
                    ],
                }
            ],
        }
    )
    listing = to_listing(plan)
    assert listing == (
        'vehicle ugv UGV\n0: wait ugv id="a b" n="NaN" t="true" x="1.5" "#"="=" "id"=1\n'
    )
    assert parse_plan_listing(listing).plan == plan


def test_cycle_of_conditions_still_writes_in_mission_order():
    plan = Plan.model_validate(
        {
            "vehicles": [{"id": "a", "type": "UGV"}, {"id": "b", "type": "UGV"}],
            "missions": [
                {
                    "vehicle": "a",
                    "commands": [{"id": "a1", "command": "wait", "conditions": ["b1"]}],
                },
                {
                    "vehicle": "b",
                    "commands": [{"id": "b1", "command": "wait", "conditions": ["a1"]}],
                },
            ],
        }
    )
    assert parse_plan_listing(to_listing(plan)).plan == plan
