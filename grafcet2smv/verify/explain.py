"""Return a trace in plan words: per event, the commands finished and where vehicles are."""

from __future__ import annotations

from ..check.verdict import Trace, TraceState
from ..transform.plan_to_grafcet import PlanGrafcet


def _where(pg: PlanGrafcet, state: TraceState) -> dict[str, str]:
    tr = pg.trace
    out = {}
    values = dict(state.values)
    for veh, steps in tr.mission_steps.items():
        on = [s for s in steps if s in state.active]
        if not on:
            out[veh] = "ended"
            continue
        origin = tr.steps[on[0]]
        nxt = steps[origin.position + 1] if origin.position + 1 < len(steps) else None
        wait = ""
        if nxt is not None:
            cmd = tr.steps[nxt].command or ""
            missing = [
                d for d in tr.waits.get(cmd, ()) if not values.get(tr.condition_var[d], False)
            ]
            if missing:
                wait = f" (then {cmd} waits for {', '.join(missing)})"
        out[veh] = ("initial step" if origin.command is None else origin.command) + wait
    return out


def explain_trace(pg: PlanGrafcet, trace: Trace) -> list[str]:
    """Return the lines of a trace in plan words (after the first state, only what moved)."""
    lines = []
    previous: dict[str, str] = {}
    finished_of = {v: k for k, v in pg.trace.command_input.items()}
    for i, st in enumerate(trace.states):
        where = _where(pg, st)
        if st.error:
            lines.append(f"{i:>3}  error: {st.error}")
        if i == 0:
            head = "start"
            changed = where
        else:
            done = [finished_of.get(n, n) for n, v in st.inputs if v is True]
            head = ("finished: " + ", ".join(done)) if done else "no command finishes"
            if len(done) > 4:
                head = f"finished: {', '.join(done[:4])} … ({len(done)} commands)"
            changed = {v: w for v, w in where.items() if previous.get(v) != w}
        body = "; ".join(f"{v}: {w}" for v, w in changed.items()) or "nothing moves"
        lines.append(f"{i:>3}  {head} -> {body}")
        previous = where
    if trace.loop_start is not None:
        lines.append(f"     ... and from state {trace.loop_start} on, this repeats forever")
    return lines
