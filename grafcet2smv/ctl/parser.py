"""Return the CTL formula of a text in NuSMV notation, or raise a FormulaError at its column.

    AG !(active(ugv_to_handover) & active(uav_to_handover))
    AG (active(ugv_grab) -> AF done(ugv_drop))
    E[!ended(ugv) U done("x; y")]      # quoted ids may hold any character

Operators, loosest first: ``<->``, ``->`` (right-associative), ``|``, ``&``,
then the unary ``!``, ``AG AF AX EG EF EX`` and ``A[p U q]``, ``E[p U q]``.
"""

from __future__ import annotations

import json
from functools import cache

from lark import (
    Lark,
    Token,
    Transformer,
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    v_args,
)

from ..errors import FormulaError
from . import syntax as s

GRAMMAR = r"""
?start: iff
?iff: implies | iff "<->" implies            -> iff
?implies: or_ | or_ "->" implies             -> implies
?or_: and_ | or_ "|" and_                    -> or_
?and_: unary | and_ "&" unary                -> and_
?unary: "!" unary                            -> not_
      | TEMPORAL unary                       -> temporal
      | A_BRACKET iff U iff "]"              -> au
      | E_BRACKET iff U iff "]"              -> eu
      | "(" iff ")"
      | atom
?atom: TRUE                                  -> true
     | FALSE                                 -> false
     | NAME "(" arg ")"                      -> call
     | NAME CMPOP SIGNED_INT                 -> compare
     | NAME                                  -> name
arg: ARG | STRING

TEMPORAL.3: /(AG|AF|AX|EG|EF|EX)(?![A-Za-z0-9_.])/
A_BRACKET.3: /A\s*\[/
E_BRACKET.3: /E\s*\[/
U.3: /U(?![A-Za-z0-9_.])/
TRUE.3: /TRUE(?![A-Za-z0-9_.])/
FALSE.3: /FALSE(?![A-Za-z0-9_.])/
CMPOP: "<=" | ">=" | "!=" | "=" | "<" | ">"
NAME: /[A-Za-z_][A-Za-z0-9_.]*/ | /[0-9][A-Za-z0-9_.]*/
ARG: /[^\s()"]+/
STRING: /"(?:[^"\\]|\\.)*"/
SIGNED_INT: /-?[0-9]+/

%import common.WS
%ignore WS
"""


@cache
def _parser() -> Lark:
    """Return the parser, built on first use (keeps CLI start-up fast)."""
    return Lark(GRAMMAR, start="start", parser="lalr", lexer="contextual")


class _Build(Transformer):
    def true(self, _: list[Token]) -> s.Formula:
        return s.Bool(True)

    def false(self, _: list[Token]) -> s.Formula:
        return s.Bool(False)

    @v_args(inline=True)
    def name(self, tok: Token) -> s.Formula:
        return s.Name(str(tok))

    @v_args(inline=True)
    def arg(self, tok: Token) -> str:
        return json.loads(str(tok)) if tok.type == "STRING" else str(tok)

    @v_args(inline=True)
    def call(self, func: Token, arg: str) -> s.Formula:
        return s.Call(str(func), arg)

    @v_args(inline=True)
    def compare(self, name: Token, op: Token, value: Token) -> s.Formula:
        return s.Compare(str(name), str(op), int(value))

    @v_args(inline=True)
    def not_(self, a: s.Formula) -> s.Formula:
        return s.Not(a)

    @v_args(inline=True)
    def and_(self, a: s.Formula, b: s.Formula) -> s.Formula:
        return s.And(a, b)

    @v_args(inline=True)
    def or_(self, a: s.Formula, b: s.Formula) -> s.Formula:
        return s.Or(a, b)

    @v_args(inline=True)
    def implies(self, a: s.Formula, b: s.Formula) -> s.Formula:
        return s.Implies(a, b)

    @v_args(inline=True)
    def iff(self, a: s.Formula, b: s.Formula) -> s.Formula:
        return s.Iff(a, b)

    @v_args(inline=True)
    def temporal(self, op: Token, a: s.Formula) -> s.Formula:
        ops: dict[str, type[s.AG | s.AF | s.AX | s.EG | s.EF | s.EX]] = {
            "AG": s.AG,
            "AF": s.AF,
            "AX": s.AX,
            "EG": s.EG,
            "EF": s.EF,
            "EX": s.EX,
        }
        return ops[str(op)](a)

    @v_args(inline=True)
    def au(self, _a: Token, p: s.Formula, _u: Token, q: s.Formula) -> s.Formula:
        return s.AU(p, q)

    @v_args(inline=True)
    def eu(self, _e: Token, p: s.Formula, _u: Token, q: s.Formula) -> s.Formula:
        return s.EU(p, q)


def parse_ctl(text: str, source: str | None = None) -> s.Formula:
    """Return the formula of ``text``; a FormulaError names the column on a syntax error."""
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        col = getattr(exc, "column", None)
        tok = getattr(exc, "token", None)
        if (
            isinstance(exc, UnexpectedEOF)
            or col in (None, -1)
            or (tok is not None and tok.type == "$END")
        ):
            col = len(text) + 1
            what = "unexpected end of formula"
        elif isinstance(exc, UnexpectedCharacters):
            pos = exc.pos_in_stream if exc.pos_in_stream is not None else int(col) - 1
            what = f"unexpected character {text[pos]!r}"
        else:
            tok = getattr(exc, "token", None)
            what = (
                f"unexpected {str(tok)!r}"
                if tok is not None and str(tok)
                else "unexpected end of formula"
            )
        caret = f"\n    {text}\n    {' ' * (int(col) - 1)}^"
        raise FormulaError(
            f"{what} at column {col}{caret}", source=source, column=int(col)
        ) from None
    formula: s.Formula = _Build().transform(tree)
    return formula
