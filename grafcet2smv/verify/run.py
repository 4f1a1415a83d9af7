"""Return the PlanReport of one plan: the library instantiated and decided.

Each property goes to the engine that decides it.

Engines: ``structural`` patterns by graph search; ``static`` patterns by the
happens-before analysis; ``ctl`` patterns by the happens-before analysis where
it decides the formula exactly (``static.decide``), else by the model checker —
``--engine static|mc|both`` forces one or both; under ``both`` (or
``cross_check``) a disagreement is a TOOL_ERROR, never a silent pick.
"""

from __future__ import annotations

import difflib
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..check.base import Capability, Query, Target, get_checker
from ..check.verdict import Result, Status
from ..collector import collector_paused
from ..errors import InputError, PlanError
from ..library.conform import conformance
from ..library.instantiate import Instance, instantiate
from ..library.load import Library, LoadedPattern, compose_library
from ..plan.jsonpos import format_path
from ..plan.load import LoadedPlan, load_plan
from ..plan.model import Plan
from ..static.decide import Decider
from ..static.happens_before import HappensBefore, build, describe_cycle
from ..static.structural import Index, check_structure
from ..static.witness import everything_live, trace_to
from ..transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet
from .causes import exclusion, root_causes
from .grafcet_input import LoadedGrafcet, is_grafcet_model, load_grafcet_model
from .locate import LazySpans, Places
from .model import ENGINES, Finding, LazyLines, Outcome, PlanReport, Rule, VerifyOptions

Progress = Callable[[int, int, str], None]
UNDECIDED = "the static analysis does not decide this formula exactly; use --engine mc"


