"""The bare-GRAFCET analyses: hand-made GRAFCETs with known answers, and random ones checked
against an explicit exploration with the reference semantics."""

from __future__ import annotations

import random

import pytest
from hypothesis import HealthCheck, given, settings

from grafcet2smv.check.explain import replay_problems
from grafcet2smv.check.verdict import Status
from grafcet2smv.grafcet.expr import Cmp, IntConst, IntVar
from grafcet2smv.grafcet.model import (
    Grafcet,
    IntRange,
    Step,
    StoredAction,
    Transition,
    VarDecl,
    VarKind,
)
from grafcet2smv.grafcet.parse import parse_expr
from grafcet2smv.grafcet.semantics import event
from grafcet2smv.verify.bare import analyse
from tests.check.hier_random import hierarchical
from tests.check.int_random import edge_chain, with_int_inputs
from tests.check.station_random import stations
from tests.verify.bare_explicit import explore


def E(text: str):
    return parse_expr(text, set())


def inputs(*names: str, comment: str = "") -> tuple[VarDecl, ...]:
    return tuple(VarDecl(n, VarKind.INPUT, comment=comment) for n in names)


def by_id(a):
    return {r.property: r for r in a.results}


def model(steps, transitions, variables=(), actions=(), initial=("1",)) -> Grafcet:
    return Grafcet(
        "g",
        tuple(Step(s, s in initial) for s in steps),
        tuple(Transition(n, tuple(p), tuple(q), E(r)) for n, p, q, r in transitions),
        tuple(variables),
        tuple(actions),
    )


SELECTION = model(
    ["1", "2", "3"],
    [
        ("t1", "1", "2", "a"),
        ("t2", "1", "3", "!a & b"),
        ("t3", "2", "1", "!a & !b"),
        ("t4", "3", "1", "!a & !b"),
    ],
    inputs("a", "b", "c"),
)
PARALLEL = model(
    ["1", "2", "3", "4"],
    [("t1", "1", "23", "a"), ("t2", "2", "4", "b"), ("t3", "34", "1", "c")],
    inputs("a", "b", "c"),
)


def test_a_selection_makes_its_branches_exclusive() -> None:
    a = analyse(SELECTION, exclusive=[("2", "3")])
    assert a.complete and a.reachable_steps == {"1", "2", "3"} and not a.unreachable_steps
    assert a.concurrent_pairs == frozenset()
    assert by_id(a)["steps-exclusive[2,3]"].status is Status.HOLDS
    assert a.maximal_count == 3 and set(a.maximal_situations) == {
        frozenset({"1"}),
        frozenset({"2"}),
        frozenset({"3"}),
    }
    assert a.never_fired == frozenset() and a.unstable is Status.HOLDS and a.dead is Status.HOLDS


def test_a_parallel_split_makes_its_branches_concurrent_with_witnesses() -> None:
    a = analyse(PARALLEL, exclusive=[("2", "3"), ("1", "4")])
    assert a.concurrent_pairs == {frozenset({"2", "3"}), frozenset({"3", "4"})}
    r = by_id(a)["steps-exclusive[2,3]"]
    assert r.status is Status.VIOLATED and r.trace is not None
    assert {"2", "3"} <= r.trace.states[-1].active and not replay_problems(r.trace, PARALLEL)
    assert by_id(a)["steps-exclusive[1,4]"].status is Status.HOLDS
    for pair, trace in a.pair_traces.items():
        assert pair <= trace.states[-1].active and not replay_problems(trace, PARALLEL)
    assert set(a.pair_traces) == a.concurrent_pairs
    assert set(a.maximal_situations) == {
        frozenset({"1"}),
        frozenset({"2", "3"}),
        frozenset({"3", "4"}),
    }


def test_a_never_true_receptivity_never_fires_and_its_step_is_unreachable() -> None:
    g = model(
        ["1", "2", "3"],
        [("t1", "1", "2", "a & !a"), ("t2", "2", "3", "1"), ("t3", "1", "1", "b")],
        inputs("a", "b"),
    )
    a = analyse(g)
    assert a.never_fired == {"t1", "t2"} and a.fired == {"t3"}
    assert a.unreachable_steps == {"2", "3"} and a.reachable_steps == {"1"}
    r = by_id(a)["transition-can-fire[t3]"]
    assert r.status is Status.HOLDS and r.trace is not None
    last = r.trace.states[-1]
    out = event(g, *_start(r.trace), dict(last.inputs))
    assert "t3" in out.fired


def _start(trace):
    from grafcet2smv.grafcet.semantics import Situation

    prev = trace.states[-2]
    return (Situation(prev.active, prev.values),)


