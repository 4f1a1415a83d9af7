"""Return the CTL formula of a text in NuSMV notation, or raise a FormulaError at its column.

    AG !(active(ugv_to_handover) & active(uav_to_handover))
    AG (active(ugv_grab) -> AF done(ugv_drop))
    E[!ended(ugv) U done("x; y")]      # quoted ids may hold any character

Operators, loosest first: ``<->``, ``->`` (right-associative), ``|``, ``&``,
then the unary ``!``, ``AG AF AX EG EF EX`` and ``A[p U q]``, ``E[p U q]``.

The parser builds the formula while it parses (LALR callbacks, no parse tree,
no recursion), keeps a chain ``a & b & ... & z`` (or ``|``) balanced so that
its depth grows with the logarithm of its length, and refuses a formula nested
deeper than ``limits.MAX_NESTING``: every later walk of the formula recurses.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cache
from typing import cast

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
from ..limits import MAX_NESTING
from . import syntax as s

GRAMMAR = r"""
?start: iff
?iff: implies | iff IFF implies              -> iff
?implies: or_ | or_ IMPLIES implies          -> implies
?or_: and_ | or_ OR and_                     -> or_
?and_: unary | and_ AND unary                -> and_
?unary: NOT unary                            -> not_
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
NOT: "!"
AND: "&"
OR: "|"
IMPLIES: "->"
IFF: "<->"
CMPOP: "<=" | ">=" | "!=" | "=" | "<" | ">"
NAME: /[A-Za-z_][A-Za-z0-9_.]*/ | /[0-9][A-Za-z0-9_.]*/
ARG: /[^\s()"]+/
STRING: /"(?:[^"\\]|\\.)*"/
SIGNED_INT: /-?[0-9]+/

