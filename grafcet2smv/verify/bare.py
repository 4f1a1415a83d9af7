"""Return the bare-GRAFCET analyses: reachable steps, concurrency, races, dead transitions, errors.

``analyse(g)`` is the API; ``verify`` on a GRAFCET model reports its results
(``verify.bare_report``). Every set is exact, computed on the embedded
checker's Kripke structure (spec §3; ``check.embedded.bare``); what a timeout
leaves undecided is TIMEOUT, what the encoding cannot represent UNSUPPORTED,
never HOLDS. Witness traces are replayed with the reference semantics
(``grafcet.semantics``); a trace it does not reproduce is flagged in the message.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

from ..check.embedded.bare import BareFacts, build_facts
from ..check.embedded.clock import Clock, Timeout
from ..check.embedded.encoding import EncodingError
from ..check.explain import replay_problems
from ..check.verdict import Result, Status, Trace
from ..grafcet.model import Grafcet

BACKEND = "embedded"
ASSUMPTION = "none"
DELAY = re.compile(r"\bdelay\b", re.IGNORECASE)  # the comment of an input that stands for a delay

# property families: id -> (title template, formula template, severity)
FAMILIES: dict[str, tuple[str, str, str]] = {
    "step-reachable": ("step {0} is reachable", "EF X{0}", "warning"),
    "steps-exclusive": (
        "steps {0} are never active together",
        "AG !({1})",
        "error",
    ),
    "no-race": (
        "no two stored actions write different values to {0} in one firing",
        "AG !conflict({0})",
        "error",
    ),
    "in-range": (
        "no stored action writes {0} outside its range",
        "AG !range({0})",
        "error",
    ),
    "transition-can-fire": (
        "transition {0} can fire",
        "EF fires({0})  (in a micro-step of some event)",
        "warning",
    ),
    "stable": (
        "every transient evolution reaches a stable situation",
        "AG !unstable",
        "error",
    ),
    "no-dead-situation": (
        "no reachable situation is dead (no event ever fires a transition again)",
        "AG EF (some event fires a transition)",
        "warning",
    ),
}
PHASES = ("steps", "pairs", "transient", "stable", "dead")


@dataclass(frozen=True)
class BareAnalysis:
    """The analyses of one bare GRAFCET, exact where ``complete``.

    Plain fields (for comparisons with other tools):

    - ``reachable_steps`` / ``unreachable_steps``: steps active / never active in a
      reachable stable situation (spec §3); ``transient_steps``: the steps active in
      some transient situation (a step only there is unreachable yet passed through);
    - ``concurrent_pairs``: every pair {s, t} active together in a reachable stable
      situation; ``maximal_situations``: the step sets of reachable stable situations
      that no other contains (up to a limit; ``maximal_count`` is how many there are);
    - ``races``: the variables two stored actions write with different values in one
      micro-step of a reachable evolution; ``range_errors``: integer variables written
      out of range;
    - ``never_fired``: the transitions that fire in no micro-step of any evolution from
      a reachable stable situation; ``fired``: those that can fire;
    - ``unstable``: HOLDS if no reachable event leads to an unstable evolution (VIOLATED
      if one does); ``dead``: HOLDS if no reachable stable situation is dead, with
      ``dead_situations`` (step sets, up to a limit) where some are;
    - ``complete``: every analysis finished (no TIMEOUT/UNSUPPORTED); elements of an
      unfinished analysis are in none of its sets.

    ``results`` holds one Result per property instance (ids such as
    ``step-reachable[S3]``, ``steps-exclusive[S2,S5]``, ``no-race[x]``,
    ``transition-can-fire[t4]``, ``stable``, ``no-dead-situation``), with witnesses.
    ``through_delay``: the ids whose trace sets a delay input (delays are
    over-approximated: such a witness may be spurious).
    """

    reachable_steps: frozenset[str] = frozenset()
    unreachable_steps: frozenset[str] = frozenset()
    transient_steps: frozenset[str] = frozenset()
    concurrent_pairs: frozenset[frozenset[str]] = frozenset()
    maximal_situations: tuple[frozenset[str], ...] = ()
    maximal_count: int | None = None
    races: frozenset[str] = frozenset()
    range_errors: frozenset[str] = frozenset()
    fired: frozenset[str] = frozenset()
    never_fired: frozenset[str] = frozenset()
    unstable: Status = Status.UNKNOWN
    dead: Status = Status.UNKNOWN
    dead_situations: tuple[frozenset[str], ...] = ()
    complete: bool = False
    results: tuple[Result, ...] = ()
    states: int | None = None
    time_s: float = 0.0
    message: str = ""  # why an analysis did not finish
    through_delay: frozenset[str] = frozenset()
    pair_traces: dict[frozenset[str], Trace] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)  # seconds per phase


def family_of(pid: str) -> str:
    """Return the family of a property id (``step-reachable[S3]`` -> ``step-reachable``)."""
    return pid.split("[", 1)[0]


def parse_groups(specs: Sequence[str], g: Grafcet) -> list[tuple[str, ...]]:
    """Return the step groups of ``--exclusive A,B[,C…]`` (ValueError naming a bad one)."""
    groups = []
    for spec in specs:
        names = tuple(n.strip() for n in spec.split(","))
        if len(names) < 2 or any(not n for n in names):
            raise ValueError(f"--exclusive {spec!r}: give two or more step names, A,B[,C…]")
        for n in names:
            if n not in g.step_by_name:
                raise ValueError(f"--exclusive {spec!r}: no step {n!r} in the model")
        twice = next((n for i, n in enumerate(names) if n in names[:i]), None)
        if twice is not None:  # a step is always "active together" with itself
            raise ValueError(f"--exclusive {spec!r}: step {twice!r} is named twice")
        groups.append(names)
    return groups


@dataclass
class _Run:
    g: Grafcet
    clock: Clock
    witnesses: bool
    pair_witnesses: int
    delays: frozenset[str]
    results: dict[str, Result] = field(default_factory=dict)
    states: int | None = None

    def result(
        self,
        pid: str,
        status: Status,
        t0: float,
        message: str = "",
        trace: Trace | None = None,
        **extra: object,
    ) -> Result:
        family = family_of(pid)
        args = pid[len(family) + 1 : -1] if "[" in pid else ""
        names = args.split(",") if args else []
        formula = FAMILIES[family][1].format(
            args, " & ".join(f"X{n}" for n in names) if family == "steps-exclusive" else ""
        )
        if trace is not None:
            problems = replay_problems(trace, self.g)
            if problems:
                message = (message + "; " if message else "") + (
                    "WARNING: the trace does not replay: " + "; ".join(problems)
                )
            used = sorted(
                {n for st in trace.states for n, v in st.inputs if v is True and n in self.delays}
            )
            if used:
                extra["through_delay"] = used
                message = (message + "; " if message else "") + (
                    f"the trace sets the delay input{'s' if len(used) > 1 else ''}"
                    f" {', '.join(used)}: delays are over-approximated, it may be spurious"
                )
        r = Result(
            pid,
            formula,
            status,
            BACKEND,
            ASSUMPTION,
            time.monotonic() - t0,
            self.states,
            trace,
            message,
            dict(extra),
        )
        self.results[pid] = r
        return r


def property_ids(g: Grafcet, groups: Sequence[tuple[str, ...]] = ()) -> list[str]:
    """Return the ids of the properties ``analyse`` decides for ``g``, in report order."""
    ids = [f"step-reachable[{s.name}]" for s in g.steps]
    ids += [f"steps-exclusive[{','.join(gr)}]" for gr in groups]
    written = list(dict.fromkeys(a.variable for a in g.stored_actions))
    ids += [f"no-race[{v}]" for v in written]
    ids += [f"in-range[{v}]" for v in written if not g.variable_by_name[v].is_bool]
    ids += [f"transition-can-fire[{t.name}]" for t in g.transitions]
    return ids + ["stable", "no-dead-situation"]


def analyse(
    g: Grafcet,
    timeout: float | None = None,
    *,
    exclusive: Sequence[tuple[str, ...]] = (),
    witnesses: bool = True,
    pair_witnesses: int = 10,
    maximal_limit: int = 64,
    dead_limit: int = 20,
    on_result: Callable[[Result], None] | None = None,
) -> BareAnalysis:
    """Return the bare-GRAFCET analyses of ``g`` within ``timeout`` seconds (see BareAnalysis).

    ``exclusive``: step groups that must be pairwise exclusive (each a
    ``steps-exclusive`` property); ``witnesses``: build traces (reachable steps, firing
    transitions, races, instability, a dead situation, violated exclusions);
    ``pair_witnesses``: traces for the first so many concurrent pairs (in
    ``pair_traces``); the limits bound the situations listed. ``on_result`` hears of
    each result when it is decided.
    """
    for gr in exclusive:  # as parse_groups makes them: a group of one step cannot fail
        if len(set(gr)) != len(gr) or len(gr) < 2 or any(n not in g.step_by_name for n in gr):
            raise ValueError(
                f"steps-exclusive group {gr!r}: two or more distinct steps of the model"
            )
    t_start = time.monotonic()
    clock = Clock(timeout)
    delays = frozenset(v.name for v in g.inputs if DELAY.search(v.comment))
    run = _Run(g, clock, witnesses, pair_witnesses, delays)
    ids = property_ids(g, exclusive)
    out: dict[str, object] = {}
    done: list[str] = []
    heard: set[str] = set()
    message = ""
    try:
        facts = build_facts(g, clock)
        run.states = facts.count(facts.stable)
        out["build_s"] = clock.elapsed()
        for phase in PHASES:
            t0 = time.monotonic()
            PHASE_OF[phase](facts, run, out, exclusive, maximal_limit, dead_limit)
            out[f"{phase}_s"] = time.monotonic() - t0
            done.append(phase)
            if on_result is not None:
                for pid in ids:
                    if pid in run.results and pid not in heard:
                        heard.add(pid)
                        on_result(run.results[pid])
    except EncodingError as exc:
        message = f"the model cannot be encoded: {exc}"
        status = Status.UNSUPPORTED
    except Timeout as exc:
        message = f"{exc} (finished: {', '.join(done) or 'nothing'})"
        status = Status.TIMEOUT
    except MemoryError:
        message = "out of memory"
        status = Status.MEMOUT
    else:
        status = Status.HOLDS
    results = []
    for pid in ids:
        r = run.results.get(pid)
        if r is None:
            assert status is not Status.HOLDS, f"{pid} was not decided"
            r = run.result(pid, status, clock.start, message)
        results.append(r)
    by = {r.property: r for r in results}
    fam = {pid: family_of(pid) for pid in ids}

    def named(family: str, st: Status) -> frozenset[str]:
        return frozenset(
            pid[len(family) + 1 : -1] for pid in ids if fam[pid] == family and by[pid].status == st
        )

    return BareAnalysis(
        reachable_steps=named("step-reachable", Status.HOLDS),
        unreachable_steps=named("step-reachable", Status.VIOLATED),
        transient_steps=out.get("transient_steps", frozenset()),  # type: ignore[arg-type]
        concurrent_pairs=out.get("pairs", frozenset()),  # type: ignore[arg-type]
        maximal_situations=tuple(out.get("maximal", ())),  # type: ignore[arg-type]
        maximal_count=out.get("maximal_count"),  # type: ignore[arg-type]
        races=named("no-race", Status.VIOLATED),
        range_errors=named("in-range", Status.VIOLATED),
        fired=named("transition-can-fire", Status.HOLDS),
        never_fired=named("transition-can-fire", Status.VIOLATED),
        unstable=by["stable"].status,
        dead=by["no-dead-situation"].status,
        dead_situations=tuple(out.get("dead", ())),  # type: ignore[arg-type]
        complete=status is Status.HOLDS,
        results=tuple(results),
        states=run.states,
        time_s=time.monotonic() - t_start,
        message=message,
        through_delay=frozenset(r.property for r in results if "through_delay" in r.extra),
        pair_traces=out.get("pair_traces", {}),  # type: ignore[arg-type]
        timings={k: v for k, v in out.items() if k.endswith("_s")},  # type: ignore[misc]
    )


Phase = Callable[[BareFacts, _Run, dict[str, object], Sequence[tuple[str, ...]], int, int], None]


def _linked(g: Grafcet) -> set[str]:
    """Return the steps some path of the step/transition graph leads to from a step that can
    be activated otherwise: an initial step, a step with an activation link (its enclosing
    step activates it) or a step a forcing order names."""
    import networkx as nx

    starts = set(g.initial_steps) | {s.name for s in g.steps if s.activation_link}
    starts |= {s for f in g.forcing for s in f.steps}
    found: set[str] = set()
    for s in starts:
        found |= {n for k, n in nx.descendants(g.graph, ("S", s)) if k == "S"} | {s}
    return found


def _steps(
    f: BareFacts, run: _Run, out: dict[str, object], groups: Sequence[tuple[str, ...]], *_: int
) -> None:
    linked = _linked(run.g)
    for s in run.g.steps:
        t0 = time.monotonic()
        run.clock.tick()
        pid = f"step-reachable[{s.name}]"
        target = f.stable & f.enc.active(s.name)
        if target == f.bdd.false:
            why = f"step {s.name} is active in no reachable stable situation"
            if s.name not in linked:
                why += " (no path of transitions leads to it from an initial step, an activation"
                why += " link or a forcing order)"
            run.result(pid, Status.VIOLATED, t0, why)
            continue
        trace = f.trace_to_stable(target) if run.witnesses else None
        run.result(pid, Status.HOLDS, t0, trace=trace)


def _pairs(
    f: BareFacts,
    run: _Run,
    out: dict[str, object],
    groups: Sequence[tuple[str, ...]],
    maximal_limit: int,
    *_: int,
) -> None:
    pairs = f.concurrent_pairs()
    out["pairs"] = pairs
    order = {s.name: i for i, s in enumerate(run.g.steps)}
    traces: dict[frozenset[str], Trace] = {}
    if run.witnesses:
        for pair in sorted(pairs, key=lambda p: sorted(order[x] for x in p))[: run.pair_witnesses]:
            a, b = sorted(pair, key=order.__getitem__)
            trace = f.trace_to_stable(f.stable & f.enc.active(a) & f.enc.active(b))
            assert trace is not None
            traces[pair] = trace
    out["pair_traces"] = traces
    for gr in groups:
        t0 = time.monotonic()
        pid = f"steps-exclusive[{','.join(gr)}]"
        bad = [(a, b) for i, a in enumerate(gr) for b in gr[i + 1 :] if frozenset((a, b)) in pairs]
        if not bad:
            run.result(pid, Status.HOLDS, t0, "no reachable stable situation has two of them")
            continue
        a, b = bad[0]
        trace = (
            f.trace_to_stable(f.stable & f.enc.active(a) & f.enc.active(b), "counterexample")
            if run.witnesses
            else None
        )
        both = ", ".join(f"{x}+{y}" for x, y in bad)
        run.result(pid, Status.VIOLATED, t0, f"active together: {both}", trace)
    n, found = f.maximal_situations(maximal_limit)
    out["maximal_count"], out["maximal"] = n, found


def _transient(f: BareFacts, run: _Run, out: dict[str, object], *_: object) -> None:
    g = run.g
    t0 = time.monotonic()
    out["transient_steps"] = f.transient_steps()
    for s in g.steps:  # an unreachable step passed through only within events: say so
        pid = f"step-reachable[{s.name}]"
        r = run.results[pid]
        if r.status is Status.VIOLATED and s.name in out["transient_steps"]:  # type: ignore[operator]
            run.results[pid] = replace(
                r,
                message=r.message + "; it is active only within transient evolutions (passed"
                " through in one event, never stable)",
            )
    written = list(dict.fromkeys(a.variable for a in g.stored_actions))
    for v in written:
        t1 = time.monotonic()
        run.clock.tick()
        pid = f"no-race[{v}]"
        if v not in f.micro.conflicts:
            run.result(pid, Status.HOLDS, t1, "its stored actions all write the same value")
            continue
        target = f.race(v)
        if target == f.bdd.false:
            run.result(pid, Status.HOLDS, t1, "no reachable firing writes it in conflict")
            continue
        found = f.transient_trace(target, "counterexample") if run.witnesses else None
        msg = "two stored actions write different values to it in one firing"
        if found is not None:
            msg += f" (micro-step {found[1] + 1} of the last event)"
        run.result(pid, Status.VIOLATED, t1, msg, found[0] if found else None)
    for v in written:
        if g.variable_by_name[v].is_bool:
            continue
        t1 = time.monotonic()
        pid = f"in-range[{v}]"
        target = f.out_of_range(v)
        if target == f.bdd.false:
            run.result(pid, Status.HOLDS, t1)
            continue
        found = f.transient_trace(target, "counterexample") if run.witnesses else None
        msg = "a stored action writes it outside its range"
        run.result(pid, Status.VIOLATED, t1, msg, found[0] if found else None)
    for t in g.transitions:
        t1 = time.monotonic()
        run.clock.tick()
        pid = f"transition-can-fire[{t.name}]"
        target = f.can_fire(t.name)
        if target == f.bdd.false:
            run.result(
                pid,
                Status.VIOLATED,
                t1,
                "it fires in no micro-step of any evolution from a reachable stable situation",
            )
            continue
        found = f.transient_trace(target) if run.witnesses else None
        msg = f"it fires in micro-step {found[1] + 1} of the last event" if found else ""
        run.result(pid, Status.HOLDS, t1, msg, found[0] if found else None)
    out["rings"] = len(f.rings)
    out["fire_s"] = time.monotonic() - t0


def _stable(f: BareFacts, run: _Run, out: dict[str, object], *_: object) -> None:
    t0 = time.monotonic()
    target = f.cycles()
    if target == f.bdd.false:
        run.result("stable", Status.HOLDS, t0, "no reachable event leads to an unstable evolution")
        return
    found = f.transient_trace(target, "counterexample") if run.witnesses else None
    trace = found[0] if found else None
    msg = "an event leads to a transient evolution that revisits a situation"
    if trace is not None and len(trace.states) >= 2:
        msg = _cycle(run.g, trace) or msg
    run.result("stable", Status.VIOLATED, t0, msg, trace)


def _cycle(g: Grafcet, trace: Trace) -> str:
    """Return the reference's account of the last event of ``trace`` (the cycle), or ''."""
    from ..grafcet.semantics import Situation, event, uses_edges

    prev, last = trace.states[-2], trace.states[-1]
    inputs = {v.name: False for v in g.inputs} | dict(last.inputs)
    previous = {v.name: False for v in g.inputs} | dict(prev.inputs)
    outcome = event(
        g, Situation(prev.active, prev.values), inputs, previous if uses_edges(g) else None
    )
    return outcome.detail


def _dead(
    f: BareFacts, run: _Run, out: dict[str, object], _g: object, _m: int, dead_limit: int
) -> None:
    t0 = time.monotonic()
    D = f.dead()
    if D == f.bdd.false:
        run.result(
            "no-dead-situation",
            Status.HOLDS,
            t0,
            "from every reachable situation some event sequence fires a transition",
        )
        return
    situations: list[frozenset[str]] = []
    rest = D
    while rest != f.bdd.false and len(situations) < dead_limit:
        steps = f.project_steps(rest)
        situations.append(steps)
        rest &= ~f.steps_cube(steps)
    out["dead"] = situations
    trace = f.trace_to_stable(D, "counterexample") if run.witnesses else None
    shown = "; ".join("{" + ",".join(sorted(s)) + "}" for s in situations[:5])
    more = " …" if rest != f.bdd.false or len(situations) > 5 else ""
    run.result(
        "no-dead-situation",
        Status.VIOLATED,
        t0,
        f"dead situations (active steps): {shown}{more}",
        trace,
        dead_states=f.count(D),
    )


PHASE_OF: dict[str, Phase] = {
    "steps": _steps,
    "pairs": _pairs,
    "transient": _transient,
    "stable": _stable,
    "dead": _dead,
}