def test_a_step_passed_through_is_unreachable_but_its_exit_fires() -> None:
    g = model(
        ["1", "2", "3"],
        [("t1", "1", "2", "a"), ("t2", "2", "3", "1"), ("t3", "3", "1", "b")],
        inputs("a", "b"),
    )
    a = analyse(g)
    assert a.unreachable_steps == {"2"} and "2" in a.transient_steps
    assert "only within transient evolutions" in by_id(a)["step-reachable[2]"].message
    assert a.never_fired == frozenset()
    assert "micro-step 2" in by_id(a)["transition-can-fire[t2]"].message


def test_a_step_after_an_activation_link_is_linked_and_one_without_a_path_is_not() -> None:
    from grafcet2smv.grafcet.model import Partial

    g = Grafcet(
        "g",
        (Step("1", True), Step("2"), Step("11", activation_link=True), Step("12"), Step("13")),
        (
            Transition("t1", ("1",), ("2",), E("a")),
            Transition("u1", ("11",), ("12",), E("b")),
            Transition("u2", ("12",), ("11",), E("1")),
        ),
        inputs("a", "b"),
        (),
        (Partial("G0", ("1", "2")), Partial("P", ("11", "12", "13"), "2")),
    )
    r = by_id(analyse(g))
    passed, alone = r["step-reachable[12]"], r["step-reachable[13]"]
    assert passed.status is Status.VIOLATED and alone.status is Status.VIOLATED
    assert "within transient evolutions" in passed.message and "no path" not in passed.message
    assert "no path of transitions" in alone.message


def test_a_race_is_found_per_variable_with_its_trace() -> None:
    g = model(
        ["1", "2", "3"],
        [("t1", "1", "23", "a"), ("t2", "23", "1", "b")],
        inputs("a", "b") + (VarDecl("x", VarKind.INTERNAL), VarDecl("y", VarKind.INTERNAL)),
        (
            StoredAction("2", "x", E("1"), "activation"),
            StoredAction("3", "x", E("0"), "activation"),
            StoredAction("2", "y", E("1"), "activation"),
            StoredAction("3", "y", E("1"), "activation"),
        ),
    )
    a = analyse(g)
    assert a.races == {"x"}
    r = by_id(a)["no-race[x]"]
    assert r.status is Status.VIOLATED and r.trace is not None
    assert r.trace.states[-1].error == "conflict" and not replay_problems(r.trace, g)
    assert by_id(a)["no-race[y]"].status is Status.HOLDS
    # the conflict is an error sink: steps 2 and 3 are never stable, t2 never fires
    assert a.unreachable_steps == {"2", "3"} and a.never_fired == {"t2"}


def test_an_out_of_range_write_is_reported() -> None:
    g = model(
        ["1", "2"],
        [("t1", "1", "2", "a"), ("t2", "2", "1", "b")],
        inputs("a", "b") + (VarDecl("n", VarKind.INTERNAL, IntRange(0, 2), 0),),
        (StoredAction("2", "n", parse_expr("n + 1", {"n"}, want="int"), "activation"),),
    )
    a = analyse(g)
    assert a.range_errors == {"n"}
    r = by_id(a)["in-range[n]"]
    assert r.status is Status.VIOLATED and r.trace is not None
    assert r.trace.states[-1].error == "range" and not replay_problems(r.trace, g)


def test_instability_is_found_with_the_cycle() -> None:
    g = model(["1", "2"], [("t1", "1", "2", "a"), ("t2", "2", "1", "a")], inputs("a"))
    a = analyse(g)
    r = by_id(a)["stable"]
    assert a.unstable is Status.VIOLATED and r.trace is not None
    assert r.trace.states[-1].error == "unstable" and "cycles through" in r.message
    assert not replay_problems(r.trace, g)


def test_a_final_transition_leaves_a_dead_situation() -> None:
    g = model(["1", "2"], [("t1", "1", "2", "a"), ("t2", "2", "", "b")], inputs("a", "b"))
    a = analyse(g)
    assert a.dead is Status.VIOLATED and a.dead_situations == (frozenset(),)
    r = by_id(a)["no-dead-situation"]
    assert r.trace is not None and r.trace.states[-1].active == frozenset()


def test_a_quiet_situation_that_waits_for_a_rising_edge_is_not_dead() -> None:
    # after 1 -> 2 on a rising edge of a, no event fires while a stays high; a later one does
    g = model(["1", "2"], [("t1", "1", "2", "rise(a)"), ("t2", "2", "1", "rise(a)")], inputs("a"))
    a = analyse(g)
    assert a.dead is Status.HOLDS and a.complete


