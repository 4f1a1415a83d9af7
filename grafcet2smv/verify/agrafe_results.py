"""Return what AGRAFE's static analysis printed, read from its result files.

AGRAFE (the GRAFCET editor and analyser of Helmut-Schmidt-Universität) writes
three kinds of text result beside an analysed ``.grafcet`` file:

- ``..._Result_Concurrency_<name>.txt``: per partial grafcet and initialisation
  kind, the reachable steps and the steps possibly active together, then a
  "global" concurrency table over all steps;
- ``..._Result_AI_<name>.txt``: the final abstract values of abstract
  interpretation, one interval per variable for each step and transition; an
  empty interval (lower bound above upper bound) means "never reached";
- ``..._Result_AI_veri_<name>.txt``: the detectors' verdicts: transitions that
  always or never fire, hierarchical conflicts, race conditions on stored
  actions, possibly transient steps.

They are data: every line is matched against the shapes AGRAFE prints, and a
line of no known shape is an error naming the file, line and column, so that
a result is never half read. Step and transition identifiers are AGRAFE's
``id`` attributes; AGRAFE sometimes prefixes them with ``s`` and ``t``
(``s21``), which :func:`node_id` strips.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError

MAX_RESULT_BYTES = 16 * 1024 * 1024

_LIST = re.compile(r"\[(?P<items>[^\]]*)\]")
_NODE = re.compile(r"^[st]?(?P<id>-?\d+)$")


def node_id(token: str, *, source: str, line: int, column: int) -> str:
    """Return the AGRAFE id in ``token`` (``s21`` and ``21`` are both 21)."""
    m = _NODE.match(token.strip())
    if m is None:
        raise InputError(
            f"not an AGRAFE step or transition id: {token.strip()!r}",
            source=source,
            line=line,
            column=column,
        )
    return m.group("id")


def _ids(text: str, *, source: str, line: int, column: int) -> tuple[str, ...]:
    """Return the ids of a printed list ``[a, b, c]`` (empty for ``[]``)."""
    m = _LIST.search(text)
    if m is None:
        raise InputError("expected a list [ ... ]", source=source, line=line, column=column)
    inner = m.group("items").strip()
    if not inner:
        return ()
    out: list[str] = []
    offset = m.start("items")
    for part in m.group("items").split(","):
        lead = len(part) - len(part.lstrip())
        out.append(node_id(part, source=source, line=line, column=column + offset + lead))
        offset += len(part) + 1
    return tuple(out)


def read_text(path: Path) -> str:
    """Return a result file's text: a regular file, bounded, decoded strictly."""
    from ..textfile import decode_utf8, read_bounded

    source = str(path)

    def too_big(size: int | None) -> InputError:
        return InputError(f"larger than {MAX_RESULT_BYTES} bytes", source=source)

    raw = read_bounded(
        path,
        MAX_RESULT_BYTES,
        "result",
        lambda message: InputError(message, source=source),
        too_big,
    )
    return decode_utf8(raw, source)


@dataclass(frozen=True)
class Dependency:
    """One block of a concurrency result: a partial under one initialisation kind."""

    partial: str
    initialisation: str
    reachable: tuple[str, ...]
    concurrent: dict[str, tuple[str, ...]]


@dataclass(frozen=True)
class ConcurrencyResult:
    """AGRAFE's reachability and concurrency result for one GRAFCET."""

    dependencies: tuple[Dependency, ...]
    global_concurrency: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def reachable(self) -> frozenset[str]:
        """Return the steps AGRAFE found reachable under some initialisation."""
        return frozenset(s for d in self.dependencies for s in d.reachable)

    @property
    def pairs(self) -> frozenset[frozenset[str]]:
        """Return the pairs of steps AGRAFE reports as possibly active together."""
        out: set[frozenset[str]] = set()
        tables = [d.concurrent for d in self.dependencies] + [self.global_concurrency]
        for table in tables:
            for s, others in table.items():
                out.update(frozenset((s, o)) for o in others if o != s)
        return frozenset(out)


