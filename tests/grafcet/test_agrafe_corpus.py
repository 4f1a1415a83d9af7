"""Every AGRAFE corpus file imports, or is refused naming the element and the reason.

The corpus (tests/data/agrafe, MIT) is the AGRAFE project's GRAFCET-instances
library; docs/import.md lists the refusals. Each import round-trips through
the JSON model format.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from grafcet2smv.errors import ModelError
from grafcet2smv.grafcet.agrafe import UNSUPPORTED, import_agrafe, parse_int_ranges
from grafcet2smv.grafcet.expr import And, Not, Var
from grafcet2smv.grafcet.io import grafcet_from_json, grafcet_to_json, load_grafcet
from grafcet2smv.grafcet.model import ContinuousAction, VarKind
from grafcet2smv.grafcet.outputs import input_outputs

CORPUS = Path(__file__).resolve().parents[1] / "data" / "agrafe"
FILES = sorted(CORPUS.glob("*.grafcet"))

# integers whose range the model does not fix exactly: the ranges given, as a user would
RANGES = {
    "productionSystem__grafcet.productionSystem.v1__productionSystem": ["kE=0..5"],
    "productionSystem__grafcet.productionSystem.v2__productionSystem": ["kE=0..5"],
    "productionSystem__grafcet.productionSystem.v3__productionSystem": ["kE=0..5"],
    "satisfiabilityOfConditions__sastisfiabilityOfConditionsExample": [
        "e3=0..10",
        "e5=0..10",
        "e6=0..10",
    ],
    "testInstances_transitions__flawedTransitions3": ["x=-1..6"],
    "testInstances_transitions__flawedTransitions5": ["x1=0..10", "x2=0..10"],
    **{
        f"qualityControlPlantSchumacherVerified__{name}": [
            "K2=0..4",
            "K3=0..6",
            "K51=0..6",
            "K52=0..6",
            "K71=0..6",
            "K72=0..1",
        ]
        for name in ("plant", "plant2", "copy__plant")
    },
}

# refused: (XMI path of the element, what the error says)
REFUSED = {
    "qualityControlPlantSchumacher__plant": (
        "//@partialGrafcets.2/@actionTypes.0",
        "the ContinuousAction writes internal 'Station1_fertig'",
    ),
    "testInstances_hierarchicalConflicts__hierarchicalConflict0": (
        "//@partialGrafcets.0/@transitions.0",
        "unsupported: transition G1_T1 has no upstream step (a source transition)",
    ),
    "testInstances_reachability__stepReachability4": (
        "//@partialGrafcets.0/@synchronizations.0",
        "a synchronization links steps to steps",
    ),
    "testInstances_transitions__flawedTransitions4": (
        "//@partialGrafcets.0/@actionTypes.0/@term",
        "AGRAFE constraint StoredActionCondType",
    ),
}


def _stem(p: Path) -> str:
    return p.name.removesuffix(".grafcet")


def test_the_corpus_is_all_there() -> None:
    assert len(FILES) == 41
    assert (CORPUS / "LICENSE").read_text().startswith("MIT License")
    assert set(REFUSED) | set(RANGES) <= {_stem(f) for f in FILES}


@pytest.mark.parametrize("path", FILES, ids=_stem)
def test_each_corpus_file_imports_or_is_refused_with_its_element(
    path: Path, tmp_path: Path
) -> None:
    ranges = parse_int_ranges(RANGES.get(_stem(path), []))
    refusal = REFUSED.get(_stem(path))
    if refusal is not None:
        with pytest.raises(ModelError) as info:
            import_agrafe(path, ranges, accept=UNSUPPORTED)
        err = info.value
        assert err.path == refusal[0] and refusal[1] in err.message, str(err)
        assert err.line is not None and err.column is not None
        return
    imported = import_agrafe(path, ranges, accept=UNSUPPORTED)
    g = imported.grafcet
    assert g.steps and g.initial_steps
    # every element is located in the XMI
    for s in g.steps:
        loc = imported.locate(f"step {s.name}")
        assert loc is not None and loc.path.startswith("//@") and loc.line and loc.column
    for t in g.transitions:
        assert imported.locate(f"transition {t.name}") is not None
    for i, a in enumerate(g.actions):
        loc = imported.locate(f"action {i} of step {a.step}")
        assert loc is not None and "/@actionTypes." in loc.path
    for v in g.variables:
        assert imported.locate(f"variable {v.name}") is not None
    # the JSON form reads back to the same model
    text = grafcet_to_json(g)
    assert grafcet_from_json(text, "x.grafcet.json", accept=UNSUPPORTED) == g
    out = tmp_path / "m.grafcet.json"
    out.write_text(text)
    assert load_grafcet(out) == g  # as check and export load it: validated, nothing deferred
    assert import_agrafe(path, ranges).grafcet == g


def test_integer_ranges_are_needed_where_the_model_does_not_fix_them() -> None:
    path = CORPUS / "testInstances_transitions__flawedTransitions3.grafcet"
    with pytest.raises(ModelError, match=r"give --int-range x=LO\.\.HI"):
        import_agrafe(path)


def test_the_quality_control_plant_memorises_its_stored_outputs() -> None:
    path = CORPUS / "qualityControlPlantSchumacherVerified__plant.grafcet"
    imported = import_agrafe(path, parse_int_ranges(RANGES[_stem(path)]), accept=UNSUPPORTED)
    g = imported.grafcet
    assert g.variable_by_name["Handling1"].kind == VarKind.INTERNAL
    assert g.partial_by_name["G7"].enclosing == "G0_S16" and not g.forcing
    assert any("imported as internal" in n.message for n in imported.notes)


def test_production_system_v3_keeps_the_output_that_follows_its_inputs() -> None:
    """The corpus's one assignation condition on inputs: oPConv6 at step 503 of G5 is
    ¬(iPAtConv6Exit · iPAtConv6Part), kept as it is and located at its action type."""
    path = CORPUS / "productionSystem__grafcet.productionSystem.v3__productionSystem.grafcet"
    imported = import_agrafe(path, parse_int_ranges(RANGES[_stem(path)]), accept=UNSUPPORTED)
    g = imported.grafcet
    ((i, a),) = [(i, a) for i, a in enumerate(g.actions) if getattr(a, "output", "") == "oPConv6"]
    assert a == ContinuousAction(
        "G5_S503",
        "oPConv6",
        Not(And((Var("iPAtConv6Exit"), Var("iPAtConv6Part")))),
        "ContinuousAction 14",
    )
    loc = imported.locate(f"action {i} of step G5_S503")
    assert loc is not None and loc.path == "//@partialGrafcets.5/@actionTypes.12"
    text = path.read_text().splitlines()
    assert 'id="14" continuousActionType="assignationCondition"' in text[loc.line - 1]
    assert input_outputs(g) == {"oPConv6": ("iPAtConv6Exit", "iPAtConv6Part")}
    assert g.variable_by_name["oPConv6"].kind == VarKind.OUTPUT
