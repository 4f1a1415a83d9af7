"""Return the expression of a receptivity or action text, in the ASCII notation.

    a & !b | X12            inputs/internal variables, step variable of step 12
    X("step 3") & rise(a)   a quoted step name; ↑a
    n + 1 >= 2 | 1          integer terms and comparisons; 1 and 0 are true and false

``!`` binds tightest, then ``&``, then ``|``; comparisons and ``+ -`` inside them.
Names declared as integers (``int_vars``) are integer terms, others Boolean.
"""

from __future__ import annotations

import json
from functools import cache

from lark import Lark, Token, Tree, UnexpectedInput

from ..errors import ModelError
from .expr import (
    FALSE,
    TRUE,
    Add,
    Cmp,
    Expr,
    Falling,
    IntConst,
    IntExpr,
    IntVar,
    Not,
    Rising,
    StepVar,
    Sub,
    Var,
    conj,
    disj,
)

GRAMMAR = r"""
?start: or_
?or_: and_ | or_ "|" and_           -> or_
?and_: not_ | and_ "&" not_         -> and_
?not_: "!" not_                     -> not_
     | cmp
?cmp: sum | sum CMPOP sum           -> cmp
?sum: primary | sum SIGN primary    -> arith
?primary: INT                       -> int_
        | TRUE                      -> true
        | FALSE                     -> false
        | STEP                      -> step
        | "X" "(" STRING ")"        -> step_quoted
        | RISE "(" name ")"         -> rise
        | FALL "(" name ")"         -> fall
        | name
        | "(" or_ ")"
name: NAME | STRING

STEP.3: /X[0-9A-Za-z_]+/
RISE.3: /rise(?=\s*\()/
FALL.3: /fall(?=\s*\()/
TRUE.3: /TRUE(?![A-Za-z0-9_])/
FALSE.3: /FALSE(?![A-Za-z0-9_])/
NAME: /[A-Za-z_][A-Za-z0-9_]*/
STRING: /"(?:[^"\\]|\\.)*"/
INT: /[0-9]+/
SIGN: "+" | "-"
CMPOP: "<=" | ">=" | "!=" | "=" | "<" | ">"
%import common.WS
%ignore WS
"""


@cache
def _parser() -> Lark:
    """Return the parser, built on first use (keeps CLI start-up fast)."""
    return Lark(GRAMMAR, start="start", parser="lalr")


def _fail(text: str, column: int | None, message: str, where: str | None) -> ModelError:
    caret = f"\n    {text}\n    {' ' * ((column or 1) - 1)}^" if column else ""
    return ModelError(f"{message}{caret}", path=where, column=column)


def _col(node: object) -> int | None:
    """Return the column of a token (None for a subtree)."""
    col = getattr(node, "column", None)
    return col if isinstance(col, int) else None


def _name(tree: Tree) -> str:
    tok = tree.children[0]
    assert isinstance(tok, Token)
    return json.loads(str(tok)) if tok.type == "STRING" else str(tok)


def parse_expr(
    text: str,
    int_vars: frozenset[str] | set[str] = frozenset(),
    where: str | None = None,
    want: str = "bool",
) -> Expr | IntExpr:
    """Return the Boolean (``want="bool"``) or integer (``want="int"``) expression of ``text``."""
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        col = getattr(exc, "column", None)
        tok = getattr(exc, "token", None)
        if col in (None, -1) or (tok is not None and tok.type == "$END"):
            col = len(text) + 1
        raise _fail(text, int(col), f"cannot parse expression at column {col}", where) from None

    def boolean(t: Tree | Token) -> Expr:
        if isinstance(t, Tree):
            d = t.data
            if d == "or_":
                return disj(boolean(t.children[0]), boolean(t.children[1]))
            if d == "and_":
                return conj(boolean(t.children[0]), boolean(t.children[1]))
            if d == "not_":
                return Not(boolean(t.children[0]))
            if d == "cmp":
                left, op, right = t.children
                return Cmp(str(op), integer(left), integer(right))
            if d == "true":
                return TRUE
            if d == "false":
                return FALSE
            if d == "int_":
                v = str(t.children[0])
                if v in ("0", "1"):
                    return TRUE if v == "1" else FALSE
                raise _fail(text, _col(t.children[0]), f"{v} is not a Boolean (use 1 or 0)", where)
            if d == "step":
                return StepVar(str(t.children[0])[1:])
            if d == "step_quoted":
                return StepVar(json.loads(str(t.children[0])))
            if d == "rise":
                return Rising(_name(t.children[1]))  # type: ignore[arg-type]
            if d == "fall":
                return Falling(_name(t.children[1]))  # type: ignore[arg-type]
            if d == "name":
                n = _name(t)
                if n in int_vars:
                    raise _fail(
                        text, _col(t.children[0]), f"{n!r} is an integer; compare it", where
                    )
                return Var(n)
            if d == "arith":
                raise _fail(text, None, "an integer sum where a condition is expected", where)
        raise _fail(text, None, f"unexpected {t!r}", where)

    def integer(t: Tree | Token) -> IntExpr:
        if isinstance(t, Tree):
            d = t.data
            if d == "int_":
                return IntConst(int(str(t.children[0])))
            if d == "name":
                n = _name(t)
                if n not in int_vars:
                    raise _fail(
                        text, _col(t.children[0]), f"{n!r} is not an integer variable", where
                    )
                return IntVar(n)
            if d == "arith":
                left, sign, right = t.children
                return (Add if str(sign) == "+" else Sub)(integer(left), integer(right))
        raise _fail(text, None, "a condition where an integer is expected", where)

    return boolean(tree) if want == "bool" else integer(tree)