def _select(
    library: Library,
    wanted: Sequence[str],
    instances_of: Callable[[list[LoadedPattern]], list[Instance]],
) -> list[Instance]:
    if not wanted:
        return instances_of([lp for lp in library.patterns if lp.pattern.default])
    ids = {lp.pattern.id for lp in library.patterns}
    by_pattern = [w for w in wanted if w in ids]
    rest = [w for w in wanted if w not in ids]
    chosen = [
        lp
        for lp in library.patterns
        if lp.pattern.id in by_pattern or any(w.startswith(lp.pattern.id + "[") for w in rest)
    ]
    instances = instances_of(chosen)
    known = {i.id for i in instances}
    for w in rest:
        if w not in known:
            close = difflib.get_close_matches(w, sorted(ids | known), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise InputError(f"--property {w!r}: no such property pattern or instance{hint}")
    return [i for i in instances if i.pattern.pattern.id in by_pattern or i.id in rest]


def _rule(lp: LoadedPattern, folder: Path) -> Rule:
    p = lp.pattern
    return Rule(
        p.id,
        p.title,
        " ".join(p.description.split()),
        " ".join(p.rationale.split()),
        p.severity,
        p.kind,
        lp.path.relative_to(folder).as_posix() if lp.path.is_relative_to(folder) else lp.path.name,
    )


def _located(lp: LoadedPlan, path: tuple[str | int, ...], message: str) -> PlanError:
    """Return a finding about the plan as an error at its file:line:col and JSON path."""
    pos = lp.locator(path)
    return PlanError(
        message,
        source=lp.source,
        path=format_path(path) or None,
        line=pos[0] if pos else None,
        column=pos[1] if pos else None,
    )


def _first_of(errors: list[PlanError], noun: str, suffix: str = "") -> PlanError:
    """Return the first error, counting the others in its message."""
    first, n = errors[0], len(errors) - 1
    more = f" (and {n} more {noun}{'s' if n > 1 else ''})" if n else ""
    return PlanError(
        first.message + suffix + more,
        source=first.source,
        path=first.path,
        line=first.line,
        column=first.column,
    )


def plan_findings(lp: LoadedPlan, library: Library) -> list[PlanError]:
    """Return the plan's warnings (as located errors), or raise its first vocabulary error.

    A missing required parameter is a format error; the rest (an idle vehicle, an
    unknown command or parameter, an unfit command) are warnings.
    """
    issues = conformance(lp.plan, library.vocabulary)
    errors = [_located(lp, i.path, i.message) for i in issues if i.error]
    if errors:
        raise _first_of(errors, "error")
    warnings = [
        PlanError(w.message, source=lp.source, path=w.path, line=w.line, column=w.column)
        for w in lp.warnings
    ]
    return warnings + [_located(lp, i.path, i.message) for i in issues if not i.error]


def _deadlock(
    iid: str, hb: HappensBefore, pg: PlanGrafcet, assumption: str, traces: bool = True
) -> Result:
    t0 = time.perf_counter()
    cycles = hb.cycles()
    if not cycles:
        return Result(
            iid,
            "",
            Status.HOLDS,
            "static",
            assumption,
            time.perf_counter() - t0,
            message="the happens-before graph has no cycle",
        )
    trace = (
        trace_to(hb, pg, everything_live(hb), kind="counterexample", loop="all-true")
        if hb.size < 20000 and traces
        else None
    )
    msg = " | ".join("circular wait: " + describe_cycle(c, hb) for c in cycles)
    return Result(
        iid,
        "",
        Status.VIOLATED,
        "static",
        assumption,
        time.perf_counter() - t0,
        trace=trace,
        message=msg,
    )


def _never_starts(hb: HappensBefore) -> list[Finding]:
    """Return the commands that never start (on or after a cycle), as one finding."""
    never = [
        c
        for m, cmds in enumerate(hb.commands)
        for k, c in enumerate(cmds, 1)
        if not hb.is_live(hb.node(m, k))
    ]
    if not never:
        return []
    text = "never start: " + ", ".join(never[:20]) + (" …" if len(never) > 20 else "")
    return [Finding("never-starts", text, tuple(never))]


def _mc(
    backend: str,
    target: Target,
    queries: list[Query],
    assumption: str,
    timeout: float | None,
    on_result: Callable[[Result], None] | None = None,
) -> list[Result]:
    """Return the model checker's results; a failing backend gives TOOL_ERROR, never HOLDS.

    ``on_result`` hears of each result as it is decided, where the backend can tell."""
    try:
        checker = get_checker(backend)
        if on_result is not None and Capability.PROGRESS in getattr(checker, "capabilities", ()):
            results = checker.check(  # type: ignore[call-arg]
                target, queries, assumption=assumption, timeout=timeout, on_result=on_result
            )
        else:
            results = checker.check(target, queries, assumption=assumption, timeout=timeout)
    except InputError:
        raise
    except Exception as exc:  # a backend that crashes is a tool error, reported per property
        return [
            Result(
                q.id,
                q.text,
                Status.TOOL_ERROR,
                backend,
                assumption,
                message=f"{type(exc).__name__}: {exc}",
            )
            for q in queries
        ]
    if len(results) != len(queries):
        return [
            Result(
                q.id,
                q.text,
                Status.TOOL_ERROR,
                backend,
                assumption,
                message="backend returned a wrong number of results",
            )
            for q in queries
        ]
    return list(results)


def _mc_parallel(
    backend: str,
    target: Target,
    queries: list[Query],
    assumption: str,
    timeout: float | None,
    jobs: int,
    on_result: Callable[[Result], None] | None = None,
) -> list[Result]:
    if jobs <= 1 or len(queries) < 2:
        return _mc(backend, target, queries, assumption, timeout, on_result)
    from concurrent.futures import ProcessPoolExecutor

    chunks = [queries[i::jobs] for i in range(jobs)]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(_mc, backend, target, c, assumption, timeout) for c in chunks if c]
        by_id = {r.property: r for f in futures for r in f.result()}
    return [by_id[q.id] for q in queries]


