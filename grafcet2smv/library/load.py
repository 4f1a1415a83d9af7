"""Return the property library of a folder: vocabulary and patterns, validated at file:line."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..errors import InputError
from ..resources import asset_dir
from .model import Parameters, Pattern, VehicleType, VocabularyFile
from .yamlpos import Locator, format_path, load_yaml

VOCABULARY_FILE = "vocabulary.yaml"


@dataclass(frozen=True)
class Vocabulary:
    """Command names by category, the category of each name, and the parameter rules."""

    categories: dict[str, tuple[str, ...]]
    unknown: str = "hold"  # the category an unknown command is checked as
    parameters: dict[str, Parameters] | None = None  # None: no parameter rules (not from a file)
    vehicle_types: dict[str, VehicleType] = field(default_factory=dict)
    index: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "index", {n: cat for cat, names in self.categories.items() for n in names}
        )

    def category_of(self, command: str) -> str | None:
        """Return the category of a command name, or None if it is not in the vocabulary."""
        return self.index.get(command)

    def checked_as(self, command: str) -> str:
        """Return the category a command is selected by: its own, or ``unknown``'s."""
        return self.index.get(command, self.unknown)


@dataclass(frozen=True)
class LoadedPattern:
    """A pattern with the file it came from and a locator of its parts in that file."""

    pattern: Pattern
    path: Path
    locator: Locator

    def line_of(self, path: Sequence[str | int]) -> int | None:
        """Return the line of a part of the pattern file."""
        pos = self.locator(path)
        return pos[0] if pos else None


@dataclass(frozen=True)
class Library:
    """A property library: a folder of pattern files and its vocabulary."""

    folder: Path
    vocabulary: Vocabulary
    patterns: tuple[LoadedPattern, ...]

    def get(self, pattern_id: str) -> LoadedPattern | None:
        """Return the pattern of an id, or None."""
        return next((p for p in self.patterns if p.pattern.id == pattern_id), None)


def _validated(model: type[BaseModel], data: Any, locator: Locator, source: str) -> Any:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        path = [p for p in err["loc"] if isinstance(p, str | int)]
        # pydantic names union members in the path; keep only what is in the file
        real: list[str | int] = []
        node: Any = data
        for p in path:
            if isinstance(node, dict) and p in node:
                node = node[p]
                real.append(p)
            elif isinstance(node, list) and isinstance(p, int) and p < len(node):
                node = node[p]
                real.append(p)
        pos = locator(real)
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "missing" and path:
            msg = f"missing key {path[-1]!r}"
        raise InputError(
            f"{format_path(real)}: {msg}" if real else msg,
            source=source,
            line=pos[0] if pos else None,
            column=pos[1] if pos else None,
        ) from None


def load_vocabulary(path: Path) -> Vocabulary:
    """Return the vocabulary file of a library, its cross-references checked."""
    text = _read(path)
    data, locator = load_yaml(text, str(path))
    vf: VocabularyFile = _validated(VocabularyFile, data, locator, str(path))

    def fail(where: list[str | int], message: str) -> InputError:
        pos = locator(where)
        return InputError(
            f"{format_path(where)}: {message}",
            source=str(path),
            line=pos[0] if pos else None,
            column=pos[1] if pos else None,
        )

    seen: dict[str, str] = {}
    for cat, names in vf.categories.items():
        for n in names:
            if n in seen:
                raise fail(
                    ["categories", cat],
                    f"command {n!r} is in two categories ({seen[n]!r} and {cat!r})",
                )
            seen[n] = cat
    cats = sorted(vf.categories)

    def known_category(where: list[str | int], cat: str) -> None:
        if cat not in vf.categories:
            raise fail(where, f"unknown category {cat!r}; the vocabulary has {', '.join(cats)}")

    known_category(["unknown"], vf.unknown)
    for cat, params in vf.parameters.items():
        known_category(["parameters", cat], cat)
        both = set(params.required) & set(params.optional)
        if both:
            raise fail(["parameters", cat], f"{sorted(both)[0]!r} is both required and optional")
    for vt, rules in vf.vehicle_types.items():
        for cat in rules.required_parameters:
            known_category(["vehicle_types", vt, "required_parameters", cat], cat)
        for n in rules.unfit_commands:
            if n not in seen:
                raise fail(["vehicle_types", vt, "unfit_commands"], f"unknown command {n!r}")
    return Vocabulary(dict(vf.categories), vf.unknown, dict(vf.parameters), dict(vf.vehicle_types))


def load_pattern(path: Path) -> LoadedPattern:
    """Return one pattern file, validated."""
    data, locator = load_yaml(_read(path), str(path))
    pattern: Pattern = _validated(Pattern, data, locator, str(path))
    return LoadedPattern(pattern, path, locator)


def pattern_files(folder: Path) -> list[Path]:
    """Return the pattern files of a library folder (every *.yaml but the vocabulary), sorted."""
    return sorted(p for p in folder.rglob("*.yaml") if p.name != VOCABULARY_FILE)


def load_library(folder: Path | None = None) -> Library:
    """Return the library in ``folder`` (default: the shipped ``properties/``)."""
    folder = folder or asset_dir("properties")
    if not folder.is_dir():
        raise InputError("not a property library folder", source=str(folder))
    vocab_path = folder / VOCABULARY_FILE
    if not vocab_path.is_file():
        vocab_path = asset_dir("properties") / VOCABULARY_FILE
    vocabulary = load_vocabulary(vocab_path)
    files = pattern_files(folder)
    if not files:
        # a library that checks nothing must not report "all properties hold"
        raise InputError(
            "no property pattern files (*.yaml besides vocabulary.yaml) in this library folder",
            source=str(folder),
        )
    patterns = [load_pattern(p) for p in files]
    seen: dict[str, Path] = {}
    for lp in patterns:
        if lp.pattern.id in seen:
            raise InputError(
                f"pattern id {lp.pattern.id!r} is already used by {seen[lp.pattern.id]}",
                source=str(lp.path),
                line=lp.line_of(["id"]),
            )
        seen[lp.pattern.id] = lp.path
        # a pattern naming a category the vocabulary lacks would select nothing or give false
        # violations: refuse the library, as `properties lint` does
        for where, cat in categories_used(lp.pattern):
            if cat not in vocabulary.categories:
                raise InputError(
                    unknown_category(cat, vocabulary), source=str(lp.path), line=lp.line_of(where)
                )
    return Library(folder, vocabulary, tuple(patterns))


def categories_used(p: Pattern) -> list[tuple[list[str | int], str]]:
    """Return every category a pattern names, with where it names it."""
    used: list[tuple[list[str | int], str]] = [
        (["select", "category"], c) for c in p.select.category
    ]
    for side, f in (("first", p.select.first), ("second", p.select.second)):
        if f is not None:
            used += [(["select", side, "category"], c) for c in f.category]
    if p.check is not None:
        used += [(["check", "category"], c) for c in (p.check.category,) if c]
        used += [(["check", "categories"], c) for c in p.check.categories]
    return used


def unknown_category(cat: str, vocabulary: Vocabulary) -> str:
    """Return the message for a category the vocabulary does not have."""
    return (
        f"unknown category {cat!r}; the vocabulary has {', '.join(sorted(vocabulary.categories))}"
    )


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", source=str(path)) from None
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", source=str(path)) from None
