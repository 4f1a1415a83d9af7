"""Return a GRAFCET as GAL for ITS-Tools, with CTL (.ctl) and reachability (.prop) files.

The same micro-step encoding as the SMV export (``smv``, docs/exports.md): the
trees of grafcet.relation, printed as GAL statements, in the flat-GAL subset
the C++ tools read (``its-reach``/``its-ctl -t GAL``): int variables (0/1 for
Booleans), unlabelled transitions ``aux_event``
(latch a new input vector, chosen by ``self."aux_in_…"`` calls to two labelled
transitions per input: 2n transitions, not 2^n) and ``aux_fire`` (one
simultaneous firing, computed into 0/1 flags first so that every test reads
the values before the firing), and ``aux_sink`` (error self-loop). ``aux_st``
is 1 exactly in the GRAFCET's states; CTL is relativised to it. GAL has no
fairness: under ``commands-finish`` a property with AF, AU or EG is refused.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..ctl import syntax as s
from ..errors import ExportError
from ..grafcet import relation
from ..grafcet.expr import (
    Add,
    And,
    Cmp,
    Const,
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
    to_text,
)
from ..grafcet.model import Grafcet, VarKind
from ..grafcet.semantics import CONFLICT
from ..query import (
    ERROR_CODE,
    EVENT_TRANSITION,
    Query,
    Target,
    justice_for,
    needs_fairness,
    state_refusal,
)
from .base import COMPACT_REFUSAL, ENCODINGS, Element, Export, ExportedProperty
from .encoding import (
    Analysis,
    ModelNames,
    analyse,
    declaration_order,
    model_names,
    output_definition,
)
from .names import comment, mangle
from .relativise import SINK, invariant_body, reachable_body, reads_instability, relativise
from .smv import step_comment
from .templating import render

FAIRNESS_REFUSAL = (
    "GAL/ITS has no fairness constraints and this property (it has AF, AU or EG) depends on"
    " the commands-finish assumption; export it to SMV, or with --assume none"
)


StepCodes = Mapping[str, tuple[str, int]]
"""step -> (identifier, value) that means "the step is active" (default: its 0/1 variable)."""


def _step_code(step: str, n: ModelNames, steps: StepCodes | None) -> tuple[str, int]:
    return steps[step] if steps is not None else (n.step[step], 1)


def gal_expr(e: Expr | IntExpr, g: Grafcet, n: ModelNames, steps: StepCodes | None = None) -> str:
    """Return a GRAFCET expression in GAL syntax (Booleans are 0/1 ints)."""

    def step(name: str) -> str:
        ident, value = _step_code(name, n, steps)
        return f"({ident} == {value})"

    def go(x: Expr | IntExpr) -> str:
        if isinstance(x, Const):
            return "true" if x.value else "false"
        if isinstance(x, Var):
            kind = g.variable_by_name[x.name].kind
            if kind == VarKind.OUTPUT:
                parts = [f"({step(st)} && {go(c)})" for st, c in output_definition(g, x.name)]
                return "(" + " || ".join(parts) + ")" if parts else "false"
            return f"({(n.input if kind == VarKind.INPUT else n.internal)[x.name]} == 1)"
        if isinstance(x, IntVar):
            kind = g.variable_by_name[x.name].kind
            return (n.input if kind == VarKind.INPUT else n.internal)[x.name]
        if isinstance(x, Prev):  # a Boolean input's is 0/1, read as a condition
            low = bottom(g, x.name)
            return n.prev[x.name] if low is not None else f"({n.prev[x.name]} == 1)"
        if isinstance(x, StepVar):
            return step(x.step)
        if isinstance(x, Rising | Falling):
            now, before = (1, 0) if isinstance(x, Rising) else (0, 1)
            return f"({n.input[x.name]} == {now} && {n.prev[x.name]} == {before})"
        if isinstance(x, Not):
            return f"!({go(x.arg)})"
        if isinstance(x, And | Or):
            op = " && " if isinstance(x, And) else " || "
            return "(" + op.join(go(a) for a in x.args) + ")"
        if isinstance(x, Cmp):
            return f"({go(x.left)} {'==' if x.op == '=' else x.op} {go(x.right)})"
        if isinstance(x, IntConst):
            return str(x.value) if x.value >= 0 else f"({x.value})"
        if isinstance(x, Add | Sub):
            return f"({go(x.left)} {'+' if isinstance(x, Add) else '-'} {go(x.right)})"
        raise TypeError(repr(x))

    return go(e)


def bottom(g: Grafcet, name: str) -> int | None:
    """Return the low end of an integer input's range (its value before the first event),
    None for a Boolean input (0 then)."""
    t = g.variable_by_name[name].type
    return None if isinstance(t, str) else t.lo


def input_values(g: Grafcet, name: str) -> range:
    """Return the values an input takes: 0, 1 for a Boolean, its range for an integer."""
    t = g.variable_by_name[name].type
    return range(2) if isinstance(t, str) else range(t.lo, t.hi + 1)


def _flag_gal(kind: str, an: Analysis) -> str:
    if kind == "stable":
        return "(aux_st == 1)"
    if an.cyclic and kind in ("error", "unstable"):  # export_gal sends these to the .ctl file
        raise ExportError(f"the atom {kind} of a cyclic GRAFCET is not propositional in GAL")
    if not an.sinks:
        return "false"
    return {
        "error": "(aux_err != 0)",
        "conflict": "(aux_err == 1 || aux_err == 2)",
        "unstable": "false",
    }[kind]


def prop_expr(
    f: s.Formula, g: Grafcet, n: ModelNames, an: Analysis, steps: StepCodes | None = None
) -> str:
    """Return a propositional formula as a GAL Boolean expression (for .prop files)."""

    def go(x: s.Formula) -> str:
        if isinstance(x, s.Bool):
            return "true" if x.value else "false"
        if isinstance(x, s.Pred):
            return gal_expr(x.expr, g, n, steps)
        if isinstance(x, s.Flag):
            return _flag_gal(x.kind, an)
        if isinstance(x, s.Not):
            return f"!({go(x.arg)})"
        if isinstance(x, s.And | s.Or):
            return f"({go(x.left)} {'&&' if isinstance(x, s.And) else '||'} {go(x.right)})"
        if isinstance(x, s.Implies):
            return f"(!({go(x.left)}) || {go(x.right)})"
        if isinstance(x, s.Iff):
            a, b = go(x.left), go(x.right)
            return f"(({a} && {b}) || (!({a}) && !({b})))"
        raise ExportError(f"not propositional: {s.to_text(x)}")

    return go(f)


def ctl_text(
    f: s.Formula, g: Grafcet, n: ModelNames, an: Analysis, steps: StepCodes | None = None
) -> str:
    """Return a (relativised) CTL formula in its-ctl syntax: atoms ``(var=INT)``, spaced && / ||."""
    TRUE, FALSE = "(aux_st>=0)", "(aux_st<0)"

    def step(name: str) -> str:
        ident, value = _step_code(name, n, steps)
        return f"({ident}={value})"

    def atom(x: Expr | IntExpr) -> str:
        if isinstance(x, Const):
            return TRUE if x.value else FALSE
        if isinstance(x, StepVar):
            return step(x.step)
        if isinstance(x, Var):
            if g.variable_by_name[x.name].kind == VarKind.OUTPUT:
                parts = [f"({step(st)} && {atom(c)})" for st, c in output_definition(g, x.name)]
                return "(" + " || ".join(parts) + ")" if parts else FALSE
            return f"({n.internal[x.name]}=1)"
        if isinstance(x, Not):
            return f"!({atom(x.arg)})"
        if isinstance(x, And | Or):
            op = " && " if isinstance(x, And) else " || "
            return "(" + op.join(atom(a) for a in x.args) + ")"
        if (
            isinstance(x, Cmp)
            and isinstance(x.left, IntVar)
            and isinstance(x.right, IntConst)
            and x.right.value >= 0
        ):
            return f"({n.internal[x.left.name]}{x.op}{x.right.value})"
        if isinstance(x, Cmp):  # the quoted atom goes to the GAL expression parser whole
            return '("' + gal_expr(x, g, n, steps).replace(" ", "") + '")'
        raise ExportError(f"cannot export {x!r} to its-ctl")

    # the state an unstable event leads to (relativise.SINK): entered by the event, and its
    # (deterministic) evolution never reaches a stable state
    unstable = "((aux_ev=1) && EG((aux_st=0)))" if an.cyclic else FALSE
    sink = {"error": "(aux_err>=1)", "conflict": "((aux_err=1) || (aux_err=2))"}

    def flag(kind: str) -> str:
        if kind == "stable":
            return "(aux_st=1)"
        if kind == "unstable":
            return unstable
        if not an.sinks:
            return unstable if kind == "error" else FALSE
        if kind == "error" and an.cyclic:
            return f"({sink['error']} || {unstable})"
        return sink[kind]

    def go(x: s.Formula) -> str:
        if isinstance(x, s.Bool):
            return TRUE if x.value else FALSE
        if isinstance(x, s.Pred):
            return atom(x.expr)
        if isinstance(x, s.Flag):
            return flag(x.kind)
        if isinstance(x, s.Not):
            return f"!({go(x.arg)})"
        if isinstance(x, s.And | s.Or):
            return f"({go(x.left)} {'&&' if isinstance(x, s.And) else '||'} {go(x.right)})"
        if isinstance(x, s.Implies):
            return f"(!({go(x.left)}) || {go(x.right)})"
        if isinstance(x, s.Iff):
            a, b = go(x.left), go(x.right)
            return f"(({a} && {b}) || (!({a}) && !({b})))"
        if isinstance(x, s.EU | s.AU):
            return f"{type(x).__name__[0]}({go(x.left)} U {go(x.right)})"
        if isinstance(x, s.EX | s.AX | s.EF | s.AF | s.EG | s.AG):
            return f"{type(x).__name__}({go(x.arg)})"
        raise ExportError(f"cannot export the unresolved atom {s.to_text(x)!r}")

    return go(f)


def settled_steps(rel: relation.Relation) -> list[str]:
    """Return the steps whose next value is not the firing's alone (enclosure, forcing), in
    hierarchy order: each one's temporary ``aux_n_<step>`` is computed before it is read."""
    if not rel.grafcet.is_hierarchical:
        return []
    from ..grafcet.hierarchy import order

    plain = {
        r.step
        for r in rel.steps
        if r.next == relation.step_rule(r.step, r.leaving, r.entering).next
    }
    return [s for p in order(rel.grafcet) for s in p.steps if s not in plain]


