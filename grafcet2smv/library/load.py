"""Return the property library of a folder: vocabulary and patterns, validated at file:line."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..errors import InputError
from ..resources import asset_dir
from .model import Pattern, VocabularyFile
from .yamlpos import Locator, format_path, load_yaml

VOCABULARY_FILE = "vocabulary.yaml"


@dataclass(frozen=True)
class Vocabulary:
    """Command names by category, and the category of each command name."""

    categories: dict[str, tuple[str, ...]]
    index: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "index", {n: cat for cat, names in self.categories.items() for n in names}
        )

    def category_of(self, command: str) -> str | None:
        """Return the category of a command name, or None if it is not in the vocabulary."""
        return self.index.get(command)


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
        raise InputError(
            f"{format_path(real)}: {msg}",
            source=source,
            line=pos[0] if pos else None,
            column=pos[1] if pos else None,
        ) from None


def load_vocabulary(path: Path) -> Vocabulary:
    """Return the vocabulary file of a library."""
    text = _read(path)
    data, locator = load_yaml(text, str(path))
    vf: VocabularyFile = _validated(VocabularyFile, data, locator, str(path))
    seen: dict[str, str] = {}
    for cat, names in vf.categories.items():
        for n in names:
            if n in seen:
                pos = locator(["categories", cat])
                raise InputError(
                    f"command {n!r} is in two categories ({seen[n]!r} and {cat!r})",
                    source=str(path),
                    line=pos[0] if pos else None,
                )
            seen[n] = cat
    return Vocabulary(dict(vf.categories))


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
    patterns = [load_pattern(p) for p in pattern_files(folder)]
    seen: dict[str, Path] = {}
    for lp in patterns:
        if lp.pattern.id in seen:
            raise InputError(
                f"pattern id {lp.pattern.id!r} is already used by {seen[lp.pattern.id]}",
                source=str(lp.path),
                line=lp.line_of(["id"]),
            )
        seen[lp.pattern.id] = lp.path
    return Library(folder, vocabulary, tuple(patterns))


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", source=str(path)) from None
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", source=str(path)) from None
