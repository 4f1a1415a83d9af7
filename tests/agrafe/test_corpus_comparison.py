"""The exact check against AGRAFE's results, instance by instance over the corpus.

Every difference must have a reason (docs/agrafe.md); every fact only the
exact check finds must have a witness that replays in the reference
semantics. The industrial instances run in bench/agrafe.py (they take
minutes); here they are named, so that none drops out unnoticed.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grafcet2smv.verify.agrafe_compare import (
    REASONS,
    Instance,
    _key,
    compare_instance,
    result_files,
)

CORPUS = Path(__file__).resolve().parents[1] / "data" / "agrafe"
RANGES = json.loads((CORPUS / "ranges.json").read_text())
WITH_RESULTS = sorted(m for m in CORPUS.glob("*.grafcet") if result_files(m))
INDUSTRIAL = {  # compared in bench/agrafe.py, not in the unit tests (minutes each)
    "productionSystem__grafcet.productionSystem.v3__productionSystem",
    "qualityControlPlantSchumacherVerified__plant",
    "qualityControlPlantSchumacher__plant",
}
SMALL = [m for m in WITH_RESULTS if m.name.removesuffix(".grafcet") not in INDUSTRIAL]
REFUSED = {  # refused at import (docs/import.md): the comparison says so, never compares
    "testInstances_hierarchicalConflicts__hierarchicalConflict0",
    "testInstances_reachability__stepReachability4",
    "testInstances_transitions__flawedTransitions4",
}

_cache: dict[str, Instance] = {}


def _run(model: Path) -> Instance:
    name = model.name.removesuffix(".grafcet")
    if name not in _cache:
        _cache[name] = compare_instance(model, RANGES.get(name, []), timeout=60)
    return _cache[name]


def test_every_instance_with_results_is_accounted_for() -> None:
    names = {m.name.removesuffix(".grafcet") for m in WITH_RESULTS}
    assert INDUSTRIAL <= names
    assert len(WITH_RESULTS) == 33
    assert len(SMALL) == 30


@pytest.mark.parametrize("model", SMALL, ids=lambda m: m.name.split("__")[-1])
def test_every_difference_has_a_reason(model: Path) -> None:
    inst = _run(model)
    if inst.name in REFUSED:
        assert inst.refused and inst.comparison is None
        return
    assert inst.comparison is not None, inst.undecided
    assert inst.comparison.splits, "AGRAFE's results gave nothing to compare"
    for s in inst.comparison.splits:
        for x in (*s.agrafe_only, *s.exact_only):
            key = _key(s.kind, x)
            assert key in inst.reasons, f"{inst.name}: unexplained difference {key} ({s.source})"
            assert inst.reasons[key] in REASONS


def _split(name: str, kind: str, source_part: str):  # type: ignore[no-untyped-def]
    inst = _run(CORPUS / f"{name}.grafcet")
    assert inst.comparison is not None
    (s,) = [s for s in inst.comparison.splits if s.kind == kind and source_part in s.source]
    return inst, s


def test_two_initial_partials_are_concurrent_agrafe_misses_it() -> None:
    inst, s = _split(
        "testInstances_reachability__stepReachability6", "concurrent pair", "Concurrency"
    )
    assert s.exact_only == {frozenset({"1", "3"})}
    assert inst.reasons["concurrent pair 1,3"] == "parallel-partials"
    assert "pair 1,3" in inst.witnessed


def test_a_write_in_a_parallel_branch_reaches_what_agrafe_calls_unreached() -> None:
    inst, s = _split(
        "testInstances_conflictingActions__conflictingActions3", "reachable step", "_AI_conflict"
    )
    assert "5" in s.exact_only and "step 5" in inst.witnessed
    _, never = _split(
        "testInstances_conflictingActions__conflictingActions3", "transition never fires", "veri"
    )
    assert never.agrafe_only == {"3"}
    assert inst.reasons["transition never fires 3"] == "fires"


def test_a_race_of_mutually_exclusive_receptivities_is_a_false_alarm() -> None:
    inst, s = _split(
        "testInstances_conflictingActions__conflictingActions7", "race on variable", "veri"
    )
    assert s.agrafe_only == {"x"} and not s.both
    assert inst.reasons["race on variable x"] == "over-approximation"


def test_activation_actions_of_initial_steps_do_not_run() -> None:
    inst, s = _split(
        "testInstances_transitions__flawedTransitions2", "transition never fires", "veri"
    )
    assert s.exact_only == {"1"}
    assert inst.reasons["transition never fires 1"] == "initial-activation"


def test_a_step_passed_through_is_not_reachable_in_a_stable_situation() -> None:
    inst, s = _split(
        "testInstances_hierarchicalConflicts__hierarchicalConflict1",
        "reachable step",
        "Concurrency",
    )
    assert s.agrafe_only == {"21"}
    assert inst.reasons["reachable step 21"] == "transient-only"


def test_a_selection_race_needs_two_transitions_leaving_one_step() -> None:
    # the plant's race on K2: 202 -> 201 (K2 := 0) and 202 -> 203 (K2 := K2 + 1) fire together
    from grafcet2smv.grafcet.expr import TRUE, Const
    from grafcet2smv.grafcet.model import Grafcet, Step, StoredAction, Transition
    from grafcet2smv.verify.agrafe_compare import _selection_race

    def model(transitions: tuple[Transition, ...]) -> Grafcet:
        steps = (Step("1", True), Step("2"), Step("3"))
        writes = (
            StoredAction("2", "k", Const(True), "activation"),
            StoredAction("3", "k", Const(False), "activation"),
        )
        return Grafcet("g", steps, transitions, (), writes)

    selection = (Transition("a", ("1",), ("2",), TRUE), Transition("b", ("1",), ("3",), TRUE))
    split = (Transition("a", ("1",), ("2", "3"), TRUE),)
    assert _selection_race(model(selection), "k")
    assert not _selection_race(model(split), "k")  # one transition: concurrent steps
    assert not _selection_race(model(selection), "other")
