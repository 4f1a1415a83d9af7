"""The relational model of collapsible GRAFCETs agrees with the micro-step event function."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target
from grafcet2smv.check.embedded import EmbeddedChecker
from grafcet2smv.check.embedded.clock import Clock
from grafcet2smv.check.embedded.encoding import encode
from grafcet2smv.check.embedded.relational import RelationalModel, build_relational
from grafcet2smv.check.explain import replay_problems
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.grafcet.collapse import collapse
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet
from tests.static.plans import random_plan


def _formulas(target: Target) -> list[str]:
    tm = target.trace
    assert tm is not None
    cmds = list(tm.command_step)
    ended = " & ".join(f"ended({v})" for v in tm.mission_steps)
    out = [f"AG EF ({ended})", f"AF ({ended})", f"EG !({ended})", f"EF EG !({ended})"]
    for a, b in zip(cmds, cmds[1:] + cmds[:1], strict=True):
        out += [
            f"AG !(active({a}) & active({b}))",
            f"AG (active({a}) -> AF done({b}))",
            f"A [ !done({a}) U done({b}) ]",
            f"EX active({a})",
            f"AX AX !active({b})",
            f"EF (active({a}) & EX EX done({b}))",
        ]
    out += [f"EF {v}" for v in tm.condition_var.values()]
    return out


@pytest.mark.parametrize("seed", range(40))
def test_relational_agrees_with_the_event_function(seed: int) -> None:
    target = Target.of_plan(plan_to_grafcet(random_plan(seed, max_missions=3, max_len=3)))
    qs = [
        Query(t, resolve(parse_ctl(t), target.grafcet, target.trace), t) for t in _formulas(target)
    ]
    for assumption in (COMMANDS_FINISH, NO_ASSUMPTION):
        new = EmbeddedChecker(strategy="collapsed").check(target, qs, assumption=assumption)
        old = EmbeddedChecker(strategy="linear").check(target, qs, assumption=assumption)
        for q, a, b in zip(qs, new, old, strict=True):
            assert a.status == b.status, f"{q.text} under {assumption}"
            assert a.states == b.states
            if a.trace is not None:
                assert replay_problems(a.trace, target.grafcet) == [], q.text


def test_plans_get_the_relational_model() -> None:
    """The default strategy builds the relational model for a plan (so the test above compares it)."""
    target = Target.of_plan(plan_to_grafcet(random_plan(3)))
    enc = encode(target.grafcet, collapsed=collapse(target.grafcet))
    model = build_relational(enc, (), Clock(None))
    assert isinstance(model, RelationalModel) and model.parts
