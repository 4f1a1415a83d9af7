"""Return a GRAFCET as an SMV model for NuSMV 2.5/2.6 and nuXmv (docs/exports.md).

One SMV step is one micro-step: inputs are state variables latched by the
external event, then every firable transition fires at once until none is
(IEC 60848 rules 2-4). The micro-step is grafcet.relation's, printed: each
transition's guard a DEFINE, each step's and variable's next value a case,
each conflict and range error a DEFINE that sends the model to its error
sink. ``aux_stable`` marks the states that are states of the
GRAFCET's Kripke structure (spec §3), and every property is relativised to
them (``relativise``). Fairness (spec §5) is the event constraint itself:
``aux_ev`` marks the state an event leads to, which still holds the situation
the event started from and the event's inputs.
"""

from __future__ import annotations

from collections.abc import Sequence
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
)
from ..grafcet.model import Grafcet, VarKind
from ..grafcet.outputs import input_outputs
from ..query import ERROR_CODE, STABLE_MARK, Query, Target, justice_for, state_refusal
from .base import COMPACT_REFUSAL, ENCODINGS, Element, Export, ExportedProperty
from .encoding import (
    Analysis,
    ModelNames,
    analyse,
    declaration_order,
    feedback_transitions,
    model_names,
    output_definition,
)
from .names import comment
from .relativise import invariant_body, relativise
from .templating import render

FLAVOURS = ("nusmv", "nuxmv")
FLAGS = {
    "stable": STABLE_MARK,
    "error": "aux_error",
    "conflict": "aux_conflict",
    "unstable": "aux_unstable",
}


def smv_expr(e: Expr | IntExpr, g: Grafcet, n: ModelNames) -> str:
    """Return a GRAFCET expression in SMV syntax, over the export's identifiers."""

    def go(x: Expr | IntExpr) -> str:
        if isinstance(x, Const):
            return "TRUE" if x.value else "FALSE"
        if isinstance(x, Var | IntVar):
            kind = g.variable_by_name[x.name].kind
            if kind == VarKind.INPUT:
                return n.input[x.name]
            return n.internal[x.name] if kind == VarKind.INTERNAL else n.output[x.name]
        if isinstance(x, StepVar):
            return n.step[x.step]
        if isinstance(x, Prev):
            return n.prev[x.name]
        if isinstance(x, Rising):
            return f"({n.input[x.name]} & !{n.prev[x.name]})"
        if isinstance(x, Falling):
            return f"(!{n.input[x.name]} & {n.prev[x.name]})"
        if isinstance(x, Not):
            return f"!{go(x.arg)}"
        if isinstance(x, And | Or):
            op = " & " if isinstance(x, And) else " | "
            return "(" + op.join(go(a) for a in x.args) + ")"
        if isinstance(x, Cmp):
            return f"({go(x.left)} {x.op} {go(x.right)})"
        if isinstance(x, IntConst):
            return str(x.value)
        if isinstance(x, Add | Sub):
            return f"({go(x.left)} {'+' if isinstance(x, Add) else '-'} {go(x.right)})"
        raise TypeError(repr(x))

    return go(e)


def _set(values: range) -> str:
    """Return the SMV set of ``values``: every value of an integer input's range."""
    return "{" + ", ".join(str(k) for k in values) + "}"


