"""Tests of the SWRL rule parser: the paper's rule, vocabulary checks, safety, located errors."""

from __future__ import annotations

import pytest

from grafcet2smv.errors import InputError
from grafcet2smv.runtime.parser import parse_rules
from grafcet2smv.runtime.syntax import Kind, Literal, Variable
from tests.runtime.helpers import DATA, geofence

HEADER = """prefix swrlb: <http://www.w3.org/2003/11/swrlb#>
class UGV, RestrictedArea
objectproperty hasImpendingPosition
dataproperty Velocity, ImpendingFault
actuator Velocity
fault ImpendingFault
builtin swrlb:multiply, swrlb:lessThan, iswithin
"""

PAPER = (
    "UGV(?v) ^ hasImpendingPosition(?v, ?p) ^ RestrictedArea(?a) ^ iswithin(?p, ?a) ^ Velocity(?v, ?s)"  # noqa: E501
    ' ^ swrlb:multiply(?n, 0.5, ?s) -> ImpendingFault(?v, "The UGV may enter a restricted area") ^ Velocity(?v, ?n)'  # noqa: E501
)


def test_the_papers_rule_parses_verbatim() -> None:
    rs = parse_rules(HEADER + PAPER + "\n")
    (rule,) = rs.rules
    assert [a.predicate for a in rule.body] == [
        "UGV",
        "hasImpendingPosition",
        "RestrictedArea",
        "iswithin",
        "Velocity",
        "swrlb:multiply",
    ]
    mult = rule.body[-1]
    assert mult.args == (Variable("n"), Literal(0.5), Variable("s"))
    assert rule.head[0].args[1] == Literal("The UGV may enter a restricted area")
    assert rule.name == "rule@8" and rule.line == 8
    assert str(rule) == PAPER


def test_shipped_geofence_rules() -> None:
    rs = geofence()
    assert [r.name for r in rs.rules] == ["R1", "R2", "U1", "U2"]
    assert rs.vocabulary.kinds["iswithin"] is Kind.BUILTIN
    assert rs.vocabulary.actuators == {"Velocity", "Loiter"}
    assert rs.rule("U2").head[1].args[1] == Literal(True)
    assert rs.rule("R2").head[1].args[1] == Literal(0.0)


def test_labels_comments_and_typed_literals() -> None:
    text = (
        HEADER
        + "# a comment\nslow: UGV(?v) ^ Velocity(?v, ?s)"
        + ' ^ swrlb:lessThan(?s, "2.5"^^xsd:double) -> ImpendingFault(?v, "x")\n'
    )
    (rule,) = parse_rules(text).rules
    assert rule.name == "slow"
    assert rule.body[2].args[1] == Literal(2.5)


def _error(text: str) -> InputError:
    with pytest.raises(InputError) as info:
        parse_rules(text, "r.swrl")
    return info.value


def test_syntax_error_has_line_and_column() -> None:
    err = _error(HEADER + 'UGV(?v) ^ Velocity(?v ?s) -> ImpendingFault(?v, "x")\n')
    assert (err.line, err.column) == (8, 23)
    assert str(err).startswith("r.swrl:8:23: unexpected")


def test_unknown_predicate_is_located() -> None:
    err = _error(HEADER + 'UGV(?v) ^\n  Speed(?v, ?s) -> ImpendingFault(?v, "x")\n')
    assert "unknown predicate Speed" in err.message
    assert (err.line, err.column) == (9, 3)


def test_unsafe_head_variable_is_rejected() -> None:
    err = _error(HEADER + "UGV(?v) -> Velocity(?v, ?n)\n")
    assert "unsafe" in err.message and "?n" in err.message
    assert err.line == 8


def test_unsafe_builtin_input_is_rejected() -> None:
    err = _error(HEADER + 'UGV(?v) ^ swrlb:lessThan(?s, 1.0) -> ImpendingFault(?v, "x")\n')
    assert "unsafe" in err.message and "?s" in err.message


def test_builtin_result_binds_a_head_variable() -> None:
    rs = parse_rules(
        HEADER + "UGV(?v) ^ Velocity(?v, ?s) ^ swrlb:multiply(?n, 0.5, ?s) -> Velocity(?v, ?n)\n"
    )
    assert rs.rules[0].head[0].args[1] == Variable("n")


def test_wrong_arity() -> None:
    err = _error(HEADER + 'UGV(?v, ?w) -> ImpendingFault(?v, "x")\n')
    assert "takes 1 argument" in err.message


def test_builtin_as_conclusion_is_rejected() -> None:
    err = _error(HEADER + "UGV(?v) ^ Velocity(?v, ?s) -> swrlb:lessThan(?s, 1.0)\n")
    assert "cannot be a conclusion" in err.message


def test_unimplemented_builtin_declaration() -> None:
    err = _error("builtin swrlb:dateTime\n")
    assert "not implemented" in err.message and err.line == 1


def test_actuator_must_be_a_data_property() -> None:
    err = _error("class UGV\nactuator UGV\n")
    assert "must be declared as a dataproperty" in err.message


def test_duplicate_rule_names() -> None:
    err = _error(
        HEADER + 'a: UGV(?v) -> ImpendingFault(?v, "x")\na: UGV(?v) -> ImpendingFault(?v, "y")\n'
    )
    assert "used twice" in err.message


def test_test_data_rule_files_parse() -> None:
    assert len(parse_rules((DATA / "chain.swrl").read_text()).rules) == 3
    assert len(parse_rules((DATA / "broken.swrl").read_text()).rules) == 2
