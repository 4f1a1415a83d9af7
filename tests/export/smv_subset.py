"""Parse and interpret the SMV subset grafcet2smv exports (tests only, never the real tools).

Sections: VAR (boolean, lo..hi), DEFINE, ASSIGN (init/next), INVAR (a state that
violates one is no state: a transition into it does not exist), FAIRNESS/JUSTICE,
CTLSPEC/INVARSPEC NAME n := expr. Expressions: TRUE/FALSE, integers,
! & | -> <->, = != < <= > >=, + -, case/esac, {a, b} sets, and the CTL operators.
Nondeterministic values ({FALSE, TRUE}) are kept as ``Unknown`` and split
lazily when an expression reads them, so 2^n input vectors cost only the
inputs an evolution actually reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from lark import Lark, Transformer, v_args

GRAMMAR = r"""
start: "MODULE" "main" section*
?section: "VAR" vardecl*                             -> var_section
       | "DEFINE" define*                          -> define_section
       | "ASSIGN" assign*                          -> assign_section
       | FAIRKW expr                               -> fairness
       | "TRANS" expr                              -> trans
       | "INVAR" expr                              -> invar
       | "CTLSPEC" "NAME" NAME ":=" expr ";"       -> ctlspec
       | "INVARSPEC" "NAME" NAME ":=" expr ";"     -> invarspec
vardecl: NAME ":" vtype ";"
vtype: "boolean"                                  -> booltype
     | SIGNED ".." SIGNED                         -> rangetype
define: NAME ":=" expr ";"
assign: "init" "(" NAME ")" ":=" expr ";"        -> init
      | "next" "(" NAME ")" ":=" expr ";"        -> next
?expr: implies
     | implies "<->" implies                      -> iff
?implies: or_
        | or_ "->" implies                        -> implies
?or_: and_
    | or_ "|" and_                                -> or_
?and_: cmp
     | and_ "&" cmp                               -> and_
?cmp: sum
    | sum CMPOP sum                               -> cmp
?sum: unary
    | sum ADDOP unary                             -> arith
?unary: "!" unary                                 -> not_
      | TEMP unary                                -> temporal
      | "E" "[" expr "U" expr "]"                 -> eu
      | "A" "[" expr "U" expr "]"                 -> au
      | atom
?atom: "next" "(" NAME ")"                        -> next_ref
     | NAME                                       -> name
     | SIGNED                                     -> const_int
     | "TRUE"                                     -> true
     | "FALSE"                                    -> false
     | "(" expr ")"
     | "case" branch+ "esac"                      -> case
     | "{" expr ("," expr)* "}"                   -> set_