def gal_term(
    x: relation.Term, rel: relation.Relation, n: ModelNames, fired: Callable[[str], str]
) -> str:
    """Return a tree of grafcet.relation in GAL syntax, inside ``if (...)``.

    A transition that fires is ``fired(name)`` (its flag in ``aux_fire``, or its
    guard where flags are not set), stored action j that runs is its flag
    ``aux_a{j}`` and its value ``aux_u{j}`` (computed before any assignment).
    """
    g = rel.grafcet
    settled = set(settled_steps(rel))

    def operand(v: relation.Value | int) -> str:
        return f"aux_u{v.write}" if isinstance(v, relation.Value) else str(v)

    def go(y: relation.Term, nested: bool) -> str:
        if isinstance(y, relation.Active):
            return f"{n.step[y.step]} == 1"
        if isinstance(y, relation.After):
            if y.step in settled:
                return f"aux_n_{n.step[y.step]} == 1"
            return go(rel.step_rule[y.step].next, nested)
        if isinstance(y, relation.First):
            return "aux_first == 1"
        if isinstance(y, relation.Neg) and isinstance(y.arg, relation.Active):
            return f"{n.step[y.arg.step]} == 0"
        if isinstance(y, relation.Fired):
            return fired(y.transition)
        if isinstance(y, relation.Runs):
            return f"aux_a{y.write} == 1"
        if isinstance(y, relation.Compare):
            return f"{operand(y.left)} {'==' if y.op == '=' else y.op} {operand(y.right)}"
        if isinstance(y, relation.Neg):
            return f"!({go(y.arg, False)})"
        if isinstance(y, relation.AllOf | relation.AnyOf):
            if not y.args:
                text = "true" if isinstance(y, relation.AllOf) else "false"
            else:
                op = " && " if isinstance(y, relation.AllOf) else " || "
                text = op.join(go(a, True) for a in y.args)
            return f"({text})" if nested else text
        return gal_expr(y, g, n)  # type: ignore[arg-type]

    return go(x, False)


