"""Return the rule AST: terms, atoms, rules and the declared vocabulary."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

Value = float | str | bool


@dataclass(frozen=True)
class Variable:
    """A rule variable ``?name``."""

    name: str

    def __str__(self) -> str:
        return f"?{self.name}"


@dataclass(frozen=True)
class Literal:
    """A data literal: a number, a string or a Boolean."""

    value: Value

    def __str__(self) -> str:
        if isinstance(self.value, bool):
            return "true" if self.value else "false"
        if isinstance(self.value, str):
            return '"' + self.value.replace("\\", "\\\\").replace('"', '\\"') + '"'
        return repr(self.value)


@dataclass(frozen=True)
class Individual:
    """A named individual used as a constant argument."""

    name: str

    def __str__(self) -> str:
        return self.name


Term = Variable | Literal | Individual


class Kind(Enum):
    """What a predicate name denotes."""

    CLASS = "class"
    OBJECT = "objectproperty"
    DATA = "dataproperty"
    BUILTIN = "builtin"


@dataclass(frozen=True)
class Atom:
    """A predicate applied to terms, with where it was written."""

    predicate: str
    args: tuple[Term, ...]
    line: int = 0
    column: int = 0

    def variables(self) -> tuple[Variable, ...]:
        """Return the variables of the atom, in order."""
        return tuple(a for a in self.args if isinstance(a, Variable))

    def __str__(self) -> str:
        return f"{self.predicate}({', '.join(str(a) for a in self.args)})"


@dataclass(frozen=True)
class Rule:
    """A rule ``body -> head`` with its name and line."""

    name: str
    body: tuple[Atom, ...]
    head: tuple[Atom, ...]
    line: int = 0

    def __str__(self) -> str:
        return " ^ ".join(map(str, self.body)) + " -> " + " ^ ".join(map(str, self.head))


@dataclass(frozen=True)
class Vocabulary:
    """The declared predicates: classes, object and data properties, builtins.

    ``actuators`` are data properties whose conclusions are setpoint commands;
    ``faults`` are data properties whose conclusions are notified to the operator.
    """

    kinds: dict[str, Kind] = field(default_factory=dict)
    actuators: frozenset[str] = frozenset()
    faults: frozenset[str] = frozenset()
    prefixes: dict[str, str] = field(default_factory=dict)

    def of(self, kind: Kind) -> tuple[str, ...]:
        """Return the declared names of ``kind``, in declaration order."""
        return tuple(n for n, k in self.kinds.items() if k is kind)


@dataclass(frozen=True)
class RuleSet:
    """A parsed, checked rule file."""

    vocabulary: Vocabulary
    rules: tuple[Rule, ...]
    source: str = "<rules>"

    def rule(self, name: str) -> Rule:
        """Return the rule called ``name``."""
        return next(r for r in self.rules if r.name == name)
