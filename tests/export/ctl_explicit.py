"""Explicit-state fair CTL (Clarke-Emerson; Emerson-Lei fair EG) on an explored graph (tests).

Formulas are the tuple ASTs of ``smv_subset`` (and ``gal_subset``'s CTL parser):
temporal nodes ``("EX", f)``, ``("EU", f, g)``, ..., Boolean ``!, &, |, ->, <->``;
any other subtree is a state predicate handed to ``label(node, expr)``.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable
from typing import Any

Node = Hashable
TEMPORAL = {"EX", "AX", "EF", "AF", "EG", "AG", "EU", "AU"}


def _is_state_formula(e: Any) -> bool:
    if e[0] in TEMPORAL:
        return False
    if e[0] in ("!", "&", "|", "->", "<->"):
        return all(_is_state_formula(x) for x in e[1:])
    return True


class FairCTL:
    """Sets of nodes satisfying CTL formulas on fair paths (all paths when no constraint)."""

    def __init__(
        self,
        nodes: Iterable[Node],
        succ: dict[Node, list[Node]],
        label: Callable[[Node, Any], bool],
        fairness: list[Any] = (),  # type: ignore[assignment]
    ) -> None:
        self.nodes = frozenset(nodes)
        self.succ = succ
        self.pred: dict[Node, set[Node]] = {n: set() for n in self.nodes}
        for n, ss in succ.items():
            for s2 in ss:
                self.pred[s2].add(n)
        self.label = label
        self.fair_sets = [self.states(f) for f in fairness]
        self.fair = self.eg(self.nodes)

    def states(self, e: Any) -> frozenset[Node]:
        return frozenset(n for n in self.nodes if self.label(n, e))

    def ex(self, z: frozenset[Node]) -> frozenset[Node]:
        return frozenset(p for n in z for p in self.pred[n])

    def eu(self, a: frozenset[Node], b: frozenset[Node]) -> frozenset[Node]:
        z, frontier = set(b), list(b)
        while frontier:
            n = frontier.pop()
            for p in self.pred[n]:
                if p in a and p not in z:
                    z.add(p)
                    frontier.append(p)
        return frozenset(z)

    def eg(self, a: frozenset[Node]) -> frozenset[Node]:
        """Return the fair EG a (Emerson-Lei: nu Z. a & AND_j EX E[a U (Z & J_j)])."""
        z = frozenset(a)
        while True:
            new = z
            for j in self.fair_sets or [self.nodes]:
                new = new & self.ex(self.eu(a, z & j))
            new = new & a
            if new == z:
                return z
            z = new

    def sat(self, e: Any) -> frozenset[Node]:
        """Return the nodes where ``e`` holds on fair paths."""
        if _is_state_formula(e):
            return self.states(e)
        op = e[0]
        if op == "!":
            return self.nodes - self.sat(e[1])
        if op == "&":
            return self.sat(e[1]) & self.sat(e[2])
        if op == "|":
            return self.sat(e[1]) | self.sat(e[2])
        if op == "->":
            return (self.nodes - self.sat(e[1])) | self.sat(e[2])
        if op == "<->":
            a, b = self.sat(e[1]), self.sat(e[2])
            return (a & b) | ((self.nodes - a) & (self.nodes - b))
        if op == "EX":
            return self.ex(self.sat(e[1]) & self.fair)
        if op == "AX":
            return self.nodes - self.ex((self.nodes - self.sat(e[1])) & self.fair)
        if op == "EF":
            return self.eu(self.nodes, self.sat(e[1]) & self.fair)
        if op == "AG":
            return self.nodes - self.eu(self.nodes, (self.nodes - self.sat(e[1])) & self.fair)
        if op == "EU":
            return self.eu(self.sat(e[1]), self.sat(e[2]) & self.fair)
        if op == "EG":
            return self.eg(self.sat(e[1]))
        if op == "AF":
            return self.nodes - self.eg(self.nodes - self.sat(e[1]))
        if op == "AU":
            a, b = self.sat(e[1]), self.sat(e[2])
            na, nb = self.nodes - a, self.nodes - b
            bad = self.eu(nb, na & nb & self.fair) | self.eg(nb)
            return self.nodes - bad
        raise ValueError(op)
