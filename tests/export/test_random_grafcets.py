"""Random small GRAFCETs: the SMV and GAL exports have exactly the reference's stable states."""

from __future__ import annotations

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from grafcet2smv.check.base import Target
from grafcet2smv.export.encoding import analyse
from grafcet2smv.grafcet.expr import And, Const, Expr, Not, Or, Rising, StepVar, Var
from grafcet2smv.grafcet.model import Grafcet, Step, StoredAction, Transition, VarDecl, VarKind
from grafcet2smv.grafcet.validate import validate

from .run import GalRun, SmvRun, reference_projections

STEPS = ["1", "2", "3", "4"]


def _expr(draw: st.DrawFn, steps: list[str], depth: int = 0) -> Expr:
    leaves = [Const(True), Var("a"), Var("b"), Var("m"), StepVar(steps[0]), StepVar(steps[-1])]
    if depth >= 2:
        return draw(st.sampled_from(leaves))
    kind = draw(st.sampled_from(["leaf", "leaf", "not", "and", "or", "rise"]))
    if kind == "leaf":
        return draw(st.sampled_from(leaves))
    if kind == "rise":
        return Rising("a")
    if kind == "not":
        return Not(_expr(draw, steps, depth + 1))
    args = (_expr(draw, steps, depth + 1), _expr(draw, steps, depth + 1))
    return And(args) if kind == "and" else Or(args)


@st.composite
def grafcets(draw: st.DrawFn) -> Grafcet:
    n = draw(st.integers(2, 4))
    steps = STEPS[:n]
    transitions = []
    for k in range(draw(st.integers(1, 4))):
        pre = draw(st.lists(st.sampled_from(steps), min_size=1, max_size=2, unique=True))
        post = draw(st.lists(st.sampled_from(steps), min_size=0, max_size=2, unique=True))
        rec = _expr(draw, steps)
        transitions.append(Transition(f"t{k}", tuple(pre), tuple(post), rec))
    actions = []
    for _ in range(draw(st.integers(0, 2))):
        actions.append(
            StoredAction(
                draw(st.sampled_from(steps)),
                "m",
                draw(st.sampled_from([Const(True), Const(False), Var("b")])),
                draw(st.sampled_from(["activation", "deactivation"])),
            )
        )
    variables = (
        VarDecl("a", VarKind.INPUT),
        VarDecl("b", VarKind.INPUT),
        VarDecl("m", VarKind.INTERNAL),
    )
    g = Grafcet(
        "random",
        tuple(Step(s, s == "1") for s in steps),
        tuple(transitions),
        variables,
        tuple(actions),
    )
    draw(st.just(None).filter(lambda _: not validate(g)))  # e.g. every step reachable
    return g


@settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(grafcets())
def test_random_grafcet_exports_match_reference(g: Grafcet) -> None:
    target = Target(g)
    ref = reference_projections(target)
    an = analyse(g)
    event(f"cyclic={an.cyclic} conflict={an.conflict} edges={bool(an.edges)}")
    event(f"error reached={any(p[2] for p in ref)}")
    assert SmvRun(target, [], "none").stable_projections() == ref
    assert GalRun(target, [], "none").stable_projections() == ref
