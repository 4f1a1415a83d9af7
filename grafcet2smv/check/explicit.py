"""Return the explicit reference checker: breadth-first search over stable situations, labelling.

The Kripke structure is built with the reference semantics
(``grafcet.semantics.successor``), one event per input vector. The input
vectors are not enumerated blindly: an event is evaluated with a partial input
vector and split on an input only when the semantics reads it, so each state
gets one event per distinct way its transient evolution can go (exactly the
2^n vectors, grouped by what they lead to). CTL is checked by the labelling
algorithms of Clarke, Emerson and Sistla (TOPLAS 1986); fair EG by
decomposition of the p-subgraph into strongly connected components
(networkx), an SCC being fair when each justice constraint holds on one of its
internal edges (edge-based justice, spec §5).

Limits (refused with UNSUPPORTED, never guessed): ``max_branches`` distinct
events from one state, ``max_states`` states and ``max_events`` events in all.
"""

from __future__ import annotations

import itertools
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import networkx as nx

from ..ctl import syntax as s
from ..grafcet.expr import Value, edge_inputs, evaluate
from ..grafcet.model import Grafcet
from ..grafcet.semantics import (
    CONFLICT,
    RANGE,
    UNSTABLE,
    State,
    initial_situation,
    outputs,
    successor,
)
from .base import COMMANDS_FINISH, Availability, Capability, Justice, Query, Target, justice_for
from .explain import existential_form
from .verdict import Result, Status, Trace, TraceState

NAME = "explicit"
Inputs = tuple[tuple[str, bool], ...]


class TooLarge(Exception):
    """The model exceeds the explicit checker's stated limits."""


@dataclass
class Graph:
    """The reachable Kripke structure: states, and per edge the justice mask -> one input vector."""

    states: list[State] = field(default_factory=list)
    succ: list[dict[int, dict[int, Inputs]]] = field(default_factory=list)
    pred: list[set[int]] = field(default_factory=list)
    n_justice: int = 0

    @property
    def full(self) -> int:
        return (1 << self.n_justice) - 1

    def edge_masks(self, u: int, v: int) -> int:
        m = 0
        for k in self.succ[u][v]:
            m |= k
        return m


def _edge_inputs(g: Grafcet) -> set[str]:
    return {n for t in g.transitions for n in edge_inputs(t.receptivity)} | {
        n
        for a in g.stored_actions
        for n in edge_inputs(a.value)  # type: ignore[arg-type]
    }


def events_from(
    g: Grafcet, st: State, upfront: Sequence[str], inputs: Sequence[str], max_branches: int
) -> list[tuple[dict[str, Value], State]]:
    """Return the distinct events from ``st``: (the inputs they read, the successor).

    ``successor`` is called with a partial input vector; when the reference semantics
    reads an input that is not in it (a KeyError), the event is split on that input.
    An outcome computed without reading an input is the outcome of both of its values,
    so the leaves cover every input vector exactly. ``upfront`` inputs are always
    assigned (edge inputs, recorded in the next state; justice inputs of active steps).
    """
    names = set(inputs)
    out: list[tuple[dict[str, Value], State]] = []
    stack: list[dict[str, Value]] = [
        dict(zip(upfront, bits, strict=True))
        for bits in reversed(list(itertools.product((False, True), repeat=len(upfront))))
    ]
    while stack:
        if len(out) + len(stack) > max_branches:
            raise TooLarge(
                f"more than {max_branches} distinct events from one state"
                " (the explicit checker's limit)"
            )
        partial = stack.pop()
        try:
            nxt, _ = successor(g, st, partial)
        except KeyError as exc:
            name = exc.args[0] if exc.args else None
            if name not in names or name in partial:
                raise
            stack.append({**partial, name: True})
            stack.append({**partial, name: False})  # popped first: false inputs first
            continue
        out.append((partial, nxt))
    return out