def _merge(static: Result, mc: Result) -> Result:
    """Return the cross-checked verdict: the model checker's, or TOOL_ERROR on disagreement."""
    if mc.status.conclusive and mc.status != static.status:
        return Result(
            mc.property,
            mc.formula,
            Status.TOOL_ERROR,
            f"static+{mc.backend}",
            mc.assumption,
            static.time_s + mc.time_s,
            trace=mc.trace or static.trace,
            message=(
                f"engines disagree: static analysis says {static.status.value},"
                f" {mc.backend} says {mc.status.value}"
            ),
        )
    if not mc.status.conclusive:
        return mc
    return Result(
        mc.property,
        mc.formula,
        mc.status,
        f"static+{mc.backend}",
        mc.assumption,
        static.time_s + mc.time_s,
        mc.states,
        mc.trace or static.trace,
        mc.message or static.message,
    )


def _explain(pg: PlanGrafcet, res: Result) -> tuple[str, ...]:
    """Return a trace in plan words, flagging any event the reference semantics rejects."""
    from ..check.explain import render_text, replay_problems

    assert res.trace is not None
    lines = render_text(res.trace, pg.grafcet, pg.trace, indent="").splitlines()
    problems = replay_problems(res.trace, pg.grafcet)
    return tuple(lines + [f"WARNING: the trace does not replay: {p}" for p in problems])


def verify_grafcet(
    lg: LoadedGrafcet, opts: VerifyOptions, progress: Progress | None = None
) -> PlanReport:
    """Return the report of the bare-GRAFCET analyses (``verify.bare_report``, imported when
    first needed: it brings the BDD checker and networkx, which a plan's verification does
    not read)."""
    from .bare_report import verify_grafcet as bare

    return bare(lg, opts, progress)


def load_for_verify(path: str | Path) -> tuple[LoadedPlan, PlanGrafcet]:
    """Return a plan and its GRAFCET (a GRAFCET model goes to ``verify.bare_report``)."""
    if is_grafcet_model(path):
        raise InputError(
            "a GRAFCET model, not a plan: verify_plan runs the bare-GRAFCET analyses on it",
            source=str(path),
        )
    with collector_paused():
        lp = load_plan(path)
        return lp, plan_to_grafcet(lp.plan)


def verify_plan(
    plan: str | Path | tuple[LoadedPlan, PlanGrafcet] | Any,
    options: VerifyOptions | None = None,
    progress: Progress | None = None,
    library: Library | None = None,
) -> PlanReport:
    """Return the report of one plan: every selected property instantiated and decided; of a
    GRAFCET model (``verify.grafcet_input``): the bare-GRAFCET analyses (``verify.bare``).

    The cycle collector stays paused throughout (see ``collector_paused``): the
    plan, its GRAFCET and the instances live until the report is made, and full
    collections rescanning them were a quarter of the CPU time of a large plan.
    """
    with collector_paused():
        return _verify_plan(plan, options, progress, library)


