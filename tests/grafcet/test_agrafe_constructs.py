"""The AGRAFE importer on small hand-made XMI documents: each construct's model, exactly."""

from __future__ import annotations

import itertools

import pytest

from grafcet2smv.errors import ModelError
from grafcet2smv.grafcet.agrafe import UNSUPPORTED, import_agrafe_bytes
from grafcet2smv.grafcet.expr import (
    FALSE,
    TRUE,
    And,
    Cmp,
    Falling,
    IntConst,
    IntVar,
    Rising,
    StepVar,
    Var,
    evaluate,
)
from grafcet2smv.grafcet.model import (
    ContinuousAction,
    ForcingOrder,
    IntRange,
    StoredAction,
    VarKind,
)
from tests.grafcet.agrafe_xmi import (
    arc,
    decl,
    document,
    ic,
    op,
    p,
    partial,
    step,
    sub,
    transition,
    true,
    var,
)


def load(text: str, ranges: dict[str, IntRange] | None = None, hier: bool = False):
    return import_agrafe_bytes(
        text.encode(), "m.grafcet", ranges, accept=UNSUPPORTED if hier else frozenset()
    )


def refused(text: str, *fragments: str, ranges: dict[str, IntRange] | None = None) -> ModelError:
    with pytest.raises(ModelError) as info:
        load(text, ranges, hier=True)
    for f in fragments:
        assert f in str(info.value), str(info.value)
    return info.value


def chain(*terms: str, steps: int = 2) -> str:
    """Return partial G1: steps 1..n in a chain, transition i from step i to i+1."""
    body = step(1, True) + "".join(step(i) for i in range(2, steps + 1))
    body += "".join(transition(i + 1, t) for i, t in enumerate(terms))
    for i in range(len(terms)):
        body += arc(p(0, "steps", i), p(0, "transitions", i))
        body += arc(p(0, "transitions", i), p(0, "steps", (i + 1) % steps))
    return body


def test_synchronizations_merge_into_pre_and_post_sets() -> None:
    body = (
        step(1, True)
        + step(2)
        + step(3)
        + step(4)
        + transition(1, true())
        + transition(2, true())
        + "    <synchronizations/>\n    <synchronizations/>\n"
        + arc(p(0, "steps", 0), p(0, "transitions", 0))
        + arc(p(0, "transitions", 0), p(0, "synchronizations", 0))
        + arc(p(0, "synchronizations", 0), p(0, "steps", 1))
        + arc(p(0, "synchronizations", 0), p(0, "steps", 2))
        + arc(p(0, "steps", 1), p(0, "synchronizations", 1))
        + arc(p(0, "steps", 2), p(0, "synchronizations", 1))
        + arc(p(0, "synchronizations", 1), p(0, "transitions", 1))
        + arc(p(0, "transitions", 1), p(0, "steps", 3))
    )
    g = load(document("", partial(body))).grafcet
    assert [(t.name, t.pre, t.post, t.receptivity) for t in g.transitions] == [
        ("G1_T1", ("G1_S1",), ("G1_S2", "G1_S3"), TRUE),
        ("G1_T2", ("G1_S2", "G1_S3"), ("G1_S4",), TRUE),
    ]
    assert [s.name for s in g.steps] == ["G1_S1", "G1_S2", "G1_S3", "G1_S4"]
    assert g.initial_steps == {"G1_S1"}
    assert [(pt.name, pt.steps, pt.enclosing) for pt in g.partials] == [
        ("G1", ("G1_S1", "G1_S2", "G1_S3", "G1_S4"), None)
    ]


def test_a_synchronization_between_steps_is_refused() -> None:
    body = step(1, True) + step(2) + "    <synchronizations/>\n"
    body += arc(p(0, "steps", 0), p(0, "synchronizations", 0))
    body += arc(p(0, "synchronizations", 0), p(0, "steps", 1))
    err = refused(document("", partial(body)), "links steps to steps")
    assert err.path == "//@partialGrafcets.0/@synchronizations.0"


