"""The plan -> GRAFCET transformation, pinned step by step against spec §4 on the handover plan."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grafcet2smv.grafcet.expr import TRUE, And, Const, Var
from grafcet2smv.grafcet.model import ContinuousAction, StoredAction, VarKind
from grafcet2smv.grafcet.validate import validate
from grafcet2smv.plan.load import load_plan
from grafcet2smv.plan.model import Plan
from grafcet2smv.transform.plan_to_grafcet import describe, plan_to_grafcet

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

UGV = [
    "ugv_start",
    "ugv_to_package",
    "ugv_grab",
    "ugv_to_handover",
    "ugv_drop",
    "ugv_home",
    "ugv_stop",
]
UAV = [
    "uav_takeoff",
    "uav_to_handover",
    "uav_grab",
    "uav_to_target",
    "uav_drop",
    "uav_home",
    "uav_land",
]


@pytest.fixture(scope="module")
def pg():
    return plan_to_grafcet(load_plan(EXAMPLES / "package_handover.json").plan)


def test_one_initial_step_per_mission_without_action(pg):
    g = pg.grafcet
    assert g.initial_steps == {"10", "20"}
    assert g.actions_of("10") == () and g.actions_of("20") == ()
    assert pg.trace.steps["10"].command is None and pg.trace.steps["10"].position == 0
    assert pg.trace.steps["20"].vehicle == "uav"


def test_one_step_per_command_in_mission_order_with_its_continuous_action(pg):
    g, tr, plan = pg.grafcet, pg.trace, pg.plan
    assert [s.name for s in g.steps] == [f"1{k}" for k in range(8)] + [f"2{k}" for k in range(8)]
    for mission, ids in ((1, UGV), (2, UAV)):
        for k, cid in enumerate(ids, start=1):
            step = f"{mission}{k}"
            assert tr.command_step[cid] == step
            assert not g.step_by_name[step].initial
            (cont,) = [a for a in g.actions_of(step) if isinstance(a, ContinuousAction)]
            assert cont == ContinuousAction(
                step, f"{cid}Cmd", TRUE, label=describe(plan.commands[cid])
            )
    assert g.actions_of("12")[0].label == "driveTo(pos_x=2.0, pos_y=3.0, vel=1.0)"
    assert g.actions_of("11")[0].label == "start"
    assert g.actions_of("13")[0].label == "grab(object=package)"


def test_receptivities(pg):
    g = pg.grafcet
    t = g.transition_by_name
    assert [x.name for x in g.transitions] == [f"t1{k}" for k in range(8)] + [
        f"t2{k}" for k in range(8)
    ]
    assert (
        t["t10"].receptivity == Const(True) and t["t10"].pre == ("10",) and t["t10"].post == ("11",)
    )
    # the first uav command waits for ugv_drop: its condition is on the transition from 20
    assert t["t20"].receptivity == Var("ugv_dropDone") and t["t20"].post == ("21",)
    for mission, ids in ((1, UGV), (2, UAV)):
        for k, cid in enumerate(ids, start=1):
            tr = t[f"t{mission}{k}"]
            assert tr.receptivity == Var(f"{cid}Finished")
            assert tr.pre == (f"{mission}{k}",)
            assert tr.post == ((f"{mission}{k + 1}",) if k < len(ids) else ())
    assert t["t17"].post == () and t["t27"].post == ()  # final transitions


def test_condition_on_a_later_command_is_a_conjunct_upstream_of_its_step():
    pg = plan_to_grafcet(load_plan(EXAMPLES / "three_vehicles.json").plan)
    t = pg.grafcet.transition_by_name
    # usv_grab is the 3rd usv command (step 23): the transition after usv_to_pier (t22)
    assert pg.trace.command_step["usv_grab"] == "23"
    assert t["t22"].receptivity == And((Var("usv_to_pierFinished"), Var("ugv_dropDone")))
    assert t["t22"].post == ("23",)
    assert t["t30"].receptivity == Var("usv_dropDone")
    assert t["t32"].receptivity == And((Var("uav_loiterFinished"), Var("usv_returnDone")))
    assert pg.trace.transitions["t22"].conditions == ("ugv_drop",)
    assert validate(pg.grafcet) == []


def test_several_conditions_in_plan_order():
    plan = Plan.model_validate(
        {
            "vehicles": [{"id": "a", "type": "UGV"}, {"id": "b", "type": "UAV"}],
            "missions": [
                {
                    "vehicle": "a",
                    "commands": [{"id": "a1", "command": "start"}, {"id": "a2", "command": "stop"}],
                },
                {
                    "vehicle": "b",
                    "commands": [
                        {"id": "b1", "command": "takeOff"},
                        {"id": "b2", "command": "land", "conditions": ["a2", "a1"]},
                    ],
                },
            ],
        }
    )
    pg = plan_to_grafcet(plan)
    t = pg.grafcet.transition_by_name
    assert t["t21"].receptivity == And((Var("b1Finished"), Var("a2Done"), Var("a1Done")))
    assert [v.name for v in pg.grafcet.internals] == ["a1Done", "a2Done"]  # in command order
    assert pg.trace.waits == {"b2": ("a2", "a1")}


def test_stored_action_on_deactivation_of_the_awaited_step(pg):
    g = pg.grafcet
    assert g.stored_actions == (
        StoredAction("15", "ugv_dropDone", Const(True), "deactivation", label="ugv_dropDone := 1"),
    )
    assert pg.trace.command_step["ugv_drop"] == "15"


def test_variable_kinds(pg):
    g = pg.grafcet
    assert [v.name for v in g.inputs] == [f"{c}Finished" for c in UGV + UAV]
    assert [v.name for v in g.outputs] == [f"{c}Cmd" for c in UGV + UAV]
    assert [(v.name, v.kind, v.type, v.init) for v in g.internals] == [
        ("ugv_dropDone", VarKind.INTERNAL, "bool", False)
    ]
    assert len(g.variables) == 14 + 14 + 1


def test_trace_map_both_directions(pg):
    tr, g = pg.trace, pg.grafcet
    for cid in UGV + UAV:
        step = tr.command_step[cid]
        assert tr.steps[step].command == cid
        assert tr.variables[tr.command_input[cid]].role == "finished"
        assert tr.variables[tr.command_input[cid]].command == cid
        assert tr.variables[tr.command_output[cid]].role == "command"
        assert g.variable_by_name[tr.command_input[cid]].kind == VarKind.INPUT
    for step, origin in tr.steps.items():
        if origin.command is not None:
            assert tr.command_step[origin.command] == step
        assert step in tr.mission_steps[origin.vehicle]
        assert tr.mission_steps[origin.vehicle][origin.position] == step
    assert tr.condition_var == {"ugv_drop": "ugv_dropDone"}
    cond = tr.variables["ugv_dropDone"]
    assert (cond.role, cond.command, cond.waiters) == ("condition", "ugv_drop", ("uav_takeoff",))
    assert tr.mission_steps == {
        "ugv": tuple(f"1{k}" for k in range(8)),
        "uav": tuple(f"2{k}" for k in range(8)),
    }
    assert tr.final_transition == {"ugv": "t17", "uav": "t27"}
    o = tr.transitions["t20"]
    assert (o.vehicle, o.after, o.before, o.conditions) == (
        "uav",
        None,
        "uav_takeoff",
        ("ugv_drop",),
    )
    o = tr.transitions["t17"]
    assert (o.after, o.before) == ("ugv_stop", None)
    assert tr.waits == {"uav_takeoff": ("ugv_drop",)}
    assert tr.step_label("15") == "ugv: ugv_drop" and tr.step_label("20") == "uav: initial"
    assert set(tr.steps) == {s.name for s in g.steps}
    assert set(tr.transitions) == {t.name for t in g.transitions}
    assert set(tr.variables) == {v.name for v in g.variables}


def _chain(n: int, vehicle: str) -> dict:
    return {
        "vehicle": vehicle,
        "commands": [{"id": f"{vehicle}_{k}", "command": "wait"} for k in range(n)],
    }


@pytest.mark.parametrize(
    ("lengths", "first", "last"),
    [
        ((9, 3), ["10", "11", "19"], ["20", "23"]),
        ((10, 3), ["100", "101", "110"], ["200", "203"]),
        ((22, 1), ["100", "101", "122"], ["200", "201"]),
        ((3, 100), ["1000", "1003"], ["2000", "2100"]),
    ],
)
def test_step_numbers_are_padded_to_one_width(lengths, first, last):
    plan = Plan.model_validate(
        {
            "vehicles": [{"id": "a", "type": "UGV"}, {"id": "b", "type": "UGV"}],
            "missions": [_chain(lengths[0], "a"), _chain(lengths[1], "b")],
        }
    )
    g = plan_to_grafcet(plan).grafcet
    names = [s.name for s in g.steps]
    assert all(x in names for x in first + last)
    assert len({len(n) for n in names}) == 1
    assert validate(g) == []


def test_ten_missions_give_distinct_step_numbers():
    vehicles = [{"id": f"v{i}", "type": "UGV"} for i in range(12)]
    plan = Plan.model_validate(
        {"vehicles": vehicles, "missions": [_chain(1 + (i % 3), f"v{i}") for i in range(12)]}
    )
    g = plan_to_grafcet(plan).grafcet
    assert validate(g) == []
    assert "100" in {s.name for s in g.steps} and "10" in {
        s.name for s in g.steps
    }  # mission 10, mission 1


@pytest.mark.parametrize(
    "path",
    [p for p in sorted(EXAMPLES.glob("*.json")) if not p.name.endswith(".grafcet.json")],
    ids=lambda p: p.stem,
)
def test_examples_validate(path):
    assert validate(plan_to_grafcet(load_plan(path).plan).grafcet) == []


ids = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=6)


@st.composite
def plans(draw):
    n = draw(st.integers(1, 4))
    vids = draw(st.lists(ids, min_size=n, max_size=n, unique=True))
    lengths = [draw(st.integers(1, 12)) for _ in vids]
    cids = draw(st.lists(ids, min_size=sum(lengths), max_size=sum(lengths), unique=True))
    missions, k = [], 0
    for v, n_cmd in zip(vids, lengths, strict=True):
        cmds = []
        for _ in range(n_cmd):
            others = [c for c in cids if c != cids[k]]
            conds = (
                draw(st.lists(st.sampled_from(others), max_size=2, unique=True)) if others else []
            )
            cmds.append({"id": cids[k], "command": "wait", "conditions": conds})
            k += 1
        missions.append({"vehicle": v, "commands": cmds})
    return Plan.model_validate(
        {"vehicles": [{"id": v, "type": "UGV"} for v in vids], "missions": missions}
    )


@settings(max_examples=60, deadline=None)
@given(plans())
def test_any_plan_gives_a_valid_grafcet_of_the_spec_shape(plan):
    pg = plan_to_grafcet(plan)
    g, tr = pg.grafcet, pg.trace
    assert validate(g) == []
    assert len(g.steps) == len(plan.commands) + len(plan.missions)
    assert len(g.initial_steps) == len(plan.missions)
    assert len(g.inputs) == len(g.outputs) == len(plan.commands)
    awaited = {d for c in plan.commands.values() for d in c.conditions}
    assert {v.name for v in g.internals} == {f"{d}Done" for d in awaited}
    assert len(g.stored_actions) == len(awaited)
    for cid, cmd in plan.commands.items():
        step = tr.command_step[cid]
        (up,) = g.upstream(step)
        for d in cmd.conditions:
            assert Var(f"{d}Done") in (
                up.receptivity.args if isinstance(up.receptivity, And) else (up.receptivity,)
            )
    assert sum(1 for t in g.transitions if not t.post) == len(plan.missions)
