"""Return what every micro-step encoding of a GRAFCET needs: error analysis, bound, names.

The encodings (SMV, GAL) run one micro-step (the simultaneous firing of all
firable transitions, IEC 60848 rules 2-4, as grafcet.relation states it) per
tool step, with the inputs of the external event latched in state variables.
Errors are only encoded when the model can produce them:

- a conflict needs a variable with two stored actions of different values;
- a range error needs an integer variable written by a stored action;
- instability needs a cycle in the step graph. In an acyclic step graph a
  firing always removes its lowest-ranked (topological order) upstream step and
  adds only higher-ranked steps, so the set of active steps strictly decreases
  in the lexicographic order of ranks and a transient evolution never revisits
  a situation. With a cycle an evolution may revisit one; being deterministic
  (the inputs stay latched), it then cycles for ever, and it revisits one
  exactly when it never stabilises (finitely many situations). The encodings
  need no counter for this: the SMV export marks a guessed situation and
  detects the return to it, the GAL export reads "this event's evolution never
  reaches a stable state" as ``EG`` of "not stable" (docs/exports.md).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from ..grafcet.expr import Expr
from ..grafcet.expr import variables as expr_variables
from ..grafcet.model import Grafcet
from ..grafcet.relation import Relation, derive
from .base import Element
from .names import Namer


@dataclass(frozen=True)
class Analysis:
    """Which errors a GRAFCET can produce and its edge inputs."""

    conflict: bool
    range: bool
    cyclic: bool  # an evolution may never stabilise
    edges: tuple[str, ...]  # inputs whose previous value is needed

    @property
    def sinks(self) -> bool:
        """Return True if the model has error sinks (conflict, range): ``aux_err`` and copies."""
        return self.conflict or self.range

    @property
    def errors(self) -> bool:
        return self.sinks or self.cyclic


def analyse(g: Grafcet, rel: Relation | None = None) -> Analysis:
    """Return the error capabilities and edge inputs of ``g`` (from its relation)."""
    rel = derive(g) if rel is None else rel
    return Analysis(bool(rel.conflicts or rel.clashes), bool(rel.ranges), rel.cyclic, rel.edges)


def feedback_transitions(g: Grafcet) -> frozenset[str]:
    """Return transitions that meet every cycle of the step graph (a feedback set).

    Steps are ranked in reverse DFS postorder (a topological order where the
    graph is acyclic); a transition with an arc ``s -> s'`` (``s`` upstream,
    ``s'`` downstream) that does not go up in rank is in the set, and the arcs
    left all go up, so they have no cycle. An evolution that cycles fires, over
    one turn, transitions whose arcs hold a cycle (each step a firing leaves is
    entered again by a firing of the turn, from an upstream step of its own), so
    every turn fires one of these: the SMV export marks only states that do.
    """
    import networkx as nx

    steps = nx.DiGraph()  # initial steps first: the DFS roots, in this order
    steps.add_nodes_from([s.name for s in g.steps if s.initial] + [s.name for s in g.steps])
    steps.add_edges_from((a, b) for tr in g.transitions for a in tr.pre for b in tr.post)
    post = list(nx.dfs_postorder_nodes(steps))
    rank = {s: k for k, s in enumerate(reversed(post))}
    return frozenset(
        tr.name for tr in g.transitions if any(rank[b] <= rank[a] for a in tr.pre for b in tr.post)
    )


@dataclass(frozen=True)
class ModelNames:
    """The identifiers of one export, by GRAFCET element, and its back-map."""

    step: dict[str, str]
    input: dict[str, str]
    prev: dict[str, str]
    internal: dict[str, str]
    output: dict[str, str]
    trans: dict[str, str]
    bstep: dict[str, str]
    bvar: dict[str, str]
    prop: dict[str, str]
    namer: Namer
    mstep: dict[str, str] = field(default_factory=dict)  # SMV: the marked situation (cycles)
    mvar: dict[str, str] = field(default_factory=dict)

    def aux(self, ident: str, what: str) -> str:
        """Return the auxiliary identifier ``ident`` recorded in the back-map."""
        return self.namer.reserve(ident, Element("aux", what))


def model_names(
    g: Grafcet, an: Analysis, query_ids: list[str], with_copies: bool, with_marks: bool = False
) -> ModelNames:
    """Return the identifiers of every element of ``g`` and of the queries (``with_marks``:
    and of a copy of the situation, the SMV export's mark for instability)."""
    nm = Namer()
    reqs: list[tuple[str, str, Element]] = []
    reqs += [("x_", s.name, Element("step", s.name)) for s in g.steps]
    reqs += [("i_", v.name, Element("input", v.name)) for v in g.inputs]
    reqs += [("p_", v, Element("aux", f"previous value of input {v}")) for v in an.edges]
    reqs += [("v_", v.name, Element("internal", v.name)) for v in g.internals]
    reqs += [("o_", v.name, Element("output", v.name)) for v in g.outputs]
    reqs += [("t_", t.name, Element("transition", t.name)) for t in g.transitions]
    if with_copies:
        reqs += [
            ("bx_", s.name, Element("aux", f"step {s.name} at the start of the event"))
            for s in g.steps
        ]
        reqs += [
            ("bv_", v.name, Element("aux", f"{v.name} at the start of the event"))
            for v in g.internals
        ]
    if with_marks:
        reqs += [
            ("mx_", s.name, Element("aux", f"step {s.name} in the marked situation"))
            for s in g.steps
        ]
        reqs += [
            ("mv_", v.name, Element("aux", f"{v.name} in the marked situation"))
            for v in g.internals
        ]
    reqs += [("q_", q, Element("property", q)) for q in query_ids]
    ids = nm.assign(reqs)

    def of(prefix: str, names: list[str]) -> dict[str, str]:
        return {n: ids[(prefix, n)] for n in names if (prefix, n) in ids}

    steps = [s.name for s in g.steps]
    internals = [v.name for v in g.internals]
    return ModelNames(
        step=of("x_", steps),
        input=of("i_", [v.name for v in g.inputs]),
        prev=of("p_", list(an.edges)),
        internal=of("v_", internals),
        output=of("o_", [v.name for v in g.outputs]),
        trans=of("t_", [t.name for t in g.transitions]),
        bstep=of("bx_", steps),
        bvar=of("bv_", internals),
        prop=of("q_", query_ids),
        namer=nm,
        mstep=of("mx_", steps),
        mvar=of("mv_", internals),
    )


def output_definition(g: Grafcet, output: str) -> list[tuple[str, Expr]]:
    """Return the (step, condition) pairs of the continuous actions writing ``output``."""
    return [(a.step, a.condition) for a in g.continuous_actions if a.output == output]


def declaration_order(
    g: Grafcet,
    n: ModelNames,
    idents: Sequence[str],
    *,
    head: Sequence[str] = (),
    transition_ident: Mapping[str, str] | None = None,
) -> list[str]:
    """Return ``idents`` in a decision-diagram-friendly order.

    NuSMV orders its BDD variables, and libITS its DDD variables, as they are
    declared. Flags that every next-state function reads come first (``head``),
    then each step followed by what its outgoing transitions read (inputs, their
    previous values, the transition's own flag) and what its actions write
    (internal variables, their copies), so each mission's variables stay together;
    then whatever is left, in the given order.
    """
    present = set(idents)
    order = [i for i in head if i in present]
    placed = set(order)

    def put(ident: str | None) -> None:
        if ident is not None and ident in present and ident not in placed:
            order.append(ident)
            placed.add(ident)

    for st in g.steps:
        put(n.step[st.name])
        put(n.bstep.get(st.name))
        put(n.mstep.get(st.name))
        for t in g.downstream(st.name):
            if transition_ident is not None:
                put(transition_ident.get(t.name))
            for name in sorted(expr_variables(t.receptivity)):
                put(n.input.get(name))
                put(n.prev.get(name))
        for a in g.actions_of(st.name):
            variable = getattr(a, "variable", None)
            if variable is not None:
                put(n.internal.get(variable))
                put(n.bvar.get(variable))
                put(n.mvar.get(variable))
    for ident in idents:
        put(ident)
    return order