_TITLES = ("Reachability and Concurrency analysis:", "Concurrency Analysis:")
_DEPENDENCY = re.compile(
    r"^ Dependency: (?P<partial>\S+) - with initialization type (?P<kind>\w+): *$"
)
_ENTRY = re.compile(r"^(?P<key>[st]?-?\d+): +(?P<rest>.*)$")


def parse_concurrency(text: str, source: str) -> ConcurrencyResult:
    """Return the concurrency result printed in ``text``; an unknown line is an error."""
    deps: list[Dependency] = []
    global_table: dict[str, tuple[str, ...]] = {}
    current: dict[str, tuple[str, ...]] | None = None
    header: tuple[str, str] | None = None
    reachable: tuple[str, ...] | None = None
    section = ""
    saw_title = False

    def close() -> None:
        nonlocal header, reachable, current
        if header is not None:
            if reachable is None:
                raise InputError(
                    f"dependency {header[0]} has no 'reachable steps' line", source=source
                )
            deps.append(Dependency(header[0], header[1], reachable, current or {}))
        header, reachable, current = None, None, None

    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip()
        if not line.strip():
            continue
        if line.strip() in _TITLES:
            saw_title = True
            continue
        if line.startswith("Partial Grafcet "):
            close()
            continue
        m = _DEPENDENCY.match(line)
        if m:
            close()
            header = (m.group("partial"), m.group("kind"))
            section = "dependency"
            continue
        if line.startswith("reachable steps:") and header is not None:
            reachable = _ids(line, source=source, line=no, column=1)
            current = {}
            section = "steps"
            continue
        if line.strip() == "concurrent steps:" and header is not None:
            section = "steps"
            continue
        if line.strip() == "concurrent statements:" and header is not None:
            section = "statements"
            continue
        if line.strip() == "global Concurrncy:":
            close()
            section = "global"
            continue
        e = _ENTRY.match(line)
        if e and section in ("steps", "statements", "global"):
            key = node_id(e.group("key"), source=source, line=no, column=1)
            rest = e.group("rest").strip()
            if section == "statements":
                # Steps and transitions of the partial, with what they may run with;
                # AGRAFE prints "null" for transitions. The step pairs are in "concurrent steps".
                if rest != "null":
                    _ids(rest, source=source, line=no, column=e.start("rest") + 1)
                continue
            others = _ids(rest, source=source, line=no, column=e.start("rest") + 1)
            target = global_table if section == "global" else current
            assert target is not None
            if key in target:
                raise InputError(f"step {key} is listed twice", source=source, line=no, column=1)
            target[key] = others
            continue
        raise InputError(
            f"unexpected line in an AGRAFE concurrency result: {line.strip()[:60]!r}",
            source=source,
            line=no,
            column=1,
        )
    close()
    if not saw_title:
        raise InputError("not an AGRAFE concurrency result (no title line)", source=source)
    return ConcurrencyResult(tuple(deps), global_table)


@dataclass(frozen=True)
class AbstractValues:
    """AGRAFE's final abstract values: for each node, whether some block reaches it."""

    steps: dict[str, bool]
    transitions: dict[str, bool]

    @property
    def reachable(self) -> frozenset[str]:
        """Return the steps whose abstract value is not empty in some block."""
        return frozenset(s for s, r in self.steps.items() if r)


_VALUE = re.compile(r"^(?P<kind>Step|Tran) (?P<id>-?\d+): *\t(?P<rest>.*)$")
_NUM = r"[-+]?(?:\d+(?:\.\d*)?|Infinity)"
_INTERVAL = re.compile(rf"\[(?P<lo>{_NUM}),(?P<hi>{_NUM})\]")


def _nonempty(rest: str, *, source: str, line: int) -> bool:
    """Return whether the intervals printed in ``rest`` describe a reached node."""
    intervals = list(_INTERVAL.finditer(rest))
    if _INTERVAL.sub("", rest).strip():
        raise InputError(
            f"expected intervals [lo,hi]: {rest.strip()[:60]!r}", source=source, line=line
        )

    def num(t: str) -> float:
        return float(t)

    if not intervals:
        # No variable at all: AGRAFE prints nothing after the tab; it then cannot
        # tell reached from unreached, and the node is read as reached (its default).
        return True
    return all(num(m.group("lo")) <= num(m.group("hi")) for m in intervals)