def test_one_action_type_linked_from_two_steps_gives_two_actions() -> None:
    decls = decl("x", "internal") + decl("o", "output") + decl("a")
    body = chain(var(2), var(2), steps=2)
    body += (
        '    <actionTypes xsi:type="grafcet:StoredAction" id="7">'
        + var(0, "variable")
        + '<value xsi:type="terms:BooleanConstant" value="true"/></actionTypes>\n'
        '    <actionTypes xsi:type="grafcet:ContinuousAction" id="8"'
        ' continuousActionType="assignationCondition">'
        + var(1, "variable")
        + var(0)
        + "</actionTypes>\n"
        '    <actionTypes xsi:type="grafcet:StoredAction" id="9" storedActionType="deactivation">'
        + var(0, "variable")
        + '<value xsi:type="terms:BooleanConstant"/></actionTypes>\n'
        '    <actionTypes xsi:type="grafcet:StoredAction" id="10" storedActionType="event">'
        + var(0, "variable")
        + op("RisingEdge", sub(var(2)))
        + '<value xsi:type="terms:BooleanConstant" value="true"/></actionTypes>\n'
    )
    for s, a in ((0, 0), (1, 0), (1, 1), (0, 2), (1, 3)):
        body += (
            f'    <actionLinks step="{p(0, "steps", s)}" actionType="{p(0, "actionTypes", a)}"/>\n'
        )
    r = load(document(decls, partial(body)), hier=True)
    g = r.grafcet
    assert g.actions == (
        StoredAction("G1_S1", "x", TRUE, "activation", "StoredAction 7"),
        StoredAction("G1_S2", "x", TRUE, "activation", "StoredAction 7"),
        ContinuousAction("G1_S2", "o", Var("x"), "ContinuousAction 8"),
        StoredAction("G1_S1", "x", FALSE, "deactivation", "StoredAction 9"),
        StoredAction("G1_S2", "x", TRUE, "event", "StoredAction 10", Rising("a")),
    )
    assert [(v.name, v.kind) for v in g.variables] == [
        ("x", VarKind.INTERNAL),
        ("o", VarKind.OUTPUT),
        ("a", VarKind.INPUT),
    ]
    loc = r.locate("action 2 of step G1_S2")
    assert loc is not None and loc.path == "//@partialGrafcets.0/@actionTypes.1"


def _inputs(names: list[str]):
    for bits in itertools.product([False, True], repeat=2 * len(names)):
        now = dict(zip(names, bits[: len(names)], strict=True))
        before = dict(zip(names, bits[len(names) :], strict=True))
        yield now, before


@pytest.mark.parametrize("kind", ["RisingEdge", "FallingEdge"])
def test_edges_of_compound_terms_compare_with_the_previous_event(kind: str) -> None:
    decls = decl("a") + decl("b")
    term = op(kind, sub(op("Or", sub(var(0)), sub(op("Not", sub(var(1)))))))
    g = load(document(decls, partial(chain(term)))).grafcet
    e = g.transitions[0].receptivity
    for now, before in _inputs(["a", "b"]):
        phi_now = now["a"] or not now["b"]
        phi_before = before["a"] or not before["b"]
        want = (
            (phi_now and not phi_before) if kind == "RisingEdge" else (phi_before and not phi_now)
        )
        assert evaluate(e, now, set(), before) == want, (now, before)


def test_edge_of_a_variable_is_the_model_edge() -> None:
    decls = decl("a")
    g = load(document(decls, partial(chain(op("FallingEdge", sub(var(0))))))).grafcet
    assert g.transitions[0].receptivity == Falling("a")


def test_edges_of_internal_terms_are_refused() -> None:
    decls = decl("x", "internal") + decl("n", sort="Integer")
    t = op("RisingEdge", sub(var(0)))
    err = refused(document(decls, partial(chain(t))), "unsupported", "internal Boolean 'x'")
    assert err.path == "//@partialGrafcets.0/@transitions.0/@term"
    t = op("RisingEdge", sub(op("Or", sub(var(0)), sub(op("GreaterThan", sub(var(1)), ic(4))))))
    refused(document(decls, partial(chain(t))), "unsupported", "internal Boolean 'x'")


@pytest.mark.parametrize("kind", ["RisingEdge", "FallingEdge"])
def test_edges_of_terms_over_integer_inputs_compare_with_the_previous_event(kind: str) -> None:
    # ↑(n > 4 ∨ ¬a) and ↓ of it, n an integer input (range [3, 5] from its constant)
    decls = decl("a") + decl("n", sort="Integer")
    gt = op("GreaterThan", sub(var(1)), ic(4))
    term = op(kind, sub(op("Or", sub(gt), sub(op("Not", sub(var(0)))))))
    g = load(document(decls, partial(chain(term)))).grafcet
    assert g.variable_by_name["n"].type == IntRange(3, 5)
    e = g.transitions[0].receptivity
    values = list(itertools.product([False, True], range(3, 6)))
    for (a, n), (a0, n0) in itertools.product(values, values):
        now, before = {"a": a, "n": n}, {"a": a0, "n": n0}
        phi_now, phi_before = n > 4 or not a, n0 > 4 or not a0
        want = (
            (phi_now and not phi_before) if kind == "RisingEdge" else (phi_before and not phi_now)
        )
        assert evaluate(e, now, set(), before) == want, (now, before)


