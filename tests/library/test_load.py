"""Library loading: the shipped library, and located errors for bad pattern files."""

from __future__ import annotations

from pathlib import Path

import pytest

from grafcet2smv.errors import InputError
from grafcet2smv.library.load import load_library, load_pattern, load_vocabulary

GOOD = """\
id: my-pattern
title: "{{ c }} holds"
kind: ctl
select: {scope: command, category: [motion]}
formula: "EF {{ c | active }}"
rationale: because
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_shipped_library_has_the_paper_patterns() -> None:
    lib = load_library()
    ids = {lp.pattern.id for lp in lib.patterns}
    assert {
        "mission-begins",
        "mission-ends",
        "grab-then-drop",
        "required-kinds",
        "no-circular-wait",
        "condition-reachable",
        "missions-can-end",
        "missions-end",
        "grab-drop-response",
        "no-shared-place",
        "no-shared-object",
    } <= ids
    assert lib.vocabulary.category_of("takeOff") == "begin"
    assert lib.vocabulary.category_of("land") == "end"
    assert lib.vocabulary.category_of("flyTo") == "motion"
    assert lib.vocabulary.category_of("grab") == "pick"
    assert lib.vocabulary.category_of("loiter") == "hold"
    assert lib.vocabulary.category_of("teleport") is None
    kinds = {lp.pattern.kind for lp in lib.patterns}
    assert kinds == {"structural", "ctl", "static"}


def test_unknown_key_is_located(tmp_path: Path) -> None:
    p = write(tmp_path, "p.yaml", GOOD + "colour: red\n")
    with pytest.raises(InputError) as e:
        load_pattern(p)
    assert e.value.line == 7 and "colour" in str(e.value) and str(p) in str(e.value)


def test_ctl_pattern_without_formula(tmp_path: Path) -> None:
    p = write(tmp_path, "p.yaml", GOOD.replace('formula: "EF {{ c | active }}"\n', ""))
    with pytest.raises(InputError, match="needs 'formula'"):
        load_pattern(p)


def test_wrong_scope_key_is_located(tmp_path: Path) -> None:
    p = write(tmp_path, "p.yaml", GOOD.replace("scope: command", "scope: vehicle"))
    with pytest.raises(InputError) as e:
        load_pattern(p)
    assert e.value.line == 4 and "select.scope" in str(e.value)


def test_malformed_yaml_has_line_and_column(tmp_path: Path) -> None:
    p = write(tmp_path, "p.yaml", "id: [unclosed\ntitle: x\n")
    with pytest.raises(InputError) as e:
        load_pattern(p)
    assert e.value.line is not None and e.value.column is not None


def test_pair_selector_needs_first_and_second(tmp_path: Path) -> None:
    p = write(
        tmp_path, "p.yaml", GOOD.replace("{scope: command, category: [motion]}", "{scope: pair}")
    )
    with pytest.raises(InputError, match="needs 'first' and 'second'"):
        load_pattern(p)


def test_duplicate_ids_and_vocabulary(tmp_path: Path) -> None:
    write(tmp_path, "a.yaml", GOOD)
    write(tmp_path, "b.yaml", GOOD)
    with pytest.raises(InputError, match="already used"):
        load_library(tmp_path)
    v = write(tmp_path, "vocabulary.yaml", "categories:\n  begin: [start]\n  end: [start]\n")
    with pytest.raises(InputError, match="missing key 'parameters'"):
        load_vocabulary(v)
    v.write_text(v.read_text() + "parameters: {}\n")
    with pytest.raises(InputError, match="two categories"):
        load_vocabulary(v)


def test_own_library_uses_shipped_vocabulary(tmp_path: Path) -> None:
    write(tmp_path, "a.yaml", GOOD)
    lib = load_library(tmp_path)
    assert [lp.pattern.id for lp in lib.patterns] == ["my-pattern"]
    assert lib.vocabulary.category_of("driveTo") == "motion"
