"""Random coordinated GRAFCETs: a coordinator whose parallel branches each enclose a station
that reads inputs of its own and reports back through a flag, as the AGRAFE quality-control
plant is built (hypothesis strategy for the bare analyses' chained fixpoint)."""

from __future__ import annotations

from hypothesis import reject
from hypothesis import strategies as st

from grafcet2smv.grafcet.expr import FALSE, TRUE, Expr, Not, Var, conj, disj
from grafcet2smv.grafcet.model import (
    Action,
    Grafcet,
    Partial,
    Step,
    StoredAction,
    Transition,
    VarDecl,
    VarKind,
)
from grafcet2smv.grafcet.validate import validate


def _guard(draw: st.DrawFn, names: list[str]) -> Expr:
    atoms: list[Expr] = [Var(n) for n in names] + [Not(Var(n)) for n in names] + [TRUE]
    x = draw(st.sampled_from(atoms))
    if draw(st.booleans()):
        y = draw(st.sampled_from(atoms))
        x = conj(x, y) if draw(st.booleans()) else disj(x, y)
    return x


@st.composite
def stations(draw: st.DrawFn) -> Grafcet:
    """Return a valid GRAFCET: coordinator G0 (1 -> 2 ∥ 3, 2 -> 4 on fa, 3 -> 5 on fb,
    4 ∥ 5 -> 1 on fa & fb, with flags reset at 1) and stations A (enclosed by 2) and B
    (enclosed by 3) of 2-3 steps each, on inputs of their own (x1, x2 / y1, y2); a step of
    each sets its flag; A may write v, which B may read (a shared variable)."""
    steps = [Step("1", True), Step("2"), Step("3"), Step("4"), Step("5")]
    partials = [Partial("G0", ("1", "2", "3", "4", "5"))]
    go = draw(st.sampled_from([TRUE, Var("g")]))
    transitions = [
        Transition("t0", ("1",), ("2", "3"), go),
        Transition("t2", ("2",), ("4",), Var("fa")),
        Transition("t3", ("3",), ("5",), Var("fb")),
        Transition("t4", ("4", "5"), ("1",), conj(Var("fa"), Var("fb"))),
    ]
    actions: list[Action] = [
        StoredAction("1", "fa", FALSE, "activation"),
        StoredAction("1", "fb", FALSE, "activation"),
    ]
    shared = draw(st.booleans())
    for name, enclosing, ins, flag in (
        ("A", "2", ["x1", "x2"], "fa"),
        ("B", "3", ["y1", "y2"], "fb"),
    ):
        n = draw(st.integers(2, 3))
        own = [f"{name.lower()}{k}" for k in range(1, n + 1)]
        links = draw(st.lists(st.sampled_from(own), min_size=1, max_size=2, unique=True))
        steps += [Step(s, activation_link=s in links) for s in own]
        partials.append(Partial(name, tuple(own), enclosing))
        reads = ins + (["v"] if shared and name == "B" else [])
        for k in range(draw(st.integers(2, 4))):
            pre = draw(st.sampled_from(own))
            post = draw(st.lists(st.sampled_from(own), min_size=1, max_size=2, unique=True))
            transitions.append(Transition(f"{name}{k}", (pre,), tuple(post), _guard(draw, reads)))
        actions.append(StoredAction(draw(st.sampled_from(own)), flag, TRUE, "activation"))
        if shared and name == "A":
            for _ in range(draw(st.integers(1, 2))):
                actions.append(
                    StoredAction(
                        draw(st.sampled_from(own)),
                        "v",
                        draw(st.sampled_from([TRUE, FALSE, Var("x1")])),
                        draw(st.sampled_from(["activation", "deactivation"])),
                    )
                )
    inputs = ["g", "x1", "x2", "y1", "y2"]
    variables = tuple(VarDecl(n, VarKind.INPUT) for n in inputs) + tuple(
        VarDecl(n, VarKind.INTERNAL) for n in ("fa", "fb", "v")
    )
    g = Grafcet(
        "stations",
        tuple(steps),
        tuple(transitions),
        variables,
        tuple(actions),
        tuple(partials),
    )
    if [p for p in validate(g) if p.code != "unreachable-step"]:
        reject()
    return g
