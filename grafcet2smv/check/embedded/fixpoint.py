"""Return the states satisfying a fair CTL formula, by symbolic fixpoints.

CTL model checking by fixpoint characterisation (Clarke, Emerson, Sistla,
"Automatic verification of finite-state concurrent systems using temporal
logic specifications", TOPLAS 1986), computed on BDDs (McMillan, "Symbolic
Model Checking", 1993). Fair EG is the Emerson–Lei fixpoint ("Efficient model
checking in fragments of the propositional mu-calculus", LICS 1986) with
justice constraints on events (edges), spec §5:

    EG_fair p = νZ. ∧_k E[p U (p ∧ pre_k(Z))],   pre_k(Z) = ∃i. J_k(s, i) ∧ Z(F*(s, i))

and fair = EG_fair true; EX and EU restrict their targets to fair states
(Clarke, Grumberg, Peled, "Model Checking", §6.5). Every set is kept inside
the universe (the reachable states with ``restrict=True``, else every state).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ...ctl import syntax as s
from .bdd import Node
from .model import SymbolicModel
from .relational import RelationalModel


@dataclass
class Evaluator:
    """Sat sets of subformulas in one model, memoised, with the fair states."""

    model: SymbolicModel | RelationalModel
    universe: Node
    memo: dict[s.Formula, Node] = field(default_factory=dict)
    _fair: Node | None = None

    @property
    def bdd(self):  # type: ignore[no-untyped-def]
        return self.model.bdd

    @property
    def fair(self) -> Node:
        """Return the fair states: those with a fair path (all states without justice)."""
        if self._fair is None:
            self._fair = self.eg(self.universe) if self.model.justice else self.universe
        return self._fair

    def pre(self, Z: Node) -> Node:
        return self.universe & self.model.pre(Z)

    def ex(self, p: Node) -> Node:
        return self.pre(p & self.fair)

    def eu(self, p: Node, q: Node, fair: bool = True) -> Node:
        """Return E[p U q] (q restricted to fair states unless ``fair`` is False).

        Only the frontier's pre-image is computed each round: EX distributes over ∨.
        """
        Y = q & self.fair if fair else q
        frontier = Y
        while frontier != self.bdd.false:
            self.model.clock.tick()
            frontier = p & self.pre(frontier) & ~Y
            Y |= frontier
        return Y

    def eg(self, p: Node) -> Node:
        """Return EG p on fair paths (Emerson–Lei; plain νZ. p ∧ EX Z without justice).

        The constraints are applied one after the other to the current Z (a chaotic
        iteration of the same monotone operator, hence the same greatest fixpoint), last
        declared first: for a plan, removals then run back along a mission in one round;
        Z(F*) is recomputed only when Z has changed, and E[Z U T] is skipped when T = Z.
        """
        m = self.model
        resting = getattr(m, "resting", None)
        if resting is not None:  # monotone structure: every path ends in a repeated state
            return self.eu(p, p & self.universe & resting, fair=False)
        Z = p & self.universe
        while True:
            m.clock.tick()
            old = Z
            if not m.justice:
                Z = Z & self.pre(Z)
            else:
                after, after_of = None, None
                for k in reversed(range(len(m.justice))):
                    if after_of is None or after_of != Z:
                        after, after_of = m.after(Z), Z
                    target = Z & self.universe & m.pre_k(Z, k, after=after)
                    if target != Z:
                        Z = Z & self.eu(Z, target, fair=False)
            if Z == old:
                return Z

    def sat(self, f: s.Formula) -> Node:
        """Return the states (in the universe) where ``f`` holds."""
        hit = self.memo.get(f)
        if hit is not None:
            return hit
        u = self._sat(f) & self.universe
        self.memo[f] = u
        return u

    def _sat(self, f: s.Formula) -> Node:
        bdd, enc = self.bdd, self.model.enc
        if isinstance(f, s.Bool):
            return bdd.true if f.value else bdd.false
        if isinstance(f, s.Pred):
            return enc.bool_of(f.expr)
        if isinstance(f, s.Flag):
            from .encoding import ERR_CONFLICT, ERR_UNSTABLE

            return {
                "error": enc.error,
                "conflict": enc.var(ERR_CONFLICT),
                "unstable": enc.var(ERR_UNSTABLE),
            }[f.kind]
        if isinstance(f, s.Not):
            return self.universe & ~self.sat(f.arg)
        if isinstance(f, s.And):
            return self.sat(f.left) & self.sat(f.right)
        if isinstance(f, s.Or):
            return self.sat(f.left) | self.sat(f.right)
        if isinstance(f, s.Implies):
            return ~self.sat(f.left) | self.sat(f.right)
        if isinstance(f, s.Iff):
            return self.bdd.apply("<->", self.sat(f.left), self.sat(f.right))
        if isinstance(f, s.EX):
            return self.ex(self.sat(f.arg))
        if isinstance(f, s.AX):
            return ~self.ex(self.universe & ~self.sat(f.arg))
        if isinstance(f, s.EF):
            return self.eu(self.universe, self.sat(f.arg))
        if isinstance(f, s.AF):
            return ~self.eg(self.universe & ~self.sat(f.arg))
        if isinstance(f, s.EG):
            return self.eg(self.sat(f.arg))
        if isinstance(f, s.AG):
            return ~self.eu(self.universe, self.universe & ~self.sat(f.arg))
        if isinstance(f, s.EU):
            return self.eu(self.sat(f.left), self.sat(f.right))
        if isinstance(f, s.AU):
            p, q = self.sat(f.left), self.sat(f.right)
            nq = self.universe & ~q
            return ~(self.eu(nq, nq & ~p) | self.eg(nq))
        raise TypeError(f"unresolved or unknown formula node {f!r}; resolve it first (ctl.resolve)")
