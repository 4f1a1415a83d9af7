"""Return witness and counterexample traces from the happens-before analysis.

No model checker is involved.

A state (positions per mission) that is a closure of live points is reached by
one event per point: the first event has every input false (initial steps
leave as their conditions allow), then each event sets the ``Finished`` input
of exactly one command, in a topological order of the points; commands whose
conditions become true at that event start in the same transient evolution.
The tests replay every such trace through ``grafcet.semantics``.
"""

from __future__ import annotations

from ..check.verdict import Trace, TraceState
from ..transform.plan_to_grafcet import PlanGrafcet
from .happens_before import HappensBefore


def _state(
    hb: HappensBefore, pg: PlanGrafcet, pos: list[int], true_inputs: frozenset[str], first: bool
) -> TraceState:
    active = []
    for m, veh in enumerate(hb.vehicles):
        steps = pg.trace.mission_steps[veh]
        if pos[m] < len(steps):
            active.append(steps[pos[m]])
    values = []
    for v in pg.grafcet.internals:
        d = pg.trace.variables[v.name].command
        dm, dk = hb.where[d]
        values.append((v.name, pos[dm] > dk))
    inputs = () if first else tuple((i.name, i.name in true_inputs) for i in pg.grafcet.inputs)
    return TraceState(frozenset(active), tuple(values), None, inputs)


def _forced(hb: HappensBefore, pos: list[int], candidates: range | tuple[int, ...]) -> None:
    """Start the missions among ``candidates`` whose first conditions have all finished."""
    for m in candidates:
        if pos[m] == 0 and all(
            pos[hb.mission_of_node[p]] >= hb.k_of(p) for p in hb.cpred(hb.offset[m])
        ):
            pos[m] = 1


def trace_to(
    hb: HappensBefore,
    pg: PlanGrafcet,
    target: dict[int, int],
    *,
    kind: str,
    then: dict[int, int] | None = None,
    loop: str | None = None,
) -> Trace:
    """Return a trace to the state ``target`` (then ``then``), optionally closed by a self-loop.

    ``loop``: ``"all-true"`` (every command reports finished: a fair loop) or
    ``"all-false"`` (no command finishes), repeated forever on the last state.
    """
    pos = [0] * len(hb.commands)
    states = [_state(hb, pg, pos, frozenset(), True)]
    _forced(hb, pos, range(len(hb.commands)))
    states.append(_state(hb, pg, pos, frozenset(), False))
    for goal in (target, then):
        if goal is None:
            continue
        for x in hb.order:
            m, k = hb.mission_of_node[x], hb.k_of(x)
            if k < 2 or goal.get(m, 0) < k or pos[m] >= k:
                continue
            fin = pg.trace.command_input[hb.commands[m][k - 2]]
            pos[m] = k
            _forced(hb, pos, tuple(hb.mission_of_node[y] for y in hb.csucc(x) if hb.k_of(y) == 1))
            states.append(_state(hb, pg, pos, frozenset([fin]), False))
    loop_start = None
    if loop is not None:
        every = frozenset(pg.trace.command_input.values()) if loop == "all-true" else frozenset()
        states.append(_state(hb, pg, pos, every, False))
        loop_start = len(states) - 1
    return Trace(kind, tuple(states), loop_start)


def everything_live(hb: HappensBefore) -> dict[int, int]:
    """Return the greatest reachable state: every live point has happened."""
    reach: dict[int, int] = {}
    for x in hb.order:
        m, k = hb.mission_of_node[x], hb.k_of(x)
        reach[m] = max(reach.get(m, 0), k)
    return reach
