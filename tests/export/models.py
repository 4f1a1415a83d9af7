"""Small GRAFCETs and plans the export tests run on, and the projections they compare (tests)."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

from grafcet2smv.check.base import Target
from grafcet2smv.export.base import Element
from grafcet2smv.grafcet.expr import Add, Const, Falling, IntConst, IntVar, Not, Rising, Var, conj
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
from grafcet2smv.grafcet.validate import ensure_valid
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

from .oracle import Proj
from .smv_subset import Unknown

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "export"
PLANS = {
    "handover": ROOT / "examples" / "package_handover.json",
    "mutual_wait": DATA / "mutual_wait.json",
    "three_vehicles": DATA / "three_vehicles.json",
}


def plan_target(name: str) -> Target:
    return Target.of_plan(plan_to_grafcet(load_plan(PLANS[name]).plan))


def _inp(*names: str) -> tuple[VarDecl, ...]:
    return tuple(VarDecl(n, VarKind.INPUT) for n in names)


def sync() -> Grafcet:
    """A synchronisation: 1 -> (2 || 3), 2 and 3 join into 4, 4 back to 1."""
    return ensure_valid(
        Grafcet(
            "sync",
            (Step("1", True), Step("2"), Step("3"), Step("4")),
            (
                Transition("t1", ("1",), ("2", "3"), Var("a")),
                Transition("t23", ("2", "3"), ("4",), Var("b")),
                Transition("t4", ("4",), ("1",), Not(Var("a"))),
            ),
            _inp("a", "b") + (VarDecl("o", VarKind.OUTPUT),),
            (ContinuousAction("4", "o"),),
        )
    )


def selection() -> Grafcet:
    """A selection (two branches may fire together) that converges, with an integer counter."""
    return ensure_valid(
        Grafcet(
            "selection",
            (Step("1", True), Step("2"), Step("3"), Step("4")),
            (
                Transition("ta", ("1",), ("2",), Var("a")),
                Transition("tb", ("1",), ("3",), Var("b")),
                Transition("t2", ("2",), ("4",), Var("c")),
                Transition("t3", ("3",), ("4",), Var("c")),
                Transition("t4", ("4",), ("1",), Not(Var("c"))),
            ),
            _inp("a", "b", "c") + (VarDecl("n", VarKind.INTERNAL, IntRange(0, 1), 0),),
            (
                StoredAction("2", "n", Add(IntVar("n"), IntConst(1)), "activation"),
                StoredAction("3", "n", Add(IntVar("n"), IntConst(1)), "activation"),
            ),
        )
    )


def conflict() -> Grafcet:
    """Two stored actions that write different values to one variable, in a second micro-step."""
    return ensure_valid(
        Grafcet(
            "conflict",
            (Step("0", True), Step("1"), Step("2"), Step("3"), Step("4")),
            (
                Transition("t0", ("0",), ("1",), Var("a")),
                Transition("t1", ("1",), ("2", "3"), Const(True)),
                Transition("t2", ("0",), ("4",), conj(Var("b"), Not(Var("a")))),
            ),
            _inp("a", "b") + (VarDecl("v", VarKind.INTERNAL),),
            (
                StoredAction("2", "v", Const(True), "activation"),
                StoredAction("3", "v", Const(False), "activation"),
                StoredAction("4", "v", Var("b"), "activation"),
            ),
        )
    )


def unstable() -> Grafcet:
    """An unstable cycle: with a true, 1 -> 2 -> 1 -> ... within one event."""
    return ensure_valid(
        Grafcet(
            "unstable",
            (Step("1", True), Step("2"), Step("3")),
            (
                Transition("t1", ("1",), ("2",), Var("a")),
                Transition("t2", ("2",), ("1",), Var("a")),
                Transition("t3", ("2",), ("3",), Var("b")),
            ),
            _inp("a", "b"),
            (),
        )
    )


def unstable_tail() -> Grafcet:
    """An unstable cycle that does not contain the situation the event starts from.

    With a and b from step 0: 0 -> (1, m) -> (2, !m) -> (1, !m) -> (2, m) -> (1, m), a revisit
    of a situation after the first micro-step. From 1 with c and m, 3 is entered with 2
    (m := 1 against m := !m = 0: a conflict). From 0, c without a enters 3 (m := 1).
    """
    return ensure_valid(
        Grafcet(
            "unstable_tail",
            (Step("0", True), Step("1"), Step("2"), Step("3")),
            (
                Transition("t0", ("0",), ("1",), Var("a")),
                Transition("t1", ("1",), ("2",), Var("b")),
                Transition("t2", ("2",), ("1",), Var("b")),
                Transition("t4", ("1",), ("3",), conj(Var("c"), Var("m"))),
                Transition("t5", ("0",), ("3",), conj(Var("c"), Not(Var("a")))),
                Transition("t3", ("3",), ("0",), conj(Var("a"), Not(Var("b")), Not(Var("c")))),
            ),
            _inp("a", "b", "c") + (VarDecl("m", VarKind.INTERNAL),),
            (
                StoredAction("2", "m", Not(Var("m")), "activation"),
                StoredAction("3", "m", Const(True), "activation"),
            ),
        )
    )


def edges() -> Grafcet:
    """Rising and falling edges: 1 -> 2 on rise(a), 2 -> 1 on fall(a)."""
    return ensure_valid(
        Grafcet(
            "edges",
            (Step("1", True), Step("2")),
            (
                Transition("t1", ("1",), ("2",), Rising("a")),
                Transition("t2", ("2",), ("1",), Falling("a")),
            ),
            _inp("a", "b"),
            (),
        )
    )


GRAFCETS = {
    "sync": sync,
    "selection": selection,
    "conflict": conflict,
    "unstable": unstable,
    "unstable_tail": unstable_tail,
    "edges": edges,
}


def project_state(
    state: dict[str, Any],
    backmap: dict[str, Element],
    g: Grafcet,
    edge_inputs: tuple[str, ...],
    unstable: bool = False,
) -> set[Proj]:
    """Return the projections of an exported (SMV or GAL) stable state, expanding unknown inputs;
    ``unstable``: the state an unstable event leads to, which stands for its error sink."""
    active = frozenset(
        el.name for k, el in backmap.items() if el.kind == "step" and state[k] in (True, 1)
    )
    values = []
    for k, el in backmap.items():
        if el.kind == "internal":
            decl = g.variable_by_name[el.name]
            values.append((el.name, bool(state[k]) if decl.is_bool else int(state[k])))
    err = {0: None, 1: "conflict", 2: "conflict", 3: "unstable"}[int(state.get("aux_err", 0))]
    if unstable:
        assert err is None
        err = "unstable"
    ident = {el.name: k for k, el in backmap.items() if el.kind == "input"}
    choices = []
    for i in edge_inputs:
        t = g.variable_by_name[i].type
        v = state.get(ident[i], getattr(t, "lo", None))  # a one-value input is a constant
        if isinstance(t, str):
            choices.append([False, True] if isinstance(v, Unknown) else [bool(v)])
        else:
            choices.append(sorted(v.values) if isinstance(v, Unknown) else [int(v)])
    return {
        (active, tuple(sorted(values)), err, tuple(zip(edge_inputs, combo, strict=True)))
        for combo in itertools.product(*choices)
    }
