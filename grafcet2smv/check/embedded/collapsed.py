"""Return the event function F* of a collapsible GRAFCET from its firing rules (grafcet.collapse).

Each rule becomes the BDD ``fired(t)`` of (state, inputs), one strongly
connected component after the other in topological order; a component of
several transitions (a circular wait) is the least fixpoint of its rules,
iterated from "nothing fires". No micro-step is composed: the cost is one
conjunction per transition instead of one composition of every state bit per
micro-step.
"""

from __future__ import annotations

from ...grafcet.collapse import Collapsed
from .bdd import Node
from .clock import Clock
from .encoding import ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE, Encoding
from .event import Evolution, Vector


def fired(enc: Encoding, ce: Collapsed, clock: Clock) -> dict[str, Node]:
    """Return, per transition, the BDD of "it fires during the event"."""
    bdd = enc.bdd
    f: dict[str, Node] = {}

    def rule(t: str) -> Node:
        r = ce.rules[t]
        u = enc.active(r.step)
        if r.arrival is not None:
            u |= f.get(r.arrival, bdd.false)
        if r.input is not None:
            u &= enc.var(enc.inputs[r.input])
        for v in r.waits:
            w = enc.var(enc.bools[v])
            for writer in ce.writers.get(v, ()):
                w |= f.get(writer, bdd.false)
            u &= w
        return u

    for comp in ce.order:
        clock.tick()
        if not ce.cyclic(comp):
            (t,) = comp
            f[t] = rule(t)
            continue
        for t in comp:
            f[t] = bdd.false
        while True:
            clock.tick()
            new = {t: rule(t) for t in comp}
            if all(new[t] == f[t] for t in comp):
                break
            f.update(new)
    return f


def collapsed_function(enc: Encoding, ce: Collapsed, clock: Clock) -> tuple[Vector, Evolution]:
    """Return F*: the state bits after one external event, error sinks kept (spec §3)."""
    bdd = enc.bdd
    f = fired(enc, ce, clock)
    g = enc.grafcet
    sink = enc.error
    F: Vector = {}
    for ch in ce.chains:
        bits, _ = enc.positions[ch.steps[0]]
        # the token ends after the last transition of the chain that fired
        nxt = {b: enc.var(b) for b in bits}
        for k, t in enumerate(ch.transitions):
            code = enc.code(bits, k + 1)
            nxt = {b: bdd.ite(f[t], bdd.true if code[b] else bdd.false, nxt[b]) for b in bits}
        for b in bits:
            F[b] = bdd.ite(sink, enc.var(b), nxt[b])
    for v in g.internals:
        bit = enc.bools[v.name]
        u = enc.var(bit)
        for w in ce.writers.get(v.name, ()):
            u |= f[w]
        F[bit] = bdd.ite(sink, enc.var(bit), u)
    for bit in (ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE):
        F[bit] = enc.var(bit)
    return F, Evolution(F, bdd.false, bdd.false, bdd.false, 1)
