"""The NuSMV adapter on the recorded outputs of NuSMV 2.5.4 (tests/data/fixtures/nusmv-2.5.4)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from grafcet2smv.check.base import Query
from grafcet2smv.check.nusmv import (
    command_line,
    expected_order,
    interpret,
    match_verdicts,
    normalise_spec,
    parse_banner,
    parse_errors,
    parse_output,
    to_trace,
)
from grafcet2smv.check.runner import RunResult
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl.parser import parse_ctl

FIXTURES = Path(__file__).resolve().parents[1] / "data/fixtures/nusmv-2.5.4"


def fixture(name: str) -> str:
    return (FIXTURES / name).read_text(encoding="utf-8")


@dataclass(frozen=True)
class El:
    kind: str
    name: str


@dataclass(frozen=True)
class Prop:
    query_id: str
    name: str
    text: str
    kind: str
    file: str = ""
    refused: str = ""


def specs_of(smv: str) -> list[Prop]:
    """Return the CTLSPEC/INVARSPEC lines of a hand-written model, in file order."""
    out = []
    for i, m in enumerate(re.finditer(r"^(CTLSPEC|INVARSPEC) (.*?)\s*$", smv, re.M)):
        out.append(Prop(f"q{i}", f"p{i}", m.group(2), m.group(1)))
    return out


def backmap_of(smv: str) -> dict[str, El]:
    """Return the back-map a hand-written model implies: xNN steps, fNN inputs, tNN transitions."""
    bm: dict[str, El] = {}
    for ident in set(re.findall(r"\b([a-z]\w*)\b", smv)):
        if re.fullmatch(r"x\d+", ident):
            bm[ident] = El("step", ident[1:])
        elif re.fullmatch(r"f\d+", ident):
            bm[ident] = El("input", f"{ident[1:]}Finished")
        elif re.fullmatch(r"t\d+", ident):
            bm[ident] = El("transition", ident)
        elif re.fullmatch(r"c\d+|cond", ident):
            bm[ident] = El("internal", ident)
        elif ident.startswith("ended_"):
            bm[ident] = El("aux", ident)
    return bm


def queries_of(props: list[Prop]) -> list[Query]:
    return [Query(p.query_id, parse_ctl(p.text), p.text) for p in props]


def recorded_run(model: str, stdout: str | None = None) -> RunResult:
    return RunResult(
        ("NuSMV", f"{model}.smv"),
        int(fixture(f"{model}.exit")),
        fixture(f"{model}.stdout") if stdout is None else stdout,
        fixture(f"{model}.stderr"),
        0.5,
    )


def test_banner_gives_tool_and_version() -> None:
    assert parse_banner(fixture("handover.stdout")) == ("NuSMV", "2.5.4")
    assert parse_banner(fixture("VERSION.txt")) is None  # -version is unknown to 2.5.4
    assert parse_banner("*** This is nuXmv 2.0.0 (compiled on Mon Oct 14 18:05:39 2019)") == (
        "nuXmv",
        "2.0.0",
    )


def test_handover_verdicts() -> None:
    out = parse_output(fixture("handover.stdout"))
    assert out.tool == "NuSMV" and out.version == "2.5.4"
    assert [v.holds for v in out.verdicts] == [True] * 6 + [False] + [True] * 2
    assert all(v.kind == "specification" for v in out.verdicts)
    assert out.verdicts[6].text == "AF ((((!x27 & !x17) & !x10) & !x20) & x27)"
    assert out.verdicts[7].text == "AG (AF cond)"
    assert [v.trace is None for v in out.verdicts] == [True] * 6 + [False] + [True] * 2


def test_handover_counterexample_states() -> None:
    trace = parse_output(fixture("handover.stdout")).verdicts[6].trace
    assert trace is not None
    assert trace.description == "CTL Counterexample" and trace.type == "Counterexample"
    assert [st.label for st in trace.states] == [f"1.{i}" for i in range(1, 27)]
    first = trace.states[0]
    assert first.values["x10"] is True and first.values["x11"] is False and first.inputs == {}
    s11 = trace.states[10]
    assert s11.label == "1.11"
    # only changes are printed: values accumulate
    assert s11.values["x16"] is True and s11.values["cond"] is True
    assert s11.values["x15"] is False and s11.values["x20"] is True and s11.values["x10"] is False
    assert s11.inputs["f15"] is True and s11.inputs["f14"] is False
    assert trace.states[11].values["x21"] is True and trace.states[11].values["x20"] is False
    assert trace.loop_start == 24 and trace.states[24].label == "1.25"
    assert trace.states[25].values == trace.states[24].values


def test_handover_trace_mapped_to_grafcet_states() -> None:
    smv = fixture("handover.smv")
    trace = parse_output(fixture("handover.stdout")).verdicts[6].trace
    assert trace is not None
    t = to_trace(trace, backmap_of(smv), "counterexample")
    assert t.kind == "counterexample"
    assert t.states[0].active == frozenset({"10", "20"}) and t.states[0].inputs == ()
    assert t.states[10].active == frozenset({"16", "20"})
    assert dict(t.states[10].values) == {"cond": True}
    assert dict(t.states[10].inputs)["15Finished"] is True
    assert t.states[11].active == frozenset({"16", "21"})
    # 1.26 repeats the loop state 1.25: the lasso ends where its loop starts
    assert len(t.states) == 26 and t.loop_start == 24
    assert t.states[24].active == frozenset() == t.states[25].active
    assert t.states[25].values == t.states[24].values
    assert all(st.error is None for st in t.states)


def test_deadlock_verdicts_and_lasso() -> None:
    out = parse_output(fixture("deadlock.stdout"))
    assert [(v.kind, v.holds) for v in out.verdicts] == [
        ("specification", False),
        ("specification", False),
        ("specification", False),
        ("specification", False),
        ("invariant", True),
    ]
    assert out.verdicts[2].text == "AG (EF (ended_a & ended_b))"
    one = out.verdicts[0].trace
    assert one is not None and len(one.states) == 1 and one.loop_start is None
    lasso = out.verdicts[3].trace
    assert lasso is not None and [st.label for st in lasso.states] == [
        "4.1",
        "4.2",
        "4.3",
        "4.4",
        "4.5",
    ]
    # three states are marked; the first one gives the fair loop (both f21 and f11 true in it)
    assert [st.loop for st in lasso.states] == [False, True, True, True, False]
    assert lasso.loop_start == 1
    assert lasso.states[2].inputs["f21"] is True and lasso.states[3].inputs["f11"] is True
    assert lasso.states[3].inputs["f21"] is False
    t = to_trace(lasso, backmap_of(fixture("deadlock.smv")), "counterexample")
    assert t.loop_start == 1 and len(t.states) == 5
    assert t.states[4].active == t.states[1].active  # 4.5 repeats 4.2
    assert t.states[1].active == frozenset({"11", "21"})
    assert dict(t.states[1].values) == {"c12": False, "c22": False}


def test_same_target_ctl_and_invariant_traces() -> None:
    out = parse_output(fixture("same_target.stdout"))
    assert [(v.kind, v.text, v.holds) for v in out.verdicts] == [
        ("specification", "AG !(x12 & x22)", False),
        ("invariant", "!(x12 & x22)", False),
    ]
    inv = out.verdicts[1].trace
    assert inv is not None and inv.description == "AG alpha Counterexample"
    assert [st.label for st in inv.states] == ["2.1", "2.2", "2.3"]
    last = inv.states[-1].values
    assert last["x12"] is True and last["x22"] is True and last["x11"] is False
    assert inv.loop_start is None


def test_xml_trace_output_parses_the_text_trace_and_stops_at_xml() -> None:
    out = parse_output(fixture("same_target.xml-trace.stdout"))
    assert len(out.verdicts) == 1 and not out.verdicts[0].holds
    trace = out.verdicts[0].trace
    assert trace is not None and len(trace.states) == 3
    assert not any("xml" in k for st in trace.states for k in st.values)


def test_syntax_error_is_a_tool_error_with_the_message() -> None:
    assert parse_errors(fixture("syntax_error.stderr")) == [
        'line 4: at token "CTLSPEC": syntax error',
        "line 4: Parser error",
    ]
    props = [Prop("q0", "p0", "AG EF x", "CTLSPEC")]
    rs = interpret(
        recorded_run("syntax_error"),
        props,
        {},
        queries_of(props),
        backend="nusmv",
        assumption="none",
    )
    assert [r.status for r in rs] == [Status.TOOL_ERROR]
    assert 'at token "CTLSPEC": syntax error' in rs[0].message
    assert "exit code: 1" in rs[0].message


def test_normalise_spec_ignores_parenthesisation() -> None:
    assert normalise_spec("AF (!x27 & !x17 & !x10 & !x20 & x27)") == normalise_spec(
        "AF ((((!x27 & !x17) & !x10) & !x20) & x27)"
    )
    assert normalise_spec("AG EF (a & b)") == normalise_spec("AG (EF (a & b))")
    assert normalise_spec("AG !(a & b)") != normalise_spec("AG !(a | b)")


def test_expected_order_puts_invariants_after_ctl_specs() -> None:
    props = [
        Prop("a", "a", "p", "INVARSPEC"),
        Prop("b", "b", "AG p", "CTLSPEC"),
        Prop("c", "c", "q", "INVARSPEC"),
        Prop("d", "d", "EF q", "CTLSPEC"),
        Prop("e", "e", "EF r", "CTLSPEC", refused="edges"),
        Prop("f", "f", "x", "invariant", file=".prop"),
    ]
    assert [p.name for p in expected_order(props)] == ["b", "d", "a", "c"]


@pytest.mark.parametrize(
    ("model", "expected"),
    [
        ("handover", [Status.HOLDS] * 6 + [Status.VIOLATED] + [Status.HOLDS] * 2),
        ("deadlock", [Status.VIOLATED] * 4 + [Status.HOLDS]),
        ("same_target", [Status.VIOLATED, Status.VIOLATED]),
    ],
)
def test_interpret_recorded_runs(model: str, expected: list[Status]) -> None:
    smv = fixture(f"{model}.smv")
    props = specs_of(smv)
    rs = interpret(
        recorded_run(model),
        props,
        backmap_of(smv),
        queries_of(props),
        backend="nusmv",
        assumption="commands-finish",
    )
    assert [r.status for r in rs] == expected
    assert [r.property for r in rs] == [p.query_id for p in props]
    for r in rs:
        assert (r.trace is not None) == (r.status is Status.VIOLATED)
        assert r.backend == "nusmv" and r.assumption == "commands-finish"


def test_grouped_parts_combine_and_refusals_are_unsupported() -> None:
    smv = fixture("same_target.smv")
    props = [
        Prop("both", "p0", "AG !(x12 & x22)", "CTLSPEC"),
        Prop("both", "p1", "!(x12 & x22)", "INVARSPEC"),
        Prop("edge", "p2", "", "CTLSPEC", refused="rising edges are not exported"),
    ]
    qs = [
        Query("both", parse_ctl("AG !(x12 & x22)"), ""),
        Query("edge", parse_ctl("EF x12"), ""),
        Query("absent", parse_ctl("EF x13"), ""),
    ]
    rs = interpret(
        recorded_run("same_target"), props, backmap_of(smv), qs, backend="nusmv", assumption="none"
    )
    assert [r.status for r in rs] == [Status.VIOLATED, Status.UNSUPPORTED, Status.UNSUPPORTED]
    assert "rising edges" in rs[1].message


def test_text_mismatch_is_a_tool_error_not_a_verdict() -> None:
    props = [
        Prop("q0", "p0", "AG !(x12 & x23)", "CTLSPEC"),
        Prop("q1", "p1", "!(x12 & x22)", "INVARSPEC"),
    ]
    out = parse_output(fixture("same_target.stdout"))
    m = match_verdicts(props, out)
    assert isinstance(m["p0"], str) and "expected specification" in m["p0"]
    rs = interpret(
        recorded_run("same_target"),
        props,
        {},
        queries_of(props),
        backend="nusmv",
        assumption="none",
    )
    assert rs[0].status is Status.TOOL_ERROR and rs[1].status is Status.VIOLATED
    # printed by NAME (prop_print_method=name): matched by name, in order
    named = fixture("same_target.stdout").replace("AG !(x12 & x22)  is", "'p0'  is")
    m = match_verdicts(props, parse_output(named))
    assert not isinstance(m["p0"], str) and not m["p0"].holds


def test_missing_verdicts_in_truncated_output_are_never_holds() -> None:
    text = fixture("handover.stdout")
    cut = text[: text.index("-- specification AG (x13 -> AF x15)")]
    smv = fixture("handover.smv")
    props = specs_of(smv)
    rs = interpret(
        recorded_run("handover", cut),
        props,
        backmap_of(smv),
        queries_of(props),
        backend="nusmv",
        assumption="none",
    )
    assert [r.status for r in rs[:4]] == [Status.HOLDS] * 4
    assert all(r.status is Status.TOOL_ERROR for r in rs[4:])
    assert "no verdict" in rs[4].message


def test_timeout_keeps_printed_verdicts_and_times_out_the_rest() -> None:
    text = fixture("handover.stdout")
    cut = text[: text.index("-- specification AG (AF cond)")]
    smv = fixture("handover.smv")
    props = specs_of(smv)
    rr = RunResult(("NuSMV", "m.smv"), None, cut, "", 10.0, timed_out=True)
    rs = interpret(
        rr, props, backmap_of(smv), queries_of(props), backend="nusmv", assumption="none"
    )
    assert [r.status for r in rs] == [Status.HOLDS] * 6 + [Status.VIOLATED] + [Status.TIMEOUT] * 2
    assert "may be cut short" in rs[6].message


def test_garbage_missing_and_nonzero_exit() -> None:
    props = [Prop("q0", "p0", "AG p", "CTLSPEC")]
    qs = queries_of(props)
    garbage = RunResult(("NuSMV", "m.smv"), 0, "Segmentation fault?\n\x00\x01 is true", "", 0.1)
    assert (
        interpret(garbage, props, {}, qs, backend="nusmv", assumption="none")[0].status
        is Status.TOOL_ERROR
    )
    missing = RunResult(("NuSMV", "m.smv"), None, missing=True)
    r = interpret(missing, props, {}, qs, backend="nusmv", assumption="none")[0]
    assert r.status is Status.TOOL_ERROR and "not found" in r.message
    crashed = RunResult(("NuSMV", "m.smv"), -11, fixture("handover.stdout"), "", 0.1)
    assert (
        interpret(crashed, props, {}, qs, backend="nusmv", assumption="none")[0].status
        is Status.TOOL_ERROR
    )
    oom = RunResult(("NuSMV", "m.smv"), 1, "", "Out of memory\n", 0.1)
    assert (
        interpret(oom, props, {}, qs, backend="nusmv", assumption="none")[0].status is Status.MEMOUT
    )


def test_command_line() -> None:
    assert command_line("/opt/NuSMV", "model.smv") == ["/opt/NuSMV", "-dynamic", "model.smv"]
    assert command_line("nuXmv", "m.smv", ["-coi"]) == ["nuXmv", "-dynamic", "-coi", "m.smv"]
    assert command_line("NuSMV", "m.smv", ["-coi"], ()) == ["NuSMV", "-coi", "m.smv"]


# ---------------------------------------------------------------- end to end, with a fake NuSMV

DATA = Path(__file__).resolve().parents[1] / "data" / "backends"


def fake_binary(tmp_path: Path, name: str = "NuSMV", script: str = "fake_nusmv.py") -> Path:
    """Return an executable ``name`` in ``tmp_path`` running a fake tool of tests/data/backends."""
    import sys

    exe = tmp_path / name
    exe.write_text(f'#!/bin/sh\nexec "{sys.executable}" "{DATA / script}" "$@"\n')
    exe.chmod(0o755)
    return exe


def handover_target():
    from grafcet2smv.check.base import Target
    from grafcet2smv.ctl.resolve import resolve
    from grafcet2smv.plan.load import load_plan
    from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

    pg = plan_to_grafcet(
        load_plan(Path(__file__).resolve().parents[2] / "examples/package_handover.json").plan
    )
    texts = {
        "mutex": "AG !(active(ugv_drop) & active(uav_grab))",
        "reach": "EF ended(ugv)",
        "live": "AG AF ended(uav)",
        "start": "AG !active(ugv_start)",
    }
    qs = [Query(k, resolve(parse_ctl(t), pg.grafcet, pg.trace), t) for k, t in texts.items()]
    return Target.of_plan(pg), qs


def test_fake_nusmv_all_true_agrees_with_embedded_on_true_properties(
    tmp_path: Path, monkeypatch
) -> None:
    from grafcet2smv.check.crosscheck import run_backends

    exe = fake_binary(tmp_path)
    target, qs = handover_target()
    qs = qs[:3]  # the three that hold
    monkeypatch.setenv("FAKE_NUSMV_MODE", "honest")
    cc = run_backends(
        target, qs, ["embedded", "nusmv"], "commands-finish", 30, {"nusmv": {"path": str(exe)}}
    )
    assert [r.status for r in cc.by_backend["nusmv"]] == [Status.HOLDS] * 3
    assert cc.disagreements == [] and [r.status for r in cc.results] == [Status.HOLDS] * 3


def test_fake_nusmv_counterexample_is_mapped_to_stable_states(tmp_path: Path, monkeypatch) -> None:
    from grafcet2smv.check.crosscheck import run_backends
    from grafcet2smv.check.explain import replay_problems
    from grafcet2smv.check.nusmv import NuSMVChecker

    exe = fake_binary(tmp_path)
    target, qs = handover_target()
    monkeypatch.setenv("FAKE_NUSMV_FALSE", "q_start")
    monkeypatch.setenv("FAKE_NUSMV_TRACE", str(DATA / "handover_start.trace"))
    rs = NuSMVChecker(path=str(exe), encoding="micro").check(
        target, qs, assumption="commands-finish", timeout=30
    )
    assert [r.status for r in rs] == [Status.HOLDS] * 3 + [Status.VIOLATED]
    t = rs[3].trace
    assert t is not None and t.kind == "counterexample" and t.loop_start is None
    # three NuSMV states, two of them stable: the initial one and after the first event
    assert [st.active for st in t.states] == [frozenset({"10", "20"}), frozenset({"11", "20"})]
    assert t.states[0].inputs == ()
    assert dict(t.states[1].inputs)["ugv_startFinished"] is False
    assert dict(t.states[1].values) == {"ugv_dropDone": False}
    assert replay_problems(t, target.grafcet) == []
    # and the embedded checker concludes the same
    cc = run_backends(
        target,
        qs,
        ["nusmv", "embedded"],
        "commands-finish",
        30,
        {"nusmv": {"path": str(exe), "encoding": "micro"}},
    )
    assert cc.disagreements == []


def test_fake_nusmv_lasso(tmp_path: Path, monkeypatch) -> None:
    from grafcet2smv.check.explain import replay_problems
    from grafcet2smv.check.nusmv import NuSMVChecker

    exe = fake_binary(tmp_path)
    target, qs = handover_target()
    monkeypatch.setenv("FAKE_NUSMV_FALSE", "q_live")
    monkeypatch.setenv("FAKE_NUSMV_TRACE", str(DATA / "handover_stuck.trace"))
    (r,) = NuSMVChecker(path=str(exe), encoding="micro").check(
        target, [qs[2]], assumption="none", timeout=30
    )
    assert r.status is Status.VIOLATED and r.assumption == "none"
    t = r.trace
    assert t is not None and t.loop_start == 2 and len(t.states) == 4
    assert all(st.active == frozenset({"11", "20"}) for st in t.states[1:])
    assert replay_problems(t, target.grafcet) == []


@pytest.mark.parametrize(
    ("mode", "status", "words"),
    [
        ("garbage", Status.TOOL_ERROR, "no verdict"),
        ("syntax", Status.TOOL_ERROR, "syntax error"),
        ("crash", Status.TOOL_ERROR, "exit code -11"),
        ("oom", Status.MEMOUT, "Out of memory"),
    ],
)
def test_fake_nusmv_failures_are_never_holds(
    tmp_path: Path, monkeypatch, mode: str, status: Status, words: str
) -> None:
    from grafcet2smv.check.nusmv import NuSMVChecker

    exe = fake_binary(tmp_path)
    target, qs = handover_target()
    monkeypatch.setenv("FAKE_NUSMV_MODE", mode)
    rs = NuSMVChecker(path=str(exe)).check(target, qs, assumption="none", timeout=30)
    assert [r.status for r in rs] == [status] * len(qs)
    assert words in rs[0].message


def test_fake_nusmv_hang_is_timeout(tmp_path: Path, monkeypatch) -> None:
    import time

    from grafcet2smv.check.nusmv import NuSMVChecker

    exe = fake_binary(tmp_path)
    target, qs = handover_target()
    monkeypatch.setenv("FAKE_NUSMV_MODE", "hang")
    t0 = time.monotonic()
    rs = NuSMVChecker(path=str(exe)).check(target, qs, assumption="none", timeout=1.0)
    assert time.monotonic() - t0 < 15
    assert [r.status for r in rs] == [Status.TIMEOUT] * len(qs)


def test_availability_and_discovery(tmp_path: Path, monkeypatch) -> None:
    from grafcet2smv.check.base import get_checker
    from grafcet2smv.check.nusmv import NuSMVChecker

    exe = fake_binary(tmp_path)
    av = NuSMVChecker(path=str(exe)).available()
    assert av.found and av.version == "NuSMV 2.5.4" and av.path == str(exe)
    wrong = NuSMVChecker("nuxmv", path=str(exe)).available()
    assert "this binary is NuSMV, not nuXmv" in wrong.message
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("GRAFCET2SMV_NUSMV", raising=False)
    assert get_checker("nusmv").available().path == str(exe)
    other = tmp_path / "elsewhere"
    other.mkdir()
    monkeypatch.setenv("PATH", str(other))
    assert not get_checker("nusmv").available().found
    monkeypatch.setenv("GRAFCET2SMV_NUSMV", str(exe))
    assert get_checker("nusmv").available().found
    missing = NuSMVChecker(path=str(tmp_path / "nope"))
    assert not missing.available().found
    target, qs = handover_target()
    rs = missing.check(target, qs, assumption="none", timeout=5)
    assert all(r.status is Status.TOOL_ERROR and "not found" in r.message for r in rs)


def test_trace_state_error_kinds_and_inputs() -> None:
    from grafcet2smv.check.external import trace_state

    bm = {
        "x_1": El("step", "1"),
        "x_2": El("step", "2"),
        "v_n": El("internal", "n"),
        "i_a": El("input", "a"),
        "aux_err": El("aux", "error kind"),
        "aux_error": El("flag", "error"),
        "aux_conflict": El("flag", "conflict"),
        "aux_unstable": El("flag", "unstable"),
        "o_y": El("output", "y"),
    }
    base = {"x_1": True, "x_2": False, "v_n": 2, "i_a": True, "o_y": True}
    st = trace_state({**base, "aux_err": 2, "aux_error": True, "aux_conflict": True}, {}, bm)
    assert st.error == "range" and st.active == frozenset({"1"}) and st.values == (("n", 2),)
    assert st.inputs == (("a", True),)
    st = trace_state({**base, "aux_err": 3, "aux_error": True, "aux_unstable": True}, {}, bm)
    assert st.error == "unstable"
    st = trace_state({**base, "aux_error": True, "aux_conflict": True}, {}, bm)  # no code printed
    assert st.error == "conflict"
    st = trace_state({**base, "aux_err": 0, "aux_error": False}, {}, bm, event=False)
    assert st.error is None and st.inputs == ()


def test_lasso_whose_loop_starts_in_a_transient_state() -> None:
    from grafcet2smv.check.nusmv import SmvState, SmvTrace

    bm = {"x_1": El("step", "1"), "x_2": El("step", "2"), "aux_stable": El("aux", "stable state")}

    def st(label: str, x1: bool, x2: bool, stable: bool, loop: bool = False) -> SmvState:
        return SmvState(label, {"x_1": x1, "x_2": x2, "aux_stable": stable}, {}, loop)

    raw = SmvTrace(
        "CTL Counterexample",
        "Counterexample",
        (
            st("1.1", True, False, True),
            st("1.2", True, False, False),
            st("1.3", False, True, True),
            st("1.4", False, True, False, loop=True),
            st("1.5", True, False, True),
            st("1.6", False, True, False),  # repeats 1.4
        ),
    )
    t = to_trace(raw, bm, "counterexample")
    assert t is not None
    assert [sorted(s.active) for s in t.states] == [["1"], ["2"], ["1"], ["1"]]
    assert t.loop_start == 2  # the stable state the looping evolution ends in
    # stable states cannot be told apart if NuSMV did not print aux_stable
    hidden = SmvTrace("", "", tuple(SmvState(s.label, {"x_1": True}) for s in raw.states))
    assert to_trace(hidden, bm, "counterexample") is None
