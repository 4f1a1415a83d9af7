"""The reference semantics (grafcet/semantics.py) on the handover GRAFCET and small hand-built ones.

Spec §2: one external event fires every firable transition at once and repeats
with the same inputs until stable; stored actions are evaluated on the values
before the firing; a conflict or a cycle of the transient evolution is an error.
"""

from __future__ import annotations

from itertools import product
from pathlib import Path

import pytest

from grafcet2smv.grafcet.expr import TRUE, Const, Not, StepVar, Var
from grafcet2smv.grafcet.model import Grafcet, Step, StoredAction, Transition, VarDecl, VarKind
from grafcet2smv.grafcet.semantics import (
    CONFLICT,
    UNSTABLE,
    Situation,
    State,
    atoms,
    event,
    initial_situation,
    outputs,
    successor,
)
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def pg() -> PlanGrafcet:
    return plan_to_grafcet(load_plan(EXAMPLES / "package_handover.json").plan)


def _inputs(g: Grafcet, true: set[str] | None = None) -> dict[str, bool]:
    return {v.name: (true is None or v.name in true) for v in g.inputs}


def test_initial_situation(pg):
    sit = initial_situation(pg.grafcet)
    assert sit == Situation(frozenset({"10", "20"}), (("ugv_dropDone", False),))
    assert not any(outputs(pg.grafcet, sit).values())  # initial steps carry no action


def test_all_inputs_true_run_both_missions_to_the_end_in_one_event(pg):
    g = pg.grafcet
    out = event(g, initial_situation(g), _inputs(g))
    assert out.error is None
    assert out.situation == Situation(frozenset(), (("ugv_dropDone", True),))
    fired = [f.transitions for f in out.firings]
    assert fired[:6] == [("t10",), ("t11",), ("t12",), ("t13",), ("t14",), ("t15",)]
    assert fired[6] == ("t16", "t20")  # the uav starts in the firing right after the drop ends
    assert fired[7] == ("t17", "t21")
    assert [f.transitions for f in out.firings[8:]] == [(f"t2{k}",) for k in range(2, 8)]
    assert out.firings[5].assignments == (("ugv_dropDone", True),)
    state, _ = successor(g, State(initial_situation(g)), _inputs(g))
    a = atoms(g, state)
    assert not any(v for k, v in a.items() if k.startswith("X"))  # a passed step is never active
    assert a["ugv_dropDone"] is True and a["error"] is False


def test_no_input_moves_only_past_the_initial_step(pg):
    g = pg.grafcet
    out = event(g, initial_situation(g), _inputs(g, set()))
    assert out.situation.active == {"11", "20"}
    assert outputs(g, out.situation)["ugv_startCmd"] is True


def _class_vectors(pg: PlanGrafcet, sit: Situation) -> list[dict[str, bool]]:
    """Return input vectors covering every outcome from ``sit``.

    An event reads a mission's Finished inputs from its active command on, and
    stops at the first false one: only the length of that run of trues matters
    (the rest are set both ways, to be safe).
    """
    tr = pg.trace
    per_mission = []
    for steps in tr.mission_steps.values():
        here = [s for s in steps if s in sit.active]
        cmds = [tr.steps[s].command for s in steps[1:]]
        start = tr.steps[here[0]].position if here else len(cmds)
        options = []
        for k in range(len(cmds) - start + 1):
            for rest in (False, True):
                vec = {}
                for j, c in enumerate(cmds):
                    name = tr.command_input[c]
                    if j < start:
                        vec[name] = rest
                    elif j < start + k:
                        vec[name] = True
                    elif j == start + k:
                        vec[name] = False
                    else:
                        vec[name] = rest
                options.append(vec)
        per_mission.append(options)
    return [{k: v for part in combo for k, v in part.items()} for combo in product(*per_mission)]


def test_takeoff_never_starts_before_the_drop_has_finished(pg):
    g, tr = pg.grafcet, pg.trace
    uav_started = set(tr.mission_steps["uav"][1:])
    ugv_before_drop_end = {"10", "11", "12", "13", "14", "15"}
    init = State(initial_situation(g))
    seen = {init}
    todo = [init]
    while todo:
        state = todo.pop()
        for vec in _class_vectors(pg, state.situation):
            nxt, out = successor(g, state, vec)
            assert out is not None and out.error is None
            before = state.situation.active
            for f in out.firings:  # also within the transient evolution
                if "t20" in f.transitions:
                    assert not (before & ugv_before_drop_end), (state, vec)
                before = f.after.active
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    for state in seen:
        active = state.situation.active
        if active & uav_started or not active & set(tr.mission_steps["uav"]):
            assert not active & ugv_before_drop_end
            assert state.situation.env["ugv_dropDone"] is True
    # initial; ugv in 11..15 with the uav waiting in 20; ugv in 16, 17 or done with the uav
    # past 20 (in 21..27 or done): step 20 is left in the very event that sets ugv_dropDone
    assert len(seen) == 1 + 5 + 3 * 8
    assert not any("20" in s.situation.active and s.situation.env["ugv_dropDone"] for s in seen)


