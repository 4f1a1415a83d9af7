"""Return the builtins a rule may call: W3C swrlb comparisons and arithmetic, and geometry.

W3C SWRL (Horrocks et al., 2004, §8) argument order: for a function builtin the
first argument is the result — ``swrlb:multiply(?n, 0.5, ?s)`` holds iff
``?n = 0.5 * ?s``; when ``?n`` is unbound the engine binds it. Comparisons test
bound arguments only. The geometric builtins ``iswithin(?p, ?a)`` (the geometry
of ``?p`` lies inside that of ``?a``) and ``distance(?d, ?x, ?y)`` read shapely
geometries of individuals (prepared where they are polygons).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from .syntax import Value

SWRLB = "http://www.w3.org/2003/11/swrlb#"


class BuiltinError(ValueError):
    """A builtin applied to arguments it does not accept (reported, never fatal)."""


@dataclass(frozen=True)
class Builtin:
    """A builtin: its arity range, whether the first argument is a result, its function.

    For a function builtin ``fn`` maps the other arguments to the result; for a
    test ``fn`` maps all arguments to a Boolean. A geometric builtin receives
    geometries for its individual arguments.
    """

    name: str
    min_args: int
    max_args: int
    fn: Callable[..., Any]
    function: bool = False
    geometric: bool = False


def _num(v: Value) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise BuiltinError(f"expected a number, got {v!r}")
    return float(v)


def _str(v: Value) -> str:
    if not isinstance(v, str):
        raise BuiltinError(f"expected a string, got {v!r}")
    return v


def _cmp(op: Callable[[Any, Any], bool]) -> Callable[[Sequence[Value]], bool]:
    def test(args: Sequence[Value]) -> bool:
        a, b = args
        if isinstance(a, str) and isinstance(b, str):
            return op(a, b)
        return op(_num(a), _num(b))

    return test


def _equal(args: Sequence[Value]) -> bool:
    a, b = args
    if isinstance(a, str) or isinstance(b, str) or isinstance(a, bool) or isinstance(b, bool):
        return a == b and type(a) is type(b)
    return _num(a) == _num(b)


def _divide(args: Sequence[Value]) -> float:
    a, b = _num(args[0]), _num(args[1])
    if b == 0:
        raise BuiltinError("division by zero")
    return a / b


def _mod(args: Sequence[Value]) -> float:
    a, b = _num(args[0]), _num(args[1])
    if b == 0:
        raise BuiltinError("modulo by zero")
    return math.fmod(a, b)


def _int_divide(args: Sequence[Value]) -> float:
    a, b = _num(args[0]), _num(args[1])
    if b == 0:
        raise BuiltinError("division by zero")
    return float(math.trunc(a / b))


def _product(args: Sequence[Value]) -> float:
    out = 1.0
    for a in args:
        out *= _num(a)
    return out


def _unary(f: Callable[[float], float]) -> Callable[[Sequence[Value]], float]:
    return lambda args: float(f(_num(args[0])))


def _boolean_not(args: Sequence[Value]) -> bool:
    if not isinstance(args[0], bool):
        raise BuiltinError(f"expected a Boolean, got {args[0]!r}")
    return not args[0]


def _iswithin(geoms: Sequence[Any]) -> bool:
    inner, outer = geoms
    return bool(outer.contains(inner))


def _distance(geoms: Sequence[Any]) -> float:
    a, b = (getattr(g, "context", g) for g in geoms)  # a prepared geometry has no distance()
    return float(a.distance(b))


def builtin_table() -> dict[str, Builtin]:
    """Return every implemented builtin by its local name (``multiply`` for ``swrlb:multiply``)."""
    many = 16
    table = [
        Builtin("equal", 2, 2, _equal),
        Builtin("notEqual", 2, 2, lambda a: not _equal(a)),
        Builtin("lessThan", 2, 2, _cmp(lambda a, b: a < b)),
        Builtin("lessThanOrEqual", 2, 2, _cmp(lambda a, b: a <= b)),
        Builtin("greaterThan", 2, 2, _cmp(lambda a, b: a > b)),
        Builtin("greaterThanOrEqual", 2, 2, _cmp(lambda a, b: a >= b)),
        Builtin("add", 2, many, lambda a: sum(_num(x) for x in a), function=True),
        Builtin("subtract", 3, 3, lambda a: _num(a[0]) - _num(a[1]), function=True),
        Builtin("multiply", 2, many, _product, function=True),
        Builtin("divide", 3, 3, _divide, function=True),
        Builtin("integerDivide", 3, 3, _int_divide, function=True),
        Builtin("mod", 3, 3, _mod, function=True),
        Builtin("pow", 3, 3, lambda a: _num(a[0]) ** _num(a[1]), function=True),
        Builtin("unaryPlus", 2, 2, _unary(lambda x: x), function=True),
        Builtin("unaryMinus", 2, 2, _unary(lambda x: -x), function=True),
        Builtin("abs", 2, 2, _unary(abs), function=True),
        Builtin("ceiling", 2, 2, _unary(math.ceil), function=True),
        Builtin("floor", 2, 2, _unary(math.floor), function=True),
        Builtin("round", 2, 2, _unary(lambda x: math.floor(x + 0.5)), function=True),
        Builtin("booleanNot", 2, 2, _boolean_not, function=True),
        Builtin("stringConcat", 1, many, lambda a: "".join(_str(x) for x in a), function=True),
        Builtin("stringLength", 2, 2, lambda a: float(len(_str(a[0]))), function=True),
        Builtin("contains", 2, 2, lambda a: _str(a[1]) in _str(a[0])),
        Builtin("startsWith", 2, 2, lambda a: _str(a[0]).startswith(_str(a[1]))),
        Builtin("endsWith", 2, 2, lambda a: _str(a[0]).endswith(_str(a[1]))),
        Builtin("iswithin", 2, 2, _iswithin, geometric=True),
        Builtin("distance", 3, 3, _distance, function=True, geometric=True),
    ]
    return {b.name: b for b in table}


def local_name(name: str) -> str:
    """Return ``multiply`` for ``swrlb:multiply`` (and a bare name unchanged)."""
    return name.split(":", 1)[1] if ":" in name else name