@dataclass(frozen=True)
class GalTransition:
    """One GAL transition as the template lays it out: a comment, its head, its body lines
    (indented relative to the transition), or a one-line body."""

    head: str
    body: tuple[str, ...] = ()
    inline: str = ""
    why: str = ""


def _assign_if(condition: str, statements: str) -> str:
    return f"if ({condition}) {{ {statements} }}"


def _block(head: str, lines: Sequence[str]) -> list[str]:
    return [f"{head} {{", *(f"  {line}" for line in lines), "}"]


def _variables(target: Target, an: Analysis, n: ModelNames) -> list[tuple[str, int, str]]:
    """Return the declared variables (identifier, initial value, comment) in a DD-friendly order."""
    g = target.grafcet
    variables: list[tuple[str, int, str]] = []
    for st in g.steps:
        variables.append((n.step[st.name], int(st.initial), step_comment(target, st.name)))
    for v in g.internals:
        variables.append(
            (n.internal[v.name], int(v.init), comment(f"internal {v.name} {v.comment}".strip()))
        )
    for v in g.inputs:
        low = bottom(g, v.name) or 0
        variables.append((n.input[v.name], low, comment(f"input {v.name}, latched for one event")))
    for e in an.edges:
        low = bottom(g, e) or 0
        variables.append((n.prev[e], low, comment(f"{e} at the previous event (edges)")))
    variables.append(("aux_st", 1, "1: a state of the GRAFCET (stable, initial or error sink)"))
    if an.cyclic:
        variables.append(("aux_ev", 0, "1 in the state an event leads to, until the first firing"))
    if an.sinks:
        variables.append((ERROR_CODE, 0, "error sink: 0 none, 1 conflict, 2 range"))
        for st in g.steps:
            variables.append(
                (n.bstep[st.name], 0, comment(f"step {st.name} when the event started"))
            )
        for v in g.internals:
            variables.append((n.bvar[v.name], 0, comment(f"{v.name} when the event started")))
    for t in g.transitions:
        variables.append((n.trans[t.name], 0, comment(f"1 while transition {t.name} fires")))
    by_ident = {v[0]: v for v in variables}
    order = declaration_order(
        g, n, list(by_ident), head=("aux_st", "aux_ev", ERROR_CODE), transition_ident=n.trans
    )
    return [by_ident[i] for i in order]


