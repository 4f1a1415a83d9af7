"""Return a checked ``RuleSet`` from a rule file in Protégé's human-readable SWRL syntax.

A rule file declares its vocabulary, then lists rules::

    prefix swrlb: <http://www.w3.org/2003/11/swrlb#>
    class UGV, RestrictedArea
    objectproperty hasImpendingPosition
    dataproperty Velocity, ImpendingFault
    actuator Velocity
    fault ImpendingFault
    builtin swrlb:multiply, iswithin
    R1: UGV(?v) ^ hasImpendingPosition(?v, ?p) ^ ... -> ImpendingFault(?v, "...") ^ Velocity(?v, ?n)

Rules are checked: every predicate declared with its arity, builtins
implemented, head atoms not builtins, and safety — every head variable (and
every builtin input) is bound by the body (Motik, Sattler, Studer: DL-safe rules).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import (
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    UnexpectedToken,
    VisitError,
)

from ..errors import InputError
from .builtins import builtin_table, local_name
from .syntax import Atom, Individual, Kind, Literal, Rule, RuleSet, Term, Variable, Vocabulary

GRAMMAR = r"""
start: decl* rule*

decl: "prefix" PNAME_NS IRI          -> prefix
    | "class" names                  -> d_class
    | "objectproperty" names         -> d_object
    | "dataproperty" names           -> d_data
    | "actuator" names               -> d_actuator
    | "fault" names                  -> d_fault
    | "builtin" names                -> d_builtin
names: pname ("," pname)*

rule: [LABEL] atoms "->" atoms
atoms: atom ("^" atom)*
atom: pname "(" [term ("," term)*] ")"
?term: VAR -> var
     | NUMBER -> number
     | STRING ["^^" pname] -> string
     | "true" -> true
     | "false" -> false
     | pname -> individual
pname: PNAME | NAME

LABEL.3: /[A-Za-z_][\w.-]*:(?=\s)/
PNAME.2: /[A-Za-z_][\w-]*:[A-Za-z_][\w-]*/
PNAME_NS.2: /[A-Za-z_][\w-]*:(?=\s)/
NAME: /[A-Za-z_][\w-]*/
VAR: /\?[A-Za-z_][\w-]*/
NUMBER: /[+-]?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?/
STRING: /"([^"\\]|\\.)*"/
IRI: /<[^>\s]*>/
COMMENT: /#[^\n]*/

