"""Return verdicts of NuSMV or nuXmv (BDD-based CTL with FAIRNESS) on the SMV export.

The path is check.tool's: ``export_smv`` -> a temporary ``model.smv`` ->
``NuSMV model.smv`` through ``check.runner.run`` -> ``read_output`` (pure,
tested on recorded NuSMV 2.5.4 outputs) -> one ``Result`` per query; this
module is the command line and the parser. In batch mode NuSMV checks
the CTLSPECs in file order, then the INVARSPECs, then the LTLSPECs, and prints
one ``-- specification|invariant TEXT is true|false`` line each, with a trace
after a false one (text format: ``-> State: k.n <-`` blocks that print only
the identifiers that changed, ``-> Input: k.n <-`` blocks, ``-- Loop starts
here`` before a lasso's loop state). Verdicts are matched to the exported
properties by that order *and* by text modulo NuSMV's re-parenthesisation; a
verdict that is missing, out of place or unreadable is TOOL_ERROR, never HOLDS.

The XML trace format (``show_traces -p 4``) needs the interactive shell; the
text format carries the same states, so it is the one parsed here.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..grafcet.collapse import Collapsed, collapse
from ..query import STABLE_MARK, Query, Target
from .base import Availability, Capability
from .external import ElementLike, PropertyLike, Value, event_states, trace_state
from .runner import RunResult, locate, run
from .tool import ExportLike, PartVerdict, Reading, ToolBackend, ToolRun, failure, results
from .verdict import Result, Status, Trace, TraceState


@dataclass(frozen=True)
class Flavour:
    """How to find and recognise one tool of the NuSMV family."""

    tool: str  # as the banner prints it
    programs: tuple[str, ...]  # names looked up on PATH
    env_var: str


FLAVOURS = {
    "nusmv": Flavour("NuSMV", ("NuSMV", "nusmv"), "GRAFCET2SMV_NUSMV"),
    "nuxmv": Flavour("nuXmv", ("nuXmv", "nuxmv"), "GRAFCET2SMV_NUXMV"),
}

# A model that every version accepts at once: running it prints the banner with
# the version (NuSMV 2.5.4 has no -version option, see fixtures/VERSION.txt).
PROBE_MODEL = "MODULE main\nVAR probe : boolean;\n"
PROBE_TIMEOUT = 30.0

# ---------------------------------------------------------------- output parsing

_BANNER = re.compile(r"^\*\*\* This is (NuSMV|nuXmv) (\S+)", re.M)
_VERDICT = re.compile(r"^-- (specification|invariant) (.*?)\s+is (true|false)\s*$")
_STATE = re.compile(r"^-> State: (\d+)\.(\d+) <-\s*$")
_INPUT = re.compile(r"^-> Input: (\d+)\.(\d+) <-\s*$")
_ASSIGN = re.compile(r"^\s+(\S+) = (.*?)\s*$")
_LOOP = "-- Loop starts here"
_FILE_ERROR = re.compile(r"^file (\S+): line (\d+): (.*)$", re.M)
_EMPTY_FAIR = re.compile(r"fair states set of the finite state machine is empty", re.I)


@dataclass(frozen=True)
class SmvState:
    """One state of a NuSMV trace: the full valuation, the inputs that led to it, a loop mark."""

    label: str  # "1.3"
    values: Mapping[str, Value]
    inputs: Mapping[str, Value] = field(default_factory=dict)
    loop: bool = False  # "-- Loop starts here" was printed before it


@dataclass(frozen=True)
class SmvTrace:
    description: str
    type: str
    states: tuple[SmvState, ...]

    @property
    def loop_start(self) -> int | None:
        """Return the index of the first state marked as a loop start (the fair loop), if any."""
        return next((i for i, st in enumerate(self.states) if st.loop), None)


@dataclass(frozen=True)
class SmvVerdict:
    kind: str  # "specification" | "invariant"
    text: str  # the formula as NuSMV printed it
    holds: bool
    trace: SmvTrace | None = None
    complete: bool = True  # False if the output ended before its trace could be seen whole


@dataclass(frozen=True)
class SmvOutput:
    tool: str  # "NuSMV" | "nuXmv" | "" (no banner)
    version: str
    verdicts: tuple[SmvVerdict, ...]


def parse_value(text: str) -> Value:
    """Return a printed NuSMV value: TRUE/FALSE as bool, integers as int, anything else as text."""
    if text == "TRUE":
        return True
    if text == "FALSE":
        return False
    if re.fullmatch(r"-?\d+", text):
        return int(text)
    return text


def parse_banner(text: str) -> tuple[str, str] | None:
    """Return (tool, version) from the ``*** This is NuSMV 2.5.4 (...)`` banner, if present."""
    m = _BANNER.search(text)
    return (m.group(1), m.group(2)) if m else None


def parse_errors(stderr: str) -> list[str]:
    """Return NuSMV's located error lines (``file F: line N: message``) from stderr."""
    return [f"line {m.group(2)}: {m.group(3).strip()}" for m in _FILE_ERROR.finditer(stderr)]