def smv_term(
    x: relation.Term, rel: relation.Relation, n: ModelNames, runs: Sequence[str], bare: bool = False
) -> str:
    """Return a tree of grafcet.relation in SMV syntax: a transition that fires is its
    DEFINE, a stored action that runs is its condition ``runs[j]``; ``bare`` leaves the
    outermost connective without brackets."""
    g = rel.grafcet

    def operand(v: relation.Value | int) -> str:
        return (
            f"({smv_expr(rel.writes[v.write].value, g, n)})"
            if isinstance(v, relation.Value)
            else str(v)
        )

    def go(y: relation.Term, top: bool = False) -> str:
        if isinstance(y, relation.Active):
            return n.step[y.step]
        if isinstance(y, relation.After):
            return after_ident(n, y.step)
        if isinstance(y, relation.First):
            return "aux_first"
        if isinstance(y, relation.Fired):
            return n.trans[y.transition]
        if isinstance(y, relation.Runs):
            return runs[y.write]
        if isinstance(y, relation.Compare):
            return f"{operand(y.left)} {y.op} {operand(y.right)}"
        if isinstance(y, relation.Neg):
            return "!" + go(y.arg)
        if isinstance(y, relation.AllOf | relation.AnyOf):
            if not y.args:
                return "TRUE" if isinstance(y, relation.AllOf) else "FALSE"
            text = (" & " if isinstance(y, relation.AllOf) else " | ").join(go(a) for a in y.args)
            return text if top else f"({text})"
        return smv_expr(y, g, n)

    return go(x, bare)


def after_ident(n: ModelNames, step: str) -> str:
    """Return the DEFINE of "step ``step`` is active after this micro-step"."""
    return "aux_after_" + n.step[step]


def after_steps(rel: relation.Relation) -> list[str]:
    """Return the steps whose value after the micro-step a tree reads (``After``), in step order."""
    found: set[str] = set()

    def walk(x: relation.Term) -> None:
        if isinstance(x, relation.After):
            found.add(x.step)
        elif isinstance(x, relation.Neg):
            walk(x.arg)
        elif isinstance(x, relation.AllOf | relation.AnyOf):
            for a in x.args:
                walk(a)

    for r in rel.steps:
        walk(r.next)
    for w in rel.writes:
        walk(w.runs)
    for c in rel.clashes:
        walk(c.term)
    return [st.name for st in rel.grafcet.steps if st.name in found]


def event_runs(rel: relation.Relation) -> relation.AnyOf:
    """Return "a stored action on an event runs" (in the first micro-step)."""
    return relation.AnyOf(
        tuple(relation.Runs(w.index) for w in rel.writes if w.action.when == "event")
    )


def smv_ctl(f: s.Formula, g: Grafcet, n: ModelNames) -> str:
    """Return a resolved (and relativised) CTL formula in NuSMV syntax."""

    def go(x: s.Formula) -> str:
        if isinstance(x, s.Bool):
            return "TRUE" if x.value else "FALSE"
        if isinstance(x, s.Pred):
            return smv_expr(x.expr, g, n)
        if isinstance(x, s.Flag):
            return FLAGS[x.kind]
        if isinstance(x, s.Not):
            return f"!({go(x.arg)})"
        if isinstance(x, s.And | s.Or | s.Implies | s.Iff):
            op = {s.And: "&", s.Or: "|", s.Implies: "->", s.Iff: "<->"}[type(x)]
            return f"({go(x.left)} {op} {go(x.right)})"
        if isinstance(x, s.EU | s.AU):
            return f"{type(x).__name__[0]} [ {go(x.left)} U {go(x.right)} ]"
        if isinstance(x, s.EX | s.AX | s.EF | s.AF | s.EG | s.AG):
            return f"{type(x).__name__} ({go(x.arg)})"
        raise ExportError(f"cannot export the unresolved atom {s.to_text(x)!r}")

    return go(f)


def step_comment(target: Target, step: str) -> str:
    """Return the comment of a step: its name and the mission command behind it."""
    st = target.grafcet.step_by_name[step]
    what = st.comment
    if not what and target.trace is not None and step in target.trace.steps:
        what = target.trace.step_label(step)
    return comment(f"step {step}: {what}" if what else f"step {step}")


