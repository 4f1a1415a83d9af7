"""Tests of ``grafcet2smv rules check`` and ``rules crosscheck``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grafcet2smv.cli.main import main
from tests.sim.helpers import run


def test_rules_check_prints_rules_and_join_order(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rules", "check"]) == 0
    out = capsys.readouterr().out
    assert "4 rule(s)" in out and "R1 (line 20):" in out
    assert (
        "join order: UGV, hasImpendingPosition, Velocity, swrlb:multiply, RestrictedArea, iswithin"
        in out
    )


def test_rules_check_bad_file_is_one_located_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.swrl"
    bad.write_text("class UGV\nUGV(?v) -> Speed(?v, 1.0)\n")
    assert main(["rules", "check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert (
        err.strip()
        == f"error: {bad}:2:12: rule rule@2: unknown predicate Speed (declare it in the header)"
    )


def test_crosscheck_on_recorded_ticks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ticks = [t for t in run(guards=False, record=True).ticks if t["conclusions"]][:1]
    path = tmp_path / "ticks.jsonl"
    path.write_text("".join(json.dumps(t) + "\n" for t in ticks))
    assert main(["rules", "crosscheck", str(path)]) == 0
    out = capsys.readouterr().out
    assert "agree: 2 conclusion(s)" in out and out.strip().endswith("1/1 ticks agree with Pellet")


def test_crosscheck_bad_ticks_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "ticks.jsonl"
    path.write_text('{"time": 0, "facts": {}}\n{oops\n')
    assert main(["rules", "crosscheck", str(path)]) == 2
    assert ":2:2: malformed JSON" in capsys.readouterr().err


def test_crosscheck_reports_a_disagreement(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from grafcet2smv.runtime import owl

    real = owl.engine_conclusions
    monkeypatch.setattr(
        owl, "engine_conclusions", lambda rs, kb: real(rs, kb) | {("Fault", "ugv", "invented")}
    )
    tick = next(t for t in run(guards=False, record=True).ticks if not t["conclusions"])
    path = tmp_path / "ticks.jsonl"
    path.write_text(json.dumps(tick) + "\n")
    assert main(["rules", "crosscheck", str(path)]) == 1
    out = capsys.readouterr().out
    assert "DISAGREE" in out and "engine only: [('Fault', 'ugv', 'invented')]" in out
    assert out.strip().endswith("0/1 ticks agree with Pellet")


def test_crosscheck_needs_ticks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "ticks.jsonl"
    path.write_text("\n")
    assert main(["rules", "crosscheck", str(path)]) == 2
    assert "no ticks to cross-check" in capsys.readouterr().err


def test_tick_selection_keeps_the_busy_ticks() -> None:
    from grafcet2smv.cli.cmd_rules import _select

    ticks = [{"time": float(i), "conclusions": [["R1"]] if i in (3, 7) else []} for i in range(10)]
    chosen = [t["time"] for t in _select(ticks, 4)]
    assert len(chosen) == 4 and {3.0, 7.0} <= set(chosen) and chosen == sorted(chosen)
