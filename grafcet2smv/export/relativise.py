"""Return CTL formulas relativised to the observable states of a micro-step encoding.

An encoding whose tool states include transient situations observes the
GRAFCET's Kripke structure (spec §3) only at stable states ``S``. Every
transient evolution is deterministic (the inputs stay latched), so the paths
from a stable state correspond one to one to the GRAFCET's paths, and
(Clarke-Emerson CTL, restricted to observable states):

    EX f    ->  EX E[!S U (S & f)]        AX f  ->  AX A[!S U (S & f)]
    EF f    ->  EF (S & f)                AF f  ->  AF (S & f)
    EG f    ->  EG (S -> f)               AG f  ->  AG (S -> f)
    E[f U g] -> E[(S -> f) U (S & g)]     A[f U g] -> A[(S -> f) U (S & g)]

Atoms are only read at stable states. ``STABLE`` stands for ``S``.

With a cyclic step graph an evolution may never stabilise (spec §2.4: the
error "unstable"). The GAL export has no counter and no sink for it: the
state an unstable event leads to, ``U`` (``sink``), stands for the GRAFCET's
error sink. It still holds the situation the event started from, and from it
the tool only runs the transient loop, which meets no observable state again.
With ``O = S | U`` the observable states, the table above holds with ``O`` for
``S``, except that at ``U`` (a state of the GRAFCET whose only successor is
itself) ``EX f`` and ``AX f`` are ``f``:

    EX f  ->  (U & f) | EX E[!O U (O & f)]      AX f  ->  (U & f) | AX A[!O U (O & f)]

(at ``U`` the right disjuncts are false: no path from it reaches ``O``; at a
stable state ``U & f`` is false). EF, AF, EG, AG, EU and AU need no change: at
``U`` they read ``f`` (or ``g``) there and nothing after, as on a sink's loop.
"""

from __future__ import annotations

from ..ctl import syntax as s

STABLE = s.Flag("stable")
SINK = s.Flag("unstable")  # the user's atom ``unstable`` is this state, read at O


def reads_instability(f: s.Formula) -> bool:
    """Return True if ``f`` reads the atoms ``error`` or ``unstable`` (instability)."""
    return any(isinstance(x, s.Flag) and x.kind in ("error", "unstable") for x in s.subformulas(f))


def relativise(
    f: s.Formula, stable: s.Formula = STABLE, sink: s.Formula | None = None
) -> s.Formula:
    """Return ``f`` relativised to the states where ``stable`` holds, or ``sink`` (the state
    an unstable event leads to, when the encoding has one)."""
    S = stable if sink is None else s.Or(stable, sink)

    def go(x: s.Formula) -> s.Formula:
        if isinstance(x, s.LEAVES):
            return x
        if isinstance(x, s.Not):
            return s.Not(go(x.arg))
        if isinstance(x, s.And | s.Or | s.Implies | s.Iff):
            return type(x)(go(x.left), go(x.right))
        if isinstance(x, s.EX | s.AX):
            arg = go(x.arg)
            until = s.EU if isinstance(x, s.EX) else s.AU
            step = type(x)(until(s.Not(S), s.And(S, arg)))
            return step if sink is None else s.Or(s.And(sink, arg), step)
        if isinstance(x, s.EF | s.AF):
            return type(x)(s.And(S, go(x.arg)))
        if isinstance(x, s.EG | s.AG):
            return type(x)(s.Implies(S, go(x.arg)))
        if isinstance(x, s.EU | s.AU):
            return type(x)(s.Implies(S, go(x.left)), s.And(S, go(x.right)))
        raise TypeError(repr(x))

    return go(f)


def invariant_body(f: s.Formula) -> s.Formula | None:
    """Return p if ``f`` is ``AG p`` with p propositional, else None."""
    if isinstance(f, s.AG) and s.is_propositional(f.arg):
        return f.arg
    return None


def reachable_body(f: s.Formula) -> s.Formula | None:
    """Return p if ``f`` is ``EF p`` with p propositional, else None."""
    if isinstance(f, s.EF) and s.is_propositional(f.arg):
        return f.arg
    return None


def fair_as_resting(f: s.Formula, resting: s.Formula) -> s.Formula:
    """Return ``f`` read on fair paths, as plain CTL, for a model whose paths all come to rest.

    In the collapsed model of a plan (grafcet.collapse: positions and internal
    variables never decrease) every infinite path ends in one state repeated
    forever, and every state has a fair path (let every command finish). A path
    is fair exactly when that last state satisfies every justice constraint, so
    with ``resting`` = "has a self-loop and satisfies every justice constraint"
    (grafcet.collapse.resting):

        E_f G p    ->  E[p U (p & resting)]
        A_f F p    ->  !E[!p U (!p & resting)]
        A_f[p U q] ->  !E[!q U (!p & !q)] & !E[!q U (!q & resting)]

    and EX, EU (hence EF, AX, AG) are unchanged, every state being fair.
    """

    def go(x: s.Formula) -> s.Formula:
        if isinstance(x, s.LEAVES):
            return x
        if isinstance(x, s.Not):
            return s.Not(go(x.arg))
        if isinstance(x, s.And | s.Or | s.Implies | s.Iff):
            return type(x)(go(x.left), go(x.right))
        if isinstance(x, s.EG):
            p = go(x.arg)
            return s.EU(p, s.And(p, resting))
        if isinstance(x, s.AF):
            notp: s.Formula = s.Not(go(x.arg))
            return s.Not(s.EU(notp, s.And(notp, resting)))
        if isinstance(x, s.AU):
            p, q = go(x.left), go(x.right)
            return s.And(
                s.Not(s.EU(s.Not(q), s.And(s.Not(p), s.Not(q)))),
                s.Not(s.EU(s.Not(q), s.And(s.Not(q), resting))),
            )
        if isinstance(x, s.EX | s.AX | s.EF | s.AG):
            return type(x)(go(x.arg))
        if isinstance(x, s.EU):
            return s.EU(go(x.left), go(x.right))
        raise TypeError(repr(x))

    return go(f)
