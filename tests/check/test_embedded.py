"""Tests of the embedded symbolic checker beyond the corpus: options, counts, traces, limits."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target, get_checker
from grafcet2smv.check.embedded import EmbeddedChecker
from grafcet2smv.check.explain import replay_problems
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.grafcet.expr import Cmp, IntConst, IntVar
from grafcet2smv.grafcet.model import Grafcet, IntRange, Step, Transition, VarDecl, VarKind
from tests.check.corpus import CASES, groups, query, target


def _q(t: Target, text: str) -> Query:
    return Query(text, resolve(parse_ctl(text), t.grafcet, t.trace), text)


def _situation(st):  # type: ignore[no-untyped-def]
    return (st.active, st.values, st.error)


@pytest.mark.parametrize(
    "options",
    [{"strategy": "squaring"}, {"restrict": True}, {"reachability": False}, {"traces": False}],
    ids=["squaring", "restricted-to-reachable", "no-count", "no-traces"],
)
def test_options_keep_the_corpus_verdicts(options: dict[str, object]) -> None:
    checker = EmbeddedChecker(**options)  # type: ignore[arg-type]
    for (model, assumption), cases in groups().items():
        rs = checker.check(target(model), [query(c) for c in cases], assumption=assumption)
        for c, r in zip(cases, rs, strict=True):
            assert r.status.value == c.expected, (c.name, options)
            if options.get("traces") is False:
                assert r.trace is None


def test_reachable_state_counts_by_hand() -> None:
    # mini_handover: the initial state; ugv in u_move or u_drop with the uav waiting (2);
    # ugv ended, u_dropDone set, uav in a_takeoff, a_fly or ended (3): 6 states.
    # transient: {1}, {3}, and the unstable sinks at {1} and at {3}: 4 states.
    # counter: (1,0) (2,1) (1,1) (2,2) (1,2), and a range-error sink at each of them: 10.
    # handover example: 30 (5 ugv positions before the drop with the uav waiting, 3 ugv
    # positions after it times 8 uav positions, and the initial state).
    from grafcet2smv.plan.load import load_plan
    from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

    ex = Target.of_plan(plan_to_grafcet(load_plan("examples/package_handover.json").plan))
    cases = {"mini_handover.json": 6, "transient.grafcet.json": 4, "counter.grafcet.json": 10}
    for model, n in cases.items():
        t = target(model)
        for name in ("embedded", "explicit"):
            (r,) = get_checker(name).check(t, [_q(t, "TRUE")], assumption=NO_ASSUMPTION)
            assert r.states == n, (model, name)
    (r,) = get_checker("embedded").check(ex, [_q(ex, "TRUE")])
    assert r.states == 30


def test_handover_example_safety_and_takeoff_condition() -> None:
    from grafcet2smv.plan.load import load_plan
    from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

    t = Target.of_plan(plan_to_grafcet(load_plan("examples/package_handover.json").plan))
    texts = [
        "AG !(active(ugv_to_handover) & active(uav_to_handover))",
        "AG !(active(ugv_drop) & active(uav_grab))",
        "EF ugv_dropDone",
        "AG EF (ended(ugv) & ended(uav))",
        "AF (ended(ugv) & ended(uav))",
        "AG !active(uav_grab)",
    ]
    rs = get_checker("embedded").check(t, [_q(t, x) for x in texts], assumption=COMMANDS_FINISH)
    assert [r.status for r in rs] == [Status.HOLDS] * 5 + [Status.VIOLATED]
    cex = rs[-1].trace
    assert cex is not None and cex.kind == "counterexample"
    assert t.trace is not None and t.trace.command_step["uav_grab"] in cex.states[-1].active
    assert replay_problems(cex, t.grafcet) == []
    assert rs[2].trace is not None and rs[2].trace.kind == "witness"
    assert dict(rs[2].trace.states[-1].values)["ugv_dropDone"] is True


@pytest.mark.parametrize("backend", ["embedded", "explicit"])
def test_lasso_counterexample_of_a_response_property(backend: str) -> None:
    t = target("mini_handover.json")
    (r,) = get_checker(backend).check(
        t, [_q(t, "AF (ended(ugv) & ended(uav))")], assumption=NO_ASSUMPTION
    )
    assert r.status is Status.VIOLATED
    tr = r.trace
    assert tr is not None and tr.loop_start is not None
    # the lasso's last state is the loop's first; on the loop the missions never both end
    assert _situation(tr.states[-1]) == _situation(tr.states[tr.loop_start])
    assert len(tr.states) - 1 > tr.loop_start
    assert any(s.active for s in tr.states[tr.loop_start :])
    assert replay_problems(tr, t.grafcet) == []


@pytest.mark.parametrize("backend", ["embedded", "explicit"])
def test_fair_lasso_covers_every_justice_constraint(backend: str) -> None:
    # mutual wait: u0 and a0 stay active forever (their exits need the other's Done), and the
    # fair path must show u0Finished and a0Finished true on some event of the loop
    t = target("mutual_wait.json")
    (r,) = get_checker(backend).check(t, [_q(t, "AF done(u0)")], assumption=COMMANDS_FINISH)
    assert r.status is Status.VIOLATED
    tr = r.trace
    assert tr is not None and tr.loop_start is not None
    loop_inputs = [dict(s.inputs) for s in tr.states[tr.loop_start + 1 :]]
    assert any(i.get("u0Finished") for i in loop_inputs)
    assert any(i.get("a0Finished") for i in loop_inputs)
    assert replay_problems(tr, t.grafcet) == []


def test_timeout_is_a_verdict_never_holds() -> None:
    t = target("mini_handover.json")
    rs = EmbeddedChecker().check(t, [_q(t, "AG !error")], timeout=1e-9)
    assert [r.status for r in rs] == [Status.TIMEOUT]
    assert "timeout" in rs[0].message


def test_an_integer_input_takes_every_value_of_its_range() -> None:
    g = Grafcet(
        "intin",
        (Step("1", True), Step("2"), Step("3")),
        (
            Transition("t", ("1",), ("2",), Cmp("=", IntVar("k"), IntConst(3))),
            Transition("u", ("1",), ("3",), Cmp(">", IntVar("k"), IntConst(3))),
        ),
        (VarDecl("k", VarKind.INPUT, IntRange(0, 3)),),
    )
    t = Target(g)
    for name in ("embedded", "explicit"):
        got = get_checker(name).check(t, [_q(t, "EF X2"), _q(t, "EF X3")], assumption=NO_ASSUMPTION)
        # k = 3 is in the range, k > 3 is not: no event takes step 3
        assert [r.status for r in got] == [Status.HOLDS, Status.VIOLATED], name
        assert got[0].states == 2


def test_unknown_strategy_is_refused() -> None:
    with pytest.raises(ValueError, match="strategy"):
        EmbeddedChecker(strategy="magic")


def test_corpus_is_large_enough() -> None:
    assert len(CASES) >= 60


def test_memory_error_is_memout(monkeypatch: pytest.MonkeyPatch) -> None:
    import grafcet2smv.check.embedded.checker as mod

    def boom(*args: object, **kwargs: object) -> None:
        raise MemoryError

    monkeypatch.setattr(mod, "_model", boom)  # whichever model the GRAFCET gets
    t = target("mini_handover.json")
    (r,) = EmbeddedChecker().check(t, [_q(t, "AG !error")])
    assert r.status is Status.MEMOUT and r.trace is None


def test_a_state_count_too_large_for_a_double_is_unknown_not_a_crash() -> None:
    from grafcet2smv.check.embedded.bdd import count_states, new_manager

    bdd = new_manager()
    bdd.declare(*(f"b{i}" for i in range(1100)))
    u = bdd.var("b0")
    assert count_states(bdd, u, 10) == 2**9
    assert count_states(bdd, bdd.true, 52) == 2**52
    # CUDD counts in a double: 2^1099 overflows it, and past 2^53 it may round
    assert count_states(bdd, u, 1100) is None
    assert count_states(bdd, bdd.var("b1") | bdd.var("b2"), 62) is None


def test_a_low_path_is_the_least_assignment_in_the_manager_order() -> None:
    # one walk down the graph (complemented edges included) against every assignment
    import itertools
    import random

    from grafcet2smv.check.embedded.bdd import new_manager, pick_low

    bdd = new_manager()
    names = [f"v{i}" for i in range(6)]
    bdd.declare(*names)
    order = sorted(names, key=bdd.level_of_var)
    rng = random.Random(7)
    for _ in range(400):
        u = bdd.false
        for _ in range(rng.randint(1, 4)):
            term = bdd.true
            for v in rng.sample(names, rng.randint(1, 4)):
                term &= bdd.var(v) if rng.random() < 0.5 else ~bdd.var(v)
            u |= term
        if rng.random() < 0.5:
            u = ~u
        if u == bdd.false:
            continue
        path = pick_low(bdd, u)
        assert path is not None
        got = {v: path.get(v, False) for v in names}
        assert bdd.let(got, u) == bdd.true
        least = next(
            dict(zip(order, bits, strict=True))
            for bits in itertools.product((False, True), repeat=len(order))
            if bdd.let(dict(zip(order, bits, strict=True)), u) == bdd.true
        )
        assert got == least
