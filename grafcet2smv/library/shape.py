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

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from jinja2 import nodes
from jinja2.sandbox import SandboxedEnvironment

from ..ctl import syntax as s
from ..ctl.parser import parse_ctl
from ..errors import FormulaError

ATOM_FILTERS = {
    "active": "active",
    "done": "done",
    "ended": "ended",
    "waiting": "waiting",
    "cond": "var",
}
"""Template filter -> the atom function it writes, ``func(id)``."""

_PLACEHOLDER = "__g2s_hole_"


@dataclass(frozen=True, slots=True)
class Hole:
    """One output of a template: a context variable, raw or through one filter."""

    name: str
    filter: str | None = None  # None: the value itself
    separator: str | None = None  # the argument of ``join``


Part = str | Hole


def _hole(node: nodes.Node) -> Hole | None:
    if isinstance(node, nodes.Name) and node.ctx == "load":
        return Hole(node.name)
    if not isinstance(node, nodes.Filter) or not isinstance(node.node, nodes.Name):
        return None
    if node.kwargs or node.dyn_args is not None or node.dyn_kwargs is not None:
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
    filters: Mapping[str, Callable[[str], object]]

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
        used = {p.filter for p in parts if isinstance(p, Hole) and p.filter not in (None, "join")}
        return cls(tuple(parts), {f: env.filters[f] for f in used if f is not None})

    def render(self, ctx: Mapping[str, object]) -> str | None:
        """Return what Jinja renders for ``ctx`` (before squashing), or None to let Jinja do it."""
        out: list[str] = []
        for p in self.parts:
            if type(p) is str:
                out.append(p)
                continue
            assert isinstance(p, Hole)
            value = ctx.get(p.name)
            if p.filter == "join":
                if type(value) is not list or any(type(v) is not str for v in value):
                    return None
                assert p.separator is not None
                out.append(p.separator.join(value))
            elif type(value) is not str:
                return None  # missing (StrictUndefined raises), or not a plain string
            elif p.filter is None:
                out.append(value)
            else:
                out.append(str(self.filters[p.filter](value)))
        return "".join(out)


@dataclass(frozen=True, slots=True)
class FormulaShape:
    """A formula template parsed once, with a placeholder id in each atom hole."""

    shape: Shape
    skeleton: s.Formula
    holes: tuple[str, ...]  # the context variable of hole k (placeholder k)

    @classmethod
    def of(cls, shape: Shape | None, squash: Callable[[str], str]) -> FormulaShape | None:
        """Return the parsed skeleton of a formula shape, or None when substitution is not exact."""
        if shape is None:
            return None
        literal = "".join(p for p in shape.parts if isinstance(p, str))
        if '"' in literal or "\\" in literal or _PLACEHOLDER in literal:
            return None
        text: list[str] = []
        holes: list[str] = []
        funcs: list[str] = []
        for p in shape.parts:
            if isinstance(p, str):
                text.append(p)
            elif p.filter in ATOM_FILTERS:
                funcs.append(ATOM_FILTERS[p.filter])
                text.append(f"{funcs[-1]}({_PLACEHOLDER}{len(holes)}__)")
                holes.append(p.name)
            else:
                return None  # a raw id could be any tokens
        try:
            skeleton = parse_ctl(squash("".join(text)))
        except FormulaError:
            return None
        seen = [0] * len(holes)
        for f in s.subformulas(skeleton):
            for word in _words(f):
                if _PLACEHOLDER not in word:
                    continue
                k = _hole_number(word, len(holes))
                ok = (
                    k is not None and isinstance(f, s.Call) and f.arg == word and f.func == funcs[k]
                )
                if not ok or k is None:
                    return None
                seen[k] += 1
        if any(n != 1 for n in seen):
            return None
        return cls(shape, skeleton, tuple(holes))

    def parsed(self, ctx: Mapping[str, object]) -> s.Formula | None:
        """Return the formula the real text parses to (the skeleton with the binding's ids)."""
        ids: list[str] = []
        for name in self.holes:
            value = ctx.get(name)
            if type(value) is not str:
                return None
            ids.append(value)
        return _substitute(self.skeleton, ids)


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


def _substitute(f: s.Formula, ids: list[str]) -> s.Formula:
    """Return ``f`` with placeholder ``k`` replaced by ``ids[k]`` (depth is bounded by the parser)."""
    if isinstance(f, s.Call):
        if f.arg.startswith(_PLACEHOLDER):
            k = _hole_number(f.arg, len(ids))
            assert k is not None
            return s.Call(f.func, ids[k])
        return f
    if isinstance(f, s.UNARY):
        return type(f)(_substitute(f.arg, ids))
    if isinstance(f, s.BINARY):
        return type(f)(_substitute(f.left, ids), _substitute(f.right, ids))
    return f
