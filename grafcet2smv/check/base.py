"""Return the Checker protocol, its capabilities, and the explicit backend registry.

What a check is asked (Query, Target, the assumptions) lives in
grafcet2smv.query, below check/ and export/, and is re-exported here. Each
backend declares its capabilities; a property that needs one it lacks is
answered UNSUPPORTED (never a guess). Backends live one per module; the
registry below is an explicit dict of lazy constructors — no entry points.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol

from ..query import (
    ASSUMPTIONS,
    COMMANDS_FINISH,
    NO_ASSUMPTION,
    Justice,
    Query,
    Target,
    commands_finish,
    justice_for,
    state_refusal,
)
from .verdict import Result

__all__ = [  # what a check is asked lives in ..query (below export/ and check/)
    "ASSUMPTIONS",
    "COMMANDS_FINISH",
    "NO_ASSUMPTION",
    "Availability",
    "BackendSpec",
    "Capability",
    "Checker",
    "Justice",
    "Query",
    "REGISTRY",
    "Target",
    "around_refusals",
    "commands_finish",
    "get_checker",
    "justice_for",
]


class Capability(str, Enum):
    CTL = "ctl"  # full CTL (nested path quantifiers)
    INVARIANT = "invariant"  # AG of a state predicate
    REACHABILITY = "reachability"  # EF of a state predicate
    FAIRNESS = "fairness"  # justice constraints (spec §5)
    INTEGERS = "integers"  # bounded-integer variables
    EDGES = "edges"  # ↑/↓ of inputs in receptivities
    TRACES = "traces"  # counterexamples and witnesses
    PROGRESS = "progress"  # check(..., on_result=f) calls f with each result as it is decided


@dataclass(frozen=True)
class Availability:
    """Whether a backend can run here: found, version, path, and why not."""

    found: bool
    version: str = ""
    path: str = ""
    message: str = ""


class Checker(Protocol):
    """A model-checking backend."""

    name: str
    capabilities: frozenset[Capability]

    def available(self) -> Availability:
        """Return whether this backend can run here."""
        ...

    def check(
        self,
        target: Target,
        queries: Sequence[Query],
        *,
        assumption: str = COMMANDS_FINISH,
        timeout: float | None = None,
    ) -> list[Result]:
        """Return one Result per query, in order; never raise for a tool failure."""
        ...


@dataclass(frozen=True)
class BackendSpec:
    """A registry entry: the module and class that implement a backend."""

    module: str
    cls: str
    options: dict[str, object] = field(default_factory=dict)


# The explicit registry. Modules are imported only when a backend is used.
REGISTRY: dict[str, BackendSpec] = {
    "embedded": BackendSpec("grafcet2smv.check.embedded", "EmbeddedChecker"),
    "explicit": BackendSpec("grafcet2smv.check.explicit", "ExplicitChecker"),
    "nusmv": BackendSpec("grafcet2smv.check.nusmv", "NuSMVChecker", {"flavour": "nusmv"}),
    "nuxmv": BackendSpec("grafcet2smv.check.nusmv", "NuSMVChecker", {"flavour": "nuxmv"}),
    "its": BackendSpec("grafcet2smv.check.its", "ITSChecker"),
}
DEFAULT_BACKEND = "embedded"


def get_checker(name: str, **options: object) -> Checker:
    """Return a backend instance by registry name (options such as a binary path)."""
    from ..errors import InputError

    spec = REGISTRY.get(name)
    if spec is None:
        raise InputError(f"unknown backend {name!r}; known: {', '.join(REGISTRY)}")
    factory: Callable[..., Checker] = getattr(importlib.import_module(spec.module), spec.cls)
    return factory(**{**spec.options, **options})


def around_refusals(
    target: Target,
    queries: Sequence[Query],
    refuse: Callable[[Query, str], Result],
    check: Callable[[Sequence[Query]], list[Result]],
) -> list[Result] | None:
    """Return one Result per query when some read an atom without a value on a state (an
    output that follows the inputs, ``query.state_refusal``): those ``refuse(query, why)``
    (UNSUPPORTED, never built), the others ``check``ed, in the queries' order. None when
    no query is refused."""
    why = [state_refusal(target.grafcet, q.formula) for q in queries]
    if not any(why):
        return None
    done = {i: refuse(q, w) for i, (q, w) in enumerate(zip(queries, why, strict=True)) if w}
    asked = [q for i, q in enumerate(queries) if i not in done]
    rest = iter(check(asked) if asked else [])
    return [done[i] if i in done else next(rest) for i in range(len(queries))]
