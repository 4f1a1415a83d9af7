"""The CTL parser loads lark's stored analysis of its grammar (ctl/_lalr.py): it is current,
it is the one used, and it parses (or refuses, in the same words) as the parser built
from the grammar does."""

import random

import pytest

from grafcet2smv.ctl import _lalr, parser
from grafcet2smv.errors import FormulaError

TOKENS = [
    "AG", "AF", "AX", "EG", "EF", "EX", "A[", "E[", "A [", "U", "]", "(", ")", "!", "&", "|",
    "->", "<->", "<=", ">=", "!=", "=", "<", ">", "TRUE", "FALSE", "a", "b1", "x.y", "7",
    "-3", "12abc", "active", "done", "ended", "var", '"q; r"', '"bad\\q"', '"', "$", " ",
    "\n", "AGE", "Uber", "EFx",
]  # fmt: skip


def _outcome(p: object, text: str) -> object:
    """Return what parse_ctl gives for ``text`` with parser ``p``: the formula or the error."""
    saved = parser._parser
    parser._parser = lambda: p  # type: ignore[assignment]
    try:
        return ("formula", parser.parse_ctl(text))
    except FormulaError as exc:
        return ("error", str(exc), exc.column)
    finally:
        parser._parser = saved


def test_the_stored_analysis_is_current():
    # when this fails, store it again (see parser.table_source)
    assert _lalr.KEY == parser.table_key()


def test_the_stored_analysis_is_the_one_loaded(monkeypatch):
    parser._parser.cache_clear()
    monkeypatch.setattr(parser, "_built", lambda: pytest.fail("built instead of loaded"))
    try:
        assert parser.parse_ctl("AG (active(a) -> AF done(b))") is not None
    finally:
        parser._parser.cache_clear()


def test_a_stale_key_builds_from_the_grammar(monkeypatch):
    built = []
    real = parser._built
    monkeypatch.setattr(_lalr, "KEY", "stale")
    monkeypatch.setattr(parser, "_built", lambda: built.append(1) or real())
    parser._parser.cache_clear()
    try:
        assert str(parser.parse_ctl("EF var(x)")) == str(parser.parse_ctl("EF var(x)"))
        assert built == [1]
    finally:
        parser._parser.cache_clear()


def test_loaded_and_built_parsers_agree_on_random_texts():
    parser._parser.cache_clear()
    loaded, built = parser._parser(), parser._built()
    assert loaded is not built
    rng = random.Random(10)
    texts = [
        "AG !(active(ugv_to_handover) & active(uav_to_handover))",
        "AG (active(ugv_grab) -> AF done(ugv_drop))",
        'E[!ended(ugv) U done("x; y")]',
        "a <-> b -> c | d & !e",
        "A[p U n >= 2]",
    ]
    texts += [" ".join(rng.choices(TOKENS, k=rng.randint(1, 12))) for _ in range(3000)]
    kinds = set()
    for text in texts:
        got = _outcome(loaded, text)
        assert got == _outcome(built, text), text
        kinds.add(got[0])
    assert kinds == {"formula", "error"}  # both paths are compared
