"""The fast instantiation (library.shape) gives exactly the instances of Jinja + lark.

Ids, titles, formula texts, parsed and resolved trees are compared on the
examples, on generated plans (places, objects, conditions, odd ids) and on a
library of templates written to defeat the shortcut; errors must read the same.
"""

from __future__ import annotations

import importlib
import json
import random
import shutil
from pathlib import Path

import pytest

from grafcet2smv.errors import InputError
from grafcet2smv.library import instantiate, load_library
from grafcet2smv.library.instantiate import environment, squash
from grafcet2smv.library.shape import FormulaShape, Shape
from grafcet2smv.plan.load import load_plan
from grafcet2smv.plan.model import Plan
from grafcet2smv.transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet

inst_module = importlib.import_module("grafcet2smv.library.instantiate")
ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.json") if ".grafcet." not in p.name)
DATA = ROOT / "tests" / "data" / "verify"
ODD = ["go (fast)", 'say "hi"', "back\\slash", "été", "new\nline", "AG", "x; y", "_a.b-c", "9lives"]


def generated(seed: int) -> Plan:
    """Return a plan with shared places, shared objects, waits and (every third seed) odd ids."""
    rng = random.Random(seed)
    n = rng.randint(2, 5)
    missions = []
    for v in range(n):
        cmds: list[dict[str, object]] = [{"id": f"v{v}_0", "command": "start"}]
        for k in range(1, rng.randint(2, 7)):
            cid = f"v{v}_{k}"
            if seed % 3 == 0 and rng.random() < 0.4:
                cid = f"{rng.choice(ODD)} {v}/{k}"
            kind = rng.choice(["driveTo", "driveTo", "grab", "drop", "wait"])
            cmd: dict[str, object] = {"id": cid, "command": kind}
            if kind == "driveTo":
                cmd["params"] = {
                    "pos_x": float(rng.randint(0, 3)),
                    "pos_y": float(rng.randint(0, 2)),
                    "vel": 1.0,
                }
            elif kind in ("grab", "drop"):
                cmd["params"] = {"object": rng.choice(["box", "p q", "été"])}
            cmds.append(cmd)
        cmds.append({"id": f"v{v}_end", "command": "stop"})
        missions.append({"vehicle": f"veh {v}" if seed % 2 else f"v{v}", "commands": cmds})
    ids = [c["id"] for m in missions for c in m["commands"]]
    for m in missions:
        for c in m["commands"]:
            if rng.random() < 0.25:
                other = rng.choice(ids)
                if other not in [x["id"] for x in m["commands"]]:
                    c["conditions"] = [other]
    vehicles = [{"id": m["vehicle"], "type": "UGV"} for m in missions]
    return Plan.model_validate({"safety_distance": 0.5, "vehicles": vehicles, "missions": missions})


def pipeline(vehicles: int, commands: int, first: str = "v0_1") -> Plan:
    """Return bench/static.py's pipeline shape: waits at every third command, shared places."""
    missions = []
    for v in range(vehicles):
        cmds: list[dict[str, object]] = [{"id": f"v{v}_0", "command": "start"}]
        for k in range(1, commands - 1):
            x = float((v - (k == 3)) * 100 + k)
            cmd: dict[str, object] = {
                "id": first if (v, k) == (0, 1) else f"v{v}_{k}",
                "command": "driveTo",
                "params": {"pos_x": x, "pos_y": 0.0, "vel": 1.0},
            }
            if v and k % 3 == 0:
                cmd["conditions"] = [f"v{v - 1}_{k}"]
            cmds.append(cmd)
        cmds.append({"id": f"v{v}_{commands - 1}", "command": "stop"})
        missions.append({"vehicle": f"v{v}", "commands": cmds})
    vehicles_ = [{"id": m["vehicle"], "type": "UGV"} for m in missions]
    return Plan.model_validate({"vehicles": vehicles_, "missions": missions})


def same_instances(lib, pg: PlanGrafcet) -> int:
    """Assert both ways give the same instances of every pattern (default or not); return how many."""
    every = list(lib.patterns)
    slow = instantiate(lib, pg, every, fast=False)
    fast = instantiate(lib, pg, every)
    assert [i.id for i in fast] == [i.id for i in slow]
    for f, s in zip(fast, slow, strict=True):
        assert (f.id, f.title, f.text) == (s.id, s.title, s.text)
        assert f.parsed == s.parsed, f.id
        assert f.formula == s.formula, f.id
        assert f.binding == s.binding
    return len(fast)


