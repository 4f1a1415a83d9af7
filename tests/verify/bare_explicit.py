"""Return the bare-GRAFCET analyses computed explicitly with the reference semantics (tests only).

Every state of the Kripke structure is enumerated with ``grafcet.semantics``
(every input vector at every state); each event's transient evolution is
walked micro-step by micro-step (the first with the stored actions on events,
hierarchy settled by the reference), so that the transient situations, the
transitions that fire and the variables written in conflict or out of range
are seen directly.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from grafcet2smv.grafcet.expr import eval_int, evaluate
from grafcet2smv.grafcet.model import Grafcet
from grafcet2smv.grafcet.semantics import (
    Situation,
    State,
    _runs,
    firable,
    fire,
    has_event_actions,
    initial_situation,
    no_event,
    settle,
    successor,
    uses_edges,
)


@dataclass(frozen=True)
class Explicit:
    reachable_steps: frozenset[str]
    transient_steps: frozenset[str]
    concurrent_pairs: frozenset[frozenset[str]]
    maximal: frozenset[frozenset[str]]
    fired: frozenset[str]
    races: frozenset[str]
    range_errors: frozenset[str]
    unstable: bool
    dead: frozenset[frozenset[str]]  # active steps of the dead situations


def _problems(
    g: Grafcet,
    sit: Situation,
    names: tuple[str, ...],
    inputs: dict,
    previous: dict | None,
    first: bool,
) -> tuple[set[str], set[str]]:
    """Return the variables that the firing of ``names`` writes with different values, and
    those it writes out of range (every one, not only the first the reference meets); none
    where the hierarchy's constraints disagree (no stored action runs then)."""
    trans = [g.transition_by_name[n] for n in names]
    deact = {p for t in trans for p in t.pre}
    act = {q for t in trans for q in t.post}
    new_active: frozenset[str] | set[str] = (sit.active - deact) | act
    if g.is_hierarchical:
        new_active, reason = settle(g, sit.active, set(new_active))
        if reason:
            return set(), set()
    env = {**sit.env, **inputs}
    seen: dict[str, set[object]] = {}
    outside: set[str] = set()
    for a in g.stored_actions:
        if _runs(a, sit.active, frozenset(new_active), first, env, previous):
            decl = g.variable_by_name[a.variable]
            if decl.is_bool:
                v: object = evaluate(a.value, env, sit.active, previous)  # type: ignore[arg-type]
            else:
                v = eval_int(a.value, env, previous)  # type: ignore[arg-type]
                rng = decl.type
                assert not isinstance(rng, str)
                if not rng.lo <= int(v) <= rng.hi:  # type: ignore[call-overload]
                    outside.add(a.variable)
            seen.setdefault(a.variable, set()).add(v)
    return {x for x, vals in seen.items() if len(vals) > 1}, outside


def explore(g: Grafcet) -> Explicit:
    """Return the analyses of ``g`` by explicit enumeration (inputs: every vector, integer
    inputs every value of their range)."""
    names = [v.name for v in g.inputs]
    domains = [
        (False, True) if isinstance(v.type, str) else tuple(range(v.type.lo, v.type.hi + 1))
        for v in g.inputs
    ]
    vectors = [dict(zip(names, vals, strict=True)) for vals in itertools.product(*domains)]
    edges = uses_edges(g)
    events = has_event_actions(g)
    start = State(initial_situation(g), None, tuple(sorted(no_event(g).items())) if edges else ())
    seen = {start}
    todo = [start]
    succ: dict[State, set[State]] = {}
    fired: set[str] = set()
    races: set[str] = set()
    ranges: set[str] = set()
    transient: set[str] = set()
    unstable = False
    quiet: set[State] = set()
    while todo:
        st = todo.pop()
        succ[st] = set()
        if st.error is not None:
            succ[st].add(st)
            unstable |= st.error == "unstable"
            continue
        previous = dict(st.last_inputs) if edges else None
        moves = False
        for ins in vectors:
            # the transient evolution, micro-step by micro-step, as semantics.event walks it:
            # with stored actions on events, a first micro-step that runs them (and fires
            # what is firable, maybe nothing); the start is a situation seen only without it
            cur, first = st.situation, events
            visited = set() if first else {cur}
            while True:
                transient |= cur.active
                now = firable(g, cur, ins, previous)
                if first:
                    env = {**cur.env, **ins}
                    acts = any(
                        _runs(a, cur.active, cur.active, True, env, previous)
                        for a in g.stored_actions
                    )
                    if not now and not acts:
                        break
                elif not now:
                    break
                if now:
                    moves = True
                    fired.update(now)  # its guard holds: it fires (the firing may be an error)
                bad, outside = _problems(g, cur, now, ins, previous, first)
                races |= bad
                ranges |= outside
                firing, reason = fire(g, cur, now, ins, previous, first)
                first = False
                if firing is None:  # a conflict or a range error ends the evolution
                    break
                cur = firing.after
                if cur in visited:
                    break
                visited.add(cur)
            nxt, _ = successor(g, st, ins)
            succ[st].add(nxt)
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
        if not moves:
            quiet.add(st)
    stable = [s for s in seen if s.error is None]
    sets = {frozenset(s.situation.active) for s in stable}
    # dead: quiet, and every state reachable from it quiet
    live = {s for s in seen if s.error is None and s not in quiet}
    changed = True
    while changed:
        changed = False
        for s in stable:
            if s not in live and succ[s] & live:
                live.add(s)
                changed = True
    dead = frozenset(frozenset(s.situation.active) for s in stable if s not in live)
    pairs = frozenset(frozenset(p) for a in sets for p in itertools.combinations(sorted(a), 2))
    return Explicit(
        frozenset().union(*sets) if sets else frozenset(),
        frozenset(transient),
        pairs,
        frozenset(a for a in sets if not any(a < b for b in sets)),
        frozenset(fired),
        frozenset(races),
        frozenset(ranges),
        unstable,
        dead,
    )
