"""The DOT graph: structure, and DOT string escaping of every user text."""

from __future__ import annotations

import re

from grafcet2smv.render.dot import dot_escape, render_dot
from tests.render.helpers import DATA, EXAMPLES, plan_grafcet
from tests.render.models import sync_grafcet

QUOTED = re.compile(r'"((?:[^"\\]|\\.)*)"')


def _unquote(s: str) -> str:
    return re.sub(r"\\(.)", r"\1", s)


def _strings(dot: str) -> list[str]:
    """Return every quoted string, checking that nothing outside them is a stray quote."""
    for line in dot.splitlines():
        rest = QUOTED.sub("", line)
        assert '"' not in rest and "\\" not in rest, line
    return [_unquote(m) for m in QUOTED.findall(dot)]


def test_handover_graph_structure():
    pg = plan_grafcet(EXAMPLES / "package_handover.json")
    dot = render_dot(pg.grafcet, pg.trace, plan=pg.plan)
    assert dot.startswith('digraph "package-handover" {') and dot.rstrip().endswith("}")
    assert dot.count("shape=square") == len(pg.grafcet.steps)
    assert dot.count("peripheries=2") == 2
    assert dot.count("fillcolor=black") == len(pg.grafcet.transitions)
    assert dot.count("subgraph") == 2
    strings = _strings(dot)
    assert "ugv (UGV)" in strings and "uav (UAV)" in strings
    assert "driveTo(pos_x=2.0, pos_y=3.0, vel=1.0)" in strings
    assert "↓ ugv_dropDone := 1" in strings
    # the stored action is drawn after the continuous one, in a row
    assert re.search(r'"S5A0" -> "S5A1"', dot) and not re.search(r'"S5" -> "S5A1"', dot)
    assert re.search(r'"T8R" \[shape=plaintext, label="ugv_dropDone"', dot)
    assert "ugv_dropDone" in strings and "1" in strings
    (cond,) = [line for line in dot.splitlines() if "style=dashed" in line]
    src, dst = QUOTED.findall(cond)[:2]
    # from the stored action of step 15 (the 6th step, S5) to t20 (the 9th transition, T8)
    assert (src, dst) == ("S5A1", "T8")


def test_no_final_transition_has_a_successor():
    pg = plan_grafcet(EXAMPLES / "package_handover.json")
    dot = render_dot(pg.grafcet, pg.trace, plan=pg.plan)
    edges = re.findall(r'^\s*"(\w+)" -> "(\w+)"(?! \[style=invis)', dot, re.M)
    sources = {a for a, _ in edges}
    assert ("T7", "T7R") not in edges  # the label beside the bar is no successor
    assert "T7" not in sources and "T15" not in sources  # t17, t27
    assert ("T6", "S7") in edges


def test_hostile_text_is_escaped():
    pg = plan_grafcet(DATA / "hostile_ids.json")
    dot = render_dot(pg.grafcet, pg.trace, plan=pg.plan)
    strings = _strings(dot)
    assert 'b & <b> (UAV "x")' in strings
    assert 'b "quoted" & <id>Finished' in strings
    assert any('b "quoted" & <id>Done' in s for s in strings)
    assert any("note=]]> \\ {x}" in s for s in strings)  # a backslash stays one backslash


def test_escape_function():
    assert dot_escape('a"b\\c') == 'a\\"b\\\\c'
    assert dot_escape("line\nbreak") == "line break"
    assert dot_escape(("one", 'two"')) == 'one\\ltwo\\"\\l'


def test_bare_grafcet():
    dot = render_dot(sync_grafcet())
    strings = _strings(dot)
    assert dot.count("shape=square") == 7
    assert "width=0.8" in dot  # synchronisations are wider bars
    assert ("clamp") in strings and "↑ count := 1" in strings
    assert "Internal variables\\lcount: internal variable\\l" in dot
    back = [
        line
        for line in dot.splitlines()
        if "constraint=false, arrowhead=normal, style=solid" in line
    ]
    assert len(back) == 2


def test_deterministic():
    g = sync_grafcet()
    assert render_dot(g) == render_dot(g)
