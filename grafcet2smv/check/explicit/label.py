"""Return the states satisfying fair CTL formulas on an explicit graph, by labelling.

Clarke, Emerson, Sistla (TOPLAS 1986); fair EG by the strongly connected
components of the p-subgraph (networkx), an SCC being fair when each justice
constraint holds on one of its internal edges (edge-based justice, spec §5).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import networkx as nx

from ...ctl import syntax as s
from ...grafcet.expr import evaluate
from ...grafcet.model import Grafcet
from ...grafcet.semantics import CONFLICT, RANGE, UNSTABLE, outputs
from .graph import Graph


@dataclass
class Labeller:
    """Sat sets of subformulas over an explicit graph, with the fair states (fair CTL)."""

    g: Grafcet
    gr: Graph
    memo: dict[s.Formula, frozenset[int]] = field(default_factory=dict)
    _fair: frozenset[int] | None = None

    @property
    def all(self) -> frozenset[int]:
        return frozenset(range(len(self.gr.states)))

    @property
    def fair(self) -> frozenset[int]:
        if self._fair is None:
            self._fair = self.eg(self.all) if self.gr.n_justice else self.all
        return self._fair

    def pre(self, S: frozenset[int]) -> frozenset[int]:
        return frozenset(u for v in S for u in self.gr.pred[v])

    def eu(self, p: frozenset[int], q: frozenset[int]) -> frozenset[int]:
        """Return E[p U q] with q restricted to fair states (backward search)."""
        out = set(q & self.fair)
        work = deque(out)
        while work:
            v = work.popleft()
            for u in self.gr.pred[v]:
                if u not in out and u in p:
                    out.add(u)
                    work.append(u)
        return frozenset(out)

    def fair_sccs(self, p: frozenset[int]) -> list[set[int]]:
        """Return the SCCs of the p-subgraph that carry an infinite fair path."""
        sub = nx.DiGraph()
        sub.add_nodes_from(p)
        sub.add_edges_from((u, v) for u in p for v in self.gr.succ[u] if v in p)
        out = []
        for comp in nx.strongly_connected_components(sub):
            if len(comp) == 1:
                (u,) = comp
                if u not in self.gr.succ[u]:
                    continue
            mask = 0
            for u in comp:
                for v in self.gr.succ[u]:
                    if v in comp:
                        mask |= self.gr.edge_masks(u, v)
            if mask == self.gr.full:
                out.append(set(comp))
        return out

    def eg(self, p: frozenset[int]) -> frozenset[int]:
        """Return fair EG p: the p-states from which a fair SCC of the p-subgraph is reachable."""
        core = set().union(*self.fair_sccs(p)) if p else set()
        out = set(core)
        work = deque(out)
        while work:
            v = work.popleft()
            for u in self.gr.pred[v]:
                if u not in out and u in p:
                    out.add(u)
                    work.append(u)
        return frozenset(out)

    def sat(self, f: s.Formula) -> frozenset[int]:
        hit = self.memo.get(f)
        if hit is None:
            hit = self._sat(f)
            self.memo[f] = hit
        return hit

    def _sat(self, f: s.Formula) -> frozenset[int]:
        A = self.all
        if isinstance(f, s.Bool):
            return A if f.value else frozenset()
        if isinstance(f, s.Pred):
            out = set()
            for i, st in enumerate(self.gr.states):
                env = {**st.situation.env, **outputs(self.g, st.situation)}
                if evaluate(f.expr, env, st.situation.active):
                    out.add(i)
            return frozenset(out)
        if isinstance(f, s.Flag):
            kinds = {
                "error": (CONFLICT, RANGE, UNSTABLE),
                "conflict": (CONFLICT, RANGE),
                "unstable": (UNSTABLE,),
            }
            return frozenset(i for i, st in enumerate(self.gr.states) if st.error in kinds[f.kind])
        if isinstance(f, s.Not):
            return A - self.sat(f.arg)
        if isinstance(f, s.And):
            return self.sat(f.left) & self.sat(f.right)
        if isinstance(f, s.Or):
            return self.sat(f.left) | self.sat(f.right)
        if isinstance(f, s.Implies):
            return (A - self.sat(f.left)) | self.sat(f.right)
        if isinstance(f, s.Iff):
            left, right = self.sat(f.left), self.sat(f.right)
            return (left & right) | (A - left - right)
        if isinstance(f, s.EX):
            return self.pre(self.sat(f.arg) & self.fair)
        if isinstance(f, s.AX):
            return A - self.pre((A - self.sat(f.arg)) & self.fair)
        if isinstance(f, s.EF):
            return self.eu(A, self.sat(f.arg))
        if isinstance(f, s.AG):
            return A - self.eu(A, A - self.sat(f.arg))
        if isinstance(f, s.EG):
            return self.eg(self.sat(f.arg))
        if isinstance(f, s.AF):
            return A - self.eg(A - self.sat(f.arg))
        if isinstance(f, s.EU):
            return self.eu(self.sat(f.left), self.sat(f.right))
        if isinstance(f, s.AU):
            p, q = self.sat(f.left), self.sat(f.right)
            nq = A - q
            return A - (self.eu(nq, nq - p) | self.eg(nq))
        raise TypeError(f"unresolved or unknown formula node {f!r}; resolve it first (ctl.resolve)")