def parse_abstract_values(text: str, source: str) -> AbstractValues:
    """Return the final abstract values printed in ``text`` (the last section)."""
    lines = text.splitlines()
    start = None
    for no, raw in enumerate(lines):
        if raw.strip() == "#################  Final abstract values  ###############":
            start = no
    if start is None:
        raise InputError("no 'Final abstract values' section", source=source)
    steps: dict[str, bool] = {}
    trans: dict[str, bool] = {}
    for no in range(start + 1, len(lines)):
        line = lines[no].rstrip("\n")
        if not line.strip() or line.startswith("=====") or line.startswith("Variables:"):
            continue
        m = _VALUE.match(line)
        if m is None:
            raise InputError(
                f"unexpected line in AGRAFE abstract values: {line.strip()[:60]!r}",
                source=source,
                line=no + 1,
                column=1,
            )
        reached = _nonempty(m.group("rest"), source=source, line=no + 1)
        table = steps if m.group("kind") == "Step" else trans
        table[m.group("id")] = table.get(m.group("id"), False) or reached
    return AbstractValues(steps, trans)


@dataclass(frozen=True)
class Race:
    """One race AGRAFE reports: two stored actions on ``variable`` (with their kinds)."""

    variable: str
    first: str
    second: str


@dataclass(frozen=True)
class Verdicts:
    """The detectors' verdicts of an ``AI_veri`` result.

    ``ran`` is false when the file holds no detector section at all (AGRAFE
    printed only its "Error" marker and, maybe, an empty concurrency title):
    such a file says nothing, and is never read as "nothing found".
    """

    ran: bool
    always_fires: frozenset[str] = frozenset()
    never_fires: frozenset[str] = frozenset()
    races: tuple[Race, ...] = ()
    transient_steps: frozenset[str] = frozenset()
    hierarchy_conflicts: tuple[tuple[str, str], ...] = ()
    concurrency: ConcurrencyResult | None = None


_ALWAYS = re.compile(r"^ERROR: Transition (?P<id>-?\d+) (?P<what>always|never) fires\.$")
_STACTION = r"StAction \[(?P<{0}>\w+), val=\w+, var=(?P<{1}>[^,\]]+), in=[^\]]*\]"
_RACE = re.compile(
    r"^Action "
    + _STACTION.format("k1", "v1")
    + " is in conflict with "
    + _STACTION.format("k2", "v2")
    + "$"
)
_TRANSIENT = re.compile(r"^The following steps might be transient: (?P<list>\[[^\]]*\])$")
_HIER = re.compile(
    r"^Hierarchy \w+ associated to step (?P<a>\S+) is in conflict with \w+ associated to step "
    r"(?P<b>\S+)$"
)
_KNOWN = {
    "Caution: Results might be unsound.",
    "No race conditions detected",
    "No transient steps detected.",
    "The following race conditions were detected:",
    "The following conflicts between hierarchies were detected:",
}
# AGRAFE writes the word "Error" into the same stream when a detector fails;
# it lands glued to the start or the end of a line.
_ERROR_MARK = re.compile(r"^(?:Error)+|(?:Error)+$")