def test_an_event_action_that_enables_a_transition_runs_in_the_first_micro_step() -> None:
    # nothing fires from {1} while v is false, but the event rise(a) sets v in the first
    # micro-step of the event, and t1 fires in the second: {1} is not dead, {2} is
    g = model(
        ["1", "2"],
        [("t1", "1", "2", "v")],
        inputs("a") + (VarDecl("v", VarKind.INTERNAL),),
        (StoredAction("1", "v", E("1"), "event", condition=E("rise(a)")),),
    )
    a = analyse(g)
    assert a.complete and a.reachable_steps == {"1", "2"} and a.fired == {"t1"}
    assert "micro-step 2" in by_id(a)["transition-can-fire[t1]"].message
    assert a.dead is Status.VIOLATED and a.dead_situations == (frozenset({"2"}),)
    assert not replay_problems(by_id(a)["step-reachable[2]"].trace, g)


def test_two_event_actions_writing_different_values_race() -> None:
    g = model(
        ["1", "2"],
        [("t1", "1", "2", "b"), ("t2", "2", "1", "!b")],
        inputs("a", "b") + (VarDecl("v", VarKind.INTERNAL),),
        (
            StoredAction("2", "v", E("1"), "event", condition=E("rise(a)")),
            StoredAction("2", "v", E("0"), "event", condition=E("rise(a) & !b")),
        ),
    )
    a = analyse(g)
    assert a.complete and a.races == {"v"}
    r = by_id(a)["no-race[v]"]
    assert r.trace is not None and r.trace.states[-1].error == "conflict"
    assert "micro-step 1" in r.message and not replay_problems(r.trace, g)


def test_a_timeout_decides_nothing_as_holds() -> None:
    a = analyse(PARALLEL, timeout=1e-9)
    assert not a.complete and a.results
    assert all(r.status is Status.TIMEOUT for r in a.results)
    assert not a.reachable_steps and not a.fired and a.unstable is Status.TIMEOUT


def test_an_integer_input_and_its_previous_value_decide_the_steps() -> None:
    # 1 -[↑(x > 4)]-> 2 -[x < 3]-> 3 -[↑(x > 4)]-> 4: step 4 needs x to leave 4 and come back
    a = analyse(edge_chain())
    assert a.complete, a.message
    assert a.reachable_steps == {"1", "2", "3", "4"}
    assert ("2", "3") not in {tuple(sorted(p)) for p in a.concurrent_pairs}
    for r in a.results:
        if r.trace is not None:
            assert not replay_problems(r.trace, edge_chain()), r.property


def test_an_integer_input_compared_with_a_constant_out_of_its_range_never_fires() -> None:
    k = IntVar("k")
    g = Grafcet(
        "g",
        (Step("1", True), Step("2"), Step("3")),
        (
            Transition("t1", ("1",), ("2",), Cmp("=", k, IntConst(3))),
            Transition("t2", ("2",), ("3",), Cmp(">", k, IntConst(3))),
        ),
        (VarDecl("k", VarKind.INPUT, IntRange(0, 3)),),
    )
    a = analyse(g)
    assert a.complete, a.message
    assert a.reachable_steps == {"1", "2"} and a.never_fired == {"t2"}


def test_a_witness_through_a_delay_input_is_marked() -> None:
    g = model(
        ["1", "2"],
        [("t1", "1", "2", "a & d"), ("t2", "2", "1", "b")],
        inputs("a", "b") + inputs("d", comment="t1 delay elapsed (5 s)"),
    )
    a = analyse(g)
    assert "step-reachable[2]" in a.through_delay and "step-reachable[1]" not in a.through_delay
    assert "may be spurious" in by_id(a)["step-reachable[2]"].message


# -- random GRAFCETs against the explicit exploration ------------------------------------------


def random_grafcet(rng: random.Random) -> Grafcet:
    n = rng.randint(2, 5)
    steps = [str(i) for i in range(1, n + 1)]
    initial = set(rng.sample(steps, rng.choice((1, 1, 2))))
    atoms = ["a", "b", "!a", "!b", "v", "!v", "1", "rise(a)", "X1", "!X2"]
    trans = []
    for k in range(rng.randint(1, 6)):
        pre = rng.sample(steps, rng.choice((1, 1, 1, 2)))
        post = rng.sample(steps, rng.choice((0, 1, 1, 1, 2)))
        rec = " & ".join(rng.sample(atoms, rng.choice((1, 1, 2))))
        if rng.random() < 0.15:
            rec = "a & !a"
        trans.append(Transition(f"t{k}", tuple(pre), tuple(post), E(rec)))
    actions = []
    for _ in range(rng.randint(0, 6)):
        actions.append(
            StoredAction(
                rng.choice(steps),
                rng.choice(("v", "w")),
                E(rng.choice(("1", "0", "1", "0", "a", "!v"))),
                rng.choice(("activation", "deactivation")),
            )
        )
    return Grafcet(
        "random",
        tuple(Step(s, s in initial) for s in steps),
        tuple(trans),
        (
            VarDecl("a", VarKind.INPUT),
            VarDecl("b", VarKind.INPUT),
            VarDecl("v", VarKind.INTERNAL),
            VarDecl("w", VarKind.INTERNAL),
        ),
        tuple(actions),
    )