def test_boolean_equality_is_equivalence_and_integer_comparisons_are_cmp() -> None:
    decls = decl("a") + decl("b") + decl("n", sort="Integer")
    eq = op("Equality", sub(var(0)), sub(var(1)))
    cmp = op(
        "And", sub(op("LessThan", sub(var(2)), ic(5))), sub(op("Equality", sub(var(2)), ic(2)))
    )
    g = load(document(decls, partial(chain(eq, cmp)))).grafcet
    e = g.transitions[0].receptivity
    for a, b in itertools.product([False, True], repeat=2):
        assert evaluate(e, {"a": a, "b": b}, set()) == (a == b)
    assert g.transitions[1].receptivity == And(
        (Cmp("<", IntVar("n"), IntConst(5)), Cmp("=", IntVar("n"), IntConst(2)))
    )
    # an input only compared with constants: [min c - 1, max c + 1]
    assert g.variable_by_name["n"].type == IntRange(1, 6)


def test_step_variables_read_the_step() -> None:
    decls = decl("X1", "step", step=p(0, "steps", 0))
    g = load(document(decls, partial(chain(var(0))))).grafcet
    assert g.transitions[0].receptivity == StepVar("G1_S1")
    assert g.variables == ()


def test_enclosure_forcing_and_activation_links() -> None:
    body0 = (
        step(1, True)
        + step(2, kind="EnclosingStep", extra=' partialGrafcets="//@partialGrafcets.1"')
        + transition(1, true())
        + transition(2, true())
        + arc(p(0, "steps", 0), p(0, "transitions", 0))
        + arc(p(0, "transitions", 0), p(0, "steps", 1))
        + arc(p(0, "steps", 1), p(0, "transitions", 1))
        + arc(p(0, "transitions", 1), p(0, "steps", 0))
        + '    <actionTypes xsi:type="grafcet:ForcingOrder" id="1" partialGrafcet="//@partialGrafcets.2"'
        ' forcingOrderType="explicitSituation" forcedSteps="//@partialGrafcets.2/@steps.1"/>\n'
        '    <actionTypes xsi:type="grafcet:ForcingOrder" id="2" partialGrafcet="//@partialGrafcets.2"/>\n'
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
        f'    <actionLinks step="{p(0, "steps", 0)}" actionType="{p(0, "actionTypes", 1)}"/>\n'
    )
    body1 = step(1, extra=' activationLink="true"')
    body2 = step(1, True) + step(2)
    doc = document(
        "",
        partial(body0)
        + partial(body1, "G2", ' enclosingStep="//@partialGrafcets.0/@steps.1"')
        + partial(body2, "G3"),
    )
    r = load(doc, hier=True)
    g = r.grafcet
    assert [(pt.name, pt.steps, pt.enclosing) for pt in g.partials] == [
        ("G1", ("G1_S1", "G1_S2"), None),
        ("G2", ("G2_S1",), "G1_S2"),
        ("G3", ("G3_S1", "G3_S2"), None),
    ]
    assert g.step_by_name["G2_S1"].activation_link
    assert g.forcing == (
        ForcingOrder("G1_S2", "G3", "explicit", ("G3_S2",), "ForcingOrder 1"),
        ForcingOrder("G1_S1", "G3", "current", (), "ForcingOrder 2"),
    )
    assert g.is_hierarchical
    loc = r.locate("forcing 1")
    assert loc is not None and loc.path == "//@partialGrafcets.0/@actionTypes.1"
    # the semantics has the hierarchy: a strict import (as check and export load) takes it
    assert load(doc).grafcet == g