def _model(
    target: Target,
    rel: relation.Relation,
    an: Analysis,
    n: ModelNames,
    fair: list[tuple[str, str]],
    flavour: str,
) -> dict[str, object]:
    """Return the template context of the model part (variables, DEFINEs, ASSIGN, fairness)."""
    g = target.grafcet
    ex = lambda e: smv_expr(e, g, n)  # noqa: E731
    runs: list[str] = []  # each stored action's condition, on the values before the firing
    for w in rel.writes:
        runs.append(smv_term(w.runs, rel, n, runs))
    term = lambda x, bare=False: smv_term(x, rel, n, runs, bare)  # noqa: E731
    variables: list[tuple[str, str, str]] = []
    defines: list[tuple[str, str, str]] = []
    inits: list[tuple[str, str]] = []
    nexts: list[tuple[str, str]] = []

    def vtype(name: str) -> str:
        t = g.variable_by_name[name].type
        if isinstance(t, str):
            return "boolean"
        if t.lo == t.hi and g.variable_by_name[name].kind is not VarKind.INPUT:
            # NuSMV stores a one-value variable as a constant and refuses its init/next:
            # one more value is declared, which no write reaches (a write out of lo..hi
            # is a range error, and the error sink keeps the value of the event's start)
            return f"{t.lo}..{t.hi + 1}"
        return f"{t.lo}..{t.hi}"

    def bottom(name: str) -> str:
        t = g.variable_by_name[name].type
        return "FALSE" if isinstance(t, str) else str(t.lo)

    def lit(value: object) -> str:
        return ("TRUE" if value else "FALSE") if isinstance(value, bool) else str(value)

    for st in g.steps:
        variables.append((n.step[st.name], "boolean", step_comment(target, st.name)))
        inits.append((n.step[st.name], lit(st.initial)))
    for v in g.internals:
        variables.append(
            (n.internal[v.name], vtype(v.name), comment(f"internal {v.name} {v.comment}".strip()))
        )
        inits.append((n.internal[v.name], lit(v.init)))
    # an integer input of one value is a constant (NuSMV stores a one-value variable as a
    # constant and refuses assignments to it): a DEFINE, for it and its previous value
    constant = {v.name for v in g.inputs if not isinstance(v.type, str) and v.type.lo == v.type.hi}
    for v in g.inputs:
        why = comment(f"input {v.name}, latched for one event")
        if v.name in constant:
            defines.append((n.input[v.name], bottom(v.name), why + " (one value)"))
            continue
        variables.append((n.input[v.name], vtype(v.name), why))
        inits.append((n.input[v.name], bottom(v.name)))
    for e in an.edges:
        why = comment(f"{e} at the previous event (edges)")
        if e in constant:
            defines.append((n.prev[e], bottom(e), why + " (one value)"))
            continue
        variables.append((n.prev[e], vtype(e), why))
        inits.append((n.prev[e], bottom(e)))
    variables.append(("aux_init", "boolean", "the initial state (treated as stable, spec 2)"))
    inits.append(("aux_init", "TRUE"))
    if rel.first:
        variables.append(("aux_first", "boolean", "the first micro-step of an event"))
        inits.append(("aux_first", "FALSE"))
    events = any("aux_ev" in expr for expr, _ in fair)  # commands-finish reads the events
    if events:
        variables.append(("aux_ev", "boolean", "this state was entered by an external event"))
        inits.append(("aux_ev", "FALSE"))
    if an.cyclic:
        why = "instability mark: 0 none, 1 this situation is the mark, 2 the mark is set"
        variables.append(("aux_mark", "0..2", why))
        inits.append(("aux_mark", "0"))
        for st in g.steps:
            why = comment(f"step {st.name} in the marked situation")
            variables.append((n.mstep[st.name], "boolean", why))
            inits.append((n.mstep[st.name], "FALSE"))
        for v in g.internals:
            why = comment(f"{v.name} in the marked situation")
            variables.append((n.mvar[v.name], vtype(v.name), why))
            inits.append((n.mvar[v.name], bottom(v.name)))
    if an.errors:
        variables.append(("aux_err", "0..3", "error sink: 0 none, 1 conflict, 2 range, 3 unstable"))
        inits.append(("aux_err", "0"))
        for st in g.steps:
            variables.append(
                (n.bstep[st.name], "boolean", comment(f"step {st.name} when the event started"))
            )
            inits.append((n.bstep[st.name], "FALSE"))
        for v in g.internals:
            variables.append(
                (n.bvar[v.name], vtype(v.name), comment(f"{v.name} when the event started"))
            )
            inits.append((n.bvar[v.name], lit(v.init)))

    by_ident = {v[0]: v for v in variables}
    order = declaration_order(
        g, n, list(by_ident), head=("aux_init", "aux_first", "aux_ev", "aux_mark", "aux_err")
    )
    variables = [by_ident[i] for i in order]

    for t, f in zip(g.transitions, rel.firings, strict=True):
        defines.append(
            (
                n.trans[t.name],
                term(f.guard, True),
                comment(f"transition {t.name} firable {t.comment}".strip()),
            )
        )
    for name in after_steps(rel):
        rule = rel.step_rule[name]
        defines.append(
            (
                after_ident(n, name),
                term(rule.next, True),
                comment(f"step {name} after this micro-step"),
            )
        )
    defines.append(("aux_firing", term(rel.firable), "some transition is firable"))
    if an.cyclic:
        back = feedback_transitions(g)
        closing = [n.trans[t.name] for t in g.transitions if t.name in back]
        defines.append(
            (
                "aux_closing",
                "(" + " | ".join(closing) + ")",
                "a transition of the feedback set fires: every turn of a cycle has one",
            )
        )
    moving = "aux_firing"
    if rel.first:
        defines.append(
            ("aux_event_action", term(event_runs(rel)), "a stored action on the event runs")
        )
        moving = "(aux_firing | aux_event_action)"
    if an.errors:
        defines.append(("aux_error", "(aux_err != 0)", "an error sink"))
        defines.append(("aux_conflict", "(aux_err = 1 | aux_err = 2)", "conflict or range error"))
        defines.append(("aux_unstable", "(aux_err = 3)", "unstable GRAFCET"))
    else:
        note = "no error is possible in this GRAFCET (docs/exports.md)"
        for d in ("aux_error", "aux_conflict", "aux_unstable"):
            defines.append((d, "FALSE", note))
    defines.append(
        (
            "aux_stable",
            f"(aux_init | aux_error | !{moving})",
            "a state of the GRAFCET's Kripke structure",
        )
    )
    defines.append(("aux_event", "(aux_stable & !aux_error)", "the next step is an external event"))
    dependent = input_outputs(g)  # no value on a state: not defined (grafcet.outputs)
    for o in g.outputs:
        if o.name in dependent:
            continue
        parts = [
            n.step[st] if c == Const(True) else f"({n.step[st]} & {ex(c)})"
            for st, c in output_definition(g, o.name)
        ]
        defines.append(
            (n.output[o.name], " | ".join(parts) if parts else "FALSE", comment(f"output {o.name}"))
        )

    if an.errors:
        errs: list[str] = []
        if an.conflict:
            clash = term(
                relation.AnyOf(
                    tuple(c.term for c in rel.clashes) + tuple(p.term for p in rel.conflicts)
                )
            )
            defines.append(("aux_conflict_now", clash, "two stored actions write different values"))
            errs.append("aux_conflict_now")
        if an.range:
            out = term(relation.AnyOf(tuple(p.term for p in rel.ranges)))
            defines.append(("aux_range_now", out, "a stored action leaves its range"))
            errs.append("aux_range_now")
        if an.cyclic:
            same = [f"{n.mstep[st.name]} = {n.step[st.name]}" for st in g.steps]
            same += [f"{n.mvar[v.name]} = {n.internal[v.name]}" for v in g.internals]
            defines.append(
                (
                    "aux_unstable_now",
                    f"(aux_mark = 2 & {' & '.join(same)})",
                    "the evolution is back in the marked situation: it revisited one",
                )
            )
            errs.append("aux_unstable_now")
        defines.append(
            ("aux_errnow", f"({' | '.join(errs)})", "this micro-step ends in an error sink")
        )

    def case(branches: list[tuple[str, str]]) -> str:
        return "case " + " ".join(f"{c} : {v};" for c, v in branches) + " esac"

    restore = an.errors
    for r in rel.steps:
        x = n.step[r.step]
        br = (
            [(STABLE_MARK, x)]
            + ([("aux_errnow", n.bstep[r.step])] if restore else [])
            + [("TRUE", term(r.next))]
        )
        nexts.append((x, case(br)))
    for v in g.internals:
        # a running write gives the variable its value (running writes agree, or it is a
        # conflict and the error branch above restores the variable), else it keeps its own
        x = n.internal[v.name]
        br = [(STABLE_MARK, x)] + ([("aux_errnow", n.bvar[v.name])] if restore else [])
        br += [(runs[w.index], ex(w.value)) for w in rel.writes_of(v.name)] + [("TRUE", x)]
        nexts.append((x, case(br)))
    for v in g.inputs:
        x = n.input[v.name]
        rng = v.type
        if v.name in constant:
            continue
        values = "{FALSE, TRUE}" if isinstance(rng, str) else _set(range(rng.lo, rng.hi + 1))
        nexts.append((x, case([("aux_event", values), ("TRUE", x)])))
    for e in an.edges:
        if e in constant:
            continue
        nexts.append((n.prev[e], case([("aux_event", n.input[e]), ("TRUE", n.prev[e])])))
    nexts.append(("aux_init", "FALSE"))
    if rel.first:
        nexts.append(("aux_first", "aux_event"))
    if events:
        nexts.append(("aux_ev", case([("aux_error", "aux_ev"), ("TRUE", "aux_event")])))
    if an.cyclic:
        # the successor of a transient state not yet marked may become the mark (a free
        # choice; so never the state an event leads to, which with stored actions on events
        # runs the first micro-step, before the reference counts revisits); INVAR kills a
        # mark whose evolution stabilises (no stable state holds one) or where no feedback
        # transition fires
        branches = [("aux_stable", "0"), ("aux_errnow", "0"), ("aux_mark != 0", "2")]
        nexts.append(("aux_mark", case([*branches, ("TRUE", "{0, 1}")])))
        # a marked state is transient (INVAR); the copy is cleared after the mark (an event
        # or a sink: the first state of a sink may still hold it, the next one does not —
        # reading aux_errnow here would double the size of the transition relation)
        take, keep = "aux_mark = 1", "aux_mark = 2"
        for st in g.steps:
            x, m = n.step[st.name], n.mstep[st.name]
            nexts.append((m, case([(take, x), (keep, m), ("TRUE", "FALSE")])))
        for v in g.internals:
            x, m = n.internal[v.name], n.mvar[v.name]
            nexts.append((m, case([(take, x), (keep, m), ("TRUE", bottom(v.name))])))
    if an.errors:
        kinds = [("aux_conflict_now", "1", an.conflict), ("aux_range_now", "2", an.range)]
        kinds.append(("aux_unstable_now", "3", an.cyclic))
        br = [("aux_error", "aux_err"), ("aux_stable", "0")]
        br += [(k, v) for k, v, on in kinds if on] + [("TRUE", "0")]
        nexts.append(("aux_err", case(br)))
        for st in g.steps:
            nexts.append(
                (
                    n.bstep[st.name],
                    case([("aux_event", n.step[st.name]), ("TRUE", n.bstep[st.name])]),
                )
            )
        for v in g.internals:
            nexts.append(
                (
                    n.bvar[v.name],
                    case([("aux_event", n.internal[v.name]), ("TRUE", n.bvar[v.name])]),
                )
            )
    keyword = "JUSTICE" if flavour == "nuxmv" else "FAIRNESS"
    fairness = [(keyword, expr, why) for expr, why in fair]
    return {
        "variables": variables,
        "defines": defines,
        "inits": inits,
        "nexts": nexts,
        "fairness": fairness,
    }


