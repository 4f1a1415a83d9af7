"""Parse and interpret the flat-GAL subset, .ctl and .prop files grafcet2smv exports (tests only).

GAL: ``gal NAME { int V = K; ... transition T [guard] (label "l")? { ... } }``
with assignments, ``self."l";`` calls, ``if/else`` and ``abort``; a transition
with a label only fires through a call (libITS). A call whose alternatives all
assign a constant to one variable unconditionally is a nondeterministic
assignment, kept ``Unknown`` and split when read (as in ``smv_subset``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from .smv_subset import NeedSplit, Unknown

_TOKEN = re.compile(
    r"\s+|//[^\n\r]*|/\*.*?\*/|(?P<str>\"(?:\\.|[^\"\\])*\")|(?P<int>[0-9]+)|(?P<id>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>==|!=|<=|>=|&&|\|\||[{}\[\]();=<>!+\-.,:#])",
    re.S,
)


def tokenize(text: str) -> list[str]:
    out, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise SyntaxError(f"bad character {text[pos]!r} at {pos}")
        pos = m.end()
        if m.lastgroup:
            out.append(m.group(m.lastgroup))
    return out


class Parser:
    """Recursive descent over tokens, with the GAL C++ grammar's Boolean/integer split."""

    def __init__(self, tokens: list[str]) -> None:
        self.t, self.i = tokens, 0

    def peek(self, k: int = 0) -> str:
        return self.t[self.i + k] if self.i + k < len(self.t) else ""

    def take(self, expected: str | None = None) -> str:
        tok = self.peek()
        if expected is not None and tok != expected:
            raise SyntaxError(f"expected {expected!r}, got {tok!r} (token {self.i})")
        self.i += 1
        return tok

    def ident(self) -> str:
        tok = self.take()
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", tok):
            raise SyntaxError(f"expected an identifier, got {tok!r}")
        return tok

    # integers
    def int_expr(self) -> Any:
        e = self.unary()
        while self.peek() in ("+", "-"):
            op = self.take()
            e = (op, e, self.unary())
        return e

    def unary(self) -> Any:
        if self.peek() == "-":
            self.take()
            return ("-", ("const", 0), self.int_prim())
        return self.int_prim()

    def int_prim(self) -> Any:
        tok = self.peek()
        if tok.isdigit():
            self.take()
            return ("const", int(tok))
        if tok == "(":
            self.take()
            e = self.int_expr()
            self.take(")")
            return e
        return ("var", self.ident())

    # Booleans
    def bool_expr(self) -> Any:
        e = self.bool_and()
        while self.peek() == "||":
            self.take()
            e = ("||", e, self.bool_and())
        return e

    def bool_and(self) -> Any:
        e = self.bool_not()
        while self.peek() == "&&":
            self.take()
            e = ("&&", e, self.bool_not())
        return e

    def bool_not(self) -> Any:
        if self.peek() == "!":
            self.take()
            return ("!", self.bool_prim())
        return self.bool_prim()

    def bool_prim(self) -> Any:
        if self.peek() in ("true", "false"):
            return ("const", self.take() == "true")
        save = self.i
        try:
            left = self.int_expr()
            if self.peek() in ("==", "!=", "<", "<=", ">", ">="):
                op = self.take()
                return (op, left, self.int_expr())
        except SyntaxError:
            pass
        self.i = save
        self.take("(")
        e = self.bool_expr()
        self.take(")")
        return e

    # system
    def body(self) -> list[Any]:
        self.take("{")
        stmts = []
        while self.peek() != "}":
            stmts.append(self.stmt())
        self.take("}")
        return stmts

    def stmt(self) -> Any:
        tok = self.peek()
        if tok == "self":
            self.take()
            self.take(".")
            return ("call", self.string())
        if tok == "abort":
            self.take()
            self.take(";")
            return ("abort",)
        if tok == "if":
            self.take()
            self.take("(")
            cond = self.bool_expr()
            self.take(")")
            yes = self.body()
            no = []
            if self.peek() == "else":
                self.take()
                no = self.body()
            return ("if", cond, yes, no)
        name = self.ident()
        self.take("=")
        e = self.int_expr()
        self.take(";")
        return ("assign", name, e)

    def string(self) -> str:
        tok = self.take()
        if not tok.startswith('"'):
            raise SyntaxError(f"expected a string, got {tok!r}")
        self.take(";")
        return tok[1:-1]