def test_names_are_unique_and_locations_point_into_the_xmi() -> None:
    text = document(
        decl("a"),
        partial(chain(var(0), var(0)))
        + partial(chain(var(0)).replace("@partialGrafcets.0", "@partialGrafcets.1"), "G2"),
    )
    text = text.replace('<transitions id="2">', '<transitions id="1">', 1)
    r = load(text)
    assert [t.name for t in r.grafcet.transitions] == ["G1_T1", "G1_T1_2", "G2_T1"]
    assert any("transition id 1 is repeated" in n.message for n in r.notes)
    loc = r.locate("step G2_S1")
    assert loc is not None and loc.path == "//@partialGrafcets.1/@steps.0"
    line = text.splitlines()[loc.line - 1]  # type: ignore[operator]
    assert line[loc.column - 1 :].startswith("<steps")  # type: ignore[operator]
    assert str(loc).startswith("m.grafcet:")
    assert loc.region() == (loc.line, loc.column, loc.line, loc.column + len("<steps"))


def test_stored_outputs_become_internal_and_unwritten_outputs_read_zero() -> None:
    decls = decl("o", "output") + decl("u", "output")
    body = chain(var(1), true())
    body += (
        '    <actionTypes xsi:type="grafcet:StoredAction" id="1">'
        + var(0, "variable")
        + '<value xsi:type="terms:BooleanConstant" value="true"/></actionTypes>\n'
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
    )
    r = load(document(decls, partial(body)))
    g = r.grafcet
    assert g.variable_by_name["o"].kind == VarKind.INTERNAL
    assert g.variable_by_name["u"].kind == VarKind.OUTPUT
    assert g.transitions[0].receptivity == FALSE
    assert any("imported as internal" in n.message for n in r.notes)
    assert any("reads the constant 0" in n.message for n in r.notes)


@pytest.mark.parametrize("value, ok", [("", True), (' value="true"', False)])
def test_an_output_set_continuously_and_stored(value: str, ok: bool) -> None:
    decls = decl("o", "output")
    body = chain(true(), true())
    body += (
        '    <actionTypes xsi:type="grafcet:StoredAction" id="1">'
        + var(0, "variable")
        + f'<value xsi:type="terms:BooleanConstant"{value}/></actionTypes>\n'
        '    <actionTypes xsi:type="grafcet:ContinuousAction" id="2">'
        + var(0, "variable")
        + "</actionTypes>\n"
        f'    <actionLinks step="{p(0, "steps", 0)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 1)}"/>\n'
    )
    text = document(decls, partial(body))
    if ok:
        r = load(text)
        assert r.grafcet.actions == (ContinuousAction("G1_S2", "o", label="ContinuousAction 2"),)
        assert any("is dropped" in n.message for n in r.notes)
    else:
        err = refused(text, "unsupported", "set both by continuous actions")
        assert err.path == "//@partialGrafcets.0/@actionTypes.0"


def test_time_delayed_transitions_get_a_delay_input() -> None:
    decls = decl("a")
    text = document(decls, partial(chain(var(0))))
    text = text.replace(
        '<transitions id="1">', '<transitions id="1" delayTime="2" timeConditionType="timeDelayed">'
    )
    g = load(text).grafcet
    assert g.transitions[0].receptivity == And((Var("a"), Var("G1_T1_delay")))
    d = g.variable_by_name["G1_T1_delay"]
    assert d.kind == VarKind.INPUT and "2 s" in d.comment
    limited = text.replace("timeDelayed", "timeLimited")
    refused(limited, "unsupported", "timeLimited")
    reset = text.replace('delayTime="2"', 'delayTime="2" resetTime="1"')
    refused(reset, "unsupported", "resetTime")
    untyped = text.replace(' timeConditionType="timeDelayed"', "")
    r = load(untyped)
    assert r.grafcet.transitions[0].receptivity == Var("a")
    assert any("timeConditionType is none" in n.message for n in r.notes)


def _counter(value_xml: str) -> str:
    decls = decl("n", "internal", "Integer")
    body = chain(true(), true())
    body += (
        '    <actionTypes xsi:type="grafcet:StoredAction" id="1">'
        + var(0, "variable")
        + value_xml
        + "</actionTypes>\n"
        '    <actionTypes xsi:type="grafcet:StoredAction" id="2">'
        + var(0, "variable")
        + ic(5, "value")
        + "</actionTypes>\n"
        f'    <actionLinks step="{p(0, "steps", 0)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 1)}"/>\n'
    )
    return document(decls, partial(body))