def _compute(w: relation.Write, n: ModelNames, g: Grafcet) -> str:
    """Return the statement that stores write ``w``'s value into ``aux_u{j}`` (0/1 for Booleans)."""
    val, value = f"aux_u{w.index}", w.value
    if isinstance(value, Const):
        return f"{val} = {int(value.value)};"
    if g.variable_by_name[w.variable].is_bool:
        return f"if ({gal_expr(value, g, n)}) {{ {val} = 1; }} else {{ {val} = 0; }}"
    return f"{val} = {gal_expr(value, g, n)};"


def _fire(
    rel: relation.Relation, an: Analysis, n: ModelNames, guards: dict[str, str], ending: list[str]
) -> list[str]:
    """Return the body of ``aux_fire``: one micro-step of the relation, then ``ending``.

    Every flag and value is computed first, so every test reads the situation
    before the firing; then the first problem met sets the error code; then,
    without error, steps and variables change (a step both left and entered:
    0 then 1), else the copies restore the situation the event started from.
    """
    g = rel.grafcet
    T = n.trans
    term = lambda x: gal_term(x, rel, n, lambda t: f"{T[t]} == 1")  # noqa: E731
    body = [
        f"if {guards[t.name]} {{ {T[t.name]} = 1; }} // {comment(f'{t.name} {t.comment}'.strip())}"
        for t in g.transitions
    ]
    settled = settled_steps(rel)
    for st in settled:  # enclosure and forcing, superiors first
        r = rel.step_rule[st]
        body.append(_assign_if(term(r.next), f"aux_n_{n.step[st]} = 1;") + f" // step {st} after")
    for w in rel.writes:
        a = w.action
        why = comment(f"on {a.when} of step {a.step}: {a.variable} := {to_text(a.value, True)}")
        run = f"aux_a{w.index} = 1; {_compute(w, n, g)}"
        body.append(f"{_assign_if(term(w.runs), run)} // {why}")
    for c in rel.clashes:
        body.append(_assign_if(f"{ERROR_CODE} == 0 && {term(c.term)}", f"{ERROR_CODE} = 1;"))
    for p in rel.problems:
        code = 1 if p.kind == CONFLICT else 2
        body.append(_assign_if(f"{ERROR_CODE} == 0 && {term(p.term)}", f"{ERROR_CODE} = {code};"))
    plain = [r for r in rel.steps if r.step not in settled]
    update = [_assign_if(term(r.leave), f"{n.step[r.step]} = 0;") for r in plain if r.leaving]
    update += [_assign_if(term(r.enter), f"{n.step[r.step]} = 1;") for r in plain if r.entering]
    update += [f"{n.step[st]} = aux_n_{n.step[st]};" for st in settled]
    update += [
        _assign_if(f"aux_a{w.index} == 1", f"{n.internal[w.variable]} = aux_u{w.index};")
        for w in rel.writes
    ]
    if an.sinks:
        restore = [f"{n.step[s.name]} = {n.bstep[s.name]};" for s in g.steps]
        restore += [f"{n.internal[v.name]} = {n.bvar[v.name]};" for v in g.internals]
        body += _block(f"if ({ERROR_CODE} == 0)", update)[:-1] + _block("} else", restore)
    else:
        body += update
    body += [f"{T[t.name]} = 0;" for t in g.transitions]
    body += [f"aux_a{w.index} = 0; aux_u{w.index} = 0;" for w in rel.writes]
    body += [f"aux_n_{n.step[st]} = 0;" for st in settled]
    if rel.first:
        body.append("aux_first = 0;")
    if an.cyclic:
        body.append("aux_ev = 0;")
    return body + ending