@dataclass
class GalTransition:
    name: str
    guard: Any
    label: str | None
    body: list[Any]


@dataclass
class GalModel:
    name: str
    vars: dict[str, int] = field(default_factory=dict)
    transitions: list[GalTransition] = field(default_factory=list)


def parse_gal(text: str) -> GalModel:
    """Return the parsed GAL system; nothing may follow its closing brace."""
    p = Parser(tokenize(text))
    p.take("gal")
    m = GalModel(p.ident())
    p.take("{")
    while p.peek() == "int":
        p.take()
        name = p.ident()
        p.take("=")
        sign = -1 if p.peek() == "-" and p.take() else 1
        value = sign * int(p.take())
        p.take(";")
        assert name not in m.vars, f"variable {name} declared twice"
        m.vars[name] = value
    while p.peek() == "transition":
        p.take()
        name = p.ident()
        p.take("[")
        guard = p.bool_expr()
        p.take("]")
        label = None
        if p.peek() == "label":
            p.take()
            tok = p.take()
            label = tok[1:-1]
        m.transitions.append(GalTransition(name, guard, label, p.body()))
    p.take("}")
    assert p.peek() == "", f"text after the gal block: {p.peek()!r}"
    assert m.transitions, "a GAL system needs at least one transition"
    return m


def evaluate(e: Any, st: dict[str, Any]) -> Any:
    op = e[0]
    if op == "const":
        return e[1]
    if op == "var":
        if e[1] not in st:
            raise KeyError(f"undeclared GAL variable {e[1]}")
        v = st[e[1]]
        if isinstance(v, Unknown):
            raise NeedSplit(e[1])
        return v
    if op == "!":
        return not evaluate(e[1], st)
    if op == "&&":
        return evaluate(e[1], st) and evaluate(e[2], st)
    if op == "||":
        return evaluate(e[1], st) or evaluate(e[2], st)
    a, b = evaluate(e[1], st), evaluate(e[2], st)
    return {
        "+": lambda: a + b,
        "-": lambda: a - b,
        "==": lambda: a == b,
        "!=": lambda: a != b,
        "<": lambda: a < b,
        "<=": lambda: a <= b,
        ">": lambda: a > b,
        ">=": lambda: a >= b,
    }[op]()


