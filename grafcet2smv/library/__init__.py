"""Return the property library: patterns as data, instantiated for a plan (docs/properties.md)."""

from __future__ import annotations

from ..check.base import Query
from ..transform.plan_to_grafcet import PlanGrafcet
from .instantiate import Instance, instantiate
from .load import Library, LoadedPattern, Vocabulary, load_library

__all__ = [
    "Instance",
    "Library",
    "LoadedPattern",
    "Vocabulary",
    "default_queries",
    "instantiate",
    "load_library",
]


def default_queries(pg: PlanGrafcet, library: Library | None = None) -> list[Query]:
    """Return the resolved queries of the default ctl-kind properties of the library for a plan."""
    lib = library or load_library()
    return [
        Query(i.id, i.formula, i.text or "")
        for i in instantiate(lib, pg)
        if i.kind == "ctl" and i.formula is not None
    ]