def _build_trace(
    description: str, ttype: str, blocks: list[tuple[str, str, dict[str, Value], bool]]
) -> SmvTrace:
    values: dict[str, Value] = {}
    inputs: dict[str, Value] = {}
    states: list[SmvState] = []
    pending_inputs: dict[str, Value] = {}
    for kind, label, assigns, loop in blocks:
        if kind == "input":
            inputs.update(assigns)  # only changed inputs are printed
            pending_inputs = dict(inputs)
        else:
            values.update(assigns)  # only changed identifiers are printed
            states.append(SmvState(label, dict(values), pending_inputs, loop))
            pending_inputs = {}
    return SmvTrace(description, ttype, tuple(states))


def parse_output(stdout: str) -> SmvOutput:
    """Return the banner, every verdict line and the trace that follows each false verdict."""
    banner = parse_banner(stdout)
    verdicts: list[SmvVerdict] = []
    current: dict[str, object] | None = None  # the verdict being read
    blocks: list[tuple[str, str, dict[str, Value], bool]] = []
    in_trace = False
    loop_next = False

    def flush(complete: bool) -> None:
        nonlocal current, blocks, in_trace
        if current is None:
            return
        trace = None
        if in_trace:
            trace = _build_trace(str(current["desc"]), str(current["type"]), blocks)
        verdicts.append(
            SmvVerdict(
                str(current["kind"]),
                str(current["text"]),
                bool(current["holds"]),
                trace,
                complete,
            )
        )
        current, blocks, in_trace = None, [], False

    for line in stdout.splitlines():
        m = _VERDICT.match(line)
        if m:
            flush(True)
            text = re.sub(r"\s+IN\s+\S+$", "", m.group(2).strip())
            current = {
                "kind": m.group(1),
                "text": text,
                "holds": m.group(3) == "true",
                "desc": "",
                "type": "",
            }
            loop_next = False
            continue
        if current is None:
            continue
        if line.startswith("-- as demonstrated by"):
            continue
        if line.startswith("Trace Description:"):
            current["desc"] = line.split(":", 1)[1].strip()
            in_trace = True
            continue
        if line.startswith("Trace Type:"):
            current["type"] = line.split(":", 1)[1].strip()
            in_trace = True
            continue
        if not in_trace:
            if line.strip():
                flush(True)  # something else: the verdict stands, nothing follows it
            continue
        if line.strip() == _LOOP:
            loop_next = True
            continue
        m = _STATE.match(line) or _INPUT.match(line)
        if m:
            kind = "state" if line.startswith("-> State") else "input"
            blocks.append((kind, f"{m.group(1)}.{m.group(2)}", {}, loop_next and kind == "state"))
            if kind == "state":
                loop_next = False
            continue
        m = _ASSIGN.match(line)
        if m and blocks:
            blocks[-1][2][m.group(1)] = parse_value(m.group(2))
            continue
        if not line.strip():
            continue
        flush(True)  # the trace ended (e.g. an XML trace or the shell's next output)
    flush(current is None or not in_trace or _trace_looks_whole(blocks))
    tool, version = banner if banner else ("", "")
    return SmvOutput(tool, version, tuple(verdicts))


def _trace_looks_whole(blocks: list[tuple[str, str, dict[str, Value], bool]]) -> bool:
    return bool(blocks) and blocks[-1][0] == "state"


