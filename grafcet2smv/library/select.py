"""Return the bindings of a selector in a plan.

A binding is a command, pair, mission or condition a pattern is instantiated for.

"The same place" (relation ``same-place``): two commands of different vehicles
whose places are closer than the plan's ``safety_distance`` in x/y (or at
exactly the same x/y, even when ``safety_distance`` is 0). The place of a
motion command is its target; the place of any other command is the target of
the last motion command before it in its mission — the vehicle grabs, drops,
loiters or lands where it went (the paper's handover pairs: the UGV dropping at
the handover position while the UAV flies there). A command before any motion
has no known place. A command of unknown kind is located like a hold command; one
with no known place is reported by ``unplaced`` (its check is skipped, never
silently left out). Altitude is ignored: a UAV at (8, 3, 2) is at the same place
as a UGV at (8, 3), since it hovers over it (docs/spec/plan-format.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import cached_property, partial
from operator import itemgetter

from ..frozen import fast_init
from ..plan.model import Command, Plan
from .load import Vocabulary
from .model import CommandFilter, Selector


@fast_init
@dataclass(frozen=True, eq=False)
class Binding:
    """One instantiation point: the names a template sees, the commands and vehicles it is about.

    ``context`` is what a template sees: ``own``, then what ``more`` returns (the
    commands' types, categories, names and parameters), made when first read. A
    template that reads only names of ``own`` is filled from ``own`` alone
    (``library.shape``), so most instances never make the rest.
    """

    key: tuple[str, ...]  # what distinguishes this instance, e.g. (a, b)
    commands: tuple[str, ...]
    vehicles: tuple[str, ...]
    own: dict[str, object] = field(default_factory=dict)
    more: Callable[[], dict[str, object]] | None = field(default=None, repr=False)

    @cached_property
    def context(self) -> dict[str, object]:
        """Return every name a template sees (``own``, then ``more``)."""
        return self.own if self.more is None else {**self.own, **self.more()}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Binding):
            return NotImplemented
        return (self.key, self.commands, self.vehicles, self.context) == (
            other.key,
            other.commands,
            other.vehicles,
            other.context,
        )

    def __hash__(self) -> int:
        return hash((self.key, self.commands, self.vehicles, self.context))  # a dict: unhashable


def _matches(cmd: Command, f: CommandFilter, vocab: Vocabulary) -> bool:
    """Return True if the name and category filters of ``f`` take ``cmd``."""
    return _takes(cmd.command, f, vocab)


def _takes(name: str, f: CommandFilter, vocab: Vocabulary) -> bool:
    """Return True if the name and category filters of ``f`` take the commands named ``name``."""
    if f.command and name not in f.command:
        return False
    # an unknown command is selected as the vocabulary's ``unknown`` category (hold): it
    # never makes a check vanish (docs/spec/plan-format.md)
    return not f.category or vocab.checked_as(name) in f.category


def _same_value(a: object, b: object) -> bool:
    """Return True if a parameter value equals a filter value: numbers as numbers, text as
    text, never a Boolean as a number."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, int | float) and isinstance(b, int | float):
        return a == b
    return type(a) is type(b) and a == b


def _matches_vehicle(plan: Plan, cmd: Command, f: CommandFilter) -> bool:
    """Return True if the vehicle and parameter filters of ``f`` take ``cmd``."""
    vehicle = plan.missions[plan.position_of[cmd.id][0]].vehicle
    if f.vehicle and vehicle not in f.vehicle:
        return False
    if f.vehicle_type and plan.vehicle_by_id[vehicle].type not in f.vehicle_type:
        return False
    if any(k not in cmd.params for k in f.has):
        return False
    return all(
        k in cmd.params and any(_same_value(cmd.params[k], v) for v in values)
        for k, values in f.params
    )


def _filtered(plan: Plan, f: CommandFilter, vocab: Vocabulary) -> list[Command]:
    """Return the commands ``f`` takes, in plan order (names decided once per command name)."""
    groups = [cs for name, cs in plan.commands_named.items() if _takes(name, f, vocab)]
    if len(groups) == 1:
        taken = list(groups[0])
    else:
        pos = plan.position_of  # in plan order, as the ids are unique
        taken = sorted((c for cs in groups for c in cs), key=lambda c: pos[c.id])
    if f.by_name_only:
        return taken
    return [c for c in taken if _matches_vehicle(plan, c, f)]


def about(plan: Plan, cmd: Command, vocab: Vocabulary, suffix: str = "") -> dict[str, object]:
    """Return what a template sees of a command besides its id: its vehicle's type, its
    category (as it is selected), its command name and its parameters."""
    keys = _ABOUT.get(suffix) or _about_keys(suffix)
    vehicle = plan.missions[plan.position_of[cmd.id][0]].vehicle
    return {
        keys[0]: plan.vehicle_by_id[vehicle].type,
        keys[1]: vocab.checked_as(cmd.command),
        keys[2]: cmd.command,
        keys[3]: dict(cmd.params),
    }


def _about_keys(suffix: str) -> tuple[str, str, str, str]:
    return (f"type{suffix}", f"category{suffix}", f"command{suffix}", f"params{suffix}")


_ABOUT = {suffix: _about_keys(suffix) for suffix in ("", "_a", "_b")}  # the names, made once


def places(plan: Plan) -> dict[str, tuple[float, float]]:
    """Return the place of every command that has one (see the module docstring)."""
    out: dict[str, tuple[float, float]] = {}
    for m in plan.missions:
        here: tuple[float, float] | None = None
        for c in m.commands:
            # c.target, inline (this runs for every command of a plan)
            params = c.params
            x = params.get("pos_x")
            if x is not None:
                y = params.get("pos_y")
                tx, ty = type(x), type(y)
                if (tx is float or tx is int) and (ty is float or ty is int):
                    here = (x if tx is float else float(x), y if ty is float else float(y))  # type: ignore[assignment,arg-type]
                elif y is not None and c.target is not None:
                    here = c.target  # a subclass of int or float: as Command.number reads it
            if here is not None:
                out[c.id] = here
    return out


def same_place(
    a: Command,
    b: Command,
    safety_distance: float,
    where: dict[str, tuple[float, float]] | None = None,
) -> bool:
    """Return True if two commands' places count as the same place (x/y only)."""
    ta = where.get(a.id) if where is not None else a.target
    tb = where.get(b.id) if where is not None else b.target
    if ta is None or tb is None:
        return False
    d = math.dist(ta, tb)
    return d == 0.0 or d < safety_distance


def _related(
    plan: Plan,
    a: Command,
    b: Command,
    relations: tuple[str, ...],
    where: dict[str, tuple[float, float]],
) -> bool:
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
        if r == "same-place" and (
            ma[0] == mb[0] or not same_place(a, b, plan.safety_distance, where)
        ):
            return False
    return True


def bindings(
    sel: Selector,
    plan: Plan,
    vocab: Vocabulary,
    where: dict[str, tuple[float, float]] | None = None,
) -> list[Binding]:
    """Return the bindings of ``sel`` in ``plan``, in plan order (``where``: ``places(plan)``)."""
    missions, position_of = plan.missions, plan.position_of

    def vehicle(cid: str) -> str:
        return missions[position_of[cid][0]].vehicle

    if sel.scope == "plan":
        vehicles = tuple(m.vehicle for m in plan.missions)
        ctx: dict[str, object] = {
            "vehicles": list(vehicles),
            "commands": list(plan.commands),
            "conditions": list(plan.waiters),  # the awaited commands, in plan order
            "types": {v.id: v.type for v in plan.vehicles},
        }
        return [Binding((), (), vehicles, ctx)]
    if sel.scope == "mission":
        out = []
        for m, ids in zip(plan.missions, plan.mission_ids, strict=True):
            vtype = plan.vehicle_by_id[m.vehicle].type
            if (sel.vehicle and m.vehicle not in sel.vehicle) or (
                sel.vehicle_type and vtype not in sel.vehicle_type
            ):
                continue
            ctx = {
                "v": m.vehicle,
                "commands": list(ids),
                "first": ids[0],
                "last": ids[-1],
                "type": vtype,
            }
            out.append(Binding((m.vehicle,), ids, (m.vehicle,), ctx))
        return out
    if sel.scope == "command":
        return [
            Binding((c.id,), (c.id,), (v,), {"c": c.id, "v": v}, partial(about, plan, c, vocab))
            for c in _filtered(plan, sel.filter, vocab)
            if (v := vehicle(c.id)) is not None
        ]
    if sel.scope == "condition":
        waiters = plan.waiters  # awaited command -> the commands waiting for it, in plan order
        awaited_cmds = [plan.commands[d] for d in waiters]
        f = sel.filter
        if f != CommandFilter():
            taken = {c.id for c in _filtered(plan, f, vocab)}
            awaited_cmds = [c for c in awaited_cmds if c.id in taken]
        out = []
        add = out.append
        for d in awaited_cmds:
            did = d.id
            ws, v = waiters[did], missions[position_of[did][0]].vehicle
            ctx = {"c": did, "var": f"{did}Done", "waiters": list(ws), "v": v}
            add(Binding((did,), (did, *ws), (v,), ctx, partial(about, plan, d, vocab)))
        return out
    assert sel.first is not None and sel.second is not None
    pos = plan.position_of  # (mission, position): in plan order, as the ids are unique
    firsts = _filtered(plan, sel.first, vocab)
    seconds = firsts if sel.second == sel.first else _filtered(plan, sel.second, vocab)
    symmetric = sel.first == sel.second and "second-after-first" not in sel.relation
    found: list[tuple[tuple[int, int], tuple[int, int]]] = []
    if "same-place" not in sel.relation:
        where = {}
    elif where is None:
        where = places(plan)
    for a, candidates in _candidates(sel, plan, firsts, seconds, where):
        for b in candidates:
            if a.id == b.id or (symmetric and pos[b.id] < pos[a.id]):
                continue
            if _related(plan, a, b, sel.relation, where):
                found.append((pos[a.id], pos[b.id]))
    out = []
    for (ma, ja), (mb, jb) in sorted(set(found)):
        a, b = missions[ma].commands[ja], missions[mb].commands[jb]
        va, vb = vehicle(a.id), vehicle(b.id)
        ctx = {
            "a": a.id,
            "b": b.id,
            "va": va,
            "vb": vb,
            **about(plan, a, vocab, "_a"),
            **about(plan, b, vocab, "_b"),
        }
        out.append(Binding((a.id, b.id), (a.id, b.id), tuple(dict.fromkeys((va, vb))), ctx))
    return out


def unplaced(
    sel: Selector,
    plan: Plan,
    vocab: Vocabulary,
    where: dict[str, tuple[float, float]] | None = None,
) -> list[Command]:
    """Return the unknown commands a same-place selector takes but cannot locate.

    An unknown command without pos_x/pos_y before any motion of its vehicle has no
    known place: the place check cannot be instantiated for it, and is reported as
    skipped rather than left out.
    """
    if sel.scope != "pair" or "same-place" not in sel.relation:
        return []
    assert sel.first is not None and sel.second is not None
    if where is None:
        where = places(plan)
    return [
        c
        for c in plan.commands.values()
        if vocab.category_of(c.command) is None
        and c.id not in where
        and (_matches(c, sel.first, vocab) or _matches(c, sel.second, vocab))
    ]


def _candidates(
    sel: Selector,
    plan: Plan,
    firsts: list[Command],
    seconds: list[Command],
    where: dict[str, tuple[float, float]],
) -> Iterator[tuple[Command, list[Command]]]:
    """Return, for each first command, the second commands it may be related to (a superset)."""
    rel = set(sel.relation)
    if rel & {"same-mission", "second-after-first"}:
        by_mission: dict[int, list[Command]] = {}
        for b in seconds:
            by_mission.setdefault(plan.position_of[b.id][0], []).append(b)
        for a in firsts:
            yield a, by_mission.get(plan.position_of[a.id][0], [])
    elif "same-object" in rel:
        by_object: dict[str, list[Command]] = {}
        for b in seconds:
            if b.object is not None:
                by_object.setdefault(b.object, []).append(b)
        for a in firsts:
            yield a, by_object.get(a.object, []) if a.object is not None else []
    elif "same-place" in rel:
        yield from _close_pairs(plan, firsts, seconds, where)
    else:
        for a in firsts:
            yield a, seconds


def _close_pairs(
    plan: Plan,
    firsts: list[Command],
    seconds: list[Command],
    where: dict[str, tuple[float, float]],
) -> Iterator[tuple[Command, list[Command]]]:
    """Return commands of different missions at the same place, by a sweep along x."""
    sd = plan.safety_distance
    position_of = plan.position_of
    # one list for both sides: every point is a first and a second, nothing to look up
    first_ids = None if seconds is firsts else {c.id for c in firsts}
    second_ids = None if seconds is firsts else {c.id for c in seconds}
    both = firsts if seconds is firsts else {c.id: c for c in [*firsts, *seconds]}.values()
    get = where.get
    points = [
        (t[0], t[1], position_of[cid][0], c) for c in both if (t := get(cid := c.id)) is not None
    ]
    # by x alone: points of equal x may come in any order, since a pair whose x differ by at
    # most sd is met from whichever comes first (the pairs are sorted by the caller)
    points.sort(key=itemgetter(0))
    xs = [pt[0] for pt in points]
    n = len(points)
    near: dict[str, list[Command]] = {}
    by_id: dict[str, Command] = {}
    for i, (xp, yp, mp, p) in enumerate(points):
        j = i + 1
        while j < n and xs[j] - xp <= sd:  # most points have no neighbour: one test each
            _, yq, mq, q = points[j]
            xq = xs[j]
            j += 1
            if mq == mp:
                continue
            d = math.dist((xp, yp), (xq, yq))
            if d == 0.0 or d < sd:
                for a, b in ((p, q), (q, p)):
                    if first_ids is None or (
                        a.id in first_ids and b.id in second_ids  # type: ignore[operator]
                    ):
                        near.setdefault(a.id, []).append(b)
                        by_id[a.id] = a
    for aid, bs in near.items():
        yield by_id[aid], bs