%import common.WS
%ignore WS
%ignore COMMENT
"""


def _parser() -> Lark:
    return Lark(GRAMMAR, parser="lalr", propagate_positions=True, maybe_placeholders=True)


@v_args(inline=True)
class _Build(Transformer):  # type: ignore[type-arg]
    def var(self, tok: Token) -> Variable:
        return Variable(str(tok)[1:])

    def number(self, tok: Token) -> Literal:
        return Literal(float(tok))

    def string(self, tok: Token, dtype: Token | None) -> Literal:
        text = str(tok)[1:-1].encode().decode("unicode_escape")
        if dtype is not None and local_name(str(dtype)) in (
            "double",
            "float",
            "decimal",
            "integer",
            "int",
        ):
            try:
                return Literal(float(text))
            except ValueError:
                raise InputError(
                    f"{text!r} is not a number", line=tok.line, column=tok.column
                ) from None
        if dtype is not None and local_name(str(dtype)) == "boolean":
            return Literal(text == "true")
        return Literal(text)

    def true(self) -> Literal:
        return Literal(True)

    def false(self) -> Literal:
        return Literal(False)

    def pname(self, tok: Token) -> Token:
        return tok

    def individual(self, tok: Token) -> Individual:
        return Individual(str(tok))

    def atom(self, pred: Token, *args: Term | None) -> Atom:
        return Atom(
            str(pred), tuple(a for a in args if a is not None), pred.line or 0, pred.column or 0
        )

    def atoms(self, *atoms: Atom) -> tuple[Atom, ...]:
        return atoms

    def names(self, *toks: Token) -> tuple[Token, ...]:
        return toks


def _decl_kind(name: str) -> Kind | str:
    return {
        "d_class": Kind.CLASS,
        "d_object": Kind.OBJECT,
        "d_data": Kind.DATA,
        "d_builtin": Kind.BUILTIN,
    }.get(name, name)


def _syntax_error(exc: UnexpectedInput, text: str, source: str) -> InputError:
    if isinstance(exc, UnexpectedEOF):
        lines = text.splitlines() or [""]
        return InputError(
            "unexpected end of the rule file",
            source=source,
            line=len(lines),
            column=len(lines[-1]) + 1,
        )
    if isinstance(exc, UnexpectedToken):
        expected = sorted(exc.expected)[:6]
        what = (
            f"unexpected {exc.token!r}"
            if exc.token.type != "$END"
            else "unexpected end of the rule file"
        )
        return InputError(
            f"{what}; expected one of {', '.join(expected)}",
            source=source,
            line=exc.line,
            column=exc.column,
        )
    if isinstance(exc, UnexpectedCharacters):
        return InputError(
            f"unexpected character {exc.char!r}", source=source, line=exc.line, column=exc.column
        )
    return InputError(
        str(exc),
        source=source,
        line=getattr(exc, "line", None),
        column=getattr(exc, "column", None),
    )


def parse_rules(text: str, source: str = "<rules>") -> RuleSet:
    """Return the checked rule set written in ``text``."""
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        raise _syntax_error(exc, text, source) from None
    try:
        built = _Build().transform(tree)
    except VisitError as exc:
        if isinstance(exc.orig_exc, InputError):
            raise exc.orig_exc.located(source) from None
        raise
    kinds: dict[str, Kind] = {}
    actuators: list[str] = []
    faults: list[str] = []
    prefixes: dict[str, str] = {}
    implemented = builtin_table()
    rules: list[Rule] = []
    for child in built.children:
        if child.data == "rule":
            label, body, head = child.children
            line = child.meta.line if not child.meta.empty else 0
            name = str(label)[:-1] if label is not None else f"rule@{line}"
            rules.append(Rule(name, body, head, line))
            continue
        if child.data == "prefix":
            ns, iri = child.children
            prefixes[str(ns)[:-1]] = str(iri)[1:-1]
            continue
        kind = _decl_kind(child.data)
        for tok in child.children[0]:
            name = str(tok)
            where: dict[str, Any] = {"source": source, "line": tok.line, "column": tok.column}
            if isinstance(kind, Kind):
                if name in kinds and kinds[name] is not kind:
                    raise InputError(
                        f"{name} is declared both {kinds[name].value} and {kind.value}", **where
                    )
                if kind is Kind.BUILTIN and local_name(name) not in implemented:
                    raise InputError(
                        f"builtin {name} is not implemented"
                        f" (known: {', '.join(sorted(implemented))})",
                        **where,
                    )
                if (
                    ":" in name
                    and name.split(":")[0] not in prefixes
                    and name.split(":")[0] != "swrlb"
                ):
                    raise InputError(f"undeclared prefix in {name}", **where)
                kinds[name] = kind
            else:
                (actuators if kind == "d_actuator" else faults).append(name)
    for group, label in ((actuators, "actuator"), (faults, "fault")):
        for name in group:
            if kinds.get(name) is not Kind.DATA:
                raise InputError(
                    f"{label} {name} must be declared as a dataproperty", source=source
                )
    vocab = Vocabulary(kinds, frozenset(actuators), frozenset(faults), prefixes)
    seen: set[str] = set()
    for rule in rules:
        if rule.name in seen:
            raise InputError(f"rule name {rule.name} is used twice", source=source, line=rule.line)
        seen.add(rule.name)
        check_rule(rule, vocab, source)
    return RuleSet(vocab, tuple(rules), source)


def _arity_ok(atom: Atom, kind: Kind) -> tuple[bool, str]:
    n = len(atom.args)
    if kind is Kind.CLASS:
        return n == 1, "1 argument"
    if kind in (Kind.OBJECT, Kind.DATA):
        return n == 2, "2 arguments"
    b = builtin_table()[local_name(atom.predicate)]
    return b.min_args <= n <= b.max_args, f"{b.min_args}..{b.max_args} arguments"


def _unbindable_builtins(rule: Rule, vocab: Vocabulary, bound: set[Variable]) -> list[Atom]:
    """Return the body builtins whose inputs no atom binds, in body order; extend ``bound``.

    A worklist: each builtin waits on a count of unbound inputs, and binding a
    variable only visits the builtins that read it (linear, where re-scanning the
    pending builtins until none moves was quadratic in a chain of builtins).
    """
    table = builtin_table()
    builtins = [a for a in rule.body if vocab.kinds[a.predicate] is Kind.BUILTIN]
    missing: list[int] = []
    readers: dict[Variable, list[int]] = {}
    ready: list[int] = []
    for i, atom in enumerate(builtins):
        b = table[local_name(atom.predicate)]
        inputs = atom.args[1:] if b.function else atom.args
        unbound = {t for t in inputs if isinstance(t, Variable) and t not in bound}
        missing.append(len(unbound))
        for v in unbound:
            readers.setdefault(v, []).append(i)
        if not unbound:
            ready.append(i)
    while ready:
        for v in builtins[ready.pop()].variables():
            if v in bound:
                continue
            bound.add(v)
            for j in readers.get(v, ()):
                missing[j] -= 1
                if missing[j] == 0:
                    ready.append(j)
    return [a for i, a in enumerate(builtins) if missing[i] > 0]


def check_rule(rule: Rule, vocab: Vocabulary, source: str) -> None:
    """Raise InputError if ``rule`` uses an undeclared predicate, a wrong arity or is unsafe."""
    for part, atoms in (("body", rule.body), ("head", rule.head)):
        for atom in atoms:
            where: dict[str, Any] = {"source": source, "line": atom.line, "column": atom.column}
            kind = vocab.kinds.get(atom.predicate)
            if kind is None:
                raise InputError(
                    f"rule {rule.name}: unknown predicate {atom.predicate}"
                    " (declare it in the header)",
                    **where,
                )
            ok, need = _arity_ok(atom, kind)
            if not ok:
                raise InputError(
                    f"rule {rule.name}: {atom.predicate} takes {need}, not {len(atom.args)}",
                    **where,
                )
            if part == "head" and kind is Kind.BUILTIN:
                raise InputError(
                    f"rule {rule.name}: a builtin ({atom.predicate}) cannot be a conclusion",
                    **where,
                )
            if kind in (Kind.CLASS, Kind.OBJECT) and any(isinstance(a, Literal) for a in atom.args):
                raise InputError(
                    f"rule {rule.name}: {atom.predicate} takes individuals, not data literals",
                    **where,
                )
            if kind is Kind.DATA and isinstance(atom.args[0], Literal):
                raise InputError(
                    f"rule {rule.name}: the subject of {atom.predicate} must be an individual",
                    **where,
                )
            if kind is Kind.OBJECT and isinstance(atom.args[1], Literal):
                raise InputError(f"rule {rule.name}: {atom.predicate} links individuals", **where)
    bound: set[Variable] = set()
    for atom in rule.body:
        if vocab.kinds[atom.predicate] is not Kind.BUILTIN:
            bound.update(atom.variables())
    pending = _unbindable_builtins(rule, vocab, bound)
    if pending:
        atom = pending[0]
        free = [str(v) for v in atom.variables() if v not in bound]
        raise InputError(
            f"rule {rule.name} is unsafe: {', '.join(free)} in {atom.predicate}"
            " is bound by no body atom",
            source=source,
            line=atom.line,
            column=atom.column,
        )
    for atom in rule.head:
        for v in atom.variables():
            if v not in bound:
                raise InputError(
                    f"rule {rule.name} is unsafe: head variable {v} is not bound in the body",
                    source=source,
                    line=atom.line,
                    column=atom.column,
                )


def load_rules(path: Path) -> RuleSet:
    """Return the checked rule set of the file at ``path``."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read rules: {exc.strerror}", source=str(path)) from None
    return parse_rules(text, str(path))