def _model(
    target: Target, rel: relation.Relation, an: Analysis, n: ModelNames
) -> dict[str, object]:
    """Return the template context of the GAL model: its variables and its transitions."""
    g = target.grafcet
    variables = _variables(target, an, n)
    for w in rel.writes:
        variables += [
            (f"aux_a{w.index}", 0, comment(f"1 while stored action {w.index} ({w.variable}) runs")),
            (f"aux_u{w.index}", 0, "its value"),
        ]
    for st in settled_steps(rel):
        variables.append((f"aux_n_{n.step[st]}", 0, comment(f"step {st} after this micro-step")))
    if rel.first:
        variables.append(("aux_first", 0, "1 in the first micro-step of an event"))
    flags = lambda t: f"{n.trans[t]} == 1"  # noqa: E731
    guards = {f.transition: f"({gal_term(f.guard, rel, n, flags)})" for f in rel.firings}
    # outside aux_fire no flag is set: "some transition is firable" reads the guards
    anyf = f"({gal_term(rel.firable, rel, n, guards.__getitem__)})" if rel.firings else "false"
    no_error = f" && {ERROR_CODE} == 0" if an.sinks else ""
    # once the GRAFCET is stable again, reset what it does not keep: inputs whose edges are
    # not read, the copies of the situation, the micro-step counter
    settle = [
        f"{n.input[v.name]} = {bottom(g, v.name) or 0};" for v in g.inputs if v.name not in an.edges
    ]
    if an.sinks:
        settle += [f"{n.bstep[s.name]} = 0;" for s in g.steps]
        settle += [f"{n.bvar[v.name]} = 0;" for v in g.internals]
    if an.cyclic:
        settle.append("aux_ev = 0;")
    if rel.first:
        settle.append("aux_first = 0;")
    settled = _block("if (aux_st == 1)", settle) if settle else []
    event = [f"{n.prev[e]} = {n.input[e]};" for e in an.edges]
    if an.sinks:
        event += [f"{n.bstep[s.name]} = {n.step[s.name]};" for s in g.steps]
        event += [f"{n.bvar[v.name]} = {n.internal[v.name]};" for v in g.internals]
    event += [f'self."aux_in_{n.input[v.name]}";' for v in g.inputs]
    moving = anyf
    if rel.first:  # the first micro-step runs the stored actions on the event
        runs = relation.AnyOf(tuple(w.runs for w in rel.writes if w.action.when == "event"))
        event.append("aux_first = 1;")
        moving = f"({anyf} || {gal_term(runs, rel, n, guards.__getitem__)})"
    if an.cyclic:
        event.append("aux_ev = 1;")
    event += [_assign_if(moving, "aux_st = 0;"), *settled]
    transitions = [
        GalTransition(
            f"{EVENT_TRANSITION} [aux_st == 1{no_error}]",
            tuple(event),
            why="an external event: a new input vector (one labelled choice per input)",
        )
    ]
    for v in g.inputs:
        i = n.input[v.name]
        for j, value in enumerate(input_values(g, v.name)):
            head = f'aux_in_{i}_{j} [true] label "aux_in_{i}"'
            shown = str(value) if value >= 0 else f"({value})"
            transitions.append(GalTransition(head, inline=f"{{ {i} = {shown}; }}"))
    stable = f"{ERROR_CODE} == 0 && {anyf}" if an.sinks else anyf
    ending = ["aux_st = 1;", _assign_if(stable, "aux_st = 0;"), *settled]
    transitions.append(
        GalTransition(
            f"aux_fire [aux_st == 0{no_error}]",
            tuple(_fire(rel, an, n, guards, ending)),
            why="one micro-step: all firable transitions fire at once, tests read the values"
            " before it",
        )
    )
    if an.sinks:
        head = f"aux_sink [{ERROR_CODE} != 0]"
        transitions.append(GalTransition(head, inline="{ }", why="an error sink loops on itself"))
    return {"variables": variables, "transitions": transitions}


