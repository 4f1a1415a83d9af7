"""Static verdicts agree with the embedded model checker on generated plans."""

from __future__ import annotations

import itertools
import random

import pytest

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target, get_checker
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.static.decide import Decider
from grafcet2smv.static.happens_before import build
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet
from tests.static.plans import random_plan

N_PLANS = 240


def formulas(pg, rng: random.Random) -> list[str]:
    """Return the formulas to compare on one plan: every shape the static analysis decides."""
    plan = pg.plan
    cmds = list(plan.commands)
    vehicles = [m.vehicle for m in plan.missions]
    out = []
    for a, b in itertools.combinations(cmds, 2):
        if plan.mission_of[a] != plan.mission_of[b]:
            out.append(f"AG !(active({a}) & active({b}))")
    for c in cmds:
        out.append(f"EF active({c})")
        out.append(f"EF done({c})")
    for v in pg.grafcet.internals:
        out.append(f"EF {v.name}")
    ended = " & ".join(f"ended({v})" for v in vehicles)
    out += [f"AG EF ({ended})", f"AF ({ended})", f"EF ({ended})", "AG !error"]
    for v in vehicles:
        out.append(f"AG EF ended({v})")
        out.append(f"AF ended({v})")
    pairs = list(itertools.product(cmds, cmds))
    for a, b in rng.sample(pairs, min(6, len(pairs))):
        out.append(f"AG ((active({a}) | done({a})) -> AF done({b}))")
        out.append(f"AG (active({a}) -> AF done({b}))")
        out.append(f"AG (done({a}) -> AF done({b}))")
    for a, b in rng.sample(pairs, min(3, len(pairs))):
        if plan.mission_of[a] != plan.mission_of[b]:
            out.append(f"EF (active({a}) & active({b}))")
    return out


@pytest.fixture(scope="module")
def checker():
    return get_checker("embedded")


@pytest.mark.parametrize("chunk", range(8))
def test_static_agrees_with_model_checker(chunk: int, checker) -> None:
    compared = 0
    violated = 0
    for seed in range(chunk, N_PLANS, 8):
        plan = random_plan(seed)
        pg = plan_to_grafcet(plan)
        decider = Decider(pg, build(plan))
        rng = random.Random(seed)
        texts = formulas(pg, rng)
        for assumption in (COMMANDS_FINISH, NO_ASSUMPTION):
            queries, static = [], []
            for i, text in enumerate(texts):
                parsed = parse_ctl(text)
                r = decider.decide(f"q{i}", parsed, assumption)
                assert r is not None, f"static analysis should decide {text}"
                static.append(r)
                queries.append(Query(f"q{i}", resolve(parsed, pg.grafcet, pg.trace), text))
            mc = checker.check(Target.of_plan(pg), queries, assumption=assumption)
            for q, s, m in zip(queries, static, mc, strict=True):
                assert m.status.conclusive, (seed, q.text, m)
                assert s.status == m.status, (
                    f"seed {seed} ({assumption}): {q.text}: static {s.status.value} ({s.message}),"
                    f" model checker {m.status.value}\nplan: {plan.model_dump_json()}"
                )
                compared += 1
                violated += s.status == Status.VIOLATED
    assert compared > 0 and 0 < violated < compared  # both verdicts occur


def test_generated_plans_cover_cycles_and_conditions() -> None:
    plans = [random_plan(s) for s in range(N_PLANS)]
    assert len(plans) >= 200
    with_cycle = sum(bool(build(p).cycles()) for p in plans)
    with_conditions = sum(any(c.conditions for c in p.commands.values()) for p in plans)
    assert with_cycle >= 30
    assert with_conditions >= 150
    assert N_PLANS - with_cycle >= 100


def test_static_agrees_with_the_explicit_reference_checker() -> None:
    explicit = get_checker("explicit")
    compared = 0
    for seed in range(0, N_PLANS, 6):
        plan = random_plan(seed)
        pg = plan_to_grafcet(plan)
        decider = Decider(pg, build(plan))
        texts = formulas(pg, random.Random(seed))
        for assumption in (COMMANDS_FINISH, NO_ASSUMPTION):
            parsed = [parse_ctl(t) for t in texts]
            queries = [
                Query(f"q{i}", resolve(p, pg.grafcet, pg.trace), t)
                for i, (p, t) in enumerate(zip(parsed, texts, strict=True))
            ]
            results = explicit.check(Target.of_plan(pg), queries, assumption=assumption)
            for p, t, r in zip(parsed, texts, results, strict=True):
                s = decider.decide("q", p, assumption)
                assert s is not None and r.status.conclusive
                assert s.status == r.status, (seed, assumption, t, s.message)
                compared += 1
    assert compared > 1000
