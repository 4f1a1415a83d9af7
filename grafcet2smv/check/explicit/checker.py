"""Return the explicit reference checker (the oracle of the property-based tests)."""

from __future__ import annotations

import time
from collections.abc import Sequence

from ...ctl import syntax as s
from ..base import (
    COMMANDS_FINISH,
    Availability,
    Capability,
    Query,
    Target,
    around_refusals,
    justice_for,
)
from ..verdict import Result, Status
from .graph import TooLarge, build_graph
from .label import Labeller
from .paths import ExplicitPath, explain_path, to_trace

NAME = "explicit"


class ExplicitChecker:
    """The reference checker: explicit states from grafcet.semantics, fair-CTL labelling."""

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
        }
    )

    def __init__(
        self, *, max_branches: int = 4096, max_states: int = 20_000, max_events: int = 300_000
    ) -> None:
        """Limits: distinct events from one state, reachable states, events in all."""
        self.max_branches = max_branches
        self.max_states = max_states
        self.max_events = max_events

    def available(self) -> Availability:
        """Return found: the checker is plain Python, in-process."""
        return Availability(True, version="reference semantics", path="(in-process)")

    def check(
        self,
        target: Target,
        queries: Sequence[Query],
        *,
        assumption: str = COMMANDS_FINISH,
        timeout: float | None = None,
    ) -> list[Result]:
        """Return one Result per query; a model above the limits is UNSUPPORTED, never guessed."""
        t0 = time.monotonic()

        def refuse(q: Query, why: str) -> Result:
            return Result(
                q.id,
                q.text or s.to_text(q.formula),
                Status.UNSUPPORTED,
                NAME,
                assumption,
                time.monotonic() - t0,
                message=why,
            )

        def rest(asked: Sequence[Query]) -> list[Result]:
            return self.check(target, asked, assumption=assumption, timeout=timeout)

        refused = around_refusals(target, queries, refuse, rest)
        if refused is not None:  # atoms without a value on a state: answered UNSUPPORTED
            return refused
        justice = justice_for(target, assumption)
        deadline = t0 + timeout if timeout is not None else None

        def fail(status: Status, message: str) -> list[Result]:
            return [
                Result(
                    q.id,
                    q.text or s.to_text(q.formula),
                    status,
                    NAME,
                    assumption,
                    time.monotonic() - t0,
                    message=message,
                )
                for q in queries
            ]

        try:
            gr = build_graph(
                target.grafcet,
                justice,
                max_branches=self.max_branches,
                max_states=self.max_states,
                max_events=self.max_events,
                deadline=deadline,
            )
        except TooLarge as exc:
            return fail(Status.UNSUPPORTED, f"explicit checker: {exc}")
        except TimeoutError as exc:
            return fail(Status.TIMEOUT, str(exc))
        except MemoryError:
            return fail(Status.MEMOUT, "out of memory building the state graph")
        lab = Labeller(target.grafcet, gr)
        results = []
        for q in queries:
            t1 = time.monotonic()
            sat = lab.sat(q.formula)
            status = Status.HOLDS if 0 in sat else Status.VIOLATED
            universal = s.is_universal_top(q.formula)
            trace = None
            if status is Status.VIOLATED and universal:
                path = ExplicitPath([0])
                explain_path(lab, path, s.Not(q.formula))
                trace = to_trace(gr, path, "counterexample")
            elif status is Status.HOLDS and not universal:
                path = ExplicitPath([0])
                explain_path(lab, path, q.formula)
                trace = to_trace(gr, path, "witness")
            results.append(
                Result(
                    q.id,
                    q.text or s.to_text(q.formula),
                    status,
                    NAME,
                    assumption,
                    time.monotonic() - t1,
                    states=len(gr.states),
                    trace=trace,
                )
            )
        return results
