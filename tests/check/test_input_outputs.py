"""A property reading an output that follows the event's inputs: UNSUPPORTED in every backend.

The output's value is not a function of a state (spec §3: outputs are computed
from X and V; states keep only the inputs edges need), so each checker and each
export refuses the property, naming the output and the input, and decides the
others; nothing computes the output as if its inputs were false.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from grafcet2smv.check.base import NO_ASSUMPTION, Query, Target, get_checker
from grafcet2smv.check.embedded.encoding import EncodingError, encode
from grafcet2smv.check.verdict import Result, Status
from grafcet2smv.cli.main import main
from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.export.gal import export_gal
from grafcet2smv.export.smv import export_smv
from grafcet2smv.grafcet.expr import TRUE, And, Not, Or, StepVar, Var
from grafcet2smv.grafcet.io import grafcet_to_json
from grafcet2smv.grafcet.model import ContinuousAction, Grafcet, VarDecl, VarKind
from tests.grafcet.test_input_outputs import model

from .test_agreement import SETTINGS, _agree, formulas, grafcets

TEXTS = [
    "AG (o -> X2)",  # reads o: refused
    "AG (p -> X2)",
    "EF X2",
    "EF (q & !o)",  # reads o under a connective: refused
    "AG (var(o) | !X2)",  # var(o): refused
    "AG (q <-> X2)",
]
EXPECTED = [
    Status.UNSUPPORTED,
    Status.HOLDS,
    Status.HOLDS,
    Status.UNSUPPORTED,
    Status.UNSUPPORTED,
    Status.HOLDS,
]


def queries(g: Grafcet, texts: list[str] = TEXTS) -> list[Query]:
    return [Query(f"q{k}", resolve(parse_ctl(t), g), t) for k, t in enumerate(texts)]


def named(r: Result) -> None:
    assert "output 'o'" in r.message and "input 'a'" in r.message, r.message


@pytest.mark.parametrize("backend", ["embedded", "explicit"])
def test_each_checker_refuses_exactly_the_properties_reading_the_output(backend: str) -> None:
    g = model()
    res = get_checker(backend).check(Target(g), queries(g), assumption=NO_ASSUMPTION)
    assert [r.status for r in res] == EXPECTED
    assert [r.property for r in res] == [f"q{k}" for k in range(len(TEXTS))]
    for r in res:
        assert r.backend == backend
        if r.status is Status.UNSUPPORTED:
            named(r)
        else:
            assert r.states is not None and r.states > 1


def test_the_embedded_checker_reports_each_result_as_it_is_decided() -> None:
    g = model()
    heard: list[str] = []
    res = get_checker("embedded").check(
        Target(g),
        queries(g),
        assumption=NO_ASSUMPTION,
        on_result=lambda r: heard.append(r.property),
    )
    assert sorted(heard) == sorted(r.property for r in res)


@pytest.mark.parametrize("backend", ["embedded", "explicit"])
def test_only_refused_properties_build_nothing_and_say_why(backend: str) -> None:
    g = model()
    res = get_checker(backend).check(
        Target(g), queries(g, ["AG o", "EF o"]), assumption=NO_ASSUMPTION
    )
    assert [r.status for r in res] == [Status.UNSUPPORTED] * 2
    for r in res:
        named(r)


def test_the_encoding_has_no_such_output_and_refuses_to_read_one() -> None:
    g = model()
    enc = encode(g)
    assert set(enc.outputs) == {"p", "q"}
    with pytest.raises(EncodingError, match="output 'o' reads input 'a'"):
        enc.bool_of(Or((Var("p"), Var("o"))))


def test_the_smv_export_refuses_the_property_and_defines_no_such_output() -> None:
    g = model()
    ex = export_smv(Target(g), queries(g), NO_ASSUMPTION, encoding="micro")
    refused = {p.query_id: p.refused for p in ex.properties if p.refused}
    assert set(refused) == {"q0", "q3", "q4"}
    assert all("output 'o' reads input 'a'" in why for why in refused.values())
    written = [p for p in ex.properties if not p.refused]
    assert [p.query_id for p in written] == ["q1", "q2", "q5"]
    assert all(p.name in ex.text for p in written)
    assert " o_o :=" not in ex.text and " o_p :=" in ex.text  # p is defined, o is not
    assert "o_o" not in ex.text.split("MODULE main", 1)[1]


def test_the_gal_export_refuses_the_property() -> None:
    g = model()
    ex = export_gal(Target(g), queries(g), NO_ASSUMPTION, encoding="micro")
    refused = {p.query_id for p in ex.properties if p.refused}
    assert refused == {"q0", "q3", "q4"}
    assert {p.query_id for p in ex.properties if not p.refused} == {"q1", "q2", "q5"}


@pytest.mark.parametrize("backend", ["nusmv", "its"])
def test_the_external_checkers_refuse_it_before_running_anything(backend: str) -> None:
    g = model()
    checker = get_checker(backend, path="/nonexistent/checker")
    res = checker.check(Target(g), queries(g, ["AG (o -> X2)"]), assumption=NO_ASSUMPTION)
    assert [r.status for r in res] == [Status.UNSUPPORTED]
    named(res[0])


def test_check_cli_answers_unsupported_with_exit_3(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "cond.grafcet.json"
    path.write_text(grafcet_to_json(model()))
    code = main(["check", str(path), "--ctl", "AG (o -> X2)", "--ctl", "EF X2", "-f", "json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 3
    statuses = {r["formula"]: r["verdict"] for r in out["results"]}
    assert statuses == {"AG (o -> X2)": "UNSUPPORTED", "EF X2": "HOLDS"}
    (msg,) = [r["message"] for r in out["results"] if r["verdict"] == "UNSUPPORTED"]
    assert "output 'o' reads input 'a'" in msg


@SETTINGS
@given(data=st.data())
def test_random_grafcets_with_conditioned_outputs_agree(data: st.DataObject) -> None:
    """The cross-check of the embedded and the explicit checker, with two outputs added:
    ``w`` reads inputs (refused by both, everywhere it is read), ``u`` reads the state."""
    g = data.draw(grafcets())
    steps = [x.name for x in g.steps]
    inputs = [v.name for v in g.inputs]
    at = data.draw(st.sampled_from(steps))
    cond_w = And((Var(data.draw(st.sampled_from(inputs))), Not(Var("v"))))
    cond_u = data.draw(st.sampled_from([TRUE, Var("v"), Not(StepVar(steps[0]))]))
    g = Grafcet(
        g.name,
        g.steps,
        g.transitions,
        (*g.variables, VarDecl("w", VarKind.OUTPUT), VarDecl("u", VarKind.OUTPUT)),
        (*g.actions, ContinuousAction(at, "w", cond_w), ContinuousAction(at, "u", cond_u)),
    )
    atoms: list[s.Formula] = [s.Pred(StepVar(x), f"X{x}") for x in steps]
    atoms += [s.Pred(Var("v"), "v"), s.Pred(Var("u"), "u"), s.Flag("error"), s.Bool(True)]
    fs = data.draw(st.lists(formulas(atoms), min_size=1, max_size=3))
    _agree(Target(g), fs, NO_ASSUMPTION)  # the state's outputs: decided, and alike
    w = s.Pred(Var("w"), "w")
    reading = [s.AG(s.Implies(w, f)) for f in fs] + [s.EF(s.And(f, w)) for f in fs]
    qs = [Query(f"r{k}", f, s.to_text(f)) for k, f in enumerate(reading)]
    for backend in ("embedded", "explicit"):
        res = get_checker(backend).check(Target(g), qs, assumption=NO_ASSUMPTION)
        assert all(r.status is Status.UNSUPPORTED and "output 'w'" in r.message for r in res)


def test_the_bare_analyses_are_not_held_up_by_such_an_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """verify on a GRAFCET model reads steps, transitions and stored actions, no output:
    every analysis is decided (here t1, t2 cycle on b·c: unstable, the one violation)."""
    g = model()  # without its integer input x (the bare analyses do not take those yet)
    g = replace(g, variables=tuple(v for v in g.variables if v.name != "x"))
    path = tmp_path / "cond.grafcet.json"
    path.write_text(grafcet_to_json(g))
    code = main(["verify", str(path), "--no-cache", "-f", "json", "--progress", "off"])
    data = json.loads(capsys.readouterr().out)
    (rep,) = data["plans"]
    verdicts = {p["id"]: p["status"] for p in rep["properties"]}
    assert code == 1 and verdicts["stable"] == "VIOLATED"
    assert set(verdicts.values()) <= {"HOLDS", "VIOLATED"}, verdicts
    assert verdicts["step-reachable[2]"] == "HOLDS"
