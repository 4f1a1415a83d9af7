"""Return the problems of a property library, each at file:line.

Schema, vocabulary, templates, formulas and examples are checked.

Each template is rendered for a synthetic binding whose ids need quoting
(``x; y``), so a template that pastes an id without the ``q`` filter (or an
atom filter) fails here, then parsed; then the pattern is instantiated on
each of its example plans, which resolves every atom.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..ctl.parser import parse_ctl
from ..errors import InputError
from ..plan.jsonpos import format_path
from ..resources import asset_dir
from .conform import conformance
from .examples import load_example
from .instantiate import environment, instantiate_pattern, render
from .load import (
    VOCABULARY_FILE,
    Library,
    LoadedPattern,
    categories_used,
    load_pattern,
    load_vocabulary,
    pattern_files,
    unknown_category,
)

AWKWARD = "x; y"  # an id that only survives when quoted


@dataclass(frozen=True)
class LintIssue:
    """One problem, located."""

    source: str
    line: int | None
    message: str

    def __str__(self) -> str:
        return (
            f"{self.source}:{self.line}: {self.message}"
            if self.line
            else f"{self.source}: {self.message}"
        )


def _issue(exc: InputError, fallback: str) -> LintIssue:
    return LintIssue(
        exc.source or fallback,
        exc.line,
        exc.message if not exc.path else f"{exc.path}: {exc.message}",
    )


def _synthetic(scope: str) -> dict[str, object]:
    a, b = AWKWARD, AWKWARD + "2"
    contexts: dict[str, dict[str, object]] = {
        "plan": {"vehicles": [a, b], "commands": [a, b], "conditions": [a]},
        "mission": {"v": a, "commands": [a, b], "first": a, "last": b},
        "command": {"c": a, "v": a},
        "condition": {"c": a, "var": a + "Done", "waiters": [b], "v": a},
        "pair": {"a": a, "b": b, "va": a, "vb": b},
    }
    return contexts[scope]


def lint_pattern(lp: LoadedPattern, library: Library) -> list[LintIssue]:
    """Return the problems of one loaded pattern."""
    p, src = lp.pattern, str(lp.path)
    issues: list[LintIssue] = []
    for where, c in categories_used(p):
        if c not in library.vocabulary.categories:
            issues.append(
                LintIssue(src, lp.line_of(where), unknown_category(c, library.vocabulary))
            )
    env = environment(library.folder)
    ctx = {**_synthetic(p.select.scope), "plan_name": "lint"}
    try:
        render(env, lp, "title", p.title, ctx)
        if p.formula is not None:
            text = render(env, lp, "formula", p.formula, ctx)
            try:
                parse_ctl(text)
            except InputError as exc:
                issues.append(
                    LintIssue(
                        src,
                        lp.line_of(["formula"]),
                        f"formula {text!r} does not parse: {exc.message}",
                    )
                )
    except InputError as exc:
        issues.append(_issue(exc, src))
    if not p.examples:
        issues.append(
            LintIssue(
                src,
                lp.line_of(["id"]),
                "no examples: add at least one example plan with its expected verdict",
            )
        )
    for i in range(len(p.examples)):
        try:
            ex = load_example(lp, i)
            # an example that verify would refuse (a missing required parameter) tests nothing
            for bad in conformance(ex.plan.plan, library.vocabulary):
                if bad.error:
                    pos = ex.plan.locator(bad.path)
                    issues.append(
                        LintIssue(
                            src,
                            pos[0] if pos else lp.line_of(["examples", i]),
                            f"example {p.examples[i].name!r}: {format_path(bad.path)}:"
                            f" {bad.message}",
                        )
                    )
            inst = instantiate_pattern(lp, library, ex.grafcet, env)
            if not inst:
                issues.append(
                    LintIssue(
                        src,
                        lp.line_of(["examples", i]),
                        f"example {p.examples[i].name!r}: the selector selects nothing in it",
                    )
                )
            expect = p.examples[i].expect
            if isinstance(expect, dict):
                ids = {x.id for x in inst}
                for k in expect:
                    if k not in ids:
                        issues.append(
                            LintIssue(
                                src,
                                lp.line_of(["examples", i, "expect", k]),
                                f"example {p.examples[i].name!r}: no instance {k!r}"
                                f" (instances: {', '.join(sorted(ids))})",
                            )
                        )
        except InputError as exc:
            issues.append(_issue(exc, src))
    return issues


def lint_library(folder: Path | None = None) -> tuple[int, list[LintIssue]]:
    """Return (number of pattern files, problems) of the library in ``folder``."""
    folder = folder or asset_dir("properties")
    issues: list[LintIssue] = []
    vocab_path = folder / VOCABULARY_FILE
    if not vocab_path.is_file():
        vocab_path = asset_dir("properties") / VOCABULARY_FILE
    try:
        vocab = load_vocabulary(vocab_path)
    except InputError as exc:
        return 0, [_issue(exc, str(vocab_path))]
    loaded: list[LoadedPattern] = []
    files = pattern_files(folder)
    seen: dict[str, str] = {}
    for f in files:
        try:
            lp = load_pattern(f)
        except InputError as exc:
            issues.append(_issue(exc, str(f)))
            continue
        if lp.pattern.id in seen:
            issues.append(
                LintIssue(
                    str(f),
                    lp.line_of(["id"]),
                    f"pattern id {lp.pattern.id!r} is already used by {seen[lp.pattern.id]}",
                )
            )
            continue
        seen[lp.pattern.id] = str(f)
        loaded.append(lp)
    if not files:
        issues.append(
            LintIssue(
                str(folder), None, "no property pattern files (*.yaml besides vocabulary.yaml)"
            )
        )
    library = Library(folder, vocab, tuple(loaded))
    for lp in loaded:
        issues.extend(lint_pattern(lp, library))
    return len(files), issues