def random_event_grafcet(rng: random.Random) -> Grafcet:
    """Return a random flat GRAFCET with stored actions on events (and a bounded counter)."""
    g = random_grafcet(rng)
    steps = [s.name for s in g.steps]
    actions = list(g.stored_actions)
    for _ in range(rng.randint(1, 3)):
        actions.append(
            StoredAction(
                rng.choice(steps),
                rng.choice(("v", "w")),
                E(rng.choice(("1", "0", "!v", "b"))),
                "event",
                condition=E(rng.choice(("rise(a)", "rise(a) & b", "fall(b)"))),
            )
        )
    variables = g.variables
    if rng.random() < 0.5:
        variables += (VarDecl("n", VarKind.INTERNAL, IntRange(0, 2), 0),)
        actions.append(
            StoredAction(
                rng.choice(steps),
                "n",
                parse_expr("n + 1", {"n"}, want="int"),
                "event",
                condition=E("rise(a)"),
            )
        )
    return Grafcet("random", g.steps, g.transitions, variables, tuple(actions))


def assert_matches_explicit(g: Grafcet) -> None:
    want = explore(g)
    a = analyse(g, maximal_limit=100, dead_limit=100)
    assert a.complete, a.message
    assert a.reachable_steps == want.reachable_steps
    assert a.unreachable_steps == {s.name for s in g.steps} - want.reachable_steps
    assert a.transient_steps == want.transient_steps
    assert a.concurrent_pairs == want.concurrent_pairs
    assert set(a.maximal_situations) == want.maximal and a.maximal_count == len(want.maximal)
    assert a.fired == want.fired
    assert a.never_fired == {t.name for t in g.transitions} - want.fired
    assert a.races == want.races
    assert a.range_errors == want.range_errors
    assert (a.unstable is Status.VIOLATED) == want.unstable
    assert set(a.dead_situations) == want.dead
    assert (a.dead is Status.VIOLATED) == bool(want.dead)
    for r in a.results:  # every witness is a path the reference semantics replays
        if r.trace is not None:
            assert not replay_problems(r.trace, g), r.property


@pytest.mark.parametrize("seed", range(120))
def test_random_grafcets_match_the_explicit_exploration(seed: int) -> None:
    assert_matches_explicit(random_grafcet(random.Random(seed)))


@pytest.mark.parametrize("seed", range(120))
def test_random_grafcets_with_event_actions_match_the_explicit_exploration(seed: int) -> None:
    g = random_event_grafcet(random.Random(seed))
    assert any(a.when == "event" for a in g.stored_actions)
    assert_matches_explicit(g)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(with_int_inputs())
def test_random_grafcets_with_integer_inputs_match_the_explicit_exploration(g: Grafcet) -> None:
    # an integer input, its previous value (edges of comparisons, Prev in action values), a
    # Boolean input with edges, and integer stored actions on activation, deactivation, events
    assert_matches_explicit(g)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hierarchical())
def test_random_hierarchical_grafcets_match_the_explicit_exploration(g: Grafcet) -> None:
    assert_matches_explicit(g)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stations())
def test_random_coordinated_stations_match_the_explicit_exploration(g: Grafcet) -> None:
    # the chained fixpoint saturates the events of one station's inputs at a time, then
    # those with every input: the same points as breadth first, and witnesses across rings
    from grafcet2smv.check.embedded.bare import _input_groups, build_facts
    from grafcet2smv.check.embedded.clock import Clock

    facts = build_facts(g, Clock(None))
    assert len(_input_groups(facts)) >= 2 and facts.rings.ring(0) != facts.init  # one group's inputs
    assert_matches_explicit(g)


def test_the_codes_of_an_integer_input_are_exactly_its_range() -> None:
    from grafcet2smv.check.embedded.bare import _codes_upto
    from grafcet2smv.check.embedded.bdd import new_manager

    bdd = new_manager()
    bits = tuple(f"b{j}" for j in range(5))
    bdd.declare(*bits)
    for top in range(32):
        u = _codes_upto(bdd, bits, top)
        codes = {
            sum(1 << j for j, b in enumerate(bits) if a[b])
            for a in bdd.pick_iter(u, care_vars=set(bits))
        }
        assert codes == set(range(top + 1)), top


def test_an_exclusive_group_with_a_repeated_step_is_refused() -> None:
    with pytest.raises(ValueError, match="distinct steps"):
        analyse(PARALLEL, exclusive=[("1", "1")])
