"""Lint: every problem of a pattern file, located; the shipped library is clean."""

from __future__ import annotations

from pathlib import Path

from grafcet2smv.library.lint import lint_library


def test_shipped_library_is_clean() -> None:
    n, issues = lint_library()
    assert n >= 12
    assert issues == []


def test_problems_are_located(tmp_path: Path) -> None:
    (tmp_path / "unquoted.yaml").write_text(
        "id: unquoted\ntitle: t\nkind: ctl\nselect:\n  scope: pair\n  first: {category: [motoin]}\n"
        "  second: {category: [motion]}\n"
        'formula: "AG !(active({{ a }}) & active({{ b }}))"\nrationale: r\n',
        encoding="utf-8",
    )
    (tmp_path / "broken.yaml").write_text(
        "id: broken\ntitle: t\nkind: ctl\nselect: {scope: plan}\n"
        'formula: "AG ("\nrationale: r\nexamples: []\n',
        encoding="utf-8",
    )
    n, issues = lint_library(tmp_path)
    assert n == 2
    text = [str(i) for i in issues]
    assert any(
        t.startswith(f"{tmp_path / 'unquoted.yaml'}:6: unknown category 'motoin'") for t in text
    )
    assert any(
        t.startswith(f"{tmp_path / 'unquoted.yaml'}:8: formula") and "does not parse" in t
        for t in text
    )
    assert any(t.startswith(f"{tmp_path / 'broken.yaml'}:5: formula") for t in text)
    assert any("no examples" in t for t in text)
