"""Return the verdicts of structural checks: depth-first searches on a plan's GRAFCET.

Each search walks the step/transition graph from a mission's initial step (or
from a command's step) and reads what each step stands for through the trace
map: the first command steps reached, the steps before a final transition,
the steps downstream of a pick, the command categories on the way.
"""

from __future__ import annotations

from collections.abc import Iterator

from ..grafcet.model import Grafcet
from ..library.load import Vocabulary
from ..library.model import StructuralCheck
from ..transform.plan_to_grafcet import PlanGrafcet


def _next_steps(g: Grafcet, step: str) -> Iterator[str]:
    for t in g.downstream(step):
        yield from t.post


def dfs(g: Grafcet, start: str) -> Iterator[str]:
    """Return the steps reachable from ``start`` (excluded), depth first, each once."""
    seen = {start}
    stack = list(reversed(list(_next_steps(g, start))))
    while stack:
        s = stack.pop()
        if s in seen:
            continue
        seen.add(s)
        yield s
        stack.extend(reversed(list(_next_steps(g, s))))


def check_structure(
    check: StructuralCheck,
    pg: PlanGrafcet,
    vocab: Vocabulary,
    *,
    vehicle: str | None = None,
    command: str | None = None,
) -> tuple[bool, str, tuple[str, ...]]:
    """Return (holds, explanation, commands it is about) for one structural check."""
    g, tr = pg.grafcet, pg.trace
    cmd_of = {s: o.command for s, o in tr.steps.items() if o.command is not None}

    def category(step: str) -> str | None:
        cid = cmd_of.get(step)
        return vocab.category_of(pg.plan.commands[cid].command) if cid else None

    def name(step: str) -> str:
        cid = cmd_of[step]
        return f"{cid} ({pg.plan.commands[cid].command})"

    if check.name in ("first-command", "last-command", "contains"):
        assert vehicle is not None
        init = tr.mission_steps[vehicle][0]
        if check.name == "first-command":
            firsts = [s for s in _next_steps(g, init) if s in cmd_of]
            bad = [s for s in firsts if category(s) != check.category]
            if bad or not firsts:
                return (
                    False,
                    f"the first command is {name(bad[0]) if bad else 'missing'}, not a {check.category} command",
                    tuple(cmd_of[s] for s in bad),
                )
            return True, f"begins with {name(firsts[0])}", tuple(cmd_of[s] for s in firsts)
        reached = [s for s in dfs(g, init) if s in cmd_of]
        if check.name == "last-command":
            lasts = [s for s in reached if any(not t.post for t in g.downstream(s))]
            bad = [s for s in lasts if category(s) != check.category]
            if bad or not lasts:
                return (
                    False,
                    f"the last command is {name(bad[0]) if bad else 'missing'}, not a {check.category} command",
                    tuple(cmd_of[s] for s in bad),
                )
            return True, f"ends with {name(lasts[0])}", tuple(cmd_of[s] for s in lasts)
        cats = {category(s) for s in reached}
        missing = [c for c in check.categories if c not in cats]
        if missing:
            return (
                False,
                f"no {' and no '.join(missing)} command in the mission",
                (cmd_of[reached[0]],) if reached else (),
            )
        return (
            True,
            f"has {', '.join(check.categories)} commands",
            (cmd_of[reached[0]],) if reached else (),
        )
    assert command is not None
    start = tr.command_step[command]
    obj = pg.plan.commands[command].object
    for s in dfs(g, start):
        if s in cmd_of and category(s) == check.category:
            other = pg.plan.commands[cmd_of[s]]
            if not check.same_object or (obj is not None and other.object == obj):
                return True, f"followed by {name(s)}", (command, other.id)
    what = f"a {check.category} command" + (f" of {obj!r}" if check.same_object else "")
    return False, f"{command} is not followed by {what} in its mission", (command,)