def normalise_spec(text: str) -> str:
    """Return a formula text without spaces and brackets: NuSMV re-parenthesises what it prints."""
    return re.sub(r"[\s()\[\]]", "", text)


# ---------------------------------------------------------------- matching and traces


_ORDER = {"CTLSPEC": 0, "SPEC": 0, "COMPUTE": 1, "INVARSPEC": 2, "LTLSPEC": 3, "PSLSPEC": 4}
_PRINTED_AS = {
    "CTLSPEC": "specification",
    "SPEC": "specification",
    "INVARSPEC": "invariant",
    "LTLSPEC": "specification",
    "PSLSPEC": "specification",
}


def expected_order(props: Sequence[PropertyLike]) -> list[PropertyLike]:
    """Return the exported main-file properties in the order NuSMV's batch mode checks them."""
    main = [p for p in props if not p.refused and p.file == ""]
    return sorted(main, key=lambda p: _ORDER.get(p.kind.upper(), 9))  # stable: file order kept


def match_verdicts(props: Sequence[PropertyLike], output: SmvOutput) -> dict[str, SmvVerdict | str]:
    """Return, per exported property name, its verdict, or why none could be read (a message).

    The printed formula must be the exported one up to brackets and spaces (or
    its NAME, if NuSMV's ``prop_print_method`` is set to names).
    """
    out: dict[str, SmvVerdict | str] = {}
    order = expected_order(props)
    for i, p in enumerate(order):
        if i >= len(output.verdicts):
            out[p.name] = "no verdict for it in the output"
            continue
        v = output.verdicts[i]
        want_kind = _PRINTED_AS.get(p.kind.upper(), "specification")
        same = normalise_spec(v.text) == normalise_spec(p.text) or v.text.strip("' ") == p.name
        if v.kind != want_kind or not same:
            out[p.name] = (
                f"verdict {i + 1} of the output is for {v.kind} {v.text!r},"
                f" expected {want_kind} {p.text!r}"
            )
            continue
        out[p.name] = v
    return out


def stable_indices(trace: SmvTrace, backmap: Mapping[str, ElementLike]) -> list[int] | None:
    """Return the indices of the trace states that are states of the Kripke structure (§3).

    The SMV export runs one NuSMV step per micro-step and defines
    ``aux_stable``, TRUE exactly in stable situations, error sinks and the
    initial state (docs/exports.md). A model without it (hand-written, one
    step per event) has only stable states. None: the marker is in the model
    but NuSMV did not print it, so stable states cannot be told apart.
    """
    if STABLE_MARK not in backmap:
        return list(range(len(trace.states)))
    if not any(STABLE_MARK in st.values for st in trace.states):
        return None
    return [i for i, st in enumerate(trace.states) if st.values.get(STABLE_MARK) is True]


def to_trace(
    trace: SmvTrace,
    backmap: Mapping[str, ElementLike],
    kind: str,
    collapsed: Collapsed | None = None,
) -> Trace | None:
    """Return a NuSMV trace as a Trace of stable states, with the event inputs of each.

    The event that leads to a stable state is what the inputs hold there: the
    export latches them into state variables at the event and keeps them
    through the transient evolution (a hand-written model's IVARs, printed in
    ``-> Input`` blocks, are read too). A lasso's last state repeats its loop
    state ``states[loop_start]``, as NuSMV prints it and as the embedded
    checker builds lassos; when NuSMV's loop starts inside a transient
    evolution, the stable state that evolution ends in closes the lasso.

    ``collapsed``: the model is the compact export (one NuSMV step per event,
    export/smv_compact.py); every state is stable, the chain positions give the
    active steps and the events' inputs are rebuilt (external.event_states).
    """
    if collapsed is not None:
        events = event_states([st.values for st in trace.states], backmap, collapsed)
        return None if events is None else Trace(kind, tuple(events), trace.loop_start)
    keep = stable_indices(trace, backmap)
    if keep is None or not keep:
        return None
    states: list[TraceState] = []
    for n, i in enumerate(keep):
        st = trace.states[i]
        ivars = trace.states[keep[n - 1] + 1].inputs if n > 0 else {}
        states.append(trace_state(st.values, ivars, backmap, event=n > 0))
    loop = trace.loop_start
    if loop is None:
        return Trace(kind, tuple(states), None)
    loop_start = next((n for n, i in enumerate(keep) if i >= loop), None)
    if loop_start is None:
        return Trace(kind, tuple(states), None)  # cannot happen for a NuSMV lasso
    if keep[-1] != len(trace.states) - 1:
        states.append(states[loop_start])  # the last NuSMV state is transient
    return Trace(kind, tuple(states), loop_start)