def export_smv(
    target: Target,
    queries: Sequence[Query],
    assumption: str,
    flavour: str = "nusmv",
    templates: Path | None = None,
    encoding: str = "auto",
) -> Export:
    """Return the SMV model of ``target`` with the ``queries`` as CTLSPEC/INVARSPEC."""
    if flavour not in FLAVOURS:
        raise ExportError(f"unknown SMV flavour {flavour!r}; known: {', '.join(FLAVOURS)}")
    if encoding not in ENCODINGS:
        raise ExportError(f"unknown SMV encoding {encoding!r}; known: {', '.join(ENCODINGS)}")
    if encoding != "micro":
        from .smv_compact import compact_smv

        compact = compact_smv(
            target, queries, justice_for(target, assumption), assumption, flavour, templates
        )
        if compact is not None:
            return compact
        if encoding == "compact":
            from .smv_compact import refusal

            why = refusal(target, justice_for(target, assumption))
            raise ExportError(f"SMV: {why}; {COMPACT_REFUSAL}")
    g = target.grafcet
    rel = relation.derive(g)
    an = analyse(g, rel)
    n = model_names(g, an, [q.id for q in queries], with_copies=an.errors, with_marks=an.cyclic)
    if rel.first:
        n.aux("aux_first", "first micro-step of an event")
        n.aux("aux_event_action", "a stored action on the event runs")
    for st in after_steps(rel):
        n.aux(after_ident(n, st), f"step {st} after the micro-step")
    for ident, what in (
        ("aux_init", "initial state"),
        ("aux_firing", "some transition firable"),
        (STABLE_MARK, "stable state"),
        ("aux_event", "external event next"),
    ):
        n.aux(ident, what)
    for flag in ("error", "conflict", "unstable"):
        n.namer.reserve(FLAGS[flag], Element("flag", flag))
    if an.errors:
        n.aux(ERROR_CODE, "error kind")
        n.aux("aux_errnow", "error in this micro-step")
        for ident, on in (
            ("aux_conflict_now", an.conflict),
            ("aux_range_now", an.range),
            ("aux_unstable_now", an.cyclic),
        ):
            if on:
                n.aux(ident, ident[4:].replace("_now", "") + " in this micro-step")
    if an.cyclic:
        n.aux("aux_mark", "instability mark")
        n.aux("aux_closing", "a feedback transition fires")
    justice = justice_for(target, assumption)
    fair: list[tuple[str, str]] = []
    if justice:
        n.aux("aux_ev", "state entered by an external event")
        err = "aux_error | " if an.errors else ""
        for j in justice:
            why = f"commands-finish: infinitely often, step {j.step} inactive or {j.input} (events)"
            fair.append((f"{err}(aux_ev & (!{n.step[j.step]} | {n.input[j.input]}))", comment(why)))
    elif an.cyclic:  # the constraints above already drop the evolutions that never end
        why = "infinitely often a state of the GRAFCET (no endless evolution: a mark missed)"
        fair.append((STABLE_MARK, comment(why)))
    props: list[ExportedProperty] = []
    refused: list[ExportedProperty] = []
    specs: list[tuple[str, str, str, str]] = []
    for q in queries:
        why = state_refusal(g, q.formula)
        if why:
            refused.append(ExportedProperty(q.id, n.prop[q.id], "", "CTLSPEC", "", why))
            continue
        body = invariant_body(q.formula)
        if body is not None:
            kind, text = "INVARSPEC", smv_ctl(s.Implies(s.Flag("stable"), body), g, n)
        else:
            kind, text = "CTLSPEC", smv_ctl(relativise(q.formula), g, n)
        name = n.prop[q.id]
        specs.append((kind, name, text, comment(f"{q.id}: {q.text}")))
        props.append(ExportedProperty(q.id, name, text, kind, ""))
    context = _model(target, rel, an, n, fair, flavour)
    context.update(
        name=comment(g.name),
        flavour=flavour,
        assumption=assumption if justice else "none",
        specs=specs,
        errors=an.errors,
        cyclic=an.cyclic,
        first=rel.first,
        invars=["!(aux_stable & aux_mark != 0)", "!(aux_mark = 1 & !aux_closing)"]
        if an.cyclic
        else [],
    )
    text = render("smv/model.smv.j2", context, templates)
    return Export(text, {}, dict(n.namer.backmap), tuple(props + refused))
