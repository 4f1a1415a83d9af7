"""Text measure and line breaking of the diagrams."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from grafcet2smv.render.text import cells, printable, width, wrap


def test_cells_count_wide_characters_twice():
    assert cells("abc") == 3
    assert cells("漢字") == 4
    assert width("ab", 10) == 2 * 10 * 0.61


def test_wrap_breaks_at_separators():
    text = "flyTo(pos_x=14.0, pos_y=6.0, pos_z=2.0, vel=2.0)"
    assert wrap(text, 60) == (text,)
    assert wrap(text, 30) == ("flyTo(pos_x=14.0, pos_y=6.0,", "pos_z=2.0, vel=2.0)")
    assert wrap("aFinished·bDone·cDone", 16) == ("aFinished·bDone", "·cDone")


def test_wrap_cuts_a_word_longer_than_a_line():
    assert wrap("x" * 25, 10) == ("x" * 10, "x" * 10, "x" * 5)


@given(st.text(min_size=1, max_size=120), st.integers(min_value=4, max_value=40))
def test_wrap_keeps_every_character_within_the_limit(text, limit):
    text = printable(text)
    lines = wrap(text, limit)
    assert all(cells(line) <= limit for line in lines)
    assert "".join(lines).replace(" ", "") == text.replace(" ", "")


def test_printable_removes_what_xml_forbids():
    assert printable("a\u0000b\nc\u001bd\ufffe") == "a\ufffdb c\ufffdd\ufffd"
