"""Tests of the builtins: W3C argument order, comparisons, errors, geometry."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon
from shapely.prepared import prep

from grafcet2smv.runtime.builtins import BuiltinError, builtin_table, local_name
from grafcet2smv.runtime.engine import Engine
from grafcet2smv.runtime.kb import KnowledgeBase
from grafcet2smv.runtime.parser import parse_rules

T = builtin_table()
HEADER = "class V\ndataproperty x, out\nbuiltin swrlb:{b}\n"


def _derive(builtin: str, body_args: str, x: float) -> list[object]:
    rs = parse_rules(
        HEADER.format(b=builtin)
        + f"V(?v) ^ x(?v, ?x) ^ swrlb:{builtin}({body_args}) -> out(?v, ?r)\n"
    )
    kb = KnowledgeBase()
    kb.add_class("V", "a")
    kb.add_data("x", "a", x)
    return [c.value for c in Engine(rs).run(kb).conclusions]


def test_multiply_binds_its_first_argument() -> None:
    assert _derive("multiply", "?r, 0.5, ?x", 3.0) == [1.5]


def test_subtract_and_divide_take_the_result_first() -> None:
    assert _derive("subtract", "?r, ?x, 2.0", 5.0) == [3.0]
    assert _derive("divide", "?r, ?x, 4.0", 2.0) == [0.5]


def test_bound_result_is_a_test() -> None:
    multiply = T["multiply"]
    assert multiply.function and multiply.fn([0.5, 4.0]) == 2.0
    rs = parse_rules(
        HEADER.format(b="multiply")
        + "V(?v) ^ x(?v, ?x) ^ swrlb:multiply(2.0, 0.5, ?x) -> out(?v, ?x)\n"
    )
    for x, hits in ((4.0, 1), (3.0, 0)):
        kb = KnowledgeBase()
        kb.add_class("V", "a")
        kb.add_data("x", "a", x)
        assert len(Engine(rs).run(kb).conclusions) == hits


@pytest.mark.parametrize(
    ("name", "a", "b", "want"),
    [
        ("lessThan", 1.0, 2.0, True),
        ("lessThan", 2.0, 2.0, False),
        ("lessThanOrEqual", 2.0, 2.0, True),
        ("greaterThan", 3.0, 2.0, True),
        ("greaterThan", 2.0, 3.0, False),
        ("greaterThanOrEqual", 2.0, 2.0, True),
        ("equal", 2.0, 2.0, True),
        ("equal", "a", "a", True),
        ("equal", "a", 1.0, False),
        ("notEqual", 1.0, 2.0, True),
        ("notEqual", True, True, False),
    ],
)
def test_comparisons(name: str, a: object, b: object, want: bool) -> None:
    assert T[name].fn([a, b]) is want


def test_type_and_zero_errors() -> None:
    with pytest.raises(BuiltinError):
        T["divide"].fn([1.0, 0.0])
    with pytest.raises(BuiltinError):
        T["multiply"].fn(["x", 2.0])
    with pytest.raises(BuiltinError):
        T["lessThan"].fn([True, 2.0])


@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=5))
def test_add_and_multiply_fold_their_inputs(xs: list[float]) -> None:
    assert T["add"].fn(xs) == pytest.approx(math.fsum(xs))
    assert T["multiply"].fn(xs) == pytest.approx(math.prod(xs))


def test_iswithin_and_distance_on_prepared_geometry() -> None:
    area = prep(Polygon([(0, 0), (2, 0), (2, 2), (0, 2)]))
    assert T["iswithin"].fn([Point(1, 1), area]) is True
    assert T["iswithin"].fn([Point(3, 1), area]) is False
    assert T["iswithin"].fn([Point(2, 1), area]) is False  # the boundary is not inside
    assert T["distance"].fn([Point(5, 1), area]) == pytest.approx(3.0)


def test_local_name() -> None:
    assert local_name("swrlb:multiply") == "multiply"
    assert local_name("iswithin") == "iswithin"