def export_gal(
    target: Target,
    queries: Sequence[Query],
    assumption: str,
    templates: Path | None = None,
    encoding: str = "auto",
) -> Export:
    """Return the GAL model of ``target`` and its .ctl/.prop companions for ``queries``."""
    if encoding not in ENCODINGS:
        raise ExportError(f"unknown GAL encoding {encoding!r}; known: {', '.join(ENCODINGS)}")
    if encoding != "micro":
        from .gal_compact import compact_gal

        compact = compact_gal(
            target, queries, justice_for(target, assumption), assumption, templates
        )
        if compact is not None:
            return compact
        if encoding == "compact":
            from .smv_compact import refusal

            why = refusal(target, justice_for(target, assumption))
            raise ExportError(f"GAL: {why}; {COMPACT_REFUSAL}")
    g = target.grafcet
    rel = relation.derive(g)
    an = analyse(g, rel)
    n = model_names(g, an, [q.id for q in queries], with_copies=an.sinks)
    n.aux("aux_st", "stable state")
    for ident, what in (
        (EVENT_TRANSITION, "external event"),
        ("aux_fire", "one simultaneous firing"),
        ("aux_sink", "error sink self-loop"),
    ):
        n.aux(ident, what)
    if an.sinks:
        n.aux(ERROR_CODE, "error kind")
    if an.cyclic:
        n.aux("aux_ev", "state entered by an external event")
    if rel.first:
        n.aux("aux_first", "first micro-step of an event")
    for st in settled_steps(rel):
        n.aux(f"aux_n_{n.step[st]}", f"step {st} after the micro-step")
    for v in g.inputs:
        for j, value in enumerate(input_values(g, v.name)):
            n.aux(f"aux_in_{n.input[v.name]}_{j}", f"choice of input {v.name} = {value}")
    for j, a in enumerate(g.stored_actions):
        n.aux(f"aux_a{j}", f"stored action {j} on step {a.step} runs")
        n.aux(f"aux_u{j}", f"value of stored action {j} ({a.variable})")
    fair = bool(justice_for(target, assumption))
    ctl: list[tuple[str, str, str]] = []
    prop: list[tuple[str, str, str, str]] = []
    exported: dict[str, ExportedProperty] = {}
    refused: list[ExportedProperty] = []
    for q in queries:
        name = n.prop[q.id]
        inv, reach = invariant_body(q.formula), reachable_body(q.formula)
        why = comment(f"{q.id}: {q.text}")
        unvalued = state_refusal(g, q.formula)
        if an.cyclic and reads_instability(q.formula):
            inv = reach = None  # instability is a CTL condition (EG): the .ctl file
        if unvalued:
            refused.append(ExportedProperty(q.id, name, "", "ctl", "", unvalued))
        elif inv is not None or reach is not None:
            if inv is not None:
                kind, text = "invariant", prop_expr(s.Implies(s.Flag("stable"), inv), g, n, an)
            else:
                kind, text = "reachable", prop_expr(s.And(s.Flag("stable"), reach), g, n, an)  # type: ignore[arg-type]
            prop.append((name, kind, text, why))
            exported[q.id] = ExportedProperty(q.id, name, text, kind, ".prop")
        elif fair and needs_fairness(q.formula):
            refused.append(ExportedProperty(q.id, name, "", "ctl", "", FAIRNESS_REFUSAL))
        else:
            text = ctl_text(relativise(q.formula, sink=SINK if an.cyclic else None), g, n, an)
            ctl.append((name, text, why))
            exported[q.id] = ExportedProperty(q.id, name, text, "ctl", ".ctl")
    context = _model(target, rel, an, n)
    gal_name, _ = mangle("g_", g.name)
    context.update(
        name=gal_name,
        title=comment(g.name),
        errors=an.errors,
        sinks=an.sinks,
        cyclic=an.cyclic,
        first=rel.first,
    )
    text = render("gal/model.gal.j2", context, templates)
    companions = {}
    if ctl:
        companions[".ctl"] = render(
            "gal/properties.ctl.j2",
            {"title": comment(g.name), "formulas": ctl, "note": "relativised to aux_st=1"},
            templates,
        )
    if prop:
        companions[".prop"] = render(
            "gal/properties.prop.j2",
            {"title": comment(g.name), "properties": prop, "note": "relativised to aux_st == 1"},
            templates,
        )
    in_file = [exported[q.id] for q in queries if q.id in exported]
    props = (
        tuple(p for p in in_file if p.file == ".ctl")
        + tuple(p for p in in_file if p.file == ".prop")
        + tuple(refused)
    )
    n.namer.reserve(gal_name, Element("aux", "the GAL system"))
    return Export(text, companions, dict(n.namer.backmap), props)
