"""Return the verdicts of several backends on the same queries, and where they disagree.

Every named backend runs (one after the other: model checkers are heavy);
one that cannot run here is reported, never silently dropped. For each query
the conclusive verdicts (HOLDS, VIOLATED) are compared: two backends that
conclude differently are a disagreement. An inconclusive answer
(UNSUPPORTED, TIMEOUT, TOOL_ERROR, ...) is not a disagreement, but it is
listed so that nobody mistakes one backend's verdict for a confirmed one.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

from .base import Query, Target, get_checker
from .external import formula_text
from .verdict import Result, Status

DISAGREE = "disagreement"
INCONCLUSIVE = "inconclusive"
MISSING = "missing"


@dataclass(frozen=True)
class CrossCheck:
    """Each backend's results, the first backend's annotated results, and the findings."""

    results: list[Result]  # the first backend's, with extra["cross_check"] = {backend: status}
    by_backend: dict[str, list[Result]]
    disagreements: list[str]
    notes: list[str]  # missing backends and inconclusive answers

    @property
    def messages(self) -> list[str]:
        """Return every finding, each prefixed by its kind (disagreement, missing, inconclusive)."""
        return [f"{DISAGREE}: {m}" for m in self.disagreements] + self.notes


def binary_options(
    backend: str, *, nusmv: str | None = None, nuxmv: str | None = None, its: str | None = None
) -> dict[str, object]:
    """Return the constructor options pointing ``backend`` at a binary given on the command line."""
    path = {"nusmv": nusmv, "nuxmv": nuxmv, "its": its}.get(backend)
    return {"path": path} if path else {}


def _unavailable(queries: Sequence[Query], backend: str, assumption: str, why: str) -> list[Result]:
    return [
        Result(q.id, formula_text(q), Status.TOOL_ERROR, backend, assumption, message=why)
        for q in queries
    ]


def run_backends(
    target: Target,
    queries: Sequence[Query],
    backends: Sequence[str],
    assumption: str,
    timeout: float | None,
    options: Mapping[str, Mapping[str, object]] | None = None,
) -> CrossCheck:
    """Return the cross-check of ``queries`` on every backend of ``backends`` (the first leads)."""
    if not backends:
        raise ValueError("cross_check needs at least one backend")
    options = options or {}
    by_backend: dict[str, list[Result]] = {}
    notes: list[str] = []
    for name in dict.fromkeys(backends):
        checker = None
        try:
            checker = get_checker(name, **dict(options.get(name, {})))
        except ImportError as exc:
            why = f"backend {name} is not installed here ({exc})"
        else:
            av = checker.available()
            why = "" if av.found else (av.message or f"backend {name} is not available")
        if checker is None or why:
            notes.append(f"{MISSING}: {name}: {why.splitlines()[0] if why else ''}")
            by_backend[name] = _unavailable(queries, name, assumption, why)
            continue
        by_backend[name] = checker.check(target, queries, assumption=assumption, timeout=timeout)
    disagreements: list[str] = []
    first = next(iter(by_backend))
    lead: list[Result] = []
    for i, q in enumerate(queries):
        said = {name: rs[i] for name, rs in by_backend.items()}
        conclusive = {n: r.status for n, r in said.items() if r.status.conclusive}
        if len(set(conclusive.values())) > 1:
            who = ", ".join(f"{n} says {st.value}" for n, st in conclusive.items())
            disagreements.append(f"{q.id}: {who}")
        for n, r in said.items():
            if not r.status.conclusive and not any(m.startswith(f"{MISSING}: {n}:") for m in notes):
                reason = r.message.splitlines()[0] if r.message else ""
                notes.append(
                    f"{INCONCLUSIVE}: {q.id}: {n} gave {r.status.value}"
                    + (f" ({reason})" if reason else "")
                )
        r0 = said[first]
        extra = {**r0.extra, "cross_check": {n: r.status.value for n, r in said.items()}}
        if len(set(conclusive.values())) > 1:
            extra["disagreement"] = True
        lead.append(replace(r0, extra=extra))
    return CrossCheck(lead, by_backend, disagreements, notes)


def cross_check(
    target: Target,
    queries: Sequence[Query],
    backends: list[str],
    assumption: str,
    timeout: float | None,
    *,
    options: Mapping[str, Mapping[str, object]] | None = None,
) -> tuple[list[Result], list[str]]:
    """Return the first backend's results and one message per disagreement, missing backend or
    inconclusive answer (each message starts with ``disagreement:``, ``missing:`` or
    ``inconclusive:``)."""
    cc = run_backends(target, queries, backends, assumption, timeout, options)
    return cc.results, cc.messages