branch: expr ":" expr ";"
FAIRKW: "FAIRNESS" | "JUSTICE"
TEMP.2: "EX" | "AX" | "EF" | "AF" | "EG" | "AG"
CMPOP: "!=" | "<=" | ">=" | "=" | "<" | ">"
ADDOP: "+" | "-"
SIGNED: /-?[0-9]+/
NAME: /[A-Za-z_][A-Za-z0-9_]*/
COMMENT: /--[^\n]*/
%import common.WS
%ignore WS
%ignore COMMENT
"""


@dataclass(frozen=True)
class Unknown:
    """A value not yet chosen among ``values`` (split when read)."""

    values: frozenset[Any]


class NeedSplit(Exception):
    def __init__(self, var: str) -> None:
        self.var = var


@dataclass
class SmvModel:
    """The parsed sections of an SMV file."""

    vars: dict[str, Any] = field(default_factory=dict)  # name -> "boolean" | (lo, hi)
    defines: dict[str, Any] = field(default_factory=dict)
    inits: dict[str, Any] = field(default_factory=dict)
    nexts: dict[str, Any] = field(default_factory=dict)
    fairness: list[Any] = field(default_factory=list)
    trans: list[Any] = field(default_factory=list)  # TRANS constraints (read next())
    invars: list[Any] = field(default_factory=list)  # INVAR constraints
    specs: list[tuple[str, str, Any]] = field(default_factory=list)  # (kind, name, expr)


@v_args(inline=True)
class _Build(Transformer):
    def start(self, *sections: Any) -> SmvModel:
        m = SmvModel()
        for kind, payload in sections:
            if kind == "var":
                m.vars.update(payload)
            elif kind == "define":
                for k, v in payload:
                    assert k not in m.defines, f"DEFINE {k} twice"
                    m.defines[k] = v
            elif kind == "assign":
                for which, k, v in payload:
                    target = m.inits if which == "init" else m.nexts
                    assert k not in target, f"{which}({k}) twice"
                    target[k] = v
            elif kind == "fair":
                m.fairness.append(payload)
            elif kind == "trans":
                m.trans.append(payload)
            elif kind == "invar":
                m.invars.append(payload)
            else:
                m.specs.append(payload)
        return m

    def var_section(self, *decls: Any) -> tuple[str, dict[str, Any]]:
        return ("var", dict(decls))

    def vardecl(self, name: Any, t: Any) -> tuple[str, Any]:
        return (str(name), t)

    def booltype(self) -> str:
        return "boolean"

    def rangetype(self, lo: Any, hi: Any) -> tuple[int, int]:
        return (int(lo), int(hi))

    def define_section(self, *ds: Any) -> tuple[str, list[Any]]:
        return ("define", list(ds))

    def define(self, name: Any, e: Any) -> tuple[str, Any]:
        return (str(name), e)

    def assign_section(self, *a: Any) -> tuple[str, list[Any]]:
        return ("assign", list(a))

    def init(self, name: Any, e: Any) -> tuple[str, str, Any]:
        return ("init", str(name), e)

    def next(self, name: Any, e: Any) -> tuple[str, str, Any]:
        return ("next", str(name), e)

    def fairness(self, _kw: Any, e: Any) -> tuple[str, Any]:
        return ("fair", e)

    def trans(self, e: Any) -> tuple[str, Any]:
        return ("trans", e)

    def invar(self, e: Any) -> tuple[str, Any]:
        return ("invar", e)

    def next_ref(self, n: Any) -> tuple[str, str]:
        return ("next", str(n))

    def ctlspec(self, name: Any, e: Any) -> tuple[str, Any]:
        return ("spec", ("CTLSPEC", str(name), e))

    def invarspec(self, name: Any, e: Any) -> tuple[str, Any]:
        return ("spec", ("INVARSPEC", str(name), e))

    def iff(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("<->", a, b)

    def implies(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("->", a, b)

    def or_(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("|", a, b)

    def and_(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("&", a, b)

    def cmp(self, a: Any, op: Any, b: Any) -> tuple[Any, ...]:
        return (str(op), a, b)

    def arith(self, a: Any, op: Any, b: Any) -> tuple[Any, ...]:
        return (str(op), a, b)

    def not_(self, a: Any) -> tuple[Any, ...]:
        return ("!", a)

    def temporal(self, op: Any, a: Any) -> tuple[Any, ...]:
        return (str(op), a)

    def eu(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("EU", a, b)

    def au(self, a: Any, b: Any) -> tuple[Any, ...]:
        return ("AU", a, b)

    def name(self, n: Any) -> tuple[str, str]:
        return ("var", str(n))

    def const_int(self, v: Any) -> tuple[str, int]:
        return ("const", int(v))

    def true(self) -> tuple[str, bool]:
        return ("const", True)

    def false(self) -> tuple[str, bool]:
        return ("const", False)

    def case(self, *branches: Any) -> tuple[Any, ...]:
        return ("case", tuple(branches))

    def branch(self, c: Any, v: Any) -> tuple[Any, Any]:
        return (c, v)

    def set_(self, *items: Any) -> tuple[Any, ...]:
        return ("set", tuple(items))


_PARSER = Lark(GRAMMAR, parser="lalr")


def parse_smv(text: str) -> SmvModel:
    """Return the sections of an exported SMV file (raises on anything outside the subset)."""
    return _Build().transform(_PARSER.parse(text))


TEMPORAL = {"EX", "AX", "EF", "AF", "EG", "AG", "EU", "AU"}


class Evaluator:
    """Evaluates propositional expressions of a model in one (partial) state."""

    def __init__(
        self,
        model: SmvModel,
        state: dict[str, Any],
        known: dict[str, Any] | None = None,
        nxt: dict[str, Any] | None = None,
    ) -> None:
        self.m, self.state, self.memo = model, state, dict(known or {})
        self.nxt = nxt  # the next state, where TRANS constraints read next()
        self.copies: list[str] = []

    def value(self, name: str) -> Any:
        if name in self.state:
            v = self.state[name]
            if isinstance(v, Unknown):
                raise NeedSplit(name)
            return v
        if name in self.m.defines:
            if name not in self.memo:
                self.memo[name] = self.eval(self.m.defines[name])
            return self.memo[name]
        raise KeyError(f"unknown identifier {name}")

    def eval_value(self, e: Any) -> Any:
        """Return the value of a next() right-hand side: a bare state variable may be unknown."""
        if e[0] == "var" and e[1] in self.state:
            self.copies.append(e[1])
            return self.state[e[1]]
        if e[0] == "case":
            for c, v in e[1]:
                if self.eval(c):
                    return self.eval_value(v)
            raise ValueError("case without a true branch")
        return self.eval(e)

    def eval(self, e: Any) -> Any:
        op = e[0]
        if op == "const":
            return e[1]
        if op == "var":
            return self.value(e[1])
        if op == "next":
            assert self.nxt is not None, f"next({e[1]}) outside TRANS"
            return self.nxt[e[1]]
        if op == "!":
            return not self.eval(e[1])
        if op == "&":
            return self.eval(e[1]) and self.eval(e[2])
        if op == "|":
            return self.eval(e[1]) or self.eval(e[2])
        if op == "->":
            return (not self.eval(e[1])) or self.eval(e[2])
        if op == "<->":
            return self.eval(e[1]) == self.eval(e[2])
        if op in ("=", "!=", "<", "<=", ">", ">="):
            a, b = self.eval(e[1]), self.eval(e[2])
            return {"=": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[
                op
            ]
        if op in ("+", "-"):
            a, b = self.eval(e[1]), self.eval(e[2])
            return a + b if op == "+" else a - b
        if op == "case":
            for c, v in e[1]:
                if self.eval(c):
                    return self.eval_value(v)
            raise ValueError("case without a true branch")
        if op == "set":
            vals = frozenset(self.eval(x) for x in e[1])
            return next(iter(vals)) if len(vals) == 1 else Unknown(vals)
        raise ValueError(f"not propositional: {op}")


def _domain(t: Any) -> list[Any]:
    return [False, True] if t == "boolean" else list(range(t[0], t[1] + 1))


def _check(name: str, t: Any, v: Any) -> None:
    vals = v.values if isinstance(v, Unknown) else {v}
    for x in vals:
        assert x in _domain(t) and type(x) is type(_domain(t)[0]), f"{name} := {x!r} outside {t}"


State = tuple[tuple[str, Any], ...]


def refine(model: SmvModel, state: dict[str, Any], var: str) -> list[dict[str, Any]]:
    """Return ``state`` with the unknown ``var`` fixed to each of its possible values."""
    u = state[var]
    assert isinstance(u, Unknown)
    return [{**state, var: v} for v in sorted(u.values, key=repr)]


def evaluate_split(
    model: SmvModel, state: dict[str, Any], e: Any
) -> list[tuple[dict[str, Any], Any]]:
    """Return (refined state, value) pairs covering ``state`` for expression ``e``."""
    try:
        return [(state, Evaluator(model, state).eval(e))]
    except NeedSplit as ns:
        return [r for sub in refine(model, state, ns.var) for r in evaluate_split(model, sub, e)]


def initial_states(model: SmvModel) -> list[dict[str, Any]]:
    """Return the initial (partial) states: every VAR has an init()."""
    assert set(model.inits) == set(model.vars), set(model.vars) ^ set(model.inits)
    st: dict[str, Any] = {}
    for k in model.vars:
        v = Evaluator(model, {}).eval(model.inits[k])
        _check(k, model.vars[k], v)
        st[k] = v
    return [st]


def successors(
    model: SmvModel,
    state: dict[str, Any],
    known: dict[str, Any] | None = None,
    frozen: frozenset[str] = frozenset(),
) -> list[dict[str, Any]]:
    """Return the successors of a (partial) state; variables without next() are free."""
    try:
        ev = Evaluator(model, state, known)
        nxt: dict[str, Any] = {}
        for k, t in model.vars.items():
            if k in model.nexts:
                v = ev.eval_value(model.nexts[k])
            else:
                v = Unknown(frozenset(_domain(t)))
            _check(k, t, v)
            nxt[k] = v
        unknown_copies = [c for c in ev.copies if isinstance(state[c], Unknown)]
        for c in unknown_copies:
            if unknown_copies.count(c) > 1:  # two copies of one unknown value are correlated
                raise NeedSplit(c)
        return [nxt]
    except NeedSplit as ns:
        assert ns.var not in frozen, (
            f"next() reads {ns.var} in a stable state, where it is irrelevant"
        )
        return [
            s for sub in refine(model, state, ns.var) for s in successors(model, sub, known, frozen)
        ]


def concrete(state: dict[str, Any]) -> list[dict[str, Any]]:
    """Return ``state`` with every unknown value fixed, in every way."""
    parts = [state]
    for k, v in state.items():
        if isinstance(v, Unknown):
            parts = [{**p, k: x} for p in parts for x in sorted(v.values, key=repr)]
    return parts


def freeze(state: dict[str, Any]) -> State:
    return tuple(sorted(state.items()))


STABLE_MARK = "__stable__"


def explore(
    model: SmvModel, stable: str, forget: frozenset[str], keep: str = "", limit: int = 300_000
) -> tuple[set[State], dict[State, list[State]]]:
    """Return the reachable (partial) states and their successors.

    States where ``stable`` holds are kept with the variables ``forget`` (the
    latched inputs) unknown and marked stable: such states differ only in values
    that no next() reads there (checked: reading one fails the test), so this
    is a bisimulation quotient. States where ``keep`` holds (the fairness
    constraints read their inputs) keep every value.
    """

    def split_all(st: dict[str, Any], exprs: list[Any]) -> list[dict[str, Any]]:
        parts = [st]
        for e in exprs:
            parts = [sub for p in parts for sub, _ in evaluate_split(model, p, e)]
        return parts

    def canon(whole: dict[str, Any]) -> list[State]:
        out = []
        pairs = [
            pair
            for st in split_all(
                whole, model.fairness + model.invars
            )  # fairness constraints must be decided on nodes, INVAR keeps or drops them
            if all(Evaluator(model, st).eval(c) for c in model.invars)
            for pair in evaluate_split(model, st, ("var", stable))
        ]
        for sub, is_stable in pairs:
            if is_stable:
                drop = forget if not (keep and sub.get(keep) is True) else frozenset()
                c = {
                    k: (Unknown(frozenset(_domain(model.vars[k]))) if k in drop else v)
                    for k, v in sub.items()
                }
                c[STABLE_MARK] = True
                out.append(freeze(c))
            else:
                out.append(freeze({**sub, STABLE_MARK: False}))
        return out

    todo = [c for s in initial_states(model) for c in canon(s)]
    assert todo, "no initial state satisfies the INVARs"
    seen = set(todo)
    edges: dict[State, list[State]] = {}
    while todo:
        s = todo.pop()
        d = dict(s)
        mark = d.pop(STABLE_MARK)
        if mark:
            nexts = successors(model, d, {stable: True}, forget)
        else:
            nexts = successors(model, d)
        succ = [c for x in nexts for c in canon(x)]
        edges[s] = succ
        for x in succ:
            if x not in seen:
                seen.add(x)
                todo.append(x)
        assert len(seen) < limit, "state space too large for the test interpreter"
    return seen, edges


def _next_support(model: SmvModel, e: Any, seen: set[str] | None = None) -> set[str]:
    """Return the variables whose next value ``e`` reads (through DEFINEs too)."""
    seen = set() if seen is None else seen
    out: set[str] = set()
    stack = [e]
    while stack:
        x = stack.pop()
        if not isinstance(x, tuple) or not x:
            continue
        if x[0] == "next":
            out.add(x[1])
        elif x[0] == "var" and x[1] in model.defines and x[1] not in seen:
            seen.add(x[1])
            stack.append(model.defines[x[1]])
        stack.extend(y for y in x if isinstance(y, tuple))
    return out


def explore_trans(
    model: SmvModel, limit: int = 50_000
) -> tuple[set[State], dict[State, list[State]]]:
    """Return the reachable states of a model whose transitions are TRANS constraints.

    Every variable has an init() and no next(); the successors of a state are all the
    valuations of the variables (their whole domains) that satisfy every TRANS, found by
    assigning the next values one variable at a time and checking each constraint as
    soon as every next value it reads is assigned.
    """
    assert not model.nexts and set(model.inits) == set(model.vars)
    names = list(model.vars)
    domains = {k: _domain(model.vars[k]) for k in names}
    ready: dict[int, list[Any]] = {}
    for c in model.trans:
        sup = _next_support(model, c)
        ready.setdefault(max((names.index(v) for v in sup), default=-1), []).append(c)
    init = {k: Evaluator(model, {}).eval(model.inits[k]) for k in names}
    for k in names:
        _check(k, model.vars[k], init[k])

    def nexts(cur: dict[str, Any]) -> list[dict[str, Any]]:
        out: list[dict[str, Any]] = []
        if not all(Evaluator(model, cur, nxt={}).eval(c) for c in ready.get(-1, [])):
            return out

        def go(i: int, nxt: dict[str, Any]) -> None:
            if i == len(names):
                out.append(dict(nxt))
                return
            for v in domains[names[i]]:
                nxt[names[i]] = v
                ev = Evaluator(model, cur, nxt=nxt)
                if all(ev.eval(c) for c in ready.get(i, [])):
                    go(i + 1, nxt)
                del nxt[names[i]]

        go(0, {})
        return out

    todo = [freeze(init)]
    seen = set(todo)
    edges: dict[State, list[State]] = {}
    while todo:
        s = todo.pop()
        succ = [freeze(x) for x in nexts(dict(s))]
        assert succ, f"the relation has no successor of {s}"
        edges[s] = succ
        for x in succ:
            if x not in seen:
                seen.add(x)
                todo.append(x)
        assert len(seen) < limit, "state space too large for the test interpreter"
    return seen, edges
