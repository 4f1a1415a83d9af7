"""Return the structural problems of a GRAFCET (graph search, name and type checks)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError
from . import hierarchy
from .expr import (
    TRUE,
    Add,
    And,
    Cmp,
    Expr,
    Falling,
    IntConst,
    IntExpr,
    IntVar,
    Not,
    Or,
    Prev,
    Rising,
    StepVar,
    Sub,
    Var,
    edge_inputs,
    walk,
)
from .model import ContinuousAction, Grafcet, StoredAction, VarKind

ADVISORY = frozenset({"unreachable-step"})
"""Problems that describe what a model does, not a malformed model: loaders accept them
(a step no arc path reaches is a finding of the analyses, reported per step)."""


@dataclass(frozen=True)
class Problem:
    """One structural problem: a code, the element concerned, and a sentence."""

    code: str
    element: str
    message: str

    def __str__(self) -> str:
        return f"{self.element}: {self.message}"


def _check_expr(
    g: Grafcet, e: Expr | IntExpr, where: str, allowed: set[VarKind], problems: list[Problem]
) -> None:
    for node in walk(e):
        if isinstance(node, StepVar):
            if node.step not in g.step_by_name:
                problems.append(Problem("unknown-step", where, f"X{node.step} names no step"))
        elif isinstance(node, Var | IntVar | Rising | Falling | Prev):
            decl = g.variable_by_name.get(node.name)
            if decl is None:
                problems.append(
                    Problem("undeclared-variable", where, f"variable {node.name!r} is not declared")
                )
                continue
            if decl.kind not in allowed:
                problems.append(
                    Problem(
                        "wrong-kind",
                        where,
                        f"{decl.kind.value} {node.name!r} cannot be read here"
                        f" (allowed: {', '.join(sorted(k.value for k in allowed))})",
                    )
                )
            if isinstance(node, Rising | Falling) and decl.kind != VarKind.INPUT:
                problems.append(
                    Problem(
                        "edge-not-input", where, f"edges apply to inputs only, not {node.name!r}"
                    )
                )
            if isinstance(node, Prev) and decl.kind != VarKind.INPUT:
                problems.append(
                    Problem(
                        "edge-not-input",
                        where,
                        f"prev applies to inputs only, not {node.name!r}",
                    )
                )
            if isinstance(node, IntVar) and decl.is_bool:
                problems.append(
                    Problem("type", where, f"{node.name!r} is Boolean, used as an integer")
                )
            if isinstance(node, Var | Rising | Falling) and not decl.is_bool:
                problems.append(
                    Problem("type", where, f"{node.name!r} is an integer, used as a Boolean")
                )
        elif isinstance(node, Cmp):
            pass
    top = e if isinstance(e, Prev) else None  # a value prev(x) takes x's type
    for name, as_int in [] if top else _prev_uses(e, isinstance(e, IntConst | IntVar | Add | Sub)):
        decl = g.variable_by_name.get(name)
        if decl is not None and decl.is_bool == as_int:
            used, is_ = ("an integer", "Boolean") if as_int else ("a Boolean", "an integer")
            problems.append(Problem("type", where, f"prev({name}) is {is_}, used as {used}"))


def _prev_uses(e: Expr | IntExpr, as_int: bool) -> list[tuple[str, bool]]:
    """Return each ``Prev`` of ``e`` with whether it stands where an integer is read."""
    if isinstance(e, Prev):
        return [(e.name, as_int)]
    if isinstance(e, Not):
        return _prev_uses(e.arg, False)
    if isinstance(e, And | Or):
        return [u for a in e.args for u in _prev_uses(a, False)]
    if isinstance(e, Cmp | Add | Sub):
        return _prev_uses(e.left, True) + _prev_uses(e.right, True)
    return []


def validate(g: Grafcet) -> list[Problem]:
    """Return every structural problem of ``g`` (empty when it is well formed)."""
    problems: list[Problem] = []
    for kind, names in (
        ("step", [s.name for s in g.steps]),
        ("transition", [t.name for t in g.transitions]),
        ("variable", [v.name for v in g.variables]),
    ):
        seen: set[str] = set()
        for n in names:
            if n in seen:
                problems.append(
                    Problem("duplicate-name", f"{kind} {n}", f"{kind} name {n!r} is used twice")
                )
            seen.add(n)
    if not g.steps:
        problems.append(Problem("no-steps", g.name, "the GRAFCET has no steps"))
    if not g.initial_steps:
        problems.append(Problem("no-initial-step", g.name, "the GRAFCET has no initial step"))
    for t in g.transitions:
        where = f"transition {t.name}"
        if not t.pre:
            problems.append(Problem("no-upstream", where, "has no upstream step"))
        for s in (*t.pre, *t.post):
            if s not in g.step_by_name:
                problems.append(Problem("unknown-step", where, f"links to unknown step {s!r}"))
        if len(set(t.pre)) != len(t.pre) or len(set(t.post)) != len(t.post):
            problems.append(Problem("repeated-step", where, "lists a step twice"))
        _check_expr(g, t.receptivity, where, {VarKind.INPUT, VarKind.INTERNAL}, problems)
    for v in g.variables:
        if not v.is_bool:
            rng = v.type
            assert not isinstance(rng, str)
            if rng.lo > rng.hi:
                problems.append(
                    Problem("type", f"variable {v.name}", f"empty range {rng.lo}..{rng.hi}")
                )
            elif v.kind != VarKind.INPUT and (
                isinstance(v.init, bool) or not rng.lo <= int(v.init) <= rng.hi
            ):
                problems.append(
                    Problem(
                        "type",
                        f"variable {v.name}",
                        f"initial value {v.init!r} outside {rng.lo}..{rng.hi}",
                    )
                )
        elif not isinstance(v.init, bool):
            problems.append(
                Problem("type", f"variable {v.name}", "a Boolean needs a Boolean initial value")
            )
        if v.kind == VarKind.INPUT and v.init is not False:
            problems.append(
                Problem("input-init", f"variable {v.name}", "inputs have no initial value")
            )
    for i, a in enumerate(g.actions):
        where = f"action {i} of step {a.step}"
        if a.step not in g.step_by_name:
            problems.append(
                Problem("unknown-step", where, f"is attached to unknown step {a.step!r}")
            )
        if isinstance(a, ContinuousAction):
            decl = g.variable_by_name.get(a.output)
            if decl is None or decl.kind != VarKind.OUTPUT or not decl.is_bool:
                problems.append(
                    Problem(
                        "action-target",
                        where,
                        f"continuous actions write Boolean outputs; {a.output!r} is not one",
                    )
                )
            # an assignment condition may read inputs (IEC 60848: the output follows its
            # condition); a property reading such an output is refused (grafcet.outputs);
            # no edge: an edge is an event (AGRAFE ContinuousActionCondType)
            _check_expr(g, a.condition, where, {VarKind.INPUT, VarKind.INTERNAL}, problems)
            if edge_inputs(a.condition):
                problems.append(
                    Problem(
                        "continuous-edge",
                        where,
                        "a continuous action's assignment condition cannot read an edge or"
                        " prev (an edge is an event; actions on events are stored actions)",
                    )
                )
        elif isinstance(a, StoredAction):
            decl = g.variable_by_name.get(a.variable)
            if decl is None or decl.kind != VarKind.INTERNAL:
                problems.append(
                    Problem(
                        "action-target",
                        where,
                        f"stored actions write internal variables; {a.variable!r} is not one",
                    )
                )
            else:
                is_int_value = isinstance(a.value, IntVar | IntConst | Add | Sub) or (
                    isinstance(a.value, Prev)
                    and a.value.name in g.variable_by_name
                    and not g.variable_by_name[a.value.name].is_bool
                )
                if decl.is_bool == is_int_value:
                    problems.append(
                        Problem("type", where, f"value type does not match {a.variable!r}")
                    )
            _check_expr(g, a.value, where, {VarKind.INPUT, VarKind.INTERNAL}, problems)
    for i, a in enumerate(g.actions):
        if isinstance(a, StoredAction):
            where = f"action {i} of step {a.step}"
            if a.condition != TRUE:
                _check_expr(g, a.condition, where, {VarKind.INPUT, VarKind.INTERNAL}, problems)
            if a.when == "event" and not edge_inputs(a.condition):
                problems.append(
                    Problem(
                        "event-without-edge",
                        where,
                        "a stored action on an event needs an event: a condition with ↑ or ↓",
                    )
                )
    hierarchy_problems = _hierarchy(g)
    problems += hierarchy_problems
    if g.initial_steps:
        import networkx as nx

        graph = g.graph
        reached: set[tuple[str, str]] = set()
        roots = set(g.initial_steps)
        while True:  # activation links and forcing orders activate steps too
            for init in roots:
                if ("S", init) in graph and ("S", init) not in reached:
                    reached |= nx.descendants(graph, ("S", init)) | {("S", init)}
            more = set() if hierarchy_problems else _activated(g, {n for _, n in reached})
            if more <= roots:
                break
            roots |= more
        for step in g.steps:
            if ("S", step.name) not in reached:
                problems.append(
                    Problem(
                        "unreachable-step",
                        f"step {step.name}",
                        "cannot be reached from an initial step",
                    )
                )
    return problems


def _activated(g: Grafcet, reached: set[str]) -> set[str]:
    """Return the steps that enclosures and forcing orders of ``reached`` steps activate."""
    out: set[str] = set()
    for p in g.partials:
        if p.enclosing in reached:
            out |= hierarchy.links(p, g) | hierarchy.initials(p, g)
    for o in g.forcing:
        if o.step in reached and o.partial in g.partial_by_name:
            p = g.partial_by_name[o.partial]
            out |= {"initial": hierarchy.initials(p, g), "explicit": frozenset(o.steps)}.get(
                o.situation, frozenset()
            )
    return out


def _hierarchy(g: Grafcet) -> list[Problem]:
    """Return the problems of the partials, enclosures and forcing orders of ``g``."""
    problems: list[Problem] = []
    seen: dict[str, str] = {}
    names: set[str] = set()
    for p in g.partials:
        where = f"partial {p.name}"
        if p.name in names:
            problems.append(
                Problem("duplicate-name", where, f"partial name {p.name!r} is used twice")
            )
        names.add(p.name)
        for s in p.steps:
            if s not in g.step_by_name:
                problems.append(Problem("unknown-step", where, f"holds unknown step {s!r}"))
            elif s in seen:
                problems.append(
                    Problem("step-in-two-partials", where, f"step {s} is also in partial {seen[s]}")
                )
            else:
                seen[s] = p.name
        if p.enclosing is not None and p.enclosing not in g.step_by_name:
            problems.append(
                Problem("unknown-step", where, f"is enclosed by unknown step {p.enclosing!r}")
            )
    for i, o in enumerate(g.forcing):
        where = f"forcing order {i} of step {o.step}"
        if o.step not in g.step_by_name:
            problems.append(
                Problem("unknown-step", where, f"is attached to unknown step {o.step!r}")
            )
        target = g.partial_by_name.get(o.partial)
        if target is None:
            problems.append(
                Problem("unknown-partial", where, f"forces unknown partial {o.partial!r}")
            )
        elif o.situation == "explicit":
            outside = [s for s in o.steps if s not in target.steps]
            if outside:
                problems.append(
                    Problem(
                        "forced-step-outside",
                        where,
                        f"forces steps {', '.join(outside)} that are not in partial {o.partial}",
                    )
                )
        elif o.steps:
            problems.append(
                Problem("forced-steps", where, f"lists steps for a {o.situation} situation")
            )
    if problems:
        return problems
    loop = hierarchy.cycle(g)
    if loop:
        problems.append(
            Problem(
                "hierarchy-cycle",
                f"partial {loop[0]}",
                f"the partials {' -> '.join((*loop, loop[0]))} enclose or force each other",
            )
        )
        return problems
    enclosed = {p.name for p in g.partials if p.enclosing is not None}
    held = {p.name for p in hierarchy.constrained(g)}
    for st in g.steps:
        if st.activation_link and g.partial_of.get(st.name) not in enclosed:
            problems.append(
                Problem(
                    "activation-link",
                    f"step {st.name}",
                    "has an activation link but is not in an enclosed partial",
                )
            )
    for t in g.transitions:
        parts = {g.partial_of.get(s) for s in (*t.pre, *t.post)}
        if len(parts) > 1 and parts & held:
            problems.append(
                Problem(
                    "cross-partial",
                    f"transition {t.name}",
                    "links steps of an enclosed or forced partial with steps outside it",
                )
            )
    for p in g.partials:
        if p.enclosing is None:
            continue
        for s in sorted(hierarchy.initials(p, g)):
            if not g.step_by_name[p.enclosing].initial:
                problems.append(
                    Problem(
                        "enclosed-initial",
                        f"step {s}",
                        f"is initial but its enclosing step {p.enclosing} is not",
                    )
                )
    if not problems and g.is_hierarchical:
        from .semantics import settle

        init = g.initial_steps
        settled, reason = settle(g, init, set(init))
        if reason or settled != init:
            what = reason or (
                "the forcing orders of initial steps change it to {"
                + ",".join(sorted(settled))
                + "}"
            )
            problems.append(
                Problem(
                    "initial-situation", g.name, f"the initial situation is not settled: {what}"
                )
            )
    return problems


def ensure_valid(g: Grafcet) -> Grafcet:
    """Return ``g`` if it is well formed, else raise ModelError naming the first problem."""
    problems = [p for p in validate(g) if p.code not in ADVISORY]
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ModelError(f"{problems[0]}{more}", path=g.name)
    return g
