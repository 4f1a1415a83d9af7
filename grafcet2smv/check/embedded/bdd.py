"""Return the BDD package used by the embedded checker: CUDD through ``dd``, else dd's pure Python.

Only this package (``check.embedded``) touches BDDs (style guide: fast path
with a pure-Python fallback, as ``dd`` itself does).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

try:  # pragma: no cover - which branch runs depends on the installation
    from dd import cudd as _bdd

    BACKEND = "dd.cudd"
except ImportError:  # pragma: no cover
    from dd import autoref as _bdd  # type: ignore[no-redef]

    BACKEND = "dd.autoref"

Node = Any  # a BDD node of the selected package
Manager = Any


def new_manager() -> Manager:
    """Return a fresh BDD manager with dynamic reordering off (we choose the order)."""
    bdd = _bdd.BDD()
    bdd.configure(reordering=False)
    return bdd


def and_exists(bdd: Manager, u: Node, v: Node, qvars: Iterable[str]) -> Node:
    """Return ∃qvars. u ∧ v (CUDD's relational product where available)."""
    names = set(qvars)
    if not names:
        return u & v
    fn = getattr(_bdd, "and_exists", None)
    if fn is not None:
        return fn(u, v, names)
    return bdd.exist(names, u & v)