def parse_verdicts(text: str, source: str) -> Verdicts:
    """Return the detectors' verdicts printed in ``text``; an unknown line is an error."""
    always: set[str] = set()
    never: set[str] = set()
    races: list[Race] = []
    transient: set[str] = set()
    hier: list[tuple[str, str]] = []
    sections = 0
    concurrency_lines: list[str] = []
    in_concurrency = False
    for no, raw in enumerate(text.splitlines(), start=1):
        line = _ERROR_MARK.sub("", raw.strip()).strip()
        if line.startswith("== Results ") and line.endswith(" =="):
            sections += 1
            in_concurrency = False
            continue
        if line in _TITLES:
            in_concurrency = True
        if in_concurrency:
            # Keep line numbers: blank lines stand for the others.
            concurrency_lines.extend([""] * (no - 1 - len(concurrency_lines)))
            concurrency_lines.append(
                raw if line in _TITLES or not line else _ERROR_MARK.sub("", raw)
            )
            continue
        if not line or line in _KNOWN:
            continue
        if m := _ALWAYS.match(line):
            (always if m.group("what") == "always" else never).add(m.group("id"))
            continue
        if m := _RACE.match(line):
            if m.group("v1") != m.group("v2"):
                raise InputError(
                    "a race between two different variables", source=source, line=no, column=1
                )
            races.append(Race(m.group("v1"), m.group("k1"), m.group("k2")))
            continue
        if m := _TRANSIENT.match(line):
            transient.update(_ids(m.group("list"), source=source, line=no, column=1))
            continue
        if m := _HIER.match(line):
            a = node_id(m.group("a"), source=source, line=no, column=1)
            b = node_id(m.group("b"), source=source, line=no, column=1)
            hier.append((a, b))
            continue
        raise InputError(
            f"unexpected line in AGRAFE detector results: {line[:60]!r}",
            source=source,
            line=no,
            column=1,
        )
    concurrency = None
    if any(ln.strip() and ln.strip() not in _TITLES for ln in concurrency_lines):
        concurrency = parse_concurrency("\n".join(concurrency_lines), source)
    if sections == 0:
        if always or never or races or transient or hier:
            raise InputError("detector lines outside a '== Results' section", source=source)
        return Verdicts(ran=False, concurrency=concurrency)
    return Verdicts(
        True,
        frozenset(always),
        frozenset(never),
        tuple(races),
        frozenset(transient),
        tuple(hier),
        concurrency,
    )


@dataclass(frozen=True)
class Result:
    """One AGRAFE result file, read by what it holds (the file names are not reliable).

    ``log_from`` is the line where AGRAFE's iteration log begins (its working
    states, not a result; it is not read), or None.
    """

    path: str
    concurrency: ConcurrencyResult | None = None
    abstract_values: AbstractValues | None = None
    verdicts: Verdicts | None = None
    log_from: int | None = None

    @property
    def kind(self) -> str:
        """Return what the file holds: concurrency, abstract-values, verdicts or log."""
        if self.abstract_values is not None:
            return "abstract-values"
        if self.verdicts is not None:
            return "verdicts"
        if self.concurrency is not None:
            return "concurrency"
        return "log"


_LOG_START = re.compile(
    r"^(?:=== \S+ ===|========  iteration \d+ ========|######## full log: ##########)$"
)


def parse_result(text: str, source: str) -> Result:
    """Return the result in ``text``, recognised by its content; an iteration log is not read."""
    lines = text.splitlines()
    log_from = None
    for no, ln in enumerate(lines, start=1):
        if _LOG_START.match(ln.strip()):
            log_from = no
            break
    head = "\n".join(lines[: log_from - 1] if log_from else lines)
    stripped = [_ERROR_MARK.sub("", ln.strip()).strip() for ln in head.splitlines()]
    if "#################  Final abstract values  ###############" in stripped:
        return Result(
            source, abstract_values=parse_abstract_values(head, source), log_from=log_from
        )
    if any(ln.startswith("== Results ") for ln in stripped) or (
        log_from is None and not any(ln for ln in stripped if ln not in ("", *_TITLES))
    ):
        v = parse_verdicts(head, source)
        return Result(source, concurrency=v.concurrency, verdicts=v)
    if any(ln in _TITLES for ln in stripped) and any(
        ln.startswith("reachable steps:") for ln in stripped
    ):
        return Result(source, concurrency=parse_concurrency(head, source), log_from=log_from)
    if log_from is not None and not any(ln for ln in stripped if ln not in ("", *_TITLES)):
        return Result(source, log_from=log_from)
    raise InputError("not an AGRAFE result: no title AGRAFE prints", source=source)


def load_result(path: Path) -> Result:
    """Return the AGRAFE result in the file at ``path``."""
    return parse_result(read_text(path), str(path))
