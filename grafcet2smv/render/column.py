"""Return the levels and lanes of one column of a GRAFCET drawing (one connected part).

A small layered layout in the manner of Sugiyama et al. (1981): links that go
back up (loops) are found by a depth-first search from the initial steps and
drawn apart; on the remaining acyclic step/transition graph every node gets the
level of its longest path from a root, and a lane (a sub-column) that keeps the
branches of a selection or of a synchronisation side by side, IEC 60848 style.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..grafcet.model import Grafcet, Transition

Node = tuple[str, str]  # ("S", step) or ("T", transition)


@dataclass(frozen=True)
class ColumnPlan:
    """Levels, lanes and link classes of one column."""

    nodes: tuple[Node, ...]  # in (level, declaration) order
    level: dict[Node, int]
    lane: dict[Node, int]
    forward: tuple[tuple[Node, Node], ...]
    back: tuple[tuple[Node, Node], ...]
    transitions: tuple[Transition, ...]


def _successors(
    g: Grafcet, steps: set[str], trans: tuple[Transition, ...]
) -> dict[Node, list[Node]]:
    succ: dict[Node, list[Node]] = {("S", s.name): [] for s in g.steps if s.name in steps}
    for t in trans:
        succ[("T", t.name)] = [("S", q) for q in t.post if q in steps]
        for p in t.pre:
            if ("S", p) in succ:
                succ[("S", p)].append(("T", t.name))
    return succ


def _back_edges(roots: list[Node], succ: dict[Node, list[Node]]) -> set[tuple[Node, Node]]:
    back: set[tuple[Node, Node]] = set()
    state: dict[Node, int] = {}  # 1 on the stack, 2 done
    for root in roots:
        if root in state:
            continue
        state[root] = 1
        stack = [(root, iter(succ[root]))]
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[node] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                back.add((node, nxt))
            elif nxt not in state:
                state[nxt] = 1
                stack.append((nxt, iter(succ[nxt])))
    return back


def plan_column(g: Grafcet, step_names: list[str]) -> ColumnPlan:
    """Return the layered layout of the steps ``step_names`` and the transitions leaving them."""
    steps = set(step_names)
    trans = tuple(t for t in g.transitions if t.pre and t.pre[0] in steps)
    succ = _successors(g, steps, trans)
    order = {n: i for i, n in enumerate(succ)}
    initial = [("S", s) for s in step_names if g.step_by_name[s].initial]
    back = _back_edges(initial + [("S", s) for s in step_names] + list(succ), succ)
    fwd_succ = {n: [m for m in ms if (n, m) not in back] for n, ms in succ.items()}
    preds: dict[Node, list[Node]] = {n: [] for n in succ}
    for n, ms in fwd_succ.items():
        for m in ms:
            preds[m].append(n)
    level: dict[Node, int] = {}
    indeg = {n: len(p) for n, p in preds.items()}
    ready = sorted((n for n, d in indeg.items() if d == 0), key=order.__getitem__)
    while ready:
        n = ready.pop(0)
        level[n] = max((level[p] + 1 for p in preds[n]), default=0)
        for m in fwd_succ[n]:
            indeg[m] -= 1
            if indeg[m] == 0:
                ready.append(m)
                ready.sort(key=order.__getitem__)
    nodes = sorted(level, key=lambda n: (level[n], order[n]))
    lane = _lanes(g, nodes, level, preds, fwd_succ)
    forward = tuple((n, m) for n in nodes for m in fwd_succ[n])
    return ColumnPlan(
        tuple(nodes),
        level,
        lane,
        forward,
        tuple(sorted(back, key=lambda e: (order[e[0]], order[e[1]]))),
        trans,
    )


def carrier(g: Grafcet, src: Node, dst: Node) -> str:
    """Return which end's lane carries the vertical run of a forward link: "src" or "dst"."""
    if src[0] == "S":
        return "src" if len(g.transition_by_name[dst[1]].pre) > 1 else "dst"
    return "dst" if len(g.transition_by_name[src[1]].post) > 1 else "src"


def _lanes(
    g: Grafcet,
    nodes: list[Node],
    level: dict[Node, int],
    preds: dict[Node, list[Node]],
    succ: dict[Node, list[Node]],
) -> dict[Node, int]:
    """Return each node's lane: depth first, so that a branch keeps its lanes to itself.

    The first branch of a divergence continues in its parent's lane and every
    further branch takes the first lane to its right that is free from its level
    down (so branches never interleave); a
    node where branches meet waits until all of them are placed and takes the
    leftmost of their lanes. This draws nested selections and synchronisations
    (the structured GRAFCETs of IEC 60848) without a link crossing a step; a
    lane already used over a link's vertical run is never reused (a new lane
    is opened instead), which keeps other graphs readable.
    """
    lane: dict[Node, int] = {}
    busy: set[tuple[int, int]] = set()  # (level, lane)

    def fresh() -> int:
        return max(lane.values(), default=-1) + 1

    def put(n: Node, desired: int) -> None:
        lv = level[n]
        own = [p for p in preds[n] if carrier(g, p, n) == "dst"]
        span = range(min((level[p] + 1 for p in own), default=lv), lv + 1)
        cand = desired
        if any((k, cand) in busy for k in span):
            cand = fresh()
        lane[n] = cand
        busy.update((k, cand) for k in span)
        for p in preds[n]:
            if carrier(g, p, n) == "src":
                busy.update((k, lane[p]) for k in range(level[p] + 1, lv))
        if n[0] == "T" and len(preds[n]) > 1:
            lanes = [lane[p] for p in preds[n]] + [cand]
            busy.update((lv, k) for k in range(min(lanes), max(lanes) + 1))

    for root in nodes:
        if root in lane or preds[root]:
            continue
        put(root, fresh())
        stack: list[tuple[Node, int, bool]] = [(root, 0, False)]  # node, next child, continued
        while stack:
            n, i, continued = stack.pop()
            if i >= len(succ[n]):
                continue
            c = succ[n][i]
            if c in lane or any(p not in lane for p in preds[c]):
                stack.append((n, i + 1, continued))
                continue
            if len(preds[c]) > 1:
                desired = min(lane[p] for p in preds[c])
            elif continued:  # a further branch: the first lane to the right free from here down
                desired = next(
                    k
                    for k in range(lane[n] + 1, fresh() + 1)
                    if not any(lv >= level[c] for lv, kk in busy if kk == k)
                )
            else:
                desired = lane[n]
            stack.append((n, i + 1, True))
            put(c, desired)
            stack.append((c, 0, False))
    return lane
