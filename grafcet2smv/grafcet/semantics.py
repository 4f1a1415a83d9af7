"""Return the evolution of a GRAFCET, explicitly, by docs/spec/grafcet-semantics.md §2–3.

This is the reference interpreter: one external event = the firing of all
firable transitions at once, repeated with the same inputs until the situation
is stable (IEC 60848 evolution rules 2–5, "search for stability"). A conflict
of stored actions or a transient evolution that revisits a situation is an
error outcome, never resolved silently. The embedded checker, the exports and
the simulation are tested against it.

Hierarchy (docs/semantics.md, "Hierarchy, forcing and stored actions on
events"): a forced partial does not fire; after the firing, the constrained
partials are settled superiors first (enclosure, then forcing orders), two
constraints that disagree on a partial are a conflict; stored actions run for
the steps activated and deactivated by the whole micro-step; stored actions on
events run at the first micro-step of an external event only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from . import hierarchy
from .expr import TRUE, Value, edge_inputs, eval_int, evaluate
from .model import ForcingOrder, Grafcet, StoredAction
from .outputs import input_outputs

CONFLICT = "conflict"
UNSTABLE = "unstable"
RANGE = "range"


@dataclass(frozen=True)
class Situation:
    """The active steps and the values of the internal variables."""

    active: frozenset[str]
    values: tuple[tuple[str, Value], ...] = ()

    @property
    def env(self) -> dict[str, Value]:
        return dict(self.values)

    def __str__(self) -> str:
        steps = ",".join(sorted(self.active)) or "-"
        vals = " ".join(f"{k}={int(v) if isinstance(v, bool) else v}" for k, v in self.values)
        return f"{{{steps}}} {vals}".rstrip()


@dataclass(frozen=True)
class Firing:
    """One simultaneous firing (a micro-step of the transient evolution)."""

    transitions: tuple[str, ...]
    deactivated: tuple[str, ...]
    activated: tuple[str, ...]
    assignments: tuple[tuple[str, Value], ...]
    after: Situation


@dataclass(frozen=True)
class EventOutcome:
    """The result of one external event: the new stable situation, or an error."""

    situation: Situation
    firings: tuple[Firing, ...] = ()
    error: str | None = None
    detail: str = ""

    @property
    def fired(self) -> tuple[str, ...]:
        return tuple(t for f in self.firings for t in f.transitions)


def initial_situation(g: Grafcet) -> Situation:
    """Return X = S0 with every internal variable at its initial value."""
    return Situation(g.initial_steps, tuple((v.name, v.init) for v in g.internals))


def firable(
    g: Grafcet,
    sit: Situation,
    inputs: Mapping[str, Value],
    previous: Mapping[str, Value] | None = None,
) -> tuple[str, ...]:
    """Return the names of the transitions enabled and receptive under ``inputs``."""
    env = {**sit.env, **inputs}
    frozen = forced(g, sit.active)
    return tuple(
        t.name
        for t in g.transitions
        if all(p in sit.active for p in t.pre)
        and not any(g.partial_of.get(p) in frozen for p in t.pre)
        and evaluate(t.receptivity, env, sit.active, previous)
    )


def forced(g: Grafcet, active: frozenset[str]) -> set[str]:
    """Return the partials that a forcing order holds while ``active`` are the active steps."""
    return {o.partial for o in g.forcing if o.step in active}


def settle(g: Grafcet, before: frozenset[str], fired: set[str]) -> tuple[frozenset[str], str]:
    """Return the situation after enclosure and forcing, from ``fired`` (after the firing), or
    (``fired``, reason) when two constraints on one partial disagree.

    The constrained partials are settled superiors first; for each: its enclosing step
    inactive imposes no active step, its enclosing step just activated imposes the steps
    with an activation link; each forcing order whose step is active imposes its situation
    (``current``: the partial as the firing left it).
    """
    now = set(fired)
    for p in hierarchy.order(g):
        mine = frozenset(p.steps)
        current = frozenset(now & mine)
        imposed: list[tuple[str, frozenset[str]]] = []
        if p.enclosing is not None:
            if p.enclosing not in now:
                imposed.append((f"enclosing step {p.enclosing} inactive", frozenset()))
            elif p.enclosing not in before:
                imposed.append((f"enclosing step {p.enclosing} activated", hierarchy.links(p, g)))
        for o in hierarchy.orders_on(g, p.name):
            if o.step not in now:
                continue
            target = {
                "current": current,
                "empty": frozenset(),
                "initial": hierarchy.initials(p, g),
                "explicit": frozenset(o.steps),
            }[o.situation]
            imposed.append((f"forcing order of step {o.step} G{{{_situation(o)}}}", target))
        for why, target in imposed[1:]:
            if target != imposed[0][1]:
                first, steps = imposed[0]
                return frozenset(fired), (
                    f"{CONFLICT}: partial {p.name}: {first} imposes {_steps(steps)},"
                    f" {why} imposes {_steps(target)} in one micro-step"
                )
        if imposed:
            now = (now - mine) | imposed[0][1]
    return frozenset(now), ""


def _situation(o: ForcingOrder) -> str:
    """Return the forced situation as IEC 60848 writes it: ``*``, empty, ``INIT``, steps."""
    if o.situation == "explicit":
        return ",".join(o.steps)
    return {"current": "*", "empty": "", "initial": "INIT"}[o.situation]


def _steps(steps: frozenset[str]) -> str:
    return "{" + ",".join(sorted(steps)) + "}"


def has_event_actions(g: Grafcet) -> bool:
    """Return whether some stored action runs on an event."""
    return hierarchy.memo(g, "events", lambda x: any(a.when == "event" for a in x.stored_actions))


def _runs(
    a: StoredAction,
    before: frozenset[str],
    after: frozenset[str],
    first: bool,
    env: Mapping[str, Value],
    previous: Mapping[str, Value] | None,
) -> bool:
    if a.when == "activation":
        happens = a.step in after and a.step not in before
    elif a.when == "deactivation":
        happens = a.step in before and a.step not in after
    else:
        happens = first and a.step in before
    return happens and (a.condition == TRUE or evaluate(a.condition, env, before, previous))


def fire(
    g: Grafcet,
    sit: Situation,
    names: tuple[str, ...],
    inputs: Mapping[str, Value],
    previous: Mapping[str, Value] | None = None,
    first: bool = False,
) -> tuple[Firing | None, str]:
    """Return the firing of ``names`` from ``sit``, or (None, reason) on a conflict.

    ``first``: the first micro-step of the external event (stored actions on events run).
    """
    trans = [g.transition_by_name[n] for n in names]
    deact = {p for t in trans for p in t.pre}
    act = {q for t in trans for q in t.post}
    new_active: frozenset[str] | set[str] = (sit.active - deact) | act
    if g.is_hierarchical:
        new_active, reason = settle(g, sit.active, set(new_active))
        if reason:
            return None, reason
    env = {**sit.env, **inputs}
    leaving = sit.active - new_active
    entering = new_active - sit.active
    writes: dict[str, tuple[Value, str]] = {}
    for a in g.stored_actions:
        if _runs(a, sit.active, frozenset(new_active), first, env, previous):
            decl = g.variable_by_name[a.variable]
            value: Value = (
                evaluate(a.value, env, sit.active, previous)  # type: ignore[arg-type]
                if decl.is_bool
                else eval_int(a.value, env, previous)  # type: ignore[arg-type]
            )
            if a.variable in writes and writes[a.variable][0] != value:
                return None, (
                    f"{CONFLICT}: {a.variable} := {writes[a.variable][0]!r} (step {writes[a.variable][1]})"
                    f" and := {value!r} (step {a.step}) in one firing"
                )
            if not decl.is_bool:
                rng = decl.type
                assert not isinstance(rng, str)
                if not rng.lo <= int(value) <= rng.hi:
                    return None, f"{RANGE}: {a.variable} := {value} outside {rng.lo}..{rng.hi}"
            writes[a.variable] = (value, a.step)
    values = tuple((k, writes[k][0] if k in writes else v) for k, v in sit.values)
    after = Situation(frozenset(new_active), values)
    return (
        Firing(
            tuple(sorted(names)),
            tuple(sorted(leaving)),
            tuple(sorted(entering)),
            tuple(sorted((k, v[0]) for k, v in writes.items())),
            after,
        ),
        "",
    )


def event(
    g: Grafcet,
    sit: Situation,
    inputs: Mapping[str, Value],
    previous: Mapping[str, Value] | None = None,
) -> EventOutcome:
    """Return the outcome of the external event ``inputs`` from the stable situation ``sit``.

    With stored actions on events, the first micro-step runs them (and fires what is
    firable, maybe nothing); the search for stability starts after it. An input that
    ``previous`` does not give has its value before the first event (``no_event``).
    """
    if uses_edges(g):
        previous = {**no_event(g), **(previous or {})}
    seen: dict[Situation, int] = {sit: 0}
    trail = [sit]
    firings: list[Firing] = []
    current = sit
    first = has_event_actions(g)
    if first:
        seen, trail = {}, []
    while True:
        names = firable(g, current, inputs, previous)
        if first:
            env = {**sit.env, **inputs}
            if not names and not any(
                _runs(a, sit.active, sit.active, True, env, previous) for a in g.stored_actions
            ):
                return EventOutcome(current, tuple(firings))
        elif not names:
            return EventOutcome(current, tuple(firings))
        firing, reason = fire(g, current, names, inputs, previous, first)
        first = False
        if firing is None:
            kind = reason.split(":", 1)[0]
            return EventOutcome(sit, tuple(firings), kind, reason)
        firings.append(firing)
        current = firing.after
        if current in seen:
            cycle = trail[seen[current] :] + [current]
            return EventOutcome(
                sit,
                tuple(firings),
                UNSTABLE,
                "unstable: the transient evolution cycles through "
                + " -> ".join(str(s) for s in cycle),
            )
        seen[current] = len(trail)
        trail.append(current)


def outputs(
    g: Grafcet, sit: Situation, inputs: Mapping[str, Value] | None = None
) -> dict[str, bool]:
    """Return the values of the outputs in a stable situation (continuous actions).

    An output whose assignment condition reads inputs follows the current event's
    ``inputs`` (IEC 60848): without them it has no value and is left out (it is not an
    atom of a state, grafcet.outputs), never computed as if the inputs were false.
    """
    dependent = input_outputs(g)
    if inputs is None:
        env, skip = sit.env, set(dependent)
    else:
        env, skip = {**sit.env, **inputs}, set()
    out = {v.name: False for v in g.outputs if v.name not in skip}
    for a in g.continuous_actions:
        if a.output in skip:
            continue
        if a.step in sit.active and evaluate(a.condition, env, sit.active):
            out[a.output] = True
    return out


@dataclass(frozen=True)
class State:
    """A state of the Kripke structure: a stable situation, or an error sink."""

    situation: Situation
    error: str | None = None
    last_inputs: tuple[tuple[str, Value], ...] = field(default=())


def atoms(g: Grafcet, state: State) -> dict[str, Value]:
    """Return the atomic propositions of a state: X_s, internals, outputs, error flags (an
    output whose condition reads inputs is no atom: ``outputs``)."""
    sit = state.situation
    vals: dict[str, Value] = {f"X{s.name}": s.name in sit.active for s in g.steps}
    vals.update(sit.env)
    vals.update(outputs(g, sit))
    vals["error"] = state.error is not None
    vals["conflict"] = state.error in (CONFLICT, RANGE)
    vals["unstable"] = state.error == UNSTABLE
    return vals


def no_event(g: Grafcet) -> dict[str, Value]:
    """Return the previous inputs before the first event: false, or the low end of the range."""
    return {v.name: False if isinstance(v.type, str) else v.type.lo for v in g.inputs}


def edge_reads(g: Grafcet) -> set[str]:
    """Return the inputs whose ↑/↓ or Prev a receptivity, action value or condition reads."""
    out = {n for t in g.transitions for n in edge_inputs(t.receptivity)}
    for a in g.stored_actions:
        out |= edge_inputs(a.value) | edge_inputs(a.condition)  # type: ignore[arg-type]
    return out


def uses_edges(g: Grafcet) -> bool:
    """Return True if a receptivity, action value or action condition reads ↑/↓ of an input."""
    return hierarchy.memo(g, "uses_edges", lambda x: bool(edge_reads(x)))


def successor(
    g: Grafcet, state: State, inputs: Mapping[str, Value]
) -> tuple[State, EventOutcome | None]:
    """Return the Kripke successor of ``state`` under the event ``inputs``.

    Error states are sinks (a self-loop): the flags stay set and the situation
    is the one in which the failing event started.
    """
    if state.error is not None:
        return state, None
    previous = dict(state.last_inputs) if state.last_inputs or uses_edges(g) else None
    out = event(g, state.situation, inputs, previous)
    keep = tuple(sorted(inputs.items())) if uses_edges(g) else ()
    return State(out.situation, out.error, keep), out
