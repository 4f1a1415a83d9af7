"""verify: the paper's plan holds; a mutual wait and a shared place are violated; exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grafcet2smv.check.verdict import Result, Status
from grafcet2smv.cli.main import main
from grafcet2smv.verify import VerifyOptions, verify_plan

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "verify"
HANDOVER = ROOT / "examples" / "package_handover.json"


def test_handover_holds_with_the_paper_properties() -> None:
    rep = verify_plan(HANDOVER)
    got = {o.id: o for o in rep.outcomes}
    assert rep.exit_code == 0 and all(o.status == Status.HOLDS for o in rep.outcomes)
    mutex = got["no-shared-place[ugv_to_handover,uav_to_handover]"]
    assert mutex.formula == "AG !(active(ugv_to_handover) & active(uav_to_handover))"
    assert got["condition-reachable[ugv_drop]"].formula == "EF var(ugv_dropDone)"
    assert {
        "mission-begins[ugv]",
        "mission-ends[uav]",
        "grab-then-drop[uav_grab]",
        "no-circular-wait",
        "missions-can-end",
        "missions-end",
        "grab-drop-response[ugv_grab,ugv_drop]",
    } <= set(got)
    assert rep.warnings == ()


@pytest.mark.parametrize("engine", ["mc", "both"])
def test_model_checking_route_agrees_on_the_handover(engine: str) -> None:
    rep = verify_plan(HANDOVER, VerifyOptions(engine=engine))
    ctl = [o for o in rep.outcomes if o.kind == "ctl"]
    assert ctl and all(o.engine == engine for o in ctl)
    assert all(o.status == Status.HOLDS and "embedded" in o.result.backend for o in ctl)


def test_mutual_wait_names_the_cycle() -> None:
    rep = verify_plan(DATA / "mutual_wait.json")
    assert rep.exit_code == 1
    cyc = next(o for o in rep.outcomes if o.id == "no-circular-wait")
    assert cyc.status == Status.VIOLATED
    assert (
        "uav_takeoff waits for ugv_go" in cyc.result.message
        and "ugv_go waits for uav_land" in cyc.result.message
    )
    assert rep.findings[0].kind == "deadlock" and set(rep.findings[0].commands) == {
        "uav_takeoff",
        "ugv_go",
        "uav_land",
    }


def test_same_place_unguarded_has_a_trace_in_plan_words() -> None:
    for engine in ("auto", "mc"):
        rep = verify_plan(DATA / "same_place.json", VerifyOptions(engine=engine))
        bad = next(o for o in rep.outcomes if o.id == "no-shared-place[ugv_to_pad,uav_to_pad]")
        assert bad.status == Status.VIOLATED and bad.result.trace is not None
        last = bad.result.trace.states[-1].active
        assert {"12", "22"} <= set(last)  # ugv_to_pad and uav_to_pad steps
        assert any("ugv: ugv_to_pad" in line for line in bad.explanation)
        assert not any("does not replay" in line for o in rep.outcomes for line in o.explanation)


def test_listing_plan_and_odd_ids() -> None:
    assert verify_plan(DATA / "handover.txt").exit_code == 0
    rep = verify_plan(DATA / "odd_ids.json")
    # 'hover' is a command of unknown kind before any motion of its UAV: it has no known
    # place, so its place check is skipped (listed, never counted as holding)
    assert rep.exit_code == 3
    assert [(o.id, o.status.value) for o in rep.outcomes if o.status.value != "HOLDS"] == [
        ("no-shared-place[hover]", "SKIPPED")
    ]
    assert any("unknown command 'survey'" in w and ":12:" in w for w in rep.warnings)
    assert "no-shared-place[go (fast),there]" in {o.id for o in rep.outcomes}


def test_property_selection() -> None:
    rep = verify_plan(HANDOVER, VerifyOptions(properties=("no-shared-place", "mission-ends[uav]")))
    # the paper's handover-position pairs: driving/flying there, and dropping/grabbing there
    assert [o.id for o in rep.outcomes] == [
        "mission-ends[uav]",
        "no-shared-place[ugv_to_handover,uav_to_handover]",
        "no-shared-place[ugv_to_handover,uav_grab]",
        "no-shared-place[ugv_drop,uav_to_handover]",
        "no-shared-place[ugv_drop,uav_grab]",
    ]
    rep = verify_plan(
        HANDOVER, VerifyOptions(properties=("dwyer.begin-precedes-motion",), engine="auto")
    )
    assert rep.outcomes and all(o.engine == "mc" and o.status == Status.HOLDS for o in rep.outcomes)


def test_static_engine_refuses_what_it_cannot_decide() -> None:
    rep = verify_plan(
        HANDOVER, VerifyOptions(properties=("dwyer.begin-precedes-motion",), engine="static")
    )
    assert rep.outcomes and all(o.status == Status.UNSUPPORTED for o in rep.outcomes)
    assert rep.exit_code == 3
    for o in rep.outcomes:  # each says why, names the formula it did not decide
        assert o.engine == "static" and o.result.backend == "static"
        assert o.result.message == (
            "the static analysis does not decide this formula exactly; use --engine mc"
        )
        assert o.result.formula == o.formula != ""
        assert o.result.property == o.id and o.result.assumption == "none"  # the pattern's


class Liar:
    """A backend that answers the opposite of the truth (to test the cross-check)."""

    name = "liar"

    def check(self, target, queries, *, assumption="commands-finish", timeout=None):
        return [Result(q.id, q.text, Status.VIOLATED, "liar", assumption) for q in queries]


class Crasher:
    name = "crasher"

    def check(self, target, queries, *, assumption="commands-finish", timeout=None):
        raise RuntimeError("segfault in the BDD package")


def test_cross_check_disagreement_is_a_tool_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("grafcet2smv.verify.run.get_checker", lambda name: Liar())
    rep = verify_plan(
        HANDOVER,
        VerifyOptions(cross_check=True, properties=("no-shared-place[ugv_to_handover,uav_to_handover]",)),
    )
    (o,) = rep.outcomes
    assert o.status == Status.TOOL_ERROR and "disagree" in o.result.message
    assert rep.exit_code == 3


def test_crashing_backend_is_never_holds(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("grafcet2smv.verify.run.get_checker", lambda name: Crasher())
    rep = verify_plan(HANDOVER, VerifyOptions(engine="mc", properties=("missions-end",)))
    assert [o.status for o in rep.outcomes] == [Status.TOOL_ERROR]
    assert "segfault" in rep.outcomes[0].result.message


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", str(HANDOVER)]) == 0
    out = capsys.readouterr().out
    assert (
        "HOLDS  ugv_to_handover (ugv) and uav_to_handover (uav)"
        " are never at or under way to the same place at once" in out
    )
    assert main(["verify", str(DATA / "mutual_wait.json")]) == 1
    assert "circular wait" in capsys.readouterr().out
    assert main(["verify", str(DATA / "same_place.json")]) == 1
    assert main(["verify", str(tmp_path / "nope.json")]) == 2
    assert main(["verify", str(HANDOVER), "--engine", "warp"]) == 2
    assert main(["verify", str(HANDOVER), "--property", "no-shared-plac"]) == 2
    assert "did you mean 'no-shared-place'" in capsys.readouterr().err
    assert (
        main(
            [
                "verify",
                str(HANDOVER),
                "--engine",
                "static",
                "--property",
                "dwyer.begin-precedes-motion",
            ]
        )
        == 3
    )


def test_cli_formats_and_output_file(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    assert main(["verify", str(DATA / "same_place.json"), "--format", "json", "-o", str(out)]) == 1
    assert json.loads(out.read_text())["exit_code"] == 1
    sarif = tmp_path / "r.sarif"
    assert (
        main(
            [
                "verify",
                str(HANDOVER),
                str(DATA / "same_place.json"),
                "-f",
                "sarif",
                "-o",
                str(sarif),
            ]
        )
        == 1
    )
    assert len(json.loads(sarif.read_text())["runs"][0]["results"]) >= 1
    assert main(["verify", str(HANDOVER), "-f", "junit", "-o", str(tmp_path / "j.xml")]) == 0
    assert (tmp_path / "j.xml").read_text().startswith("<?xml")


def test_jobs_run_the_model_checker_in_processes() -> None:
    one = verify_plan(DATA / "same_place.json", VerifyOptions(engine="mc"))
    two = verify_plan(DATA / "same_place.json", VerifyOptions(engine="mc", jobs=2))
    assert [(o.id, o.status) for o in one.outcomes] == [(o.id, o.status) for o in two.outcomes]


def test_properties_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["properties", "list"]) == 0
    assert "no-shared-place" in capsys.readouterr().out
    assert main(["properties", "show", "missions-end"]) == 0
    assert "AF {{ vehicles | map('ended') | conj }}" in capsys.readouterr().out
    assert main(["properties", "show", "nope"]) == 2
    assert main(["properties", "lint"]) == 0
    assert main(["properties", "test", "--pattern", "no-shared-place"]) == 0
    assert "PASS  no-shared-place: unguarded" in capsys.readouterr().out
    (tmp_path / "bad.yaml").write_text("id: Bad Id\n", encoding="utf-8")
    assert main(["properties", "lint", str(tmp_path)]) == 2
    assert f"{tmp_path / 'bad.yaml'}:1:" in capsys.readouterr().out


def test_verify_takes_a_loaded_input_and_analyses_bare_grafcets() -> None:
    from grafcet2smv.cli.common import load_input

    assert verify_plan(load_input(HANDOVER)).exit_code == 0
    press = ROOT / "examples" / "press_cell.grafcet.json"
    report = verify_plan(load_input(press))
    assert report.outcomes and all(o.rule != "plan-verification" for o in report.outcomes)
    assert {o.rule for o in report.outcomes} >= {"step-reachable", "transition-can-fire", "stable"}
    assert main(["verify", str(press), "--no-cache"]) == report.exit_code
