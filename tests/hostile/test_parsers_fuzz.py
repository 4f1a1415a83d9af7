"""Random text to each parser of user text: its own located error, never another exception."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.errors import FormulaError, InputError, ModelError
from grafcet2smv.grafcet.parse import parse_expr
from grafcet2smv.plan.load import parse_plan_listing
from grafcet2smv.runtime.parser import parse_rules

# Text made of the parsers' own tokens finds more than uniform noise does.
ctl_text = st.lists(
    st.sampled_from(["AG", "EF", "AX", "A[", "E[", " U ", "]", "!", "&", "|", "->", "<->", "(", ")",
                     "active(a)", 'done("x\\q")', "n >= 99999999999999999999", "X1", "TRUE", " "]),
    max_size=40,
).map("".join) | st.text(max_size=60)
expr_text = st.lists(
    st.sampled_from(["!", "&", "|", "(", ")", "a", "n", "1", "2", "+", ">=", "X1", 'X("s\\q")', "rise(a)", " "]),
    max_size=40,
).map("".join) | st.text(max_size=60)


@settings(max_examples=300)
@given(ctl_text)
def test_ctl_parser_raises_only_formula_errors(text: str) -> None:
    try:
        parse_ctl(text)
    except FormulaError as exc:
        assert exc.column is not None


@settings(max_examples=300)
@given(expr_text)
def test_expression_parser_raises_only_model_errors(text: str) -> None:
    for want in ("bool", "int"):
        try:
            parse_expr(text, {"n"}, want=want)
        except ModelError:
            pass


@settings(max_examples=200)
@given(st.text(max_size=200))
def test_listing_and_rule_parsers_raise_only_input_errors(text: str) -> None:
    for parse in (parse_plan_listing, parse_rules):
        try:
            parse(text, "f")
        except InputError:
            pass