@pytest.mark.parametrize(
    "path", EXAMPLES + [DATA / "odd_ids.json", DATA / "same_place.json"], ids=str
)
def test_examples_give_the_same_instances(path: Path) -> None:
    pg = plan_to_grafcet(load_plan(path).plan)
    assert same_instances(load_library(), pg) > 0


def test_generated_plans_give_the_same_instances() -> None:
    lib = load_library()
    total = sum(same_instances(lib, plan_to_grafcet(generated(seed))) for seed in range(40))
    total += same_instances(lib, plan_to_grafcet(pipeline(12, 8)))
    assert total > 500


def test_the_shipped_per_command_patterns_take_the_shortcut() -> None:
    """Without this the comparison above could pass with the shortcut never taken."""
    lib = load_library()
    env = environment(lib.folder)
    for pid in ("no-shared-place", "no-shared-object", "condition-reachable", "grab-drop-response"):
        p = lib.get(pid).pattern
        assert Shape.of(env, p.title) is not None, pid
        assert FormulaShape.of(Shape.of(env, p.formula or ""), squash) is not None, pid


def test_a_large_plan_parses_each_shipped_formula_once(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []
    real = inst_module.parse_ctl

    def counting(text: str, source: str | None = None):
        calls.append(text)
        return real(text, source)

    monkeypatch.setattr(inst_module, "parse_ctl", counting)
    import grafcet2smv.library.shape as shape_module

    monkeypatch.setattr(shape_module, "parse_ctl", counting)
    pg = plan_to_grafcet(pipeline(20, 10))
    lib = load_library()
    n = len(instantiate(lib, pg))
    assert n > 100
    ctl = [lp for lp in lib.patterns if lp.pattern.default and lp.pattern.formula]
    assert len(calls) <= len(ctl) + 3  # one skeleton per pattern; plan-scope formulas


TRICKY = {
    # glued to the keyword before it: the atom becomes EFvar(...), an unknown function
    "glued": ("condition", "EF{{ var | cond }}"),
    # raw ids and q: the ids are tokens of their own
    "raw": ("pair-place", "AG !(active({{ a }}) & active({{ b | q }}))"),
    # a literal quoted id next to a hole
    "quoted": ("pair-place", 'AG !({{ a | active }} & done("{{ b }}"))'),
    # two atoms with nothing between: a syntax error
    "adjacent": ("pair-place", "AG !({{ a | active }}{{ b | active }})"),
    # macros, loops and conditions are Jinja's
    "macro": (
        "pair-place",
        '{% import "dwyer.jinja" as dw %}{{ dw.response_global(a | active, b | done) }}',
    ),
    "loop": ("mission", "AG ({% for c in commands %}{{ c | done }} | {% endfor %}FALSE)"),
    "branch": ("command", "{% if c == 'v1_1' %}EF {{ c | done }}{% else %}AG TRUE{% endif %}"),
    # lists joined: a chain absorbs the list's atoms (not shortened), elsewhere it is one subtree
    "list-in-chain": ("plan", "AG ({{ vehicles | map('ended') | conj }} & EF TRUE)"),
    "list-alone": (
        "plan",
        "AF !{{ commands | map('done') | disj }} | AG EF ({{ vehicles | map('ended') | conj }})",
    ),
    # a placeholder-looking literal
    "lookalike": ("command", "AG (active(__g2s_hole_0__) | {{ c | active }})"),
    # plain, with odd white space and the filters the shortcut knows
    "plain": (
        "pair-place",
        "AG\n  (({{ a | waiting }} |\t{{ a | done }}) ->  AF {{ b | active }}) & EF {{ va | ended }}",
    ),
}
SELECT = {
    "condition": "{scope: condition}",
    "pair-place": (
        "{scope: pair, first: {category: [motion, pick, place, hold]},"
        " second: {category: [motion, pick, place, hold]}, relation: [different-vehicles, same-place]}"
    ),
    "mission": "{scope: mission}",
    "plan": "{scope: plan}",
    "command": "{scope: command, category: [motion]}",
}


def _tricky_library(tmp_path: Path, name: str) -> Path:
    folder = tmp_path / name
    folder.mkdir()
    shutil.copy(ROOT / "properties" / "vocabulary.yaml", folder / "vocabulary.yaml")
    scope, formula = TRICKY[name]
    (folder / f"{name}.yaml").write_text(
        f"id: {name}\n"
        f"title: {json.dumps('test ' + name + ' of {{ plan_name }}')}\n"
        "kind: ctl\n"
        f"select: {SELECT[scope]}\n"
        f"formula: {json.dumps(formula)}\n"
        "assume: none\n"
        "rationale: a test of the instantiation shortcut\n",
        encoding="utf-8",
    )
    return folder


@pytest.mark.parametrize("name", sorted(TRICKY))
def test_templates_that_defeat_the_shortcut_give_the_same_instances_or_error(
    tmp_path: Path, name: str
) -> None:
    lib = load_library(_tricky_library(tmp_path, name))
    pgs = [plan_to_grafcet(generated(seed)) for seed in (0, 1, 3, 6)]
    pgs.append(plan_to_grafcet(load_plan(DATA / "odd_ids.json").plan))
    pgs.append(plan_to_grafcet(pipeline(4, 5, first="__g2s_hole_0__")))
    pgs += [plan_to_grafcet(pipeline(n, 4)) for n in (1, 2, 9, 17)]
    outcomes = []
    for pg in pgs:
        try:
            outcomes.append(same_instances(lib, pg))
        except InputError as slow_error:
            with pytest.raises(InputError) as fast_error:
                instantiate(lib, pg, list(lib.patterns))
            assert str(fast_error.value) == str(slow_error)
            assert fast_error.value.line == slow_error.line
            outcomes.append(-1)
    if name in ("glued", "adjacent"):
        assert -1 in outcomes  # the error itself is compared
    else:
        assert sum(n for n in outcomes if n > 0) > 0


def test_shape_refuses_what_is_not_plain_text_and_outputs() -> None:
    env = environment(None)
    assert Shape.of(env, "{% if a %}x{% endif %}") is None
    assert Shape.of(env, "{{ a ~ b }}") is None
    assert Shape.of(env, "{{ a | upper }}") is None
    assert Shape.of(env, "{{ a | join(sep) }}") is None
    assert Shape.of(env, "{{ a") is None
    shape = Shape.of(env, "x {{ a | active }} {{ w | join(', ') }}")
    assert shape is not None
    assert shape.render({"a": "p q", "w": ["1", "2"]}) == 'x active("p q") 1, 2'
    assert shape.render({"a": 3, "w": []}) is None  # not a string: Jinja's way
    assert shape.render({"w": []}) is None  # missing: StrictUndefined's error


def test_a_shapes_compiled_fill_is_its_render() -> None:
    # every kind of step (text, raw, filter, join, mapped list), in random templates, with
    # random contexts: strings, other values, lists of strings or not, names missing
    env = environment(None)
    holes = [
        "{{ a }}", "{{ b | q }}", "{{ a | active }}", "{{ b | done }}", "{{ a | cond }}",
        "{{ w | join(', ') }}", "{{ w | join('') }}", "{{ w | map('ended') | conj }}",
        "{{ xs | map('done') | disj }}", "{{ a | waiting }}", "{{ b | ended }}",
    ]  # fmt: skip
    texts = ["", "x ", " & ", "it's {a} \"q\" ", "(", ") | ", "\n"]
    templates = [lp.pattern.title for lp in load_library().patterns]
    templates += [lp.pattern.formula or "" for lp in load_library().patterns]
    rng = random.Random(5)
    for _ in range(300):
        templates.append(
            "".join(rng.choice(texts) + rng.choice(holes) for _ in range(rng.randint(0, 4)))
        )
    values = ["p", "p q", 'x; "y"', "", 3, None, ["1", "2"], ["a"], [], ["1", 2], ("1",)]
    shapes = [sh for t in templates if (sh := Shape.of(env, t)) is not None]
    assert len(shapes) > 250
    compared = set()
    for shape in shapes:
        for _ in range(20):
            ctx = {n: rng.choice(values) for n in ("a", "b", "w", "xs") if rng.random() < 0.9}
            got = shape.fill(ctx)
            assert got == shape.render(ctx), (shape.parts, ctx)
            compared.add(got is None)
    assert compared == {True, False}


def _squash_by_regex(text: str) -> str:
    """squash as it was before its shortcut for texts with nothing to collapse."""
    import re

    out, pos = [], 0
    for m in re.finditer(r'"(?:[^"\\]|\\.)*"', text, re.S):
        out.append(re.sub(r"\s+", " ", text[pos : m.start()]))
        out.append(m.group(0))
        pos = m.end()
    out.append(re.sub(r"\s+", " ", text[pos:]))
    return "".join(out).strip()


def test_squash_shortcut_equals_the_regex_way() -> None:
    rng = random.Random(7)
    alphabet = ["a", " ", "  ", '"', "\\", "\n", "\t", "\xa0", "\u2028", "\x1c", "\x85", "\u3000"]
    alphabet += ["é", "(", "\u200b", "\ufeff"]
    for _ in range(20000):
        text = "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 12)))
        assert squash(text) == _squash_by_regex(text), repr(text)
