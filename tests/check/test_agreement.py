"""Property-based tests: the embedded checker agrees with the explicit one on random models."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target, get_checker
from grafcet2smv.check.explain import replay_problems
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.grafcet.expr import (
    TRUE,
    Add,
    Cmp,
    Const,
    Expr,
    IntConst,
    IntVar,
    Not,
    Rising,
    StepVar,
    Var,
    conj,
    disj,
)
from grafcet2smv.grafcet.model import (
    Grafcet,
    IntRange,
    Step,
    StoredAction,
    Transition,
    VarDecl,
    VarKind,
)
from grafcet2smv.grafcet.validate import validate
from grafcet2smv.plan.model import Command, Mission, Plan, Vehicle
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

SETTINGS = settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)


@st.composite
def plans(draw: st.DrawFn) -> Plan:
    """Return a random plan: 2-3 vehicles, 1-4 commands each (10 at most), random conditions."""
    n = draw(st.integers(2, 3))
    sizes = draw(
        st.lists(st.integers(1, 4), min_size=n, max_size=n).filter(lambda xs: sum(xs) <= 10)
    )
    ids = [[f"c{v}_{k}" for k in range(size)] for v, size in enumerate(sizes)]
    every = [c for cs in ids for c in cs]
    missions = []
    for v, cs in enumerate(ids):
        cmds = []
        for c in cs:
            others = [o for o in every if o != c]
            conds = (
                draw(st.lists(st.sampled_from(others), max_size=2, unique=True))
                if draw(st.integers(0, 2)) == 0
                else []
            )
            cmds.append(Command(id=c, command="go", conditions=tuple(conds)))
        missions.append(Mission(vehicle=f"v{v}", commands=tuple(cmds)))
    return Plan(
        vehicles=tuple(Vehicle(id=f"v{v}", type="UGV") for v in range(n)), missions=tuple(missions)
    )


def _bool_expr(
    draw: st.DrawFn, steps: list[str], bools: list[str], inputs: list[str], depth: int = 2
) -> Expr:
    leaves: list[Expr] = [Const(True), Const(False)]
    leaves += (
        [StepVar(x) for x in steps]
        + [Var(v) for v in bools + inputs]
        + [Rising(i) for i in inputs[:1]]
    )
    if depth == 0 or draw(st.integers(0, 2)) == 0:
        return draw(st.sampled_from(leaves))
    op = draw(st.sampled_from(["not", "and", "or"]))
    a = _bool_expr(draw, steps, bools, inputs, depth - 1)
    if op == "not":
        return Not(a)
    b = _bool_expr(draw, steps, bools, inputs, depth - 1)
    return conj(a, b) if op == "and" else disj(a, b)


@st.composite
def grafcets(draw: st.DrawFn) -> Grafcet:
    """Return a random valid GRAFCET: 2-4 steps, up to 4 transitions, stored actions, an integer."""
    n = draw(st.integers(2, 4))
    steps = [str(k) for k in range(1, n + 1)]
    initial = set(draw(st.lists(st.sampled_from(steps), min_size=1, max_size=2, unique=True)))
    inputs = ["a", "b"][: draw(st.integers(1, 2))]
    use_int = draw(st.booleans())
    trans = []
    for k in range(draw(st.integers(1, 4))):
        pre = draw(st.lists(st.sampled_from(steps), min_size=1, max_size=2, unique=True))
        post = draw(st.lists(st.sampled_from(steps), min_size=0, max_size=2, unique=True))
        rec = _bool_expr(draw, steps, ["v"], inputs)
        if use_int and draw(st.integers(0, 3)) == 0:
            rec = conj(
                rec,
                Cmp(
                    draw(st.sampled_from(["<", "=", ">="])),
                    IntVar("n"),
                    IntConst(draw(st.integers(0, 2))),
                ),
            )
        trans.append(Transition(f"t{k}", tuple(pre), tuple(post), rec))
    actions = []
    for _ in range(draw(st.integers(0, 3))):
        step = draw(st.sampled_from(steps))
        when = draw(st.sampled_from(["activation", "deactivation"]))
        if use_int and draw(st.booleans()):
            value = draw(st.sampled_from([Add(IntVar("n"), IntConst(1)), IntConst(0), IntConst(2)]))
            actions.append(StoredAction(step, "n", value, when))
        else:
            actions.append(StoredAction(step, "v", _bool_expr(draw, [], ["v"], inputs, 1), when))
    variables = [VarDecl(i, VarKind.INPUT) for i in inputs] + [VarDecl("v", VarKind.INTERNAL)]
    if use_int:
        variables.append(VarDecl("n", VarKind.INTERNAL, IntRange(0, 2), 0))
    g = Grafcet(
        "random",
        tuple(Step(x, x in initial) for x in steps),
        tuple(trans),
        tuple(variables),
        tuple(actions),
    )
    problems = [p for p in validate(g) if p.code != "unreachable-step"]
    if problems:
        from hypothesis import reject

        reject()
    return g


def formulas(atoms: list[s.Formula], depth: int = 3) -> st.SearchStrategy[s.Formula]:
    """Return random CTL formulas over ``atoms`` (all operators, nesting up to ``depth``)."""
    leaf = st.sampled_from(atoms)
    if depth == 0:
        return leaf
    sub = formulas(atoms, depth - 1)
    unary = st.tuples(st.sampled_from([s.Not, s.EX, s.AX, s.EF, s.AF, s.EG, s.AG]), sub).map(
        lambda t: t[0](t[1])
    )
    binary = st.tuples(st.sampled_from([s.And, s.Or, s.Implies, s.EU, s.AU]), sub, sub).map(
        lambda t: t[0](t[1], t[2])
    )
    return st.one_of(leaf, unary, binary)


def _agree(target: Target, fs: list[s.Formula], assumption: str) -> None:
    queries = [Query(f"q{k}", f, s.to_text(f)) for k, f in enumerate(fs)]
    emb = get_checker("embedded").check(target, queries, assumption=assumption)
    ref = get_checker("explicit").check(target, queries, assumption=assumption)
    for q, a, b in zip(queries, emb, ref, strict=True):
        assert b.status.conclusive, b.message
        assert a.status == b.status, (
            f"{q.text}: embedded {a.status.value}, explicit {b.status.value}"
        )
        assert a.states == b.states, f"state counts differ: {a.states} vs {b.states}"
        for r in (a, b):
            if r.trace is not None:
                assert replay_problems(r.trace, target.grafcet) == [], (r.backend, q.text)
                if r.trace.loop_start is not None:
                    assert (
                        r.trace.states[r.trace.loop_start] == r.trace.states[-1]
                        or len(r.trace.states) > 1
                    )


def _plan_atoms(target: Target) -> list[s.Formula]:
    from grafcet2smv.ctl.parser import parse_ctl

    tm = target.trace
    assert tm is not None
    texts = [f"active({c})" for c in tm.command_step] + [f"done({c})" for c in tm.command_step]
    texts += [f"ended({v})" for v in tm.mission_steps] + [f"waiting({c})" for c in tm.waits]
    return [resolve(parse_ctl(t), target.grafcet, tm) for t in texts]


@SETTINGS
@given(data=st.data())
def test_random_plans_agree(data: st.DataObject) -> None:
    plan = data.draw(plans())
    target = Target.of_plan(plan_to_grafcet(plan))
    atoms = _plan_atoms(target)
    fs = data.draw(st.lists(formulas(atoms), min_size=1, max_size=4))
    # response and persistence shapes, where fairness decides the verdict
    p, q = data.draw(st.sampled_from(atoms)), data.draw(st.sampled_from(atoms))
    fs += [s.AF(p), s.EF(s.EG(p)), s.AG(s.Implies(p, s.AF(q))), s.AU(s.Not(p), q), s.AG(s.AF(q))]
    for assumption in (COMMANDS_FINISH, NO_ASSUMPTION):
        _agree(target, fs, assumption)


@SETTINGS
@given(data=st.data())
def test_random_grafcets_agree(data: st.DataObject) -> None:
    g = data.draw(grafcets())
    target = Target(g)
    atoms: list[s.Formula] = [s.Pred(StepVar(x.name), f"X{x.name}") for x in g.steps]
    atoms += [
        s.Pred(Var("v"), "v"),
        s.Flag("error"),
        s.Flag("unstable"),
        s.Flag("conflict"),
        s.Bool(True),
    ]
    if "n" in g.variable_by_name:
        atoms.append(s.Pred(Cmp(">=", IntVar("n"), IntConst(1)), "n >= 1"))
    fs = data.draw(st.lists(formulas(atoms), min_size=1, max_size=4))
    _agree(target, fs, NO_ASSUMPTION)


def test_agreement_is_not_vacuous() -> None:
    """The comparison above would catch a checker that always answers the same."""
    from tests.check.corpus import target

    t = target("transient.grafcet.json")
    q = [
        Query("a", resolve(s.EF(s.Name("X2")), t.grafcet), "EF X2"),
        Query("b", resolve(s.EF(s.Name("X3")), t.grafcet), "EF X3"),
    ]
    for name in ("embedded", "explicit"):
        rs = get_checker(name).check(t, q, assumption=NO_ASSUMPTION)
        assert [r.status for r in rs] == [Status.VIOLATED, Status.HOLDS]
    assert TRUE == Const(True)