def build_graph(
    g: Grafcet,
    justice: Sequence[Justice],
    *,
    max_branches: int,
    max_states: int,
    max_events: int,
    deadline: float | None,
) -> Graph:
    """Return the reachable states and edges of ``g``'s Kripke structure (spec §3)."""
    for v in g.inputs:
        if not v.is_bool:
            raise TooLarge(f"integer input {v.name!r}: only Boolean inputs are supported")
    edges = _edge_inputs(g)
    all_inputs = [v.name for v in g.inputs]
    gr = Graph(n_justice=len(justice))
    index: dict[State, int] = {}

    def add(st: State) -> int:
        if st not in index:
            if len(gr.states) >= max_states:
                raise TooLarge(f"more than {max_states} states (the explicit checker's limit)")
            index[st] = len(gr.states)
            gr.states.append(st)
            gr.succ.append({})
            gr.pred.append(set())
        return index[st]

    # "no previous event" reads every edge input as false: the same state as all-false inputs
    add(State(initial_situation(g), None, tuple(sorted((n, False) for n in edges))))
    events = 0
    queue = deque([0])
    while queue:
        if deadline is not None and time.monotonic() > deadline:
            raise TimeoutError("timeout while building the state graph")
        u = queue.popleft()
        st = gr.states[u]
        if st.error is not None:  # an error sink: one successor, itself; justice holds vacuously
            gr.succ[u][u] = {gr.full: tuple((n, False) for n in all_inputs)}
            gr.pred[u].add(u)
            continue
        active_justice = {j.input for j in justice if j.step in st.situation.active}
        upfront = [n for n in all_inputs if n in edges or n in active_justice]
        for partial, nxt in events_from(g, st, upfront, all_inputs, max_branches):
            events += 1
            if events > max_events:
                raise TooLarge(f"more than {max_events} events (the explicit checker's limit)")
            inputs: dict[str, Value] = dict.fromkeys(all_inputs, False)
            inputs.update(partial)
            nxt = State(
                nxt.situation, nxt.error, tuple(kv for kv in nxt.last_inputs if kv[0] in edges)
            )
            known = nxt in index
            w = add(nxt)
            if not known:
                queue.append(w)
            mask = 0
            for k, j in enumerate(justice):
                if j.step not in st.situation.active or inputs[j.input]:
                    mask |= 1 << k
            gr.succ[u].setdefault(w, {}).setdefault(mask, tuple(inputs.items()))  # type: ignore[arg-type]
            gr.pred[w].add(u)
    return gr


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


class ExplicitChecker:
    """The reference checker: explicit states from grafcet.semantics, fair-CTL labelling."""

    name = NAME
    capabilities = frozenset(
        {
            Capability.CTL,
            Capability.INVARIANT,
            Capability.REACHABILITY,
            Capability.FAIRNESS,
            Capability.INTEGERS,
            Capability.EDGES,
            Capability.TRACES,
        }
    )

    def __init__(
        self, *, max_branches: int = 4096, max_states: int = 20_000, max_events: int = 300_000
    ) -> None:
        """Limits: distinct events from one state, reachable states, events in all."""
        self.max_branches = max_branches
        self.max_states = max_states
        self.max_events = max_events

    def available(self) -> Availability:
        """Return found: the checker is plain Python, in-process."""
        return Availability(True, version="reference semantics", path="(in-process)")

    def check(
        self,
        target: Target,
        queries: Sequence[Query],
        *,
        assumption: str = COMMANDS_FINISH,
        timeout: float | None = None,
    ) -> list[Result]:
        """Return one Result per query; a model above the limits is UNSUPPORTED, never guessed."""
        t0 = time.monotonic()
        justice = justice_for(target, assumption)
        deadline = t0 + timeout if timeout is not None else None

        def fail(status: Status, message: str) -> list[Result]:
            return [
                Result(
                    q.id,
                    q.text or s.to_text(q.formula),
                    status,
                    NAME,
                    assumption,
                    time.monotonic() - t0,
                    message=message,
                )
                for q in queries
            ]

        try:
            gr = build_graph(
                target.grafcet,
                justice,
                max_branches=self.max_branches,
                max_states=self.max_states,
                max_events=self.max_events,
                deadline=deadline,
            )
        except TooLarge as exc:
            return fail(Status.UNSUPPORTED, f"explicit checker: {exc}")
        except TimeoutError as exc:
            return fail(Status.TIMEOUT, str(exc))
        except MemoryError:
            return fail(Status.MEMOUT, "out of memory building the state graph")
        lab = Labeller(target.grafcet, gr)
        results = []
        for q in queries:
            t1 = time.monotonic()
            sat = lab.sat(q.formula)
            status = Status.HOLDS if 0 in sat else Status.VIOLATED
            universal = s.is_universal_top(q.formula)
            trace = None
            if status is Status.VIOLATED and universal:
                path = ExplicitPath([0])
                explain_path(lab, path, s.Not(q.formula))
                trace = to_trace(gr, path, "counterexample")
            elif status is Status.HOLDS and not universal:
                path = ExplicitPath([0])
                explain_path(lab, path, q.formula)
                trace = to_trace(gr, path, "witness")
            results.append(
                Result(
                    q.id,
                    q.text or s.to_text(q.formula),
                    status,
                    NAME,
                    assumption,
                    time.monotonic() - t1,
                    states=len(gr.states),
                    trace=trace,
                )
            )
        return results
