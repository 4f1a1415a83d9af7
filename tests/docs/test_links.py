"""The docs travel with a clone: every relative link resolves, and none leaves the repository."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted(
    [ROOT / "README.md", *ROOT.glob("docs/**/*.md"), *ROOT.glob("examples/**/*.md")]
    + [ROOT / "properties" / "README.md", ROOT / "templates" / "README.md"]
)
LINK = re.compile(r"\]\(([^)\s]+)\)")
UP = re.compile(r"(?<![\w.])(?:\.\./)+[\w.-]*")


def _targets(page: Path) -> list[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)  # code spans: `[text](id)` is not a link
    return [t for t in LINK.findall(text) if not re.match(r"[a-z]+:|#", t)]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve_inside_the_repository(page: Path) -> None:
    for target in _targets(page):
        path = (page.parent / target.split("#")[0]).resolve()
        assert path.is_relative_to(ROOT), f"{page.name}: {target} leaves the repository"
        assert path.exists(), f"{page.name}: {target} does not exist"


def test_the_normative_texts_are_in_docs_and_nothing_points_outside() -> None:
    for name in ("plan-format.md", "grafcet-semantics.md"):
        text = (ROOT / "docs" / "spec" / name).read_text(encoding="utf-8")
        assert "(normative)" in text.splitlines()[0] and "normative specification" in text
    # a path climbing up in the text (links are checked above) is read from the checkout's
    # root, as commands are run: it must not name anything beside the clone
    for page in PAGES:
        text = LINK.sub("]", page.read_text(encoding="utf-8"))
        for up in UP.findall(text):
            path = (ROOT / up).resolve()
            assert path.is_relative_to(ROOT), f"{page.name}: {up} leaves the repository"