def test_integer_ranges_inferred_given_or_refused() -> None:
    g = load(_counter(ic(3, "value"))).grafcet
    assert g.variable_by_name["n"].type == IntRange(0, 5) and g.variable_by_name["n"].init == 0
    plus = _counter(op("Addition", sub(var(0)), ic(1), tag="value"))
    err = refused(plus, "give --int-range n=LO..HI")
    assert err.path == "//@variableDeclarationContainer/@variableDeclarations.0"
    g = load(plus, {"n": IntRange(0, 9)}).grafcet
    assert g.variable_by_name["n"].type == IntRange(0, 9)
    with pytest.raises(Exception, match="start at 0"):
        load(plus, {"n": IntRange(1, 9)})
    with pytest.raises(Exception, match="names no variable"):
        load(plus, {"m": IntRange(0, 9)})


def test_a_stored_value_of_the_wrong_sort_is_refused() -> None:
    text = _counter('<value xsi:type="terms:BooleanConstant" value="true"/>')
    refused(text, "StoredActionVarType")


def test_event_stored_action_needs_an_edge() -> None:
    decls = decl("x", "internal") + decl("a")
    body = chain(true(), true())
    body += (
        '    <actionTypes xsi:type="grafcet:StoredAction" id="1" storedActionType="event">'
        + var(0, "variable")
        + var(1)
        + '<value xsi:type="terms:BooleanConstant" value="true"/></actionTypes>\n'
        f'    <actionLinks step="{p(0, "steps", 0)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
    )
    refused(document(decls, partial(body)), "StoredActionCondType")


def test_an_assignation_condition_on_an_input_is_kept_with_its_location() -> None:
    decls = decl("o", "output") + decl("a")
    body = chain(true(), true())
    body += (
        '    <actionTypes xsi:type="grafcet:ContinuousAction" id="3"'
        ' continuousActionType="assignationCondition">'
        + var(0, "variable")
        + var(1)
        + "</actionTypes>\n"
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
    )
    text = document(decls, partial(body))
    imported = load(text)
    (a,) = imported.grafcet.continuous_actions
    assert a == ContinuousAction("G1_S2", "o", Var("a"), "ContinuousAction 3")
    assert imported.grafcet.variable_by_name["a"].kind == VarKind.INPUT
    loc = imported.locate("action 0 of step G1_S2")
    line = next(i for i, t in enumerate(text.splitlines(), 1) if 'id="3"' in t)
    assert loc is not None and loc.path == "//@partialGrafcets.0/@actionTypes.0"
    assert (loc.line, loc.column) == (line, 5)


def test_a_transition_reading_an_output_that_follows_an_input_is_refused() -> None:
    decls = decl("o", "output") + decl("a")
    body = chain(true(), var(0))  # the second transition reads o
    body += (
        '    <actionTypes xsi:type="grafcet:ContinuousAction" id="3"'
        ' continuousActionType="assignationCondition">'
        + var(0, "variable")
        + var(1)
        + "</actionTypes>\n"
        f'    <actionLinks step="{p(0, "steps", 1)}" actionType="{p(0, "actionTypes", 0)}"/>\n'
    )
    refused(document(decls, partial(body)), "output 'o' cannot be read here")


def test_top_level_steps_unnamed_and_nested_partials() -> None:
    top = (
        '  <steps xsi:type="grafcet:Step" id="1" initial="true"/>\n'
        '  <steps xsi:type="grafcet:Step" id="2"/>\n'
        '  <transitions id="1"><term xsi:type="terms:BooleanConstant" value="true"/></transitions>\n'
        '  <arcs source="//@steps.0" target="//@transitions.0"/>\n'
        '  <arcs source="//@transitions.0" target="//@steps.1"/>\n'
    )
    inner = (
        '    <partialGrafcets xsi:type="grafcet:PartialGrafcet">\n'
        + step(5)
        + "    </partialGrafcets>\n"
    )
    unnamed = (
        '  <partialGrafcets xsi:type="grafcet:PartialGrafcet">\n'
        + inner
        + step(1, True)
        + "  </partialGrafcets>\n"
    )
    r = load(document("", top + unnamed, name="Line 4"))
    g = r.grafcet
    assert g.name == "Line 4"
    assert [s.name for s in g.steps] == ["top_S1", "top_S2", "P0_S1", "P0_0_S5"]
    assert [(pt.name, pt.steps) for pt in g.partials] == [
        ("P0", ("P0_S1",)),
        ("P0_0", ("P0_0_S5",)),
    ]
    assert g.transitions[0].pre == ("top_S1",) and g.transitions[0].post == ("top_S2",)
    loc = r.locate("step P0_0_S5")
    assert loc is not None and loc.path == "//@partialGrafcets.0/@partialGrafcets.0/@steps.0"
