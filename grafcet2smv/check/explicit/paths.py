"""Return witness and counterexample paths on an explicit graph: shortest paths and fair lassos."""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass, field

from ...ctl import syntax as s
from ..explain import existential_form
from ..verdict import Trace, TraceState
from .graph import Graph, Inputs
from .label import Labeller


@dataclass
class ExplicitPath:
    """A path of state indices with the input vector of each event; a loop start for a lasso."""

    states: list[int]
    inputs: list[Inputs] = field(default_factory=list)
    loop_start: int | None = None


def _bfs(
    lab: Labeller, start: int, through: frozenset[int], goal: set[int] | frozenset[int]
) -> list[int] | None:
    """Return a shortest path from ``start`` to ``goal`` through ``through`` (start included)."""
    if start in goal:
        return [start]
    parent = {start: start}
    work = deque([start])
    while work:
        u = work.popleft()
        if u not in through:
            continue
        for v in sorted(lab.gr.succ[u]):
            if v not in parent:
                parent[v] = u
                if v in goal:
                    path = [v]
                    while path[-1] != start:
                        path.append(parent[path[-1]])
                    return path[::-1]
                work.append(v)
    return None


def _extend(lab: Labeller, path: ExplicitPath, nodes: list[int]) -> None:
    for u, v in itertools.pairwise([path.states[-1], *nodes[1:]] if nodes else []):
        path.inputs.append(_some_inputs(lab, u, v))
        path.states.append(v)


def _some_inputs(lab: Labeller, u: int, v: int, need: int = 0) -> Inputs:
    for mask, ins in lab.gr.succ[u][v].items():
        if mask & need == need:
            return ins
    raise AssertionError("no such edge")


def _lasso(lab: Labeller, path: ExplicitPath, p: frozenset[int]) -> None:
    sccs = lab.fair_sccs(p)
    core = set().union(*sccs) if sccs else set()
    nodes = _bfs(lab, path.states[-1], p, core)
    assert nodes is not None
    _extend(lab, path, nodes)
    entry = path.states[-1]
    comp = frozenset(next(c for c in sccs if entry in c))
    loop = len(path.states) - 1
    for k in range(lab.gr.n_justice):
        bit = 1 << k
        sources = {
            u for u in comp for v in lab.gr.succ[u] if v in comp and lab.gr.edge_masks(u, v) & bit
        }
        covered = 0
        for i in range(loop, len(path.states) - 1):
            covered |= _mask_of(lab, path, i)
        if covered & bit:
            continue
        nodes = _bfs(lab, path.states[-1], comp, sources)
        assert nodes is not None
        _extend(lab, path, nodes)
        u = path.states[-1]
        # the edge with this constraint that also satisfies most of the others still open
        options = [
            (bin(mask & ~covered).count("1"), -v, v, mask)
            for v in lab.gr.succ[u]
            if v in comp
            for mask in lab.gr.succ[u][v]
            if mask & bit
        ]
        _, _, v, mask = max(options)
        path.inputs.append(lab.gr.succ[u][v][mask])
        path.states.append(v)
    # close the cycle with at least one event
    u = path.states[-1]
    if u == entry and len(path.states) - 1 > loop:
        path.loop_start = loop
        return
    best: list[int] | None = None
    for v in sorted(lab.gr.succ[u]):
        if v in comp:
            back = _bfs(lab, v, comp, {entry})
            if back is not None and (best is None or len(back) < len(best)):
                best = back
                first = v
    assert best is not None
    path.inputs.append(_some_inputs(lab, u, first))
    path.states.append(first)
    _extend(lab, path, best)
    path.loop_start = loop


def _mask_of(lab: Labeller, path: ExplicitPath, i: int) -> int:
    """Return the justice mask of the i-th event of ``path`` (from its recorded inputs)."""
    u, v = path.states[i], path.states[i + 1]
    for mask, ins in lab.gr.succ[u][v].items():
        if ins == path.inputs[i]:
            return mask
    return 0


def explain_path(lab: Labeller, path: ExplicitPath, f: s.Formula, depth: int = 0) -> None:
    """Extend ``path`` to show why ``f`` holds at its last state (existential parts only)."""
    if depth > 20 or path.loop_start is not None:
        return
    f = existential_form(f)
    last = path.states[-1]
    if isinstance(f, s.EX):
        target = lab.sat(f.arg) & lab.fair
        v = next((v for v in sorted(lab.gr.succ[last]) if v in target), None)
        if v is not None:
            path.inputs.append(_some_inputs(lab, last, v))
            path.states.append(v)
            explain_path(lab, path, f.arg, depth + 1)
    elif isinstance(f, s.EF | s.EU):
        through = lab.all if isinstance(f, s.EF) else lab.sat(f.left)
        goal_f = f.arg if isinstance(f, s.EF) else f.right
        nodes = _bfs(lab, last, through, lab.sat(goal_f) & lab.fair)
        if nodes is not None:
            _extend(lab, path, nodes)
            explain_path(lab, path, goal_f, depth + 1)
    elif isinstance(f, s.EG):
        p = lab.sat(f.arg)
        if last in lab.eg(p):
            _lasso(lab, path, p)
    elif isinstance(f, s.Or):
        explain_path(lab, path, f.left if last in lab.sat(f.left) else f.right, depth + 1)
    elif isinstance(f, s.And):
        for part in (f.left, f.right):
            before = len(path.states)
            explain_path(lab, path, part, depth + 1)
            if len(path.states) > before or path.loop_start is not None:
                return


def to_trace(gr: Graph, path: ExplicitPath, kind: str) -> Trace:
    """Return an explicit path as a verdict Trace."""
    out = []
    for i, u in enumerate(path.states):
        st = gr.states[u]
        ins = path.inputs[i - 1] if i > 0 else ()
        out.append(TraceState(st.situation.active, st.situation.values, st.error, ins))
    return Trace(kind, tuple(out), path.loop_start)