def test_condition_variable_set_on_deactivation_only(pg):
    g = pg.grafcet
    sit = event(
        g,
        initial_situation(g),
        _inputs(
            g,
            {
                f"{c}Finished"
                for c in ("ugv_start", "ugv_to_package", "ugv_grab", "ugv_to_handover")
            },
        ),
    ).situation
    assert (
        sit.active == {"15", "20"} and sit.env["ugv_dropDone"] is False
    )  # step 15 active: not yet
    out = event(g, sit, _inputs(g, {"ugv_dropFinished"}))
    assert out.situation.active == {"16", "21"} and out.situation.env["ugv_dropDone"] is True


def _two_steps(actions: tuple[StoredAction, ...], variables: tuple[VarDecl, ...]) -> Grafcet:
    return Grafcet(
        "timing",
        (Step("A", initial=True), Step("B")),
        (Transition("t1", ("A",), ("B",), Var("go")),),
        (VarDecl("go", VarKind.INPUT), *variables),
        actions,
    )


def test_stored_actions_read_the_values_before_the_firing():
    g = _two_steps(
        (
            StoredAction("A", "left", StepVar("A"), "deactivation"),
            StoredAction("B", "entered", StepVar("B"), "activation"),
            StoredAction("B", "flip", Not(Var("flip")), "activation"),
        ),
        (
            VarDecl("left", VarKind.INTERNAL),
            VarDecl("entered", VarKind.INTERNAL),
            VarDecl("flip", VarKind.INTERNAL),
        ),
    )
    out = event(g, initial_situation(g), {"go": True})
    env = out.situation.env
    assert out.situation.active == {"B"}
    assert env["left"] is True  # X_A was still true
    assert env["entered"] is False  # X_B was still false
    assert env["flip"] is True  # not of the value before
    assert event(g, initial_situation(g), {"go": False}).situation == initial_situation(g)


def test_conflict_of_stored_actions_is_an_error_sink():
    g = Grafcet(
        "conflict",
        (Step("A", initial=True), Step("B", initial=True), Step("C"), Step("D")),
        (Transition("ta", ("A",), ("C",), Var("i")), Transition("tb", ("B",), ("D",), Var("i"))),
        (VarDecl("i", VarKind.INPUT), VarDecl("v", VarKind.INTERNAL)),
        (
            StoredAction("A", "v", Const(True), "deactivation"),
            StoredAction("B", "v", Const(False), "deactivation"),
        ),
    )
    start = State(initial_situation(g))
    out = event(g, start.situation, {"i": True})
    assert out.error == CONFLICT and "v" in out.detail
    assert out.situation == start.situation  # the situation the event started from
    err, _ = successor(g, start, {"i": True})
    assert atoms(g, err)["conflict"] and atoms(g, err)["error"] and not atoms(g, err)["unstable"]
    assert successor(g, err, {"i": False})[0] == err  # a sink
    calm, _ = successor(g, start, {"i": False})
    assert calm.error is None


def test_transient_cycle_is_an_instability():
    g = Grafcet(
        "unstable",
        (Step("A", initial=True), Step("B")),
        (Transition("t1", ("A",), ("B",), Var("i")), Transition("t2", ("B",), ("A",), Var("i"))),
        (VarDecl("i", VarKind.INPUT),),
    )
    out = event(g, initial_situation(g), {"i": True})
    assert out.error == UNSTABLE and "cycles" in out.detail
    assert [f.transitions for f in out.firings] == [("t1",), ("t2",)]
    err, _ = successor(g, State(initial_situation(g)), {"i": True})
    assert atoms(g, err)["unstable"] and not atoms(g, err)["conflict"]
    assert event(g, initial_situation(g), {"i": False}).error is None


def test_a_step_deactivated_and_activated_at_once_stays_active_without_actions():
    g = Grafcet(
        "self",
        (Step("A", initial=True),),
        (Transition("t", ("A",), ("A",), Var("i")),),
        (VarDecl("i", VarKind.INPUT), VarDecl("n", VarKind.INTERNAL)),
        (StoredAction("A", "n", TRUE, "deactivation"),),
    )
    out = event(g, initial_situation(g), {"i": True})
    # t fires forever from {A}: the transient evolution revisits {A} at once
    assert out.error == UNSTABLE
    assert out.firings[0].deactivated == () and out.firings[0].activated == ()
    assert out.firings[0].assignments == ()