%import common.WS
%ignore WS
"""

_TEMPORAL: dict[str, type[s.AG | s.AF | s.AX | s.EG | s.EF | s.EX]] = {
    "AG": s.AG,
    "AF": s.AF,
    "AX": s.AX,
    "EG": s.EG,
    "EF": s.EF,
    "EX": s.EX,
}


class _Refused(Exception):
    """A formula the parser refuses, at a token (turned into a located FormulaError)."""

    def __init__(self, message: str, token: Token) -> None:
        super().__init__(message)
        self.message = message
        self.token = token


@dataclass(frozen=True)
class _Node:
    """A finished subformula and its depth (a leaf has depth 1)."""

    formula: s.Formula
    depth: int


@dataclass
class _Chain:
    """The operands of a chain of one associative operator, balanced when it is used."""

    op: type[s.And | s.Or]
    token: Token  # the first operator, where a refusal points
    items: list[_Node] = field(default_factory=list)


def _balanced(op: type[s.And | s.Or], items: list[_Node]) -> _Node:
    """Return the balanced tree of ``items`` (left half the larger: ``a & b & c`` is left-deep)."""
    if len(items) == 1:
        return items[0]
    half = (len(items) + 1) // 2
    left, right = _balanced(op, items[:half]), _balanced(op, items[half:])
    return _Node(op(left.formula, right.formula), 1 + max(left.depth, right.depth))


def balanced(op: type[s.And | s.Or], leaves: list[s.Formula]) -> s.Formula:
    """Return the tree the parser builds for the chain ``leaves[0] op leaves[1] op ...`` of atoms."""
    return _balanced(op, [_Node(f, 1) for f in leaves]).formula


def _node(x: _Node | _Chain) -> _Node:
    if isinstance(x, _Node):
        return x
    node = _balanced(x.op, x.items)
    if node.depth > MAX_NESTING:
        raise _Refused(f"formula nested deeper than {MAX_NESTING}", x.token)
    return node


def _op(token: Token, formula: s.Formula, *args: _Node | _Chain) -> _Node:
    depth = 1 + max((_node(a).depth for a in args), default=0)
    if depth > MAX_NESTING:
        raise _Refused(f"formula nested deeper than {MAX_NESTING}", token)
    return _Node(formula, depth)


def _chain(op: type[s.And | s.Or], a: _Node | _Chain, token: Token, b: _Node | _Chain) -> _Chain:
    """Return the chain ``a op b``; a chain of the same operator is extended, not nested."""
    chain = a if isinstance(a, _Chain) and a.op is op else _Chain(op, token, [_node(a)])
    if isinstance(b, _Chain) and b.op is op:
        chain.items.extend(b.items)
    else:
        chain.items.append(_node(b))
    return chain


Part = _Node | _Chain
CARET_WINDOW = 72  # characters of a long formula shown around an error


class _Build(Transformer):  # type: ignore[type-arg]
    """The LALR callbacks: each reduction builds its node from finished children."""

    @v_args(inline=True)
    def true(self, tok: Token) -> Part:
        return _Node(s.Bool(True), 1)

    @v_args(inline=True)
    def false(self, tok: Token) -> Part:
        return _Node(s.Bool(False), 1)

    @v_args(inline=True)
    def name(self, tok: Token) -> Part:
        return _Node(s.Name(str(tok)), 1)

    @v_args(inline=True)
    def arg(self, tok: Token) -> str:
        if tok.type != "STRING":
            return str(tok)
        try:
            value = json.loads(str(tok))
        except json.JSONDecodeError as exc:
            raise _Refused(f"bad string {str(tok)!r}: {exc.msg}", tok) from None
        assert isinstance(value, str)
        return value

    @v_args(inline=True)
    def call(self, func: Token, arg: str) -> Part:
        return _Node(s.Call(str(func), arg), 1)

    @v_args(inline=True)
    def compare(self, name: Token, op: Token, value: Token) -> Part:
        try:
            number = int(value)
        except ValueError:  # more digits than Python converts
            raise _Refused(f"number too long ({len(value)} digits)", value) from None
        return _Node(s.Compare(str(name), str(op), number), 1)

    @v_args(inline=True)
    def not_(self, tok: Token, a: Part) -> Part:
        return _op(tok, s.Not(_node(a).formula), a)

    @v_args(inline=True)
    def and_(self, a: Part, tok: Token, b: Part) -> Part:
        return _chain(s.And, a, tok, b)

    @v_args(inline=True)
    def or_(self, a: Part, tok: Token, b: Part) -> Part:
        return _chain(s.Or, a, tok, b)

    @v_args(inline=True)
    def implies(self, a: Part, tok: Token, b: Part) -> Part:
        return _op(tok, s.Implies(_node(a).formula, _node(b).formula), a, b)

    @v_args(inline=True)
    def iff(self, a: Part, tok: Token, b: Part) -> Part:
        return _op(tok, s.Iff(_node(a).formula, _node(b).formula), a, b)

    @v_args(inline=True)
    def temporal(self, op: Token, a: Part) -> Part:
        return _op(op, _TEMPORAL[str(op)](_node(a).formula), a)

    @v_args(inline=True)
    def au(self, tok: Token, p: Part, _u: Token, q: Part) -> Part:
        return _op(tok, s.AU(_node(p).formula, _node(q).formula), p, q)

    @v_args(inline=True)
    def eu(self, tok: Token, p: Part, _u: Token, q: Part) -> Part:
        return _op(tok, s.EU(_node(p).formula, _node(q).formula), p, q)


_OPTIONS = {"start": "start", "parser": "lalr", "lexer": "contextual"}


@cache
def _parser() -> Lark:
    """Return the parser, made on first use (keeps CLI start-up fast).

    Lark's analysis of GRAMMAR (its LALR tables) takes some 35 ms in a fresh process, on
    every command that reads a formula: the analysis is stored in ``ctl._lalr`` and loaded
    (2 ms) when its key says it is that of this GRAMMAR, these options and this version of
    lark; else, or if it does not load, the parser is built from GRAMMAR as before.
    """
    from . import _lalr

    if _lalr.KEY == table_key():
        try:
            return Lark._load_from_dict(_lalr.DATA, _lalr.MEMO, transformer=_Build())
        except Exception:  # noqa: BLE001  # a table lark no longer reads: built below
            pass
    return _built()


def _built() -> Lark:
    """Return the parser built from GRAMMAR (lark analyses it)."""
    return Lark(GRAMMAR, **_OPTIONS, transformer=_Build())  # type: ignore[arg-type]


def table_key() -> str:
    """Return the key of the stored analysis: a digest of GRAMMAR, the options and lark's version."""
    import hashlib

    from lark import __version__ as lark_version

    text = json.dumps([GRAMMAR, _OPTIONS, lark_version], sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def table_source() -> str:
    """Return the text of ``ctl/_lalr.py`` for this GRAMMAR and lark (to store it again:
    ``python -c "from grafcet2smv.ctl.parser import table_source as t;
    open('grafcet2smv/ctl/_lalr.py', 'w').write(t())"``)."""
    import pprint

    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    data, memo = Lark(GRAMMAR, **_OPTIONS).memo_serialize([TerminalDef, Rule])  # type: ignore[arg-type]
    return (
        '"""The CTL parser\'s LALR analysis as lark stores it (``parser._parser`` loads it when\n'
        "KEY is ``parser.table_key()``; written by ``parser.table_source``, checked by a test).\n"
        '"""\n\n'
        "# fmt: off\n"
        f"KEY = {table_key()!r}\n\n"
        f"DATA = {pprint.pformat(data, width=100, sort_dicts=True)}\n\n"
        f"MEMO = {pprint.pformat(memo, width=100, sort_dicts=True)}\n"
    )


def _caret(text: str, line: int, col: int) -> str:
    """Return the line of ``text`` at ``line`` with a caret under ``col`` (a window of a long line)."""
    shown = text.split("\n")[line - 1]
    start = max(0, col - 1 - CARET_WINDOW // 2)
    if len(shown) > CARET_WINDOW:
        shown = shown[start : start + CARET_WINDOW]
    else:
        start = 0
    return f"\n    {shown}\n    {' ' * (col - 1 - start)}^"


def parse_ctl(text: str, source: str | None = None) -> s.Formula:
    """Return the formula of ``text``; a FormulaError names the column on a syntax error."""
    try:
        return _node(cast(Part, _parser().parse(text))).formula
    except _Refused as exc:
        line, col = exc.token.line or 1, exc.token.column or 1
        at = f"line {line}, column {col}" if "\n" in text else f"column {col}"
        raise FormulaError(
            f"{exc.message} at {at}{_caret(text, line, col)}", source=source, column=col
        ) from None
    except UnexpectedInput as exc:
        raise _syntax_error(text, exc, source) from None


def _syntax_error(text: str, exc: UnexpectedInput, source: str | None) -> FormulaError:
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
        what = (
            f"unexpected {str(tok)!r}"
            if tok is not None and str(tok)
            else "unexpected end of formula"
        )
    caret = (
        _caret(text, 1, int(col))
        if "\n" not in text
        else f"\n    {text}\n    {' ' * (int(col) - 1)}^"
    )
    return FormulaError(f"{what} at column {col}{caret}", source=source, column=int(col))