# ---------------------------------------------------------------- interpretation


DEFAULT_OPTIONS = ("-dynamic",)
"""Dynamic BDD variable reordering for the micro-step export: it declares a good
static order, but plans grow, and with the order of the file alone NuSMV 2.6
needed minutes where reordering keeps it well under a second on the examples."""

COMPACT_OPTIONS: tuple[str, ...] = ()
"""No reordering for the compact export: its declared order (each chain's position,
then what the next chains wait for) is the one to keep; reordering it cost NuSMV
2.5.4 over 30 s on a 12 x 20 pipeline plan that checks in about 1 s without
(docs/performance.md)."""


def command_line(
    binary: str,
    model_file: str,
    extra: Sequence[str] = (),
    options: Sequence[str] = DEFAULT_OPTIONS,
) -> list[str]:
    """Return the batch-mode command line: the binary, options, then the model file.

    nuXmv's batch mode checks a finite-state model's CTLSPECs on BDDs like
    NuSMV (``-int``/msat engines are for infinite domains), so both take the
    same command line.
    """
    return [binary, *options, *extra, model_file]


def read_output(
    rr: RunResult,
    props: Sequence[PropertyLike],
    backmap: Mapping[str, ElementLike],
    backend: str,
    collapsed: Collapsed | None = None,
) -> dict[str, PartVerdict]:
    """Return the verdict of each exported property from a NuSMV run; anything not read as a
    verdict is not HOLDS. ``collapsed``: the run was on the compact export (``to_trace``)."""
    mine = [p for p in props if not p.refused]
    failed = failure(rr, backend, parse_errors(rr.stderr))
    if failed is not None:
        return {p.name: failed for p in mine}
    if _EMPTY_FAIR.search(rr.stdout + rr.stderr):
        msg = f"{backend}: the fair states set is empty; its verdicts cannot be trusted"
        return {p.name: PartVerdict(Status.UNKNOWN, msg) for p in mine}
    output = parse_output(rr.stdout)
    matched = match_verdicts(props, output)
    if rr.timed_out:  # verdicts printed before the kill stand; the others timed out
        cut = f"{backend} timed out after {rr.time_s:.1f} s"
    elif rr.truncated:
        cut = f"{backend}'s output was cut at its size limit"
    else:
        cut = ""
    # the last verdict before a kill or a cut may have lost the end of its trace
    suspect = output.verdicts[-1] if cut and output.verdicts else None
    verdicts: dict[str, PartVerdict] = {}
    for p in mine:
        got = matched.get(p.name, "not exported to the main SMV file")
        if isinstance(got, str):
            if cut:
                verdicts[p.name] = PartVerdict(
                    Status.TIMEOUT if rr.timed_out else Status.UNKNOWN, cut
                )
            else:
                verdicts[p.name] = PartVerdict(
                    Status.TOOL_ERROR, f"{p.name}: {got}\n{rr.describe()}"
                )
            continue
        if got.holds:
            verdicts[p.name] = PartVerdict(Status.HOLDS)
            continue
        trace, note = None, ""
        if got.trace is not None:  # NuSMV always shows why the formula is false
            trace = to_trace(got.trace, backmap, "counterexample", collapsed)
            if trace is None:
                note = f"{backend}'s trace does not show which states are stable"
            elif not got.complete or got is suspect:
                note = "the trace may be cut short: the output ended inside it"
        verdicts[p.name] = PartVerdict(Status.VIOLATED, note, trace)
    return verdicts


def interpret(
    rr: RunResult,
    props: Sequence[PropertyLike],
    backmap: Mapping[str, ElementLike],
    queries: Sequence[Query],
    *,
    backend: str,
    assumption: str,
    collapsed: Collapsed | None = None,
) -> list[Result]:
    """Return one Result per query from a NuSMV run; anything not read as a verdict is not HOLDS.

    ``collapsed``: the run was on the compact export (see ``to_trace``).
    """
    return results(
        queries,
        props,
        read_output(rr, props, backmap, backend, collapsed),
        backend=backend,
        assumption=assumption,
        time_s=rr.time_s,
        export_name="SMV",
        untraced=f"{backend} printed no trace",
    )


