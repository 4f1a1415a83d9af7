"""Outputs whose assignment condition reads inputs: the model takes them, readers are refused.

IEC 60848: a continuous action with an assignment condition sets its output while
the step is active and the condition holds, so such an output follows the current
event's inputs. The model accepts inputs in the condition (no edge); every reader
of the output inside the model is refused by validation; the reference semantics
gives the output a value only with the event's inputs (docs/semantics.md).
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from grafcet2smv.errors import ModelError
from grafcet2smv.grafcet import semantics as sem
from grafcet2smv.grafcet.expr import TRUE, And, Cmp, IntConst, IntVar, Not, Prev, Rising, Var
from grafcet2smv.grafcet.io import grafcet_from_json, grafcet_to_json
from grafcet2smv.grafcet.model import (
    ContinuousAction,
    Grafcet,
    IntRange,
    Step,
    StoredAction,
    Transition,
    VarDecl,
    VarKind,
)
from grafcet2smv.grafcet.outputs import input_outputs, refusal
from grafcet2smv.grafcet.validate import ensure_valid, validate


def model(*extra: ContinuousAction | StoredAction, rec: object = None) -> Grafcet:
    """Return 1 -b-> 2 -c-> 1; at step 2: o := a·¬v (reads input a), p := v, q unconditional."""
    return Grafcet(
        "cond",
        (Step("1", True), Step("2")),
        (
            Transition("t1", ("1",), ("2",), Var("b") if rec is None else rec),  # type: ignore[arg-type]
            Transition("t2", ("2",), ("1",), Var("c")),
        ),
        (
            VarDecl("a", VarKind.INPUT),
            VarDecl("b", VarKind.INPUT),
            VarDecl("c", VarKind.INPUT),
            VarDecl("x", VarKind.INPUT, IntRange(0, 3)),
            VarDecl("v", VarKind.INTERNAL),
            VarDecl("o", VarKind.OUTPUT),
            VarDecl("p", VarKind.OUTPUT),
            VarDecl("q", VarKind.OUTPUT),
        ),
        (
            ContinuousAction("2", "o", And((Var("a"), Not(Var("v"))))),
            ContinuousAction("2", "p", Var("v")),
            ContinuousAction("2", "q", TRUE),
            StoredAction("2", "v", Var("c"), "activation"),
            *extra,
        ),
    )


def codes(g: Grafcet) -> list[tuple[str, str]]:
    return [(p.code, p.message) for p in validate(g)]


def test_a_condition_may_read_inputs_boolean_and_integer() -> None:
    g = model(ContinuousAction("1", "o", Cmp(">", IntVar("x"), IntConst(1))))
    assert codes(g) == []
    assert input_outputs(g) == {"o": ("a", "x")}  # declaration order; p and q read no input
    # the JSON form keeps the condition
    assert grafcet_from_json(grafcet_to_json(g), "m.grafcet.json") == g


@pytest.mark.parametrize("edge", [Rising("a"), Prev("a")], ids=["rise", "prev"])
def test_a_condition_reads_no_edge(edge: Rising | Prev) -> None:
    g = model(ContinuousAction("1", "q", edge))
    assert [c for c, _ in codes(g)] == ["continuous-edge"]


# every reader a model can have: a receptivity, a stored action's value and condition,
# another continuous action's condition; each is refused naming the output
READERS = {
    "receptivity": lambda: model(rec=And((Var("b"), Var("o")))),
    "stored value": lambda: model(StoredAction("1", "v", Var("o"), "activation")),
    "stored condition": lambda: model(
        StoredAction("1", "v", TRUE, "deactivation", condition=Var("o"))
    ),
    "event condition": lambda: model(
        StoredAction("1", "v", TRUE, "event", condition=And((Rising("b"), Var("o"))))
    ),
    "continuous condition": lambda: model(ContinuousAction("1", "q", Var("o"))),
}


@pytest.mark.parametrize("reader", list(READERS))
def test_every_reader_inside_the_model_is_refused(reader: str) -> None:
    g = READERS[reader]()
    assert ("wrong-kind", "output 'o' cannot be read here (allowed: input, internal)") in codes(g)
    with pytest.raises(ModelError, match="output 'o' cannot be read here"):
        ensure_valid(g)


def test_the_refusal_names_the_output_and_its_inputs() -> None:
    g = model(ContinuousAction("1", "o", Var("b")))
    why = refusal(g, [And((Var("p"), Not(Var("o"))))])
    assert "output 'o'" in why and "inputs 'a', 'b'" in why and "spec §3" in why
    assert refusal(g, [Var("p"), Var("q"), Var("v")]) == ""  # outputs of the state: fine
    plain = model()
    assert refusal(replace(plain, actions=plain.actions[1:]), [Var("o")]) == ""  # o reads none


def test_the_reference_gives_the_output_a_value_only_with_the_events_inputs() -> None:
    g = model()
    s0 = sem.initial_situation(g)
    st, out = sem.successor(g, sem.State(s0), {"a": True, "b": True, "c": False, "x": 0})
    assert out is not None and st.situation.active == {"2"}
    sit = st.situation
    # without the inputs, o has no value: it is absent, not false
    assert sem.outputs(g, sit) == {"p": False, "q": True}
    assert "o" not in sem.atoms(g, st) and sem.atoms(g, st)["q"] is True
    # with them, it follows its condition a·¬v (v is 0: stored c = 0 at the activation)
    assert sem.outputs(g, sit, {"a": True, "b": True, "c": False, "x": 0})["o"] is True
    assert sem.outputs(g, sit, {"a": False, "b": True, "c": False, "x": 0})["o"] is False
    # an inactive step sets nothing, whatever the inputs
    assert sem.outputs(g, s0, {"a": True, "b": False, "c": False, "x": 0})["o"] is False
