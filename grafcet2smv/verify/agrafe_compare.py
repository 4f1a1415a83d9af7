"""Return the comparison of AGRAFE's analysis with the exact check, fact by fact.

AGRAFE over-approximates: it may call a step reachable, a pair of steps
concurrent or two stored actions racing when no run does so. The exact check
decides each of these on the model's reachable stable situations. For each
kind of fact the comparison sorts the elements into:

- ``both``: AGRAFE and the exact check agree that the fact holds;
- ``agrafe_only``: AGRAFE reports it and the exact check refutes it (a false
  alarm of the over-approximation, or a difference of semantics that the
  comparison names);
- ``exact_only``: the exact check finds it and AGRAFE does not (for an
  over-approximation this should not happen: a bug of ours to look at first,
  or a difference of semantics, named).

Facts are keyed by AGRAFE's own identifiers (step and transition ``id``
attributes, variable names), so a table reads against AGRAFE's output.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..grafcet.agrafe import ImportedGrafcet
from .agrafe_results import Result
from .bare import BareAnalysis


@dataclass(frozen=True)
class ExactFacts:
    """What the exact check decided, in AGRAFE's identifiers.

    ``decided`` lists the kinds of fact the check completed ("reachable",
    "pairs", "races", "never-fires"); a kind not decided is never compared.
    """

    steps: frozenset[str]
    transitions: frozenset[str]
    reachable: frozenset[str] = frozenset()
    pairs: frozenset[frozenset[str]] = frozenset()
    races: frozenset[str] = frozenset()
    never_fires: frozenset[str] = frozenset()
    decided: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Split:
    """One kind of fact, sorted by who reports it."""

    kind: str
    source: str
    both: frozenset = frozenset()
    agrafe_only: frozenset = frozenset()
    exact_only: frozenset = frozenset()
    note: str = ""


@dataclass(frozen=True)
class Comparison:
    """The comparison for one instance: a split per kind of fact AGRAFE printed."""

    instance: str
    splits: tuple[Split, ...] = ()
    not_compared: tuple[str, ...] = field(default=())


def _split(kind: str, source: str, agrafe: frozenset, exact: frozenset, note: str = "") -> Split:
    return Split(kind, source, agrafe & exact, agrafe - exact, exact - agrafe, note)


def _unknown(ids: frozenset[str], known: frozenset[str], what: str, source: str) -> None:
    """Raise when AGRAFE names an element the model does not have (never compare past it)."""
    missing = sorted(ids - known)
    if missing:
        raise ValueError(f"{source}: AGRAFE names {what} the model has not: {', '.join(missing)}")


def compare(instance: str, results: list[Result], exact: ExactFacts) -> Comparison:
    """Return the splits of every AGRAFE result of ``instance`` against ``exact``."""
    splits: list[Split] = []
    skipped: list[str] = []
    for r in results:
        src = r.path.rsplit("/", 1)[-1]
        if r.concurrency is not None:
            c = r.concurrency
            _unknown(c.reachable, exact.steps, "steps", src)
            _unknown(frozenset(s for p in c.pairs for s in p), exact.steps, "steps", src)
            if "reachable" in exact.decided:
                splits.append(_split("reachable step", src, c.reachable, exact.reachable))
            if "pairs" in exact.decided:
                splits.append(_split("concurrent pair", src, c.pairs, exact.pairs))
        if r.abstract_values is not None:
            a = r.abstract_values
            _unknown(frozenset(a.steps), exact.steps, "steps", src)
            if "reachable" in exact.decided:
                listed = frozenset(a.steps)
                splits.append(
                    _split(
                        "reachable step",
                        src,
                        a.reachable,
                        exact.reachable & listed,
                        "over the steps the abstract values list",
                    )
                )
        if r.verdicts is not None:
            v = r.verdicts
            if not v.ran:
                skipped.append(
                    f"{src}: AGRAFE's detectors did not run (the file holds only 'Error')"
                )
                continue
            _unknown(v.never_fires | v.always_fires, exact.transitions, "transitions", src)
            if "never-fires" in exact.decided:
                splits.append(
                    _split("transition never fires", src, v.never_fires, exact.never_fires)
                )
            if "races" in exact.decided:
                splits.append(
                    _split(
                        "race on variable", src, frozenset(x.variable for x in v.races), exact.races
                    )
                )
            if v.always_fires:
                skipped.append(
                    f"{src}: 'always fires' ({len(v.always_fires)} transitions) is not a property of"
                    " the bare-GRAFCET set"
                )
            if v.transient_steps:
                skipped.append(
                    f"{src}: 'might be transient' ({len(v.transient_steps)} steps): transient"
                    " situations are not states (spec §3); instability is checked instead"
                )
            if v.hierarchy_conflicts:
                skipped.append(
                    f"{src}: {len(v.hierarchy_conflicts)} hierarchical conflicts: compared as"
                    " error states of the hierarchy where the model has them"
                )
        if r.kind == "log":
            skipped.append(f"{src}: an iteration log (working states), not a result")
    return Comparison(instance, tuple(splits), tuple(skipped))


_ID = re.compile(r"^(?:Step|EnclosingStep|Transition) id=(?P<id>-?\d+)\b")


def agrafe_ids(imported: ImportedGrafcet, kind: str) -> dict[str, frozenset[str]]:
    """Return, for each AGRAFE id of a step or transition, the model elements that carry it.

    Ids are AGRAFE's ``id`` attributes; the importer keeps them in each
    element's source location. One id may name several model elements (a
    repeated transition id); the comparison then reads them together.
    """
    names = (
        [s.name for s in imported.grafcet.steps]
        if kind == "step"
        else [t.name for t in imported.grafcet.transitions]
    )
    out: dict[str, set[str]] = {}
    for name in names:
        loc = imported.source_map.entries.get(f"{kind} {name}")
        m = _ID.match(loc.original) if loc is not None else None
        if m is None:
            raise ValueError(f"{kind} {name} has no AGRAFE id in its source location")
        out.setdefault(m.group("id"), set()).add(name)
    return {k: frozenset(v) for k, v in out.items()}


def exact_facts(imported: ImportedGrafcet, analysis: BareAnalysis) -> ExactFacts:
    """Return the exact analysis of ``imported`` in AGRAFE's identifiers.

    A step id is reachable when one of its model steps is; a pair of ids is
    concurrent when one of their model steps are; a transition id never fires
    when none of its model transitions fires. Only complete analyses are
    decided (``BareAnalysis.complete``); a partial one decides nothing here.
    """
    steps = agrafe_ids(imported, "step")
    trans = agrafe_ids(imported, "transition")
    if not analysis.complete:
        return ExactFacts(frozenset(steps), frozenset(trans))
    id_of = {n: i for i, names in steps.items() for n in names}
    reachable = frozenset(i for i, names in steps.items() if names & analysis.reachable_steps)
    pairs = frozenset(
        frozenset(id_of[s] for s in pair)
        for pair in analysis.concurrent_pairs
        if len({id_of[s] for s in pair}) == 2
    )
    never = frozenset(i for i, names in trans.items() if names <= analysis.never_fired)
    return ExactFacts(
        frozenset(steps),
        frozenset(trans),
        reachable,
        pairs,
        frozenset(analysis.races),
        never,
        frozenset({"reachable", "pairs", "races", "never-fires"}),
    )


def result_files(model: Path) -> list[Path]:
    """Return the AGRAFE result files beside ``model`` (AGRAFE's naming: ``<dir>__Static_Analysis__Result_<kind>_<name>.txt``)."""
    stem = model.name.removesuffix(".grafcet")
    folder, _, name = stem.rpartition("__")
    prefix = f"{folder}__" if folder else ""
    pattern = re.compile(
        re.escape(prefix)
        + r"Static_Analysis__Result_(?:AI_|Concurrency_)(?:veri_|fullLog_|raw_)?"
        + re.escape(name)
        + r"\.txt$"
    )
    return sorted(p for p in model.parent.iterdir() if pattern.match(p.name))


@dataclass(frozen=True)
class Instance:
    """One corpus instance compared: its comparison, or why it was not (refused, not decided)."""

    name: str
    results: tuple[str, ...]
    comparison: Comparison | None = None
    refused: str = ""  # the import's error: the element and the reason
    undecided: str = ""  # the analysis did not finish (timeout, unsupported): why
    seconds: float = 0.0
    witnessed: frozenset[str] = frozenset()  # exact-only facts whose witness replays
    reasons: dict[str, str] = field(default_factory=dict)  # difference -> REASONS key


def compare_instance(model: Path, int_ranges: list[str], timeout: float | None = 60.0) -> Instance:
    """Return the comparison of one ``.grafcet`` instance with the AGRAFE results beside it."""
    import time

    from ..errors import Grafcet2SmvError
    from ..grafcet.agrafe import import_agrafe, parse_int_ranges
    from .agrafe_results import load_result
    from .bare import analyse
    from .grafcet_input import TOLERATED

    files = result_files(model)
    name = model.name.removesuffix(".grafcet")
    try:
        imported = import_agrafe(model, parse_int_ranges(int_ranges), accept=TOLERATED)
    except Grafcet2SmvError as exc:
        return Instance(name, tuple(p.name for p in files), refused=str(exc))
    t0 = time.perf_counter()
    # a witness for every concurrent pair: a pair only the exact check finds counts with one
    steps = len(imported.grafcet.steps)
    analysis = analyse(imported.grafcet, timeout, pair_witnesses=steps * steps)
    seconds = time.perf_counter() - t0
    if not analysis.complete:
        return Instance(
            name, tuple(p.name for p in files), undecided=analysis.message, seconds=seconds
        )
    facts = exact_facts(imported, analysis)
    comparison = compare(name, [load_result(p) for p in files], facts)
    witnessed = _witnessed(imported, analysis)
    return Instance(
        name,
        tuple(p.name for p in files),
        comparison,
        seconds=seconds,
        witnessed=witnessed,
        reasons=explain(comparison, imported, analysis, witnessed),
    )


# Why AGRAFE and the exact check differ; docs/agrafe.md explains each with an example.
REASONS = {
    "over-approximation": "AGRAFE reports it; no reachable stable situation has it (exhaustive)",
    "transient-only": "the step is active only inside transient evolutions, never stable (spec §3)",
    "enclosure": "an enclosing step and the steps it encloses (or their companions) are active"
    " together; AGRAFE pairs steps within one level of the hierarchy only",
    "parallel-partials": "steps of partial grafcets that run side by side from the initial"
    " situation; AGRAFE's tables pair no steps of two top-level partials",
    "parallel-write": "AGRAFE's abstract value is empty, yet a witness replays: a variable"
    " written in one parallel branch enables the other",
    "fires": "AGRAFE says it never fires; a witness where it fires replays",
    "initial-activation": "initial steps do not run their activation actions (spec §2: the"
    " initial situation is given, variables at their initial values); AGRAFE runs them",
    "selection-race": "two transitions leaving one step, with receptivities true together, fire"
    " at once (IEC 60848 rule 4) and activate steps writing different values; AGRAFE looks"
    " for races between steps it finds concurrent only, and a witness replays",
}


def _enclosers(g: object, step: str) -> set[str]:
    """Return the steps that enclose ``step``, transitively."""
    from ..grafcet.model import Grafcet

    assert isinstance(g, Grafcet)
    out: set[str] = set()
    partial = g.partial_of.get(step)
    while partial is not None:
        enc = g.partial_by_name[partial].enclosing
        if enc is None or enc in out:
            break
        out.add(enc)
        partial = g.partial_of.get(enc)
    return out


def explain(
    c: Comparison, imported: ImportedGrafcet, analysis: BareAnalysis, witnessed: frozenset[str]
) -> dict[str, str]:
    """Return a reason (a REASONS key) for every difference the exact check can account for.

    A difference with no reason is absent: the corpus test requires none to be.
    Positive facts only the exact check finds count only with a replaying witness.
    """
    g = imported.grafcet
    steps = agrafe_ids(imported, "step")
    trans = agrafe_ids(imported, "transition")
    out: dict[str, str] = {}
    initial_activation = any(
        a.when == "activation" and a.step in g.initial_steps for a in g.stored_actions
    )
    for s in c.splits:
        for x in s.agrafe_only:
            key = _key(s.kind, x)
            if s.kind == "reachable step":
                names = steps[x]
                out[key] = (
                    "transient-only" if names <= analysis.transient_steps else "over-approximation"
                )
            elif s.kind == "transition never fires":
                if all(t in analysis.fired for t in trans[x]):
                    out[key] = "fires"
            else:
                out[key] = "over-approximation"
        for x in s.exact_only:
            key = _key(s.kind, x)
            if s.kind == "concurrent pair":
                if pair_key(x) not in witnessed:
                    continue
                a, b = (next(iter(steps[i])) for i in sorted(x, key=id_order))
                related = _enclosers(g, a) | _enclosers(g, b)
                if related:
                    out[key] = "enclosure"
                elif g.partial_of.get(a) != g.partial_of.get(b):
                    out[key] = "parallel-partials"
            elif s.kind == "reachable step":
                if f"step {x}" in witnessed:
                    out[key] = "parallel-write"
            elif s.kind == "transition never fires" and initial_activation:
                out[key] = "initial-activation"
            elif s.kind == "race on variable" and f"race {x}" in witnessed:
                if _selection_race(g, str(x)):
                    out[key] = "selection-race"
    return out


def _activated(g: object, post: tuple[str, ...]) -> set[str]:
    """Return the steps a firing into ``post`` activates: those steps, and the steps with an
    activation link of the partials they enclose, transitively."""
    from ..grafcet.model import Grafcet

    assert isinstance(g, Grafcet)
    out, todo = set(), list(post)
    while todo:
        s = todo.pop()
        if s in out:
            continue
        out.add(s)
        for p in g.partials:
            if p.enclosing == s:
                todo.extend(q for q in p.steps if g.step_by_name[q].activation_link)
    return out


def _selection_race(g: object, variable: str) -> bool:
    """Return whether two transitions leaving one step activate steps whose activation actions
    write ``variable`` (a race AGRAFE's concurrency cannot see)."""
    from ..grafcet.model import Grafcet

    assert isinstance(g, Grafcet)
    writers = {
        a.step for a in g.stored_actions if a.variable == variable and a.when == "activation"
    }
    for s in g.steps:
        out = g.downstream(s.name)
        for i, t in enumerate(out):
            for u in out[i + 1 :]:
                a, b = _activated(g, t.post) & writers, _activated(g, u.post) & writers
                if a and b and (a | b) != (a & b):
                    return True
    return False


def _key(kind: str, x: object) -> str:
    """Return how one difference is named: ``concurrent pair 2,11``, ``reachable step 5``."""
    if isinstance(x, frozenset):
        return f"{kind} {pair_key(x).removeprefix('pair ')}"
    return f"{kind} {x}"


def _witnessed(imported: ImportedGrafcet, analysis: BareAnalysis) -> frozenset[str]:
    """Return the facts (``step 5``, ``pair 1,3``, ``race x``) whose witness trace replays."""
    from ..check.explain import replay_problems

    steps = agrafe_ids(imported, "step")
    id_of = {n: i for i, names in steps.items() for n in names}
    g = imported.grafcet
    out: set[str] = set()
    for r in analysis.results:
        if r.trace is None or replay_problems(r.trace, g):
            continue
        fam, _, arg = r.property.partition("[")
        arg = arg.rstrip("]")
        if fam == "step-reachable" and arg in id_of and r.status.name == "HOLDS":
            out.add(f"step {id_of[arg]}")
        if fam == "no-race" and r.status.name == "VIOLATED":
            out.add(f"race {arg}")
    for pair, trace in analysis.pair_traces.items():
        if not replay_problems(trace, g):
            out.add(pair_key(frozenset(id_of[s] for s in pair)))
    return frozenset(out)


def id_order(agrafe_id: str) -> tuple[int, str]:
    """Return the sort key of an AGRAFE id: numbers by value, other names after them."""
    return (int(agrafe_id), "") if agrafe_id.lstrip("-").isdigit() else (1 << 30, agrafe_id)


def pair_key(pair: frozenset[str]) -> str:
    """Return how a pair of AGRAFE step ids is named: ``pair 2,11`` (by number)."""
    return "pair " + ",".join(sorted(pair, key=id_order))
