"""Return the bindings of a selector in a plan: which commands, pairs, missions or conditions a pattern is for.

"The same place" (relation ``same-place``): two motion commands of different
vehicles whose targets are closer than the plan's ``safety_distance`` in x/y
(or at exactly the same x/y, even when ``safety_distance`` is 0). Altitude is
ignored: a UAV at (8, 3, 2) is at the same place as a UGV at (8, 3), since it
hovers over it (spec/plan-format.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..plan.model import Command, Plan
from .load import Vocabulary
from .model import CommandFilter, Selector


@dataclass(frozen=True)
class Binding:
    """One instantiation point: the names a template sees, and the commands and vehicles it concerns."""

    key: tuple[str, ...]  # what distinguishes this instance, e.g. (a, b)
    commands: tuple[str, ...]
    vehicles: tuple[str, ...]
    context: dict[str, object] = field(default_factory=dict)


def _matches(cmd: Command, f: CommandFilter, vocab: Vocabulary) -> bool:
    if f.command and cmd.command not in f.command:
        return False
    return not f.category or vocab.category_of(cmd.command) in f.category


def same_place(a: Command, b: Command, safety_distance: float) -> bool:
    """Return True if two motion targets count as the same place (x/y only)."""
    ta, tb = a.target, b.target
    if ta is None or tb is None:
        return False
    d = math.dist(ta, tb)
    return d == 0.0 or d < safety_distance


def _related(plan: Plan, a: Command, b: Command, relations: tuple[str, ...]) -> bool:
    ma, mb = plan.position_of[a.id], plan.position_of[b.id]
    for r in relations:
        if r == "different-vehicles" and ma[0] == mb[0]:
            return False
        if r == "same-mission" and ma[0] != mb[0]:
            return False
        if r == "second-after-first" and not (ma[0] == mb[0] and mb[1] > ma[1]):
            return False
        if r == "same-object" and (a.object is None or a.object != b.object):
            return False
        if r == "same-place" and (ma[0] == mb[0] or not same_place(a, b, plan.safety_distance)):
            return False
    return True


def bindings(sel: Selector, plan: Plan, vocab: Vocabulary) -> list[Binding]:
    """Return the bindings of ``sel`` in ``plan``, in plan order."""
    vehicle_of = {c.id: m.vehicle for m in plan.missions for c in m.commands}
    if sel.scope == "plan":
        vehicles = tuple(m.vehicle for m in plan.missions)
        awaited = sorted(
            {d for c in plan.commands.values() for d in c.conditions}, key=list(plan.commands).index
        )
        ctx: dict[str, object] = {
            "vehicles": list(vehicles),
            "commands": list(plan.commands),
            "conditions": awaited,
        }
        return [Binding((), (), vehicles, ctx)]
    if sel.scope == "mission":
        out = []
        for m in plan.missions:
            ids = [c.id for c in m.commands]
            ctx = {"v": m.vehicle, "commands": ids, "first": ids[0], "last": ids[-1]}
            out.append(Binding((m.vehicle,), tuple(ids), (m.vehicle,), ctx))
        return out
    if sel.scope == "command":
        f = CommandFilter(category=sel.category, command=sel.command)
        return [
            Binding((c.id,), (c.id,), (vehicle_of[c.id],), {"c": c.id, "v": vehicle_of[c.id]})
            for c in plan.commands.values()
            if _matches(c, f, vocab)
        ]
    if sel.scope == "condition":
        waiters: dict[str, list[str]] = {}
        for c in plan.commands.values():
            for d in c.conditions:
                waiters.setdefault(d, []).append(c.id)
        return [
            Binding(
                (d,),
                (d, *waiters[d]),
                (vehicle_of[d],),
                {"c": d, "var": f"{d}Done", "waiters": waiters[d], "v": vehicle_of[d]},
            )
            for d in plan.commands
            if d in waiters
        ]
    assert sel.first is not None and sel.second is not None
    cmds = list(plan.commands.values())
    symmetric = sel.first == sel.second and "second-after-first" not in sel.relation
    out = []
    for i, a in enumerate(cmds):
        if not _matches(a, sel.first, vocab):
            continue
        for j, b in enumerate(cmds):
            if i == j or (symmetric and j < i) or not _matches(b, sel.second, vocab):
                continue
            if _related(plan, a, b, sel.relation):
                va, vb = vehicle_of[a.id], vehicle_of[b.id]
                ctx = {"a": a.id, "b": b.id, "va": va, "vb": vb}
                out.append(Binding((a.id, b.id), (a.id, b.id), tuple(dict.fromkeys((va, vb))), ctx))
    return out
