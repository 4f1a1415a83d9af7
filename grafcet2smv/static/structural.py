"""Return the verdicts of structural checks: depth-first searches on a plan's GRAFCET.

Each search walks the step/transition graph from a mission's initial step (or
from a command's step) and reads what each step stands for through the trace
map: the first command steps reached, the steps before a final transition,
the steps downstream of a pick, the command categories on the way. The
adjacency and the step → command map are built once per plan (``Index``), from
the trace map's step names: the GRAFCET itself is not built for them.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from ..library.load import Vocabulary
from ..library.model import StructuralCheck
from ..transform.plan_to_grafcet import PlanGrafcet

Verdict = tuple[bool, str, tuple[str, ...]]


@dataclass(frozen=True)
class Index:
    """What the searches need of one plan GRAFCET, computed once."""

    pg: PlanGrafcet
    vocab: Vocabulary
    succ: dict[str, tuple[str, ...]]  # step -> steps its downstream transitions activate
    final: frozenset[str]  # steps with a final downstream transition
    cmd_of: dict[str, str]  # command step -> command id
    kind_of: dict[str, str] = field(default_factory=dict)  # command step -> command name
    _reached: dict[str, tuple[str, ...]] = field(default_factory=dict, compare=False, repr=False)

    @staticmethod
    def of(pg: PlanGrafcet, vocab: Vocabulary) -> Index:
        # A plan GRAFCET's missions are chains (transformation, spec §4): the transition
        # after step k of a mission leads to step k+1, the one after its last step is
        # final. Read from the trace map's step names, so the GRAFCET need not be built.
        succ: dict[str, tuple[str, ...]] = {}
        final = set()
        cmd_of: dict[str, str] = {}
        kind_of: dict[str, str] = {}
        reached: dict[str, tuple[str, ...]] = {}
        for m, names in zip(pg.plan.missions, pg.trace.step_names, strict=True):
            for k in range(len(names) - 1):
                succ[names[k]] = (names[k + 1],)
            succ[names[-1]] = ()
            final.add(names[-1])
            for name, cmd in zip(names[1:], m.commands, strict=True):
                cmd_of[name] = cmd.id
                kind_of[name] = cmd.command
            reached[names[0]] = tuple(names[1:])  # dfs of a chain from its first step
        return Index(pg, vocab, succ, frozenset(final), cmd_of, kind_of, reached)

    def category(self, step: str) -> str | None:
        """Return the category of the command of a step (None for an initial or unknown one)."""
        kind = self.kind_of.get(step)
        return self.vocab.category_of(kind) if kind is not None else None

    def name(self, step: str) -> str:
        """Return a command step as ``id (command)``."""
        cid = self.cmd_of[step]
        return f"{cid} ({self.pg.plan.commands[cid].command})"

    def dfs(self, start: str) -> Iterator[str]:
        """Return the steps reachable from ``start`` (excluded), depth first, each once."""
        seen = {start}
        stack = list(reversed(self.succ[start]))
        while stack:
            s = stack.pop()
            if s in seen:
                continue
            seen.add(s)
            yield s
            stack.extend(reversed(self.succ[s]))

    def reached(self, start: str) -> tuple[str, ...]:
        """Return ``dfs(start)`` as a tuple, searched once per start (several checks ask)."""
        found = self._reached.get(start)
        if found is None:
            found = self._reached[start] = tuple(self.dfs(start))
        return found


def _ends(ix: Index, check: StructuralCheck, init: str) -> Verdict:
    """Return the verdict of first-command / last-command for the mission starting at ``init``."""
    if check.name == "first-command":
        found = [s for s in ix.succ[init] if s in ix.cmd_of]
        which = "first"
    else:
        found = [s for s in ix.reached(init) if s in ix.final and s in ix.cmd_of]
        which = "last"
    bad = [s for s in found if ix.category(s) != check.category]
    if bad or not found:
        what = ix.name(bad[0]) if bad else "missing"
        return (
            False,
            f"the {which} command is {what}, not a {check.category} command",
            tuple(ix.cmd_of[s] for s in bad),
        )
    verb = "begins" if which == "first" else "ends"
    return True, f"{verb} with {ix.name(found[0])}", tuple(ix.cmd_of[s] for s in found)


def check_structure(
    check: StructuralCheck,
    pg: PlanGrafcet,
    vocab: Vocabulary,
    *,
    vehicle: str | None = None,
    command: str | None = None,
    index: Index | None = None,
) -> Verdict:
    """Return (holds, explanation, commands it is about) for one structural check."""
    ix = index or Index.of(pg, vocab)
    tr = pg.trace
    if check.name in ("first-command", "last-command", "contains"):
        assert vehicle is not None
        init = tr.mission_steps[vehicle][0]
        if check.name != "contains":
            return _ends(ix, check, init)
        reached = [s for s in ix.reached(init) if s in ix.cmd_of]
        focus = (ix.cmd_of[reached[0]],) if reached else ()
        kinds = {ix.kind_of.get(s) for s in reached}  # a category is its command name's
        cats = {ix.vocab.category_of(k) if k is not None else None for k in kinds}
        missing = [c for c in check.categories if c not in cats]
        if missing:
            return False, f"no {' and no '.join(missing)} command in the mission", focus
        return True, f"has {', '.join(check.categories)} commands", focus
    assert command is not None
    obj = pg.plan.commands[command].object
    for s in ix.dfs(tr.command_step[command]):
        if s in ix.cmd_of and ix.category(s) == check.category:
            other = pg.plan.commands[ix.cmd_of[s]]
            if not check.same_object or (obj is not None and other.object == obj):
                return True, f"followed by {ix.name(s)}", (command, other.id)
    what = f"a {check.category} command" + (f" of {obj!r}" if check.same_object else "")
    return False, f"{command} is not followed by {what} in its mission", (command,)
