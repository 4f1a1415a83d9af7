"""Run the conformance corpus on every registered backend (external ones only where installed)."""

from __future__ import annotations

from functools import cache

import pytest

from grafcet2smv.check.base import REGISTRY, get_checker
from grafcet2smv.check.explain import replay_problems
from grafcet2smv.check.verdict import Result, Status
from grafcet2smv.grafcet.semantics import initial_situation
from tests.check.corpus import CASES, Case, groups, query, target

ALWAYS = ("embedded", "explicit")


def _backend_or_skip(name: str):  # type: ignore[no-untyped-def]
    if name in ALWAYS:
        return get_checker(name)
    checker = get_checker(name)  # an import error of a backend module is a failure, not a skip
    av = checker.available()
    if not av.found:
        pytest.skip(f"SKIPPED LOUDLY: backend {name!r} is not installed here: {av.message}")
    return checker


@cache
def _results(backend: str, model: str, assumption: str) -> dict[str, Result]:
    cases = groups()[(model, assumption)]
    checker = get_checker(backend)
    rs = checker.check(target(model), [query(c) for c in cases], assumption=assumption, timeout=60)
    return {c.name: r for c, r in zip(cases, rs, strict=True)}


@pytest.mark.parametrize("backend", list(REGISTRY))
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_corpus(backend: str, case: Case) -> None:
    _backend_or_skip(backend)
    r = _results(backend, case.model, case.assumption)[case.name]
    if backend not in ALWAYS and r.status is Status.UNSUPPORTED:
        # an external backend may lack a capability; it must say so, never guess
        assert r.message, "UNSUPPORTED without a reason"
        return
    assert r.status.value == case.expected, (
        f"{case.formula}: {r.status.value} ({r.message}); {case.why}"
    )
    assert r.assumption == case.assumption
    if r.trace is not None:
        t = target(case.model)
        first = r.trace.states[0]
        assert first.active == initial_situation(t.grafcet).active
        assert replay_problems(r.trace, t.grafcet) == []


def test_corpus_has_both_verdicts_and_assumptions() -> None:
    verdicts = {c.expected for c in CASES}
    assert verdicts == {"HOLDS", "VIOLATED"}
    assert {c.assumption for c in CASES} == {"commands-finish", "none"}
    assert len({c.name for c in CASES}) == len(CASES)