# ---------------------------------------------------------------- the backend


class NuSMVChecker(ToolBackend):
    """The NuSMV / nuXmv backend: BDD-based fair CTL and invariants on the SMV export."""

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
    export_name = "SMV"
    model_file = "model.smv"

    def __init__(
        self,
        flavour: str = "nusmv",
        path: str | None = None,
        *,
        nusmv: str | None = None,
        nuxmv: str | None = None,
        extra_args: Sequence[str] = (),
        keep_dir: str | None = None,
        encoding: str = "auto",
    ) -> None:
        from ..export.base import ENCODINGS

        if flavour not in FLAVOURS:
            raise ValueError(f"unknown NuSMV flavour {flavour!r}; known: {', '.join(FLAVOURS)}")
        if encoding not in ENCODINGS:
            raise ValueError(f"unknown SMV encoding {encoding!r}; known: {', '.join(ENCODINGS)}")
        self.encoding = encoding
        self.flavour = flavour
        self.name = flavour
        self.untraced = f"{flavour} printed no trace"
        self.spec = FLAVOURS[flavour]
        self.explicit = path or (nusmv if flavour == "nusmv" else nuxmv)
        self.extra_args = tuple(extra_args)
        self.keep_dir = keep_dir

    def binary(self) -> str | None:
        """Return the binary to run: --nusmv/--nuxmv PATH, else $GRAFCET2SMV_NU(X)SMV, else PATH."""
        return locate(self.spec.programs, explicit=self.explicit, env_var=self.spec.env_var)

    def not_found(self) -> str:
        return (
            f"{self.spec.tool} not found (use --{self.flavour} PATH, ${self.spec.env_var} or PATH)"
        )

    def available(self) -> Availability:
        """Return whether the binary runs, with the version its banner prints."""
        binary = self.binary()
        if binary is None:
            return Availability(False, message=self.not_found())
        with tempfile.TemporaryDirectory(prefix="grafcet2smv-probe-") as d:
            (Path(d) / "probe.smv").write_text(PROBE_MODEL, encoding="utf-8")
            rr = run(command_line(binary, "probe.smv"), timeout=PROBE_TIMEOUT, cwd=d)
        if rr.missing or rr.error:
            return Availability(False, path=binary, message=rr.describe())
        banner = parse_banner(rr.stdout) or parse_banner(rr.stderr)
        if banner is None:
            return Availability(
                False, path=binary, message=f"no NuSMV banner in its output\n{rr.describe()}"
            )
        tool, version = banner
        note = "" if tool == self.spec.tool else f"this binary is {tool}, not {self.spec.tool}"
        return Availability(
            rr.returncode == 0,
            version=f"{tool} {version}",
            path=binary,
            message=note or ("" if rr.returncode == 0 else rr.describe()),
        )

    def export(self, target: Target, queries: Sequence[Query], assumption: str) -> ExportLike:
        from ..export.smv import export_smv

        return export_smv(target, queries, assumption, flavour=self.flavour, encoding=self.encoding)

    def runs(
        self, export: ExportLike, target: Target, queries: Sequence[Query], assumption: str
    ) -> list[ToolRun]:
        binary = self.binary()
        options = COMPACT_OPTIONS if _compact(export) else DEFAULT_OPTIONS
        argv = (
            None
            if binary is None
            else tuple(command_line(binary, self.model_file, self.extra_args, options))
        )
        props = tuple(p for p in export.properties if not p.refused)
        return [ToolRun(self.name, argv, props, self.not_found())]

    def read(self, tool_run: ToolRun, rr: RunResult, export: ExportLike, target: Target) -> Reading:
        collapsed = collapse(target.grafcet) if _compact(export) else None
        return Reading(read_output(rr, tool_run.props, export.backmap, self.name, collapsed))


def _compact(export: ExportLike) -> bool:
    """Return True if ``export`` is the compact SMV export (chain positions, one step per event)."""
    return any(el.kind == "position" for el in export.backmap.values())
