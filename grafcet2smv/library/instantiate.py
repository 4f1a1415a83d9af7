"""Return the instances of a library's patterns for one plan.

Titles and CTL formulas are rendered, parsed and resolved.

Templates are rendered in a Jinja ``SandboxedEnvironment`` (a pattern file is
data, not code) with ``StrictUndefined``; every id reaches the formula through
the CTL syntax's own quoting (filters ``q``, ``active``, ``done``, ``ended``,
``waiting``, ``cond``), so an id such as ``x; y`` stays one atom argument.
Templates may import macros from the library folder, e.g. the Dwyer patterns:
``{% import "dwyer.jinja" as dw %}``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, partial
from pathlib import Path

from jinja2 import (
    ChoiceLoader,
    FileSystemLoader,
    StrictUndefined,
    Template,
    TemplateError,
    UndefinedError,
)
from jinja2.sandbox import SandboxedEnvironment

from ..ctl import syntax as s
from ..ctl.parser import parse_ctl
from ..ctl.resolve import check, resolve
from ..didyoumean import hint as did_you_mean
from ..errors import FormulaError, InputError
from ..frozen import fast_init
from ..resources import asset_dir
from ..transform.plan_to_grafcet import PlanGrafcet
from .load import Library, LoadedPattern
from .select import Binding, bindings, places, unplaced
from .shape import ATOM_FILTERS, FormulaShape, Hole, Shape


def quote(ident: object) -> str:
    """Return an id as a CTL atom argument (quoted when it is not a plain name)."""
    return s.arg_text(str(ident))  # as to_text writes Call(func, ident)'s argument


def _atom(func: str) -> object:
    arg = s.arg_text
    return lambda ident: f"{func}({arg(str(ident))})"


def _atom_filters() -> dict[str, object]:
    return {name: _atom(func) for name, func in ATOM_FILTERS.items()}


def _join(op: str) -> object:
    """Return a filter joining formulas with ``op``, as a balanced tree (parsers recurse)."""

    def tree(parts: list[str]) -> str:
        if len(parts) == 1:
            return parts[0]
        mid = len(parts) // 2
        return f"({tree(parts[:mid])} {op} {tree(parts[mid:])})"

    def join(items: Iterable[object]) -> str:
        parts = [str(i) for i in items]
        if not parts:
            return "TRUE" if op == "&" else "FALSE"
        if len(parts) <= 8:
            return parts[0] if len(parts) == 1 else "(" + f" {op} ".join(parts) + ")"
        return tree(parts)

    return join


def environment(folders: Path | Sequence[Path] | None) -> SandboxedEnvironment:
    """Return the sandboxed Jinja environment that renders pattern templates.

    Templates (``{% import %}``) are looked up in the library folders, the last
    given first, then in the shipped ``properties/`` (dwyer.jinja).
    """
    own = [folders] if isinstance(folders, Path) else list(folders or [])
    search = [*reversed(own), asset_dir("properties")]
    env = SandboxedEnvironment(
        loader=ChoiceLoader([FileSystemLoader(str(f)) for f in dict.fromkeys(search)]),
        undefined=StrictUndefined,
        autoescape=False,
        keep_trailing_newline=False,
    )
    env.filters.update(
        q=quote,
        **_atom_filters(),
        conj=_join("&"),
        disj=_join("|"),
    )
    return env


@fast_init
@dataclass(frozen=True)
class Instance:
    """A pattern instantiated for one binding of one plan."""

    id: str
    pattern: LoadedPattern
    title: str
    binding: Binding
    text: str | None = None  # the rendered CTL formula (ctl patterns)
    parsed: s.Formula | None = None  # as written (atoms unresolved, but checked: they resolve)
    skipped: str | None = None  # why the pattern could not be instantiated here (then no formula)
    resolver: Callable[[s.Formula], s.Formula] | None = field(
        default=None, repr=False, compare=False
    )  # resolves ``parsed`` against the plan's GRAFCET

    @cached_property
    def formula(self) -> s.Formula | None:
        """Return ``parsed`` resolved against the plan's GRAFCET (when first read: the static
        analysis decides ``parsed``; model checkers read this)."""
        if self.parsed is None or self.resolver is None:
            return None
        return self.resolver(self.parsed)

    @property
    def kind(self) -> str:
        return self.pattern.pattern.kind

    @property
    def assume(self) -> str:
        return self.pattern.pattern.assume


def instance_id(pattern_id: str, key: tuple[str, ...]) -> str:
    """Return the id of an instance, e.g. ``no-shared-place[ugv_to_handover,uav_to_handover]``."""
    return f"{pattern_id}[{','.join(key)}]" if key else pattern_id


_QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)


def squash(text: str) -> str:
    """Return ``text`` on one line: runs of white space become one space, except inside
    quoted atom arguments (an id may hold any character, line separators included)."""
    if text.isprintable() and "  " not in text and text[:1] != " " and text[-1:] != " ":
        return text  # nothing to collapse: ' ' is the only white space a printable text has
    out, pos = [], 0
    for m in _QUOTED.finditer(text):
        out.append(re.sub(r"\s+", " ", text[pos : m.start()]))
        out.append(m.group(0))
        pos = m.end()
    out.append(re.sub(r"\s+", " ", text[pos:]))
    return "".join(out).strip()


def render(
    env: SandboxedEnvironment,
    lp: LoadedPattern,
    field: str,
    template: str,
    ctx: dict[str, object],
    compiled: dict[str, Template] | None = None,
) -> str:
    """Return a pattern's template rendered, or raise an InputError at its line in the file.

    ``compiled`` caches the compiled templates across the instances of a pattern.
    """
    try:
        tpl = compiled.get(template) if compiled is not None else None
        if tpl is None:
            tpl = env.from_string(template)
            if compiled is not None:
                compiled[template] = tpl
        return squash(tpl.render(**ctx))
    except TemplateError as exc:
        raise InputError(
            f"{field}: template error: {exc}{_in_scope(exc, lp, ctx)}",
            source=str(lp.path),
            line=lp.line_of([field]),
            column=lp.column_of([field]),
        ) from None


_UNDEFINED = re.compile(r"^'([^']*)' is undefined$")


def _in_scope(exc: TemplateError, lp: LoadedPattern, ctx: dict[str, object]) -> str:
    """Return, for a name the template does not see, the names it does see in its scope."""
    m = _UNDEFINED.match(str(exc))
    if not isinstance(exc, UndefinedError) or m is None:
        return ""
    names = sorted(ctx)
    return (
        f"{did_you_mean(m.group(1), names)}; a {lp.pattern.select.scope!r} selector gives the"
        f" template {', '.join(names)}"
    )


def instantiate_pattern(
    lp: LoadedPattern,
    library: Library,
    pg: PlanGrafcet,
    env: SandboxedEnvironment | None = None,
    *,
    fast: bool = True,
    memo: dict[s.Formula, s.Formula] | None = None,
) -> list[Instance]:
    """Return the instances of one pattern for a plan.

    ``fast``: plain templates are filled without Jinja and their formula parsed
    once (``library.shape``); the instances are the same either way (tested).
    ``memo`` keeps resolved atoms across the patterns of one plan.
    """
    env = env or environment(library.folders)
    p = lp.pattern
    out: list[Instance] = []
    compiled: dict[str, Template] = {}
    title_shape = Shape.of(env, p.title) if fast else None
    formula_shape = Shape.of(env, p.formula) if fast and p.formula is not None else None
    skeleton = FormulaShape.of(formula_shape, squash)
    plan_name = pg.plan.name or ""
    resolver = partial(resolve, g=None, trace=pg.trace, memo=memo)
    # one same-place selector asks for the places twice (bindings, unplaced)
    where = places(pg.plan) if "same-place" in p.select.relation else None
    # The shapes read only their holes: unless one is plan_name, they read the binding's
    # context as it is (no copy per instance), and only its own names when the holes are
    # among them (the rest is not made); Jinja always gets the whole context.
    holes = {
        h.name for sh in (title_shape, formula_shape) if sh for h in sh.parts if isinstance(h, Hole)
    }
    shared = "plan_name" not in holes
    pid, formula, trace, add = p.id, p.formula, pg.trace, out.append  # read once, not per binding
    for b in bindings(p.select, pg.plan, library.vocabulary, where):
        if shared and holes <= b.own.keys():
            ctx = b.own
        else:
            ctx = b.context if shared else {**b.context, "plan_name": plan_name}
        raw = title_shape.fill(ctx) if title_shape is not None else None
        if raw is not None:
            title = squash(raw)
        else:
            title = render(
                env, lp, "title", p.title, {**b.context, "plan_name": plan_name}, compiled
            )
        iid = instance_id(pid, b.key)
        if formula is None:
            add(Instance(iid, lp, title, b))
            continue
        raw = formula_shape.fill(ctx) if formula_shape is not None else None
        if raw is not None:
            text = squash(raw)
        else:
            whole = {**b.context, "plan_name": plan_name}
            text = render(env, lp, "formula", formula, whole, compiled)
        try:
            parsed = skeleton.parsed(ctx) if skeleton is not None and raw is not None else None
            if parsed is None:
                parsed = parse_ctl(text)
            check(parsed, None, trace)  # the error resolve would raise; resolved when read
        except FormulaError as exc:
            raise InputError(
                f"formula of {iid} ({text!r}): {exc.message}",
                source=str(lp.path),
                line=lp.line_of(["formula"]),
                column=lp.column_of(["formula"]),
            ) from None
        add(Instance(iid, lp, title, b, text, parsed, None, resolver))
    for c in unplaced(p.select, pg.plan, library.vocabulary, where):
        v = pg.plan.missions[pg.plan.position_of[c.id][0]].vehicle
        why = (
            f"{c.id} ({c.command}, a command of unknown kind) has no known place:"
            " it has no pos_x/pos_y and no motion command of its vehicle comes before it"
        )
        b = Binding((c.id,), (c.id,), (v,), {})
        out.append(Instance(instance_id(p.id, b.key), lp, f"{p.id} for {c.id}", b, skipped=why))
    return out


def instantiate(
    library: Library,
    pg: PlanGrafcet,
    selected: Iterable[LoadedPattern] | None = None,
    *,
    fast: bool = True,
) -> list[Instance]:
    """Return the instances of the selected patterns (default: the default set) for a plan."""
    env = environment(library.folders)
    chosen = (
        list(selected)
        if selected is not None
        else [lp for lp in library.patterns if lp.pattern.default]
    )
    memo: dict[s.Formula, s.Formula] | None = {} if fast else None
    return [
        i for lp in chosen for i in instantiate_pattern(lp, library, pg, env, fast=fast, memo=memo)
    ]
