"""Tests of ``grafcet2smv check``: verdict lines, traces, JSON, exit codes, bad input."""

from __future__ import annotations

import json

import pytest

from grafcet2smv.cli.main import main

HANDOVER = "examples/package_handover.json"
MUTUAL = "tests/data/check/mutual_wait.json"
MINI = "tests/data/check/mini_handover.json"


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["check", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_handover_safety_and_takeoff_condition_hold(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys,
        HANDOVER,
        "--ctl",
        "AG !(active(ugv_to_handover) & active(uav_to_handover))",
        "--ctl",
        "EF ugv_dropDone",
    )
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("HOLDS") and "AG !(active(ugv_to_handover)" in lines[0]
    assert "assuming commands-finish" in lines[0] and "30 states" in lines[0]
    assert any(x.startswith("HOLDS") and "EF ugv_dropDone" in x for x in lines)
    assert "witness" in out and "set ugv_dropDone (ugv_drop done)" in out


def test_mutual_wait_is_violated_with_a_readable_trace(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, MUTUAL, "--ctl", "AG EF (ended(ugv) & ended(uav))", "--ctl", "AF done(u0)"
    )
    assert code == 1
    assert out.count("VIOLATED") == 2
    assert "next u1 waits for a1" in out and "next a1 waits for u1" in out
    assert "loop" in out


def test_json_format(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, MINI, "--ctl", "AF ended(ugv)", "--assume", "none", "--format", "json"
    )
    assert code == 1
    data = json.loads(out)
    assert data["plan"] == MINI and data["backend"] == "embedded"
    (r,) = data["results"]
    assert (
        r["verdict"] == "VIOLATED" and r["assumption"] == "none" and r["formula"] == "AF ended(ugv)"
    )
    assert isinstance(r["time_s"], float)
    tr = r["trace"]
    assert tr["kind"] == "counterexample" and tr["loop_start"] is not None
    assert len(tr["events"]) == len(tr["states"])
    assert tr["events"][0]["status"] == [
        "ugv: initial",
        "uav: initial (next a_takeoff waits for u_drop)",
    ]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--ctl", "AG (active(u_move) &"], "--ctl #1: unexpected end of formula at column"),
        (["--ctl", "AG active(u_mov)"], "did you mean 'u_move'"),
        (["--ctl", "EF u_moveFinished"], "is an input"),
        (["--ctl", "TRUE", "--backend", "spin"], "unknown backend 'spin'"),
        (["--ctl", "TRUE", "--assume", "always"], "--assume must be one of"),
        (["--ctl", "TRUE", "--format", "xml"], "--format must be text or json"),
        (["--ctl", "TRUE", "--timeout", "0"], "--timeout must be a positive"),
        ([], "Missing option '--ctl'"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    code, out, err = run(capsys, MINI, *args)
    assert code == 2
    assert message in err and "Traceback" not in err
    assert out == ""


def test_missing_file_is_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "tests/data/check/nope.json", "--ctl", "TRUE")
    assert code == 2 and "Traceback" not in err


def test_inconclusive_exits_3(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, HANDOVER, "--ctl", "AG !error", "--timeout", "0.000000001")
    assert code == 3
    assert out.startswith("TIMEOUT") and "timeout" in out


def test_explicit_backend_on_the_handover(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, HANDOVER, "--ctl", "AG !error", "--backend", "explicit")
    assert code == 0
    assert out.startswith("HOLDS") and "[explicit," in out and "30 states" in out


def test_bare_grafcet_defaults_to_no_assumption(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "tests/data/check/counter.grafcet.json", "--ctl", "AG !conflict")
    assert code == 1
    assert "assuming none" in out and "ERROR (range)" in out


def test_cross_check_with_the_reference(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(
        capsys, MINI, "--ctl", "AF (ended(ugv) & ended(uav))", "--cross-check", "explicit"
    )
    assert code == 0, err
    assert out.startswith("HOLDS") and "disagreement" not in err


def test_cross_check_disagreement_is_an_error(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import grafcet2smv.check.crosscheck as cc
    from grafcet2smv.check.base import get_checker

    def fake(target, queries, backends, assumption, timeout):  # type: ignore[no-untyped-def]
        rs = get_checker(backends[0]).check(target, queries, assumption=assumption)
        return rs, ["disagreement: q: embedded says HOLDS, other says VIOLATED", "missing: its: x"]

    monkeypatch.setattr(cc, "cross_check", fake)
    code, out, err = run(capsys, MINI, "--ctl", "AG !error", "--cross-check", "its")
    assert code == 3
    assert out.startswith("HOLDS")
    assert "error: disagreement: q: embedded says HOLDS" in err and "warning: missing: its" in err


def test_help_does_not_import_the_bdd_package() -> None:
    import subprocess
    import sys

    code = "import sys, grafcet2smv.cli.main; print('dd' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
