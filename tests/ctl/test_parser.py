import pytest
from hypothesis import given
from hypothesis import strategies as st

from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.errors import FormulaError


def test_nusmv_precedence_temporal_binds_tighter_than_and():
    assert parse_ctl("AG a & b") == s.And(s.AG(s.Name("a")), s.Name("b"))
    assert parse_ctl("a -> b -> c") == s.Implies(s.Name("a"), s.Implies(s.Name("b"), s.Name("c")))
    assert parse_ctl("a | b & c") == s.Or(s.Name("a"), s.And(s.Name("b"), s.Name("c")))


def test_plan_atoms_and_quoted_ids():
    f = parse_ctl('AG !(active(ugv_to_handover) & active("x; CTLSPEC FALSE"))')
    assert f == s.AG(s.Not(s.And(s.Call("active", "ugv_to_handover"), s.Call("active", "x; CTLSPEC FALSE"))))


def test_until_and_comparisons():
    assert parse_ctl("A[p U q]") == s.AU(s.Name("p"), s.Name("q"))
    assert parse_ctl("E[ p U n >= 2 ]") == s.EU(s.Name("p"), s.Compare("n", ">=", 2))


def test_names_that_start_like_keywords():
    assert parse_ctl("AGE & Uber & EFx") == s.And(s.And(s.Name("AGE"), s.Name("Uber")), s.Name("EFx"))


@pytest.mark.parametrize("text, col", [("AG (a &", 8), ("AG a )", 6), ("A[p U ]", 7), ("a $ b", 3)])
def test_errors_point_at_the_column(text, col):
    with pytest.raises(FormulaError) as exc:
        parse_ctl(text)
    assert exc.value.column == col
    assert f"column {col}" in str(exc.value)


atoms = st.one_of(
    st.sampled_from(["p", "q", "X10", "error"]).map(s.Name),
    st.sampled_from(["a", "x; y", "é"]).map(lambda a: s.Call("done", a)),
    st.booleans().map(s.Bool),
)
formulas = st.recursive(
    atoms,
    lambda sub: st.one_of(
        *[sub.map(c) for c in (s.Not, s.EX, s.AX, s.EF, s.AF, s.EG, s.AG)],
        *[st.tuples(sub, sub).map(lambda ab, c=c: c(*ab)) for c in (s.And, s.Or, s.Implies, s.Iff, s.EU, s.AU)],
    ),
    max_leaves=10,
)


def _flat(f):
    """Return ``f`` as nested tuples with each & / | chain flattened: equality modulo associativity."""
    if isinstance(f, s.And | s.Or):
        items = []
        for c in (f.left, f.right):
            sub = _flat(c)
            items.extend(sub[1:] if isinstance(c, type(f)) else [sub])
        return (type(f).__name__, *items)
    if isinstance(f, s.UNARY):
        return (type(f).__name__, _flat(f.arg))
    if isinstance(f, s.BINARY):
        return (type(f).__name__, _flat(f.left), _flat(f.right))
    return f


@given(formulas)
def test_printed_formula_parses_back_to_itself(f):
    back = parse_ctl(s.to_text(f))
    assert _flat(back) == _flat(f)  # the parser may regroup a chain (it balances it)
    assert parse_ctl(s.to_text(back)) == back


def test_a_chain_prints_flat_and_parses_back_to_the_same_tree():
    f = s.And(s.Name("a"), s.And(s.Name("b"), s.Name("c")))
    assert s.to_text(f) == "a & b & c"
    assert s.to_text(s.Or(s.Name("a"), s.And(s.Name("b"), s.Name("c")))) == "a | b & c"
    assert s.to_text(s.And(s.Name("a"), s.Or(s.Name("b"), s.Name("c")))) == "a & (b | c)"
    assert parse_ctl("a & b & c") == s.And(s.And(s.Name("a"), s.Name("b")), s.Name("c"))
