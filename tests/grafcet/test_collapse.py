"""The collapsed event (grafcet/collapse.py) equals the reference micro-step semantics."""

from __future__ import annotations

import itertools
import random

import pytest

from grafcet2smv.grafcet import semantics as sem
from grafcet2smv.grafcet.collapse import NotCollapsible, collapse, end_situation
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet
from tests.export import models
from tests.static.plans import random_plan


def _situations(g, rng: random.Random, limit: int):
    """Yield situations: every subset of steps when few, else random ones (unreachable included)."""
    steps = [s.name for s in g.steps]
    internals = [v.name for v in g.internals]
    bits = len(steps) + len(internals)
    if bits <= 10:
        for code in itertools.product((False, True), repeat=bits):
            yield (
                frozenset(s for s, b in zip(steps, code, strict=False) if b),
                dict(zip(internals, code[len(steps) :], strict=True)),
            )
        return
    for _ in range(limit):
        yield (
            frozenset(s for s in steps if rng.random() < 0.4),
            {v: rng.random() < 0.5 for v in internals},
        )


@pytest.mark.parametrize("seed", range(60))
def test_collapsed_event_equals_reference(seed: int) -> None:
    g = plan_to_grafcet(random_plan(seed, max_missions=3, max_len=3, max_total=6)).grafcet
    ce = collapse(g)
    rng = random.Random(seed)
    names = [v.name for v in g.inputs]
    checked = 0
    for active, values in _situations(g, rng, 200):
        sit = sem.Situation(active, tuple((v.name, values[v.name]) for v in g.internals))
        vectors = (
            itertools.product((False, True), repeat=len(names))
            if len(names) <= 4
            else ([rng.random() < 0.6 for _ in names] for _ in range(12))
        )
        for vec in vectors:
            inputs = dict(zip(names, vec, strict=True))
            ref = sem.event(g, sit, inputs)
            assert ref.error is None, ref.detail  # the class has no error states
            got_active, got_values = end_situation(ce, active, values, inputs)
            assert got_active == ref.situation.active, (sit, inputs)
            assert got_values == ref.situation.env, (sit, inputs)
            checked += 1
    assert checked >= 16


def test_circular_wait_never_fires() -> None:
    """A circular wait is the least solution: neither waiting transition fires."""
    from grafcet2smv.plan.model import Command, Mission, Plan, Vehicle

    plan = Plan(
        vehicles=(Vehicle(id="a", type="UGV"), Vehicle(id="b", type="UGV")),
        missions=(
            Mission(vehicle="a", commands=(Command(id="a1", command="go", conditions=("b1",)),)),
            Mission(vehicle="b", commands=(Command(id="b1", command="go", conditions=("a1",)),)),
        ),
    )
    g = plan_to_grafcet(plan).grafcet
    ce = collapse(g)
    assert any(ce.cyclic(c) for c in ce.order)
    sit = sem.initial_situation(g)
    inputs = {v.name: True for v in g.inputs}
    active, _ = end_situation(ce, sit.active, sit.env, inputs)
    assert active == sem.event(g, sit, inputs).situation.active == sit.active


@pytest.mark.parametrize(
    ("model", "why"),
    [
        (models.sync, "synchronises"),
        (models.selection, "several outgoing"),
        (models.conflict, "synchronises|stored action"),
        (models.unstable, "cycle|several|more than one"),
        (models.edges, "receptivity|several"),
    ],
)
def test_outside_the_class_is_refused_with_a_reason(model, why: str) -> None:
    with pytest.raises(NotCollapsible, match=why):
        collapse(model())