class GalRunner:
    """Successors of GAL states, with lazy nondeterministic assignments."""

    def __init__(self, model: GalModel) -> None:
        self.m = model
        self.by_label: dict[str, list[GalTransition]] = {}
        for t in model.transitions:
            if t.label is not None:
                self.by_label.setdefault(t.label, []).append(t)
        self.choice: dict[str, tuple[str, frozenset[int]]] = {}
        for label, ts in self.by_label.items():
            bodies = [t.body for t in ts]
            if all(t.guard == ("const", True) for t in ts) and all(
                len(b) == 1 and b[0][0] == "assign" and b[0][2][0] == "const" for b in bodies
            ):
                targets = {b[0][1] for b in bodies}
                if len(targets) == 1:
                    self.choice[label] = (targets.pop(), frozenset(b[0][2][1] for b in bodies))

    def run(self, stmts: list[Any], st: dict[str, Any]) -> list[dict[str, Any]]:
        states = [st]
        for s in stmts:
            states = [r for x in states for r in self.stmt(s, x)]
        return states

    def stmt(self, s: Any, st: dict[str, Any]) -> list[dict[str, Any]]:
        try:
            if s[0] == "assign":
                assert s[1] in st, f"assignment to undeclared {s[1]}"
                return [{**st, s[1]: evaluate(s[2], st)}]
            if s[0] == "abort":
                return []
            if s[0] == "if":
                return self.run(s[2] if evaluate(s[1], st) else s[3], st)
            if s[0] == "call":
                assert s[1] in self.by_label, f"call of unknown label {s[1]}"
                if s[1] in self.choice:
                    var, vals = self.choice[s[1]]
                    return [{**st, var: Unknown(vals) if len(vals) > 1 else next(iter(vals))}]
                return [
                    r
                    for t in self.by_label[s[1]]
                    if evaluate(t.guard, st)
                    for r in self.run(t.body, st)
                ]
        except NeedSplit as ns:
            u = st[ns.var]
            return [r for v in sorted(u.values) for r in self.stmt(s, {**st, ns.var: v})]
        raise ValueError(s)

    def successors(self, st: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
        out = []
        for t in self.m.transitions:
            if t.label is None:
                for sub in self.stmt(("if", t.guard, t.body, [("abort",)]), st):
                    out.append((t.name, sub))
        return out


def explore(model: GalModel, limit: int = 300_000) -> tuple[set[Any], dict[Any, list[Any]]]:
    """Return the reachable states (frozen) and successors of a GAL model.

    In a cyclic model (``aux_ev``) a transient state (``aux_st == 0``) is one situation
    under one input vector, its evolution deterministic (instability reads that): nothing
    in it stays unknown.
    """
    from .smv_subset import concrete

    r = GalRunner(model)
    init = tuple(sorted(model.vars.items()))
    seen, todo = {init}, [init]
    edges: dict[Any, list[Any]] = {}

    def split(x: dict[str, Any]) -> list[dict[str, Any]]:
        return concrete(x) if x.get("aux_st") == 0 and "aux_ev" in model.vars else [x]

    while todo:
        s = todo.pop()
        succ = [tuple(sorted(y.items())) for _, x in r.successors(dict(s)) for y in split(x)]
        edges[s] = succ
        for x in succ:
            if x not in seen:
                seen.add(x)
                todo.append(x)
        assert len(seen) < limit
    return seen, edges


def parse_prop(text: str) -> list[tuple[str, str, Any]]:
    """Return (name, kind, expression) of an its-reach property file (first line skipped)."""
    out = []
    for line in text.splitlines()[1:]:
        if not line.strip():
            continue
        m = re.fullmatch(
            r"property ([A-Za-z_][A-Za-z0-9_]*) \[(reachable|invariant|never)\] : (.*)", line
        )
        assert m, f"bad .prop line {line!r}"
        p = Parser(tokenize(m.group(3)))
        e = p.bool_expr()
        assert p.peek() == "", line
        out.append((m.group(1), m.group(2), e))
    return out


def parse_ctl_file(text: str) -> list[Any]:
    """Return the formulas of an its-ctl file as ``ctl_explicit`` ASTs (atoms: ("gal", expr))."""
    formulas = []
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        assert line.endswith(";"), f"formula without ';': {line!r}"
        for op in ("&&", "||"):
            assert all(part.endswith(" ") for part in line.split(op)[:-1]), (
                f"{op} needs spaces: {line}"
            )
        tokens = tokenize(line[:-1])
        formulas.append(_CtlParser(tokens).formula())
    return formulas


class _CtlParser(Parser):
    TEMP = {"AG", "AF", "AX", "EG", "EF", "EX"}

    def formula(self) -> Any:
        e = self.c_or()
        assert self.peek() == "", f"trailing tokens {self.t[self.i :]}"
        return e

    def c_or(self) -> Any:
        e = self.c_and()
        while self.peek() == "||":
            self.take()
            e = ("|", e, self.c_and())
        return e

    def c_and(self) -> Any:
        e = self.c_unary()
        while self.peek() == "&&":
            self.take()
            e = ("&", e, self.c_unary())
        return e

    def c_unary(self) -> Any:
        tok = self.peek()
        if tok == "!":
            self.take()
            return ("!", self.c_unary())
        if tok in self.TEMP:
            self.take()
            return (tok, self.c_unary())
        if tok in ("E", "A") and self.peek(1) == "(":
            self.take()
            self.take("(")
            a = self.c_or()
            self.take("U")
            b = self.c_or()
            self.take(")")
            return (tok + "U", a, b)
        if tok == "(":
            if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", self.peek(1)) and self.peek(2) in (
                "=",
                "!=",
                "<",
                "<=",
                ">",
                ">=",
            ):
                self.take()
                name, op = self.take(), self.take()
                value = int(self.take())
                self.take(")")
                return ("gal", ("==" if op == "=" else op, ("var", name), ("const", value)))
            if self.peek(1).startswith('"'):
                self.take()
                inner = self.take()[1:-1]
                self.take(")")
                p = Parser(tokenize(inner))
                return ("gal", p.bool_expr())
            self.take()
            e = self.c_or()
            self.take(")")
            return e
        raise SyntaxError(f"unexpected {tok!r} in a CTL formula")
