"""Return the BDD package used by the embedded checker: CUDD through ``dd``, else dd's pure Python.

Only this package (``check.embedded``) touches BDDs (style guide: fast path
with a pure-Python fallback, as ``dd`` itself does).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import Any

# dd logs a substitution with nothing to substitute ("Call to `BDD.let` with no
# effect") as a warning; with no handler configured Python prints it on stderr, in
# the middle of a report. It says nothing about the user's model: keep it in dd's log.
logging.getLogger("dd").addHandler(logging.NullHandler())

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


def pick_low(bdd: Manager, u: Node) -> dict[str, bool] | None:
    """Return the variables on one path of the non-empty ``u`` to true, each false where it
    can be in the manager's order (the low branch whenever it is not empty); the variables
    off the path are free. None where the package does not show its nodes' branches.

    One walk down the graph instead of one substitution per variable; CUDD's complemented
    edges: a negated node's branches are the complements of its regular node's."""
    if not hasattr(u, "negated"):  # pragma: no cover - another package
        return None
    out: dict[str, bool] = {}
    true, false = bdd.true, bdd.false
    while u != true:
        assert u != false
        lo, hi = (~u.low, ~u.high) if u.negated else (u.low, u.high)
        if lo != false:
            out[u.var], u = False, lo
        else:
            out[u.var], u = True, hi
    return out


def count_states(bdd: Manager, u: Node, nvars: int) -> int | None:
    """Return the number of assignments of ``nvars`` variables in ``u`` (None: too many to count).

    CUDD counts in a double: past 2^1024 it fails, and past 2^53 it rounds; a count it
    cannot give exactly is unknown, not a guess.
    """
    try:
        n = bdd.count(u, nvars=nvars)
    except (RuntimeError, OverflowError):
        return None
    if isinstance(n, float) and not (n.is_integer() and n < 2.0**53):
        return None
    return int(n)
