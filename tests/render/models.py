"""Hand-built GRAFCETs for the renderer tests: synchronisation, selection, loop."""

from __future__ import annotations

from grafcet2smv.grafcet.expr import TRUE, Const, Not, Var, conj
from grafcet2smv.grafcet.model import (
    ContinuousAction,
    Grafcet,
    Step,
    StoredAction,
    Transition,
    VarDecl,
    VarKind,
)


def sync_grafcet() -> Grafcet:
    """Return a cell with a parallel branch (two arms, one synchronisation) and a selection loop."""
    b = lambda n, k: VarDecl(n, k)  # noqa: E731
    return Grafcet(
        name="press-cell",
        steps=(
            Step("0", initial=True),
            Step("1"),
            Step("2"),
            Step("3"),
            Step("4"),
            Step("5"),
            Step("6"),
        ),
        transitions=(
            Transition("t0", ("0",), ("1", "2"), Var("start")),
            Transition("t1", ("1",), ("3",), Var("clamped")),
            Transition("t2", ("2",), ("4",), Var("heated")),
            Transition("t3", ("3", "4"), ("5",), TRUE),
            Transition("t5a", ("5",), ("6",), conj(Var("pressed"), Var("ok"))),
            Transition("t5b", ("5",), ("0",), conj(Var("pressed"), Not(Var("ok")))),
            Transition("t6", ("6",), ("0",), Var("ejected")),
        ),
        variables=(
            b("start", VarKind.INPUT),
            b("clamped", VarKind.INPUT),
            b("heated", VarKind.INPUT),
            b("pressed", VarKind.INPUT),
            b("ok", VarKind.INPUT),
            b("ejected", VarKind.INPUT),
            b("count", VarKind.INTERNAL),
            b("clamp", VarKind.OUTPUT),
            b("heat", VarKind.OUTPUT),
            b("press", VarKind.OUTPUT),
            b("eject", VarKind.OUTPUT),
        ),
        actions=(
            ContinuousAction("1", "clamp"),
            ContinuousAction("2", "heat"),
            ContinuousAction("5", "press"),
            StoredAction("5", "count", Const(True), "activation", label="count := 1"),
            ContinuousAction("6", "eject", Var("count")),
        ),
    )


def machine_grafcet() -> Grafcet:
    """Return a selection of three sequences, one with a three-arm parallel branch, and a loop."""
    s = [Step("0", initial=True)] + [Step(str(k)) for k in range(1, 10)]
    t = (
        Transition("t0a", ("0",), ("1",), conj(Var("mode_a"), Not(Var("stop")))),
        Transition("t0b", ("0",), ("2",), Var("mode_b")),
        Transition("t0c", ("0",), ("3",), Var("mode_c")),
        Transition("t1", ("1",), ("4", "5", "6"), Var("ready")),
        Transition("t4", ("4",), ("7",), Var("done_x")),
        Transition("t57", ("5", "6", "7"), ("8",), TRUE),
        Transition("t2", ("2",), ("8",), Var("done_b")),
        Transition("t3", ("3",), ("9",), Var("done_c")),
        Transition("t9", ("9",), ("8",), Var("ack")),
        Transition("t8", ("8",), ("0",), Var("reset")),
    )
    inputs = (
        "mode_a",
        "stop",
        "mode_b",
        "mode_c",
        "ready",
        "done_x",
        "done_b",
        "done_c",
        "ack",
        "reset",
    )
    outs = {"4": "drill", "5": "clamp", "6": "cool", "2": "feed", "3": "sweep", "9": "alarm"}
    return Grafcet(
        name="machine",
        steps=tuple(s),
        transitions=t,
        variables=tuple(VarDecl(n, VarKind.INPUT) for n in inputs)
        + tuple(VarDecl(o, VarKind.OUTPUT) for o in outs.values()),
        actions=tuple(ContinuousAction(step, o) for step, o in outs.items()),
    )
