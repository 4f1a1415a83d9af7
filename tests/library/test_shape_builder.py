"""``FormulaShape.build`` substitutes exactly as ``_substitute`` does, node for node."""

from __future__ import annotations

import random

from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.library.shape import _builder, _placeholder, _substitute

UNARY = ["!", "EX ", "AX ", "EF ", "AF ", "EG ", "AG "]
BINARY = ["&", "|", "->", "<->"]


def formula(rng: random.Random, holes: int, depth: int = 0) -> str:
    """Return a random formula text with atoms over ``holes`` placeholders and some constants."""
    k = rng.random()
    if depth > 5 or k < 0.3:
        leaf = rng.random()
        if leaf < 0.5:
            return f"var({_placeholder(rng.randrange(holes))})"
        if leaf < 0.7:
            return rng.choice(["TRUE", "error", "x >= 2", "done(c)", "Xs1"])
        return f"active(a{rng.randrange(3)})"
    if k < 0.6:
        return f"{rng.choice(UNARY)}({formula(rng, holes, depth + 1)})"
    if k < 0.9:
        op = rng.choice(BINARY)
        return f"({formula(rng, holes, depth + 1)} {op} {formula(rng, holes, depth + 1)})"
    left, right = formula(rng, holes, depth + 1), formula(rng, holes, depth + 1)
    return f"{rng.choice(['E', 'A'])}[{left} U {right}]"


def test_the_builder_is_substitute() -> None:
    rng = random.Random(3)
    for _ in range(500):
        holes = rng.randint(1, 3)
        skeleton = parse_ctl(formula(rng, holes))
        numbers = {_placeholder(k): k for k in range(holes)}
        build = _builder(skeleton, numbers)
        for _ in range(3):
            repl: list[s.Formula] = [
                s.Call("var", f"v{rng.randrange(100)}") for _ in range(holes)
            ]
            got, want = build(repl), _substitute(skeleton, repl, numbers)
            assert got == want
            assert s.to_text(got) == s.to_text(want)
            assert [type(x) for x in _nodes(got)] == [type(x) for x in _nodes(want)]


def _nodes(f: s.Formula) -> list[s.Formula]:
    out, stack = [], [f]
    while stack:
        x = stack.pop()
        out.append(x)
        stack.extend(s.children(x))
    return out


def test_the_compiled_parsed_is_substituted() -> None:
    # FormulaShape.parsed (one function made per shape) against substituted (the builder)
    import re

    from grafcet2smv.library.instantiate import environment, squash
    from grafcet2smv.library.shape import FormulaShape, Shape

    env = environment(None)
    rng = random.Random(8)
    filters = ["active", "done", "ended", "waiting", "cond"]
    values = ["a", "x y", 'q"r', "", "Ünï", 7, None, ["a", "b"]]
    compared = {True: 0, False: 0}
    for _ in range(400):
        count = iter(range(1000))
        text = re.sub(
            r"var\(__g2s_hole_\d+__\)",
            lambda m: f"{{{{ h{next(count)} | {rng.choice(filters)} }}}}",
            formula(rng, 3),
        )
        shape = FormulaShape.of(Shape.of(env, text), squash)
        if shape is None:
            continue
        assert shape.fast is not None
        for _ in range(10):
            ctx = {f"h{k}": rng.choice(values) for k in range(8) if rng.random() < 0.95}
            got = shape.parsed(ctx)
            assert got == shape.substituted(ctx), (text, ctx)
            compared[got is None] += 1
    assert compared[True] > 100 and compared[False] > 100
