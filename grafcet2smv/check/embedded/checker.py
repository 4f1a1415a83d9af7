"""Return the embedded symbolic checker (the default backend): fair CTL on BDDs."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from ...ctl import syntax as s
from ...grafcet.collapse import collapsible
from ...grafcet.model import Grafcet
from ..base import (
    COMMANDS_FINISH,
    Availability,
    Capability,
    Justice,
    Query,
    Target,
    around_refusals,
    justice_for,
)
from ..verdict import Result, Status, Trace
from .bdd import BACKEND
from .clock import Clock, Timeout
from .encoding import Encoding, EncodingError, encode
from .event import STRATEGIES
from .fixpoint import Evaluator
from .model import SymbolicModel, build_model
from .relational import RelationalModel, build_relational, pick, relational_for
from .witness import Path, Witnesses

NAME = "embedded"


class EmbeddedChecker:
    """Symbolic fair-CTL model checking with ``dd`` (CUDD when available)."""

    name = NAME
    capabilities = frozenset(
        {
            Capability.CTL,
            Capability.INVARIANT,
            Capability.REACHABILITY,
            Capability.FAIRNESS,
            Capability.INTEGERS,
            Capability.EDGES,
            Capability.TRACES,
            Capability.PROGRESS,
        }
    )

    def __init__(
        self,
        *,
        reachability: bool = True,
        restrict: bool = False,
        traces: bool = True,
        strategy: str = "collapsed",
    ) -> None:
        """Options: count the reachable states, restrict the fixpoints to them (slower on
        plans, measured), build traces, the transient-evolution strategy."""
        if strategy not in STRATEGIES:
            raise ValueError(f"unknown strategy {strategy!r}; known: {', '.join(STRATEGIES)}")
        self.reachability = reachability or restrict
        self.restrict = restrict
        self.traces = traces
        self.strategy = strategy

    def available(self) -> Availability:
        """Return found: the checker is in-process; the version names the BDD package."""
        return Availability(True, version=BACKEND, path="(in-process)")

    def check(
        self,
        target: Target,
        queries: Sequence[Query],
        *,
        assumption: str = COMMANDS_FINISH,
        timeout: float | None = None,
        on_result: Callable[[Result], None] | None = None,
    ) -> list[Result]:
        """Return one Result per query; TIMEOUT/MEMOUT/UNSUPPORTED are verdicts, not exceptions.

        ``on_result`` is called with each result as soon as it is decided (progress)."""
        clock = Clock(timeout)

        def refuse(q: Query, why: str) -> Result:
            r = self._result(q, Status.UNSUPPORTED, assumption, clock, message=why)
            if on_result is not None:
                on_result(r)
            return r

        def rest(asked: Sequence[Query]) -> list[Result]:
            return self.check(
                target, asked, assumption=assumption, timeout=timeout, on_result=on_result
            )

        refused = around_refusals(target, queries, refuse, rest)
        if refused is not None:  # atoms without a value on a state: UNSUPPORTED, unbuilt
            return refused
        justice = justice_for(target, assumption)
        results: list[Result] = []
        model: SymbolicModel | RelationalModel | None = None
        ev: Evaluator | None = None
        try:
            model = _model(target.grafcet, justice, clock, self.strategy)
            enc = model.enc
            restrict = self.restrict or isinstance(model, RelationalModel)
            reach = model.reachable() if self.reachability or restrict else enc.bdd.true
            universe = reach if restrict else enc.bdd.true
            ev = Evaluator(model, universe)
        except EncodingError as exc:
            return [
                self._result(q, Status.UNSUPPORTED, assumption, clock, message=str(exc))
                for q in queries
            ]
        except Timeout as exc:
            return [
                self._result(
                    q, Status.TIMEOUT, assumption, clock, message=f"building the model: {exc}"
                )
                for q in queries
            ]
        except MemoryError:
            return [
                self._result(
                    q, Status.MEMOUT, assumption, clock, message="out of memory building the model"
                )
                for q in queries
            ]
        states = model.count(model.reach) if model.reach is not None else None
        for q in queries:
            t0 = time.monotonic()
            try:
                results.append(self._one(ev, q, assumption, states, t0))
            except Timeout as exc:
                results.append(
                    self._result(q, Status.TIMEOUT, assumption, clock, message=str(exc), t0=t0)
                )
            except MemoryError:
                results.append(
                    self._result(
                        q, Status.MEMOUT, assumption, clock, message="out of memory", t0=t0
                    )
                )
            if on_result is not None:
                on_result(results[-1])
        return results

    def _one(
        self, ev: Evaluator, q: Query, assumption: str, states: int | None, t0: float
    ) -> Result:
        decided = self._reachability(ev, q)
        if decided is not None:
            status, trace, note = *decided, ""
        else:
            init = _assignment(ev.model.enc)
            holds = bool(ev.bdd.let(init, ev.sat(q.formula)) == ev.bdd.true)
            status = Status.HOLDS if holds else Status.VIOLATED
            trace, note = None, ""
            if self.traces:
                universal = s.is_universal_top(q.formula)
                if status is Status.VIOLATED and universal:
                    trace, note = self._trace(ev, init, s.Not(q.formula), "counterexample")
                elif status is Status.HOLDS and not universal:
                    trace, note = self._trace(ev, init, q.formula, "witness")
        return Result(
            property=q.id,
            formula=q.text or s.to_text(q.formula),
            status=status,
            backend=NAME,
            assumption=assumption,
            time_s=time.monotonic() - t0,
            states=states,
            trace=trace,
            message=note,
            extra={"micro_step_iterations": ev.model.evolution.iterations},
        )

    def _reachability(self, ev: Evaluator, q: Query) -> tuple[Status, Trace | None] | None:
        """Return the verdict and trace of EF p / AG p (p without time), or None.

        With the relational model every set lies inside the forward-reachable states, so
        EF p holds iff some reachable fair state satisfies p, AG p iff none violates it; the
        trace is a shortest path of events through the breadth-first rings.
        """
        model, f = ev.model, q.formula
        if not isinstance(model, RelationalModel) or not isinstance(f, s.EF | s.AG):
            return None
        if not s.is_propositional(f.arg):
            return None
        p = ev.sat(f.arg)
        target = (p if isinstance(f, s.EF) else ev.universe & ~p) & ev.fair
        found = target != ev.bdd.false
        status = Status.HOLDS if found == isinstance(f, s.EF) else Status.VIOLATED
        if not (self.traces and found):
            return status, None
        path = model.path_to(target)
        assert path is not None, "a reachable target without a path"
        enc = model.enc
        kind = "witness" if isinstance(f, s.EF) else "counterexample"
        states = [enc.decode(_assignment(enc))] + [enc.decode(st, ins) for ins, st in path]
        return status, Trace(kind, tuple(states), None)

    def _trace(
        self, ev: Evaluator, init: dict[str, bool], f: s.Formula, kind: str
    ) -> tuple[Trace | None, str]:
        w = Witnesses(ev)
        path = Path(init)
        try:
            w.explain(path, f)
        except Timeout:
            return None, "the verdict is final; its trace was cut short by the timeout"
        enc = ev.model.enc
        states = [enc.decode(init)] + [enc.decode(st, ins) for ins, st in path.steps]
        return Trace(kind, tuple(states), path.loop_start), ""

    @staticmethod
    def _result(
        q: Query,
        status: Status,
        assumption: str,
        clock: Clock,
        message: str = "",
        t0: float | None = None,
    ) -> Result:
        return Result(
            property=q.id,
            formula=q.text or s.to_text(q.formula),
            status=status,
            backend=NAME,
            assumption=assumption,
            time_s=time.monotonic() - (t0 if t0 is not None else clock.start),
            message=message,
        )


def _model(
    g: Grafcet, justice: Sequence[Justice], clock: Clock, strategy: str
) -> SymbolicModel | RelationalModel:
    """Return the relational model where the GRAFCET and the justice allow it (strategy
    "collapsed"), else the micro-step event function ("linear" for "collapsed")."""
    if strategy == "collapsed":
        ce = collapsible(g)
        if ce is not None and relational_for(ce, justice):
            return build_relational(encode(g, collapsed=ce), justice, clock)
        strategy = "linear"
    return build_model(encode(g), justice, clock, strategy)


def _assignment(enc: Encoding) -> dict[str, bool]:
    """Return the initial state as a full assignment of the state bits."""
    return pick(enc, enc.initial)
