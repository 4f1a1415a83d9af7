"""Random small GRAFCETs: the SMV and GAL exports have exactly the reference's stable states."""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, event, find, given, settings
from hypothesis import strategies as st

from grafcet2smv.check.base import Target, get_checker
from grafcet2smv.check.verdict import Status
from grafcet2smv.export.encoding import analyse
from grafcet2smv.grafcet.expr import And, Const, Expr, Not, Or, Rising, StepVar, Var
from grafcet2smv.grafcet.model import Grafcet, Step, StoredAction, Transition, VarDecl, VarKind
from grafcet2smv.grafcet.semantics import UNSTABLE, event as grafcet_event
from grafcet2smv.grafcet.validate import validate

from .oracle import reachable
from .queries import queries_for
from .run import GalRun, SmvRun, reference_projections

# formulas over the instability atoms, in every operator the relativisation rewrites
CTL = [
    "EF unstable",
    "AG !error",
    "EX unstable",
    "AX !unstable",
    "AG (unstable -> AX unstable)",
    "AG (unstable -> EX unstable)",
    "EF (X1 & EX unstable)",
    "E[!unstable U X2]",
    "A[!unstable U X2]",
    "EG !unstable",
    "AF (unstable | X2)",
    "AG (X1 -> EF unstable)",
    "EF (unstable & m)",
    "AG EF X1",
]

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


def cycles_off_start(g: Grafcet) -> bool:
    """Return True if some reachable event of ``g`` is unstable through a cycle that does not
    contain the situation the event starts from (the reference's revisited situation)."""
    seen, _ = reachable(g)
    names = [v.name for v in g.inputs]
    for s in seen:
        if s.error is not None:
            continue
        for values in itertools.product([False, True], repeat=len(names)):
            last = dict(s.last_inputs) or None
            out = grafcet_event(g, s.situation, dict(zip(names, values, strict=True)), last)
            if out.error == UNSTABLE and out.firings[-1].after != s.situation:
                return True
    return False


def _verdicts_agree(g: Grafcet) -> None:
    target = Target(g)
    qs = queries_for(target, None, CTL)
    embedded = {
        q.id: r.status is Status.HOLDS
        for q, r in zip(
            qs, get_checker("embedded").check(target, qs, assumption="none"), strict=True
        )
    }
    for run in (SmvRun(target, qs, "none"), GalRun(target, qs, "none")):
        mine = run.verdicts()
        for p in run.export.properties:
            assert mine[p.name] == embedded[p.query_id], (type(run).__name__, p.query_id)


@settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(grafcets())
def test_random_grafcet_verdicts_on_instability_match_embedded(g: Grafcet) -> None:
    event(f"cyclic={analyse(g).cyclic} unstable off the start={cycles_off_start(g)}")
    _verdicts_agree(g)


def test_random_models_include_unstable_cycles_off_the_start() -> None:
    """The generator reaches an unstable evolution whose cycle avoids its start situation;
    the exports decide that model's instability properties like the embedded checker."""
    g = find(
        grafcets(),
        cycles_off_start,
        settings=settings(
            max_examples=2000,
            database=None,
            suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
        ),
    )
    assert analyse(g).cyclic
    assert any(p[2] == "unstable" for p in reference_projections(Target(g)))
    _verdicts_agree(g)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(grafcets())
def test_feedback_transitions_meet_every_cycle(g: Grafcet) -> None:
    """Without the feedback transitions the step graph has no cycle (the SMV mark needs one
    of them in every turn of a cycle), and an acyclic graph has none."""
    import networkx as nx

    from grafcet2smv.export.encoding import feedback_transitions

    back = feedback_transitions(g)
    arcs = nx.DiGraph()
    arcs.add_nodes_from(s.name for s in g.steps)
    arcs.add_edges_from(
        (a, b) for t in g.transitions if t.name not in back for a in t.pre for b in t.post
    )
    assert nx.is_directed_acyclic_graph(arcs)
    assert bool(back) == analyse(g).cyclic
