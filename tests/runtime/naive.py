"""A naive reference evaluator for rule bodies: atoms in written order, builtins by brute force.

It shares nothing with the engine's compiler: no join order, no closures. Builtins
whose result variable is unbound bind it; others wait until their inputs are bound
(retried after each atom).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from grafcet2smv.runtime.builtins import builtin_table, local_name
from grafcet2smv.runtime.kb import KnowledgeBase
from grafcet2smv.runtime.syntax import Atom, Individual, Kind, Literal, RuleSet, Variable


def _val(t: Any, env: dict[str, Any]) -> Any:
    if isinstance(t, Variable):
        return env.get(t.name)
    return t.value if isinstance(t, Literal) else t.name if isinstance(t, Individual) else t


def _same(a: Any, b: Any) -> bool:
    return a == b and type(a) is type(b)


def _match(
    atom: Atom, kind: Kind, kb: KnowledgeBase, env: dict[str, Any]
) -> Iterator[dict[str, Any]]:
    if kind is Kind.CLASS:
        pairs: list[tuple[Any, ...]] = [(m,) for m in kb.classes.get(atom.predicate, ())]
    else:
        store = kb.objects if kind is Kind.OBJECT else kb.data
        pairs = [(s, o) for s, os in store.get(atom.predicate, {}).items() for o in os]
    for values in pairs:
        new = dict(env)
        for t, v in zip(atom.args, values, strict=True):
            if isinstance(t, Variable) and t.name not in new:
                new[t.name] = v
            elif not _same(_val(t, new), v):
                break
        else:
            yield new


def _builtin(atom: Atom, kb: KnowledgeBase, env: dict[str, Any]) -> Iterator[dict[str, Any]]:
    b = builtin_table()[local_name(atom.predicate)]
    args = atom.args[1:] if b.function else atom.args
    vals = [_val(t, env) for t in args]
    if b.geometric:
        vals = [kb.geometry[v] for v in vals]
    try:
        out = b.fn(vals)
    except Exception:
        return
    if not b.function:
        if out:
            yield env
        return
    first = atom.args[0]
    if isinstance(first, Variable) and first.name not in env:
        yield {**env, first.name: out}
    elif _val(first, env) == out:
        yield env


def _ready(atom: Atom, env: dict[str, Any]) -> bool:
    b = builtin_table()[local_name(atom.predicate)]
    args = atom.args[1:] if b.function else atom.args
    return all(not isinstance(t, Variable) or t.name in env for t in args)


def _solve(
    body: list[Atom], rs: RuleSet, kb: KnowledgeBase, env: dict[str, Any]
) -> Iterator[dict[str, Any]]:
    if not body:
        yield env
        return
    kinds = rs.vocabulary.kinds
    ready = [j for j, a in enumerate(body) if kinds[a.predicate] is Kind.BUILTIN and _ready(a, env)]
    plain = [j for j, a in enumerate(body) if kinds[a.predicate] is not Kind.BUILTIN]
    i = (ready or plain)[0]  # the first builtin whose inputs are bound, else the first atom
    atom, rest = body[i], body[:i] + body[i + 1 :]
    gen = (
        _builtin(atom, kb, env)
        if kinds[atom.predicate] is Kind.BUILTIN
        else _match(atom, kinds[atom.predicate], kb, env)
    )
    for new in gen:
        yield from _solve(rest, rs, kb, new)


def naive_conclusions(rs: RuleSet, kb: KnowledgeBase) -> set[tuple[str, str, str, Any]]:
    """Return (rule, predicate, subject, value) for one pass of every rule over ``kb``."""
    out = set()
    for rule in rs.rules:
        for env in _solve(list(rule.body), rs, kb, {}):
            for h in rule.head:
                s = _val(h.args[0], env)
                v = _val(h.args[1], env) if len(h.args) > 1 else None
                out.add((rule.name, h.predicate, s, v))
    return out