def _verify_plan(
    plan: str | Path | tuple[LoadedPlan, PlanGrafcet] | Any,
    options: VerifyOptions | None,
    progress: Progress | None,
    library: Library | None,
    causes: bool = True,
    explain: bool = True,
) -> PlanReport:
    """``causes``: look for the root causes of violations; ``explain``: build and explain
    traces (both off when a changed plan is verified again to check a fix)."""
    opts = options or VerifyOptions()
    if opts.engine not in ENGINES:
        raise InputError(f"unknown engine {opts.engine!r}; known: {', '.join(ENGINES)}")
    t0 = time.perf_counter()
    if isinstance(plan, str | Path) and is_grafcet_model(plan):  # the one dispatch
        return verify_grafcet(load_grafcet_model(plan, opts.int_ranges), opts, progress)
    if isinstance(plan, LoadedGrafcet):
        return verify_grafcet(plan, opts, progress)
    if isinstance(plan, str | Path):
        lp, pg = load_for_verify(plan)
    elif isinstance(plan, tuple):
        lp, pg = plan
    else:  # cli.common.Loaded: a plan loaded with its GRAFCET
        if plan.plan is None or plan.plan_grafcet is None:  # a bare GRAFCET model
            lg = (
                load_grafcet_model(plan.source, opts.int_ranges)
                if is_grafcet_model(plan.source)
                else LoadedGrafcet(plan.grafcet, plan.source, "", lambda kind, name: None)
            )
            return verify_grafcet(lg, opts, progress)
        lp, pg = plan.plan, plan.plan_grafcet
    lib = library or compose_library(opts.library, opts.default_library)
    noted = plan_findings(lp, lib)
    if opts.strict and noted:
        raise _first_of(noted, "warning", " (--strict: warnings are errors)")
    warnings = [str(w) for w in noted]
    if not opts.properties and not any(p.pattern.default for p in lib.patterns):
        raise InputError(
            "the library has no default pattern, so verify would check nothing;"
            " name the patterns with --property",
            source=", ".join(str(f) for f in lib.folders),
        )
    instances = _select(lib, opts.properties, lambda chosen: instantiate(lib, pg, chosen))
    skipped = [
        _located(lp, lp.command_path(i.binding.commands[0]), f"{i.id} skipped: {i.skipped}")
        for i in instances
        if i.skipped is not None
    ]
    if opts.strict and skipped:
        raise _first_of(
            skipped, "skipped property", " (--strict: a property not checked is an error)"
        )
    hb = build(pg.plan)
    decider = Decider(pg, hb, traces=explain)
    decide = decider.decide
    index = Index.of(pg, lib.vocabulary)
    engine = "both" if opts.cross_check else opts.engine
    results: dict[str, Result] = {}
    crosses: dict[str, Result] = {}
    engines: dict[str, str] = {}
    focus: dict[str, tuple[str, ...]] = {}
    pending: dict[str, list[tuple[Instance, Result | None]]] = {}
    total = len(instances)
    waiting = 0  # instances left to the model checker so far
    shown: LoadedPattern | None = None  # the pattern of the instance before (they come in runs)
    for n, inst in enumerate(instances):
        if inst.pattern is not shown:
            shown = inst.pattern
            p = shown.pattern
            assumption = opts.assume or p.assume
            ctl = p.kind == "ctl"
        if progress:
            progress(n - waiting, total, f"checking {inst.id}")
        if ctl and inst.skipped is None and engine == "static":  # the common case, as below
            assert inst.parsed is not None
            results[inst.id] = decide(inst.id, inst.parsed, assumption, inst.text) or Result(
                inst.id,
                inst.text or "",
                Status.UNSUPPORTED,
                "static",
                assumption,
                message=UNDECIDED,
            )
            engines[inst.id] = "static"
            continue
        if inst.skipped is not None:
            results[inst.id] = Result(
                inst.id, "", Status.SKIPPED, "none", "none", message=inst.skipped
            )
            engines[inst.id] = "none"
            continue
        if p.kind == "structural":
            assert p.check is not None
            t1 = time.perf_counter()
            b = inst.binding
            ok, why, cmds = check_structure(
                p.check,
                pg,
                lib.vocabulary,
                vehicle=b.vehicles[0] if p.select.scope == "mission" else None,
                command=b.commands[0] if p.select.scope == "command" else None,
                index=index,
            )
            results[inst.id] = Result(
                inst.id,
                p.check.name,
                Status.HOLDS if ok else Status.VIOLATED,
                "structural",
                "none",
                time.perf_counter() - t1,
                message=why,
            )
            engines[inst.id] = "structural"
            focus[inst.id] = cmds or b.commands[:1]
            continue
        if p.kind == "static":
            results[inst.id] = _deadlock(inst.id, hb, pg, opts.assume or inst.assume, explain)
            engines[inst.id] = "static"
            continue
        assert inst.parsed is not None
        static = (
            decide(inst.id, inst.parsed, assumption, inst.text) if engine != "mc" else None
        )
        if engine == "auto" and static is not None:
            results[inst.id], engines[inst.id] = static, "static"
        else:
            pending.setdefault(assumption, []).append((inst, static))
            waiting += 1
    done = total - sum(len(v) for v in pending.values())
    target = Target.of_plan(pg) if pending else None  # builds the GRAFCET
    for assumption, items in pending.items():
        assert target is not None
        queries = [Query(i.id, i.formula, i.text or "") for i, _ in items if i.formula is not None]
        if progress:
            progress(done, total, f"model checking {queries[0].id}")

        position = {q.id: j for j, q in enumerate(queries)}

        def heard(
            res: Result, queries: list[Query] = queries, position: dict[str, int] = position
        ) -> None:
            nonlocal done
            done += 1
            if progress:
                k = position.get(res.property, -1)
                upcoming = queries[k + 1].id if 0 <= k < len(queries) - 1 else None
                if upcoming:
                    progress(done, total, f"model checking {upcoming}")

        start = done
        mc_results = _mc_parallel(
            opts.backend,
            target,
            queries,
            assumption,
            opts.timeout,
            opts.jobs,
            heard if progress else None,
        )
        done = start
        for (inst, static), res in zip(items, mc_results, strict=True):
            if static is not None:
                results[inst.id], crosses[inst.id], engines[inst.id] = (
                    _merge(static, res),
                    static,
                    "both",
                )
            else:
                results[inst.id], engines[inst.id] = res, "mc"
        done += len(items)
    outcomes: list[Outcome] = []
    holds = Status.HOLDS
    places = Places(lp, hb)  # each outcome's spans are placed when first read (LazySpans)
    add = outcomes.append
    shown = None
    for inst in instances:
        if inst.pattern is not shown:  # what the outcomes of one pattern share, read once
            shown = inst.pattern
            p = shown.pattern
            pid, kind, severity = p.id, p.kind, p.severity
            checked = p.check.name if p.check else p.analysis or ""
        iid = inst.id
        res = results[iid]
        expl = _explain(pg, res) if explain and res.trace is not None and res.status != holds else ()
        text = inst.text
        formula = text if text is not None else "" if inst.skipped else checked
        b = inst.binding
        commands = focus.get(iid, b.commands) if focus else b.commands
        vehicles = b.vehicles
        add(
            Outcome(
                iid,
                pid,
                inst.title,
                kind,
                severity,
                commands,
                vehicles,
                formula,
                engines[iid],
                res,
                expl,
                crosses.get(iid) if crosses else None,
                LazySpans(places, res.status, kind, commands, vehicles, formula),
            )
        )
    used = {i.pattern.pattern.id for i in instances}
    rules = tuple(_rule(lp_, lib.folder_of(lp_)) for lp_ in lib.patterns if lp_.pattern.id in used)
    lines = LazyLines(lp.command_lines)
    report = PlanReport(
        lp.source,
        pg.plan.name or Path(lp.source).stem,
        tuple(outcomes),
        rules,
        (),
        tuple(warnings),
        lines,
        0.0,
    )
    findings: list[Finding] = []
    if causes and any(o.status == Status.VIOLATED for o in outcomes):
        if progress:
            progress(total, total, "looking for the causes of the violations, and fixes")
        findings = _causes(report, lp, pg, hb, instances, opts, lib)
    return replace(report, findings=tuple(findings), time_s=time.perf_counter() - t0)


def _causes(
    report: PlanReport,
    lp: LoadedPlan,
    pg: PlanGrafcet,
    hb: HappensBefore,
    instances: list[Instance],
    opts: VerifyOptions,
    lib: Library,
) -> list[Finding]:
    """Return the root causes of the report's violations with their checked fixes, then the
    commands that never start."""
    pairs = {
        i.id: ab for i in instances if i.kind == "ctl" and (ab := exclusion(i.parsed)) is not None
    }

    def reverify(plan: Plan) -> PlanReport:
        changed = (replace(lp, plan=plan), plan_to_grafcet(plan))
        return _verify_plan(
            changed, replace(opts, strict=False), None, lib, causes=False, explain=False
        )

    def locate(cmd: str, awaited: str | None) -> tuple[str, int | None, int | None]:
        path = lp.command_path(cmd)
        conds = pg.plan.commands[cmd].conditions
        if awaited is not None and awaited in conds:
            path = (*path, "conditions", conds.index(awaited))
        pos = lp.locator(path)
        return format_path(path), pos[0] if pos else None, pos[1] if pos else None

    found = root_causes(report, pg.plan, hb, pairs, reverify, locate)
    return found + _never_starts(hb)
