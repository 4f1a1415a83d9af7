"""Return a pattern template as literal text and holes, to instantiate it without Jinja and lark.

A library pattern is instantiated once per binding: a plan of 100,000 commands
gives some 35,000 instances, and rendering each title and formula through Jinja,
then parsing each formula with lark, was most of ``verify``'s time. Most
templates are plain: literal text and ``{{ name }}`` or ``{{ name | filter }}``
outputs. For those (and only those) a ``Shape`` concatenates the same strings
Jinja would yield (``str`` of the value, or of the same filter function), and a
``FormulaShape`` parses the formula once, with a placeholder id in every atom
hole, then substitutes the binding's ids into that tree.

Why the substituted tree is the tree lark would build for the real text: a hole
filter writes one atom ``func(ARG)``, where ARG is the id as a plain name or a
JSON string (``instantiate.quote``). The skeleton is accepted only if each
placeholder comes back as exactly ``Call(func, placeholder)``, once, and the
literal text holds no quote, backslash or placeholder. Then the real text lexes
into the same tokens but for that ARG (or a STRING holding the id: it cannot
run past the atom's closing quote), which both reduce to ``arg``, so the parser
takes the same steps. Anything else — other nodes, values that are not strings,
a name missing from the context, a formula error — goes the straightforward
way (Jinja, lark), which also words every error as before.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from operator import itemgetter
from typing import Any, cast

from jinja2 import nodes
from jinja2.sandbox import SandboxedEnvironment

from ..ctl import syntax as s
from ..ctl.parser import balanced, parse_ctl
from ..errors import FormulaError
from ..limits import MAX_NESTING

ATOM_FILTERS = {
    "active": "active",
    "done": "done",
    "ended": "ended",
    "waiting": "waiting",
    "cond": "var",
}
"""Template filter -> the atom function it writes, ``func(id)``."""

JOINS: dict[str, type[s.And | s.Or]] = {"conj": s.And, "disj": s.Or}
"""Template filter joining a list of formulas -> its operator."""

_PLACEHOLDER = "__g2s_hole_"


@dataclass(frozen=True, slots=True)
class Hole:
    """One output of a template: a context variable, raw or through one filter."""

    name: str
    filter: str | None = None  # None: the value itself
    separator: str | None = None  # the argument of ``join``
    mapped: str | None = None  # ``xs | map('ended') | conj``: the atom filter mapped


Part = str | Hole


def _const_args(node: nodes.Filter) -> list[str] | None:
    """Return the arguments of a filter when they are all constant strings (and positional)."""
    if node.kwargs or node.dyn_args is not None or node.dyn_kwargs is not None:
        return None
    if not all(isinstance(a, nodes.Const) and type(a.value) is str for a in node.args):
        return None
    return [a.value for a in node.args if isinstance(a, nodes.Const)]


def _hole(node: nodes.Node) -> Hole | None:
    if isinstance(node, nodes.Name) and node.ctx == "load":
        return Hole(node.name)
    if not isinstance(node, nodes.Filter):
        return None
    if _const_args(node) is None:
        return None
    inner = node.node
    if node.name in JOINS and not node.args and isinstance(inner, nodes.Filter):
        mapped = _const_args(inner)
        if (
            inner.name == "map"
            and isinstance(inner.node, nodes.Name)
            and mapped is not None
            and len(mapped) == 1
            and mapped[0] in ATOM_FILTERS
        ):
            return Hole(inner.node.name, node.name, mapped=mapped[0])
        return None
    if not isinstance(node.node, nodes.Name):
        return None
    if node.name == "join":
        if len(node.args) == 1 and isinstance(node.args[0], nodes.Const):
            sep = node.args[0].value
            if type(sep) is str:
                return Hole(node.node.name, "join", sep)
        return None
    if (node.name in ATOM_FILTERS or node.name == "q") and not node.args:
        return Hole(node.node.name, node.name)
    return None


@dataclass(frozen=True, slots=True)
class Shape:
    """A template as literal text and holes, with the filter functions it calls."""

    parts: tuple[Part, ...]
    filters: Mapping[str, Callable[..., object]]
    steps: tuple[Step, ...] = field(init=False, repr=False, compare=False)
    # ``render`` as one function made for these steps (``_compiled``), which instantiation
    # calls once per binding
    fill: Callable[[Mapping[str, object]], str | None] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        steps = _steps(self.parts, self.filters)  # made once
        object.__setattr__(self, "steps", steps)
        object.__setattr__(self, "fill", _compiled(steps))

    @classmethod
    def of(cls, env: SandboxedEnvironment, template: str) -> Shape | None:
        """Return the shape of ``template``, or None when it is more than text and outputs."""
        try:
            tree = env.parse(template)
        except Exception:  # the straightforward way reports it  # noqa: BLE001
            return None
        parts: list[Part] = []
        for node in tree.body:
            if not isinstance(node, nodes.Output):
                return None
            for child in node.nodes:
                if isinstance(child, nodes.TemplateData):
                    parts.append(child.data)
                    continue
                hole = _hole(child)
                if hole is None:
                    return None
                parts.append(hole)
        used = {
            f
            for p in parts
            if isinstance(p, Hole)
            for f in (p.filter, p.mapped)
            if f is not None and f != "join"
        }
        return cls(tuple(parts), {f: env.filters[f] for f in used})

    def render(self, ctx: Mapping[str, object]) -> str | None:
        """Return what Jinja renders for ``ctx`` (before squashing), or None to let Jinja do it."""
        out: list[str] = []
        add = out.append
        for kind, name, arg in self.steps:
            if kind == _TEXT:
                add(name)
                continue
            value = ctx.get(name)
            if kind == _RAW:
                if type(value) is not str:
                    return None  # missing (StrictUndefined raises), or not a plain string
                add(value)
            elif kind == _FILTER:
                if type(value) is not str:
                    return None
                add(str(arg(value)))
            elif not _strings(value):
                return None
            elif kind == _JOIN:
                add(arg.join(value))  # type: ignore[arg-type]  # a list of str (no cast() call)
            else:  # _MAPPED
                each, join = arg
                add(str(join([each(v) for v in value])))  # type: ignore[attr-defined]
        return "".join(out)


_TEXT, _RAW, _FILTER, _JOIN, _MAPPED = range(5)
Step = tuple[int, str, Any]  # (kind, the text or the hole's name, the filter it applies)


def _compiled(steps: tuple[Step, ...]) -> Callable[[Mapping[str, object]], str | None]:
    """Return ``Shape.render`` for ``steps`` as one function: the same checks of each hole's
    value, in the same order, and the same strings joined (tested against ``render``).

    The source is made from step numbers only: each literal text, name and filter reaches
    the function as a value of its globals (``t0``, ``n0``, ``f0`` ...), never as code.
    """
    env: dict[str, object] = {"_strings": _strings}
    body: list[str] = []
    pieces: list[str] = []
    for k, (kind, name, arg) in enumerate(steps):
        if kind == _TEXT:
            env[f"t{k}"] = name
            pieces.append(f"t{k}")
            continue
        env[f"n{k}"] = name
        body.append(f"    v{k} = get(n{k})")
        if kind in (_RAW, _FILTER):
            body.append(f"    if type(v{k}) is not str:\n        return None")
            if kind == _RAW:
                pieces.append(f"v{k}")
            else:
                env[f"f{k}"] = arg
                body.append(f"    v{k} = str(f{k}(v{k}))")
                pieces.append(f"v{k}")
            continue
        body.append(f"    if not _strings(v{k}):\n        return None")
        if kind == _JOIN:
            env[f"f{k}"] = arg
            body.append(f"    v{k} = f{k}.join(v{k})")
        else:  # _MAPPED
            env[f"e{k}"], env[f"f{k}"] = arg
            body.append(f"    v{k} = str(f{k}([e{k}(v) for v in v{k}]))")
        pieces.append(f"v{k}")
    joined = f"''.join(({', '.join(pieces)},))" if pieces else "''"
    src = "def fill(ctx):\n    get = ctx.get\n" + "\n".join(body) + f"\n    return {joined}\n"
    exec(src, env)  # noqa: S102  # made above from step numbers only
    return cast(Callable[[Mapping[str, object]], str | None], env["fill"])


def _steps(
    parts: tuple[Part, ...], filters: Mapping[str, Callable[..., object]]
) -> tuple[Step, ...]:
    """Return the parts of a shape as the steps ``Shape.render`` takes."""
    out: list[Step] = []
    for p in parts:
        if isinstance(p, str):
            out.append((_TEXT, p, None))
        elif p.filter == "join":
            out.append((_JOIN, p.name, p.separator))
        elif p.mapped is not None:
            out.append((_MAPPED, p.name, (filters[p.mapped], filters[p.filter or ""])))
        elif p.filter is None:
            out.append((_RAW, p.name, None))
        else:
            out.append((_FILTER, p.name, filters[p.filter]))
    return tuple(out)


@dataclass(frozen=True, slots=True)
class FormulaShape:
    """A formula template parsed once, with a placeholder id in each atom hole.

    A list hole (``xs | map('ended') | conj``) has one placeholder atom too; it
    becomes the tree the parser builds for the chain of its atoms (a chain is one
    balanced tree whatever its parentheses), so the placeholder may not be an
    operand of ``&`` or ``|`` (a chain would absorb it), and lists of fewer than
    two go the straightforward way (no parentheses: ``TRUE`` or the atom alone).
    """

    shape: Shape
    skeleton: s.Formula
    holes: tuple[Hole, ...]  # hole k (placeholder k)
    funcs: tuple[str, ...]  # the atom function of hole k
    numbers: dict[str, int]  # placeholder id -> its hole number
    lists: bool  # some hole is a list (its chain may be deeper than the parser allows)
    build: Callable[[list[s.Formula]], s.Formula] = field(repr=False, compare=False, default=None)  # type: ignore[assignment]
    # ``parsed`` as one function (``_compiled_parsed``), when no hole is a list
    fast: Callable[[Mapping[str, object]], s.Formula | None] | None = field(
        repr=False, compare=False, default=None
    )

    def __post_init__(self) -> None:
        # _substitute(skeleton, ., numbers), its dispatch on the node types made once
        object.__setattr__(self, "build", _builder(self.skeleton, self.numbers))
        if not self.lists and _depth(self.skeleton) <= _COMPILED_DEPTH:
            fast = _compiled_parsed(self.skeleton, self.numbers, self.holes, self.funcs)
            object.__setattr__(self, "fast", fast)

    @classmethod
    def of(cls, shape: Shape | None, squash: Callable[[str], str]) -> FormulaShape | None:
        """Return the parsed skeleton of a formula shape, or None when substitution is not exact."""
        if shape is None:
            return None
        literal = "".join(p for p in shape.parts if isinstance(p, str))
        if '"' in literal or "\\" in literal or _PLACEHOLDER in literal:
            return None
        text: list[str] = []
        holes: list[Hole] = []
        funcs: list[str] = []
        for p in shape.parts:
            if isinstance(p, str):
                text.append(p)
                continue
            atom = p.mapped if p.mapped is not None else p.filter
            if atom not in ATOM_FILTERS:
                return None  # a raw id could be any tokens
            funcs.append(ATOM_FILTERS[atom])
            text.append(f"{funcs[-1]}({_placeholder(len(holes))})")
            holes.append(p)
        try:
            skeleton = parse_ctl(squash("".join(text)))
        except FormulaError:
            return None
        seen = [0] * len(holes)
        for f, parent in _with_parents(skeleton):
            for word in _words(f):
                if _PLACEHOLDER not in word:
                    continue
                k = _hole_number(word, len(holes))
                if k is None or not isinstance(f, s.Call) or f.arg != word or f.func != funcs[k]:
                    return None
                if holes[k].mapped is not None and isinstance(parent, s.And | s.Or):
                    return None
                seen[k] += 1
        if any(n != 1 for n in seen):
            return None
        numbers = {_placeholder(k): k for k in range(len(holes))}
        lists = any(h.mapped is not None for h in holes)
        return cls(shape, skeleton, tuple(holes), tuple(funcs), numbers, lists)

    def parsed(self, ctx: Mapping[str, object]) -> s.Formula | None:
        """Return the formula the real text parses to (the skeleton with the binding's ids)."""
        if self.fast is not None:
            return self.fast(ctx)
        return self.substituted(ctx)

    def substituted(self, ctx: Mapping[str, object]) -> s.Formula | None:
        """Return ``parsed(ctx)`` made by ``build`` (what ``fast`` is tested against)."""
        repl: list[s.Formula] = []
        for hole, func in zip(self.holes, self.funcs, strict=True):
            value = ctx.get(hole.name)
            if hole.mapped is None:
                if type(value) is not str:
                    return None
                repl.append(s.Call(func, value))
                continue
            if not _strings(value) or len(cast(list[str], value)) < 2:
                return None
            assert isinstance(value, list)
            repl.append(balanced(JOINS[hole.filter or ""], [s.Call(func, v) for v in value]))
        out = self.build(repl)
        if self.lists and _depth(out) > MAX_NESTING:
            return None  # the parser refuses it, in its words
        return out


_COMPILED_DEPTH = 40  # deeper skeletons keep ``build`` (a nested expression per level)


def _compiled_parsed(
    skeleton: s.Formula,
    numbers: dict[str, int],
    holes: tuple[Hole, ...],
    funcs: tuple[str, ...],
) -> Callable[[Mapping[str, object]], s.Formula | None]:
    """Return ``FormulaShape.substituted`` for a shape without list holes as one function: each
    hole's value must be a string (checked in hole order), then the skeleton is made again with
    ``Call(func, value)`` at each placeholder and the skeleton's other leaves themselves (tested
    against ``substituted``). The source names values only (``h0``, ``f0``, ``c3`` ...)."""
    env: dict[str, object] = {"Call": s.Call}
    lines = ["def parsed(ctx):", "    get = ctx.get"]
    for k, hole in enumerate(holes):
        env[f"h{k}"], env[f"f{k}"] = hole.name, funcs[k]
        lines.append(f"    v{k} = get(h{k})")
        lines.append(f"    if type(v{k}) is not str:\n        return None")

    def expr(f: s.Formula) -> str:
        if isinstance(f, s.Call) and f.arg in numbers:
            return f"Call(f{numbers[f.arg]}, v{numbers[f.arg]})"
        name = f"c{len(env)}"
        if isinstance(f, s.UNARY):
            env[name] = type(f)
            return f"{name}({expr(f.arg)})"
        if isinstance(f, s.BINARY):
            env[name] = type(f)
            return f"{name}({expr(f.left)}, {expr(f.right)})"
        env[name] = f  # a leaf of the skeleton, as build keeps it
        return name

    lines.append(f"    return {expr(skeleton)}")
    exec("\n".join(lines) + "\n", env)  # noqa: S102  # made above from numbers only
    return cast(Callable[[Mapping[str, object]], s.Formula | None], env["parsed"])


def _strings(value: object) -> bool:
    """Return True if ``value`` is a list of strings (exactly: no subclass)."""
    if type(value) is not list:
        return False
    for v in value:
        if type(v) is not str:
            return False
    return True


def _with_parents(f: s.Formula) -> Iterator[tuple[s.Formula, s.Formula | None]]:
    stack: list[tuple[s.Formula, s.Formula | None]] = [(f, None)]
    while stack:
        x, parent = stack.pop()
        yield x, parent
        stack.extend((c, x) for c in s.children(x))


def _depth(f: s.Formula) -> int:
    """Return the nesting depth of ``f`` as the parser counts it (a leaf is 1)."""
    return 1 + max((_depth(c) for c in s.children(f)), default=0)


def _words(f: s.Formula) -> tuple[str, ...]:
    """Return the strings a leaf carries (where a placeholder could hide)."""
    if isinstance(f, s.Call):
        return (f.func, f.arg)
    if isinstance(f, s.Name | s.Compare):
        return (f.name,)
    return ()


def _hole_number(word: str, n: int) -> int | None:
    digits = word.removeprefix(_PLACEHOLDER).removesuffix("__")
    if word != f"{_PLACEHOLDER}{digits}__" or not digits.isdigit():
        return None
    k = int(digits)
    return k if k < n and str(k) == digits else None


def _placeholder(k: int) -> str:
    return f"{_PLACEHOLDER}{k}__"


def _substitute(f: s.Formula, repl: list[s.Formula], numbers: dict[str, int]) -> s.Formula:
    """Return ``f`` with placeholder atom ``k`` replaced by ``repl[k]`` (depth is bounded)."""
    if isinstance(f, s.Call):
        k = numbers.get(f.arg)
        return f if k is None else repl[k]
    if isinstance(f, s.UNARY):
        return type(f)(_substitute(f.arg, repl, numbers))
    if isinstance(f, s.BINARY):
        return type(f)(_substitute(f.left, repl, numbers), _substitute(f.right, repl, numbers))
    return f


def _builder(f: s.Formula, numbers: dict[str, int]) -> Callable[[list[s.Formula]], s.Formula]:
    """Return ``lambda repl: _substitute(f, repl, numbers)``, each node's case decided here."""
    if isinstance(f, s.Call):
        k = numbers.get(f.arg)
        return (lambda repl: f) if k is None else itemgetter(k)
    if isinstance(f, s.UNARY):
        kind, arg = type(f), _builder(f.arg, numbers)
        return lambda repl: kind(arg(repl))  # type: ignore[call-arg]
    if isinstance(f, s.BINARY):
        kind2, left, right = type(f), _builder(f.left, numbers), _builder(f.right, numbers)
        return lambda repl: kind2(left(repl), right(repl))  # type: ignore[call-arg]
    return lambda repl: f
