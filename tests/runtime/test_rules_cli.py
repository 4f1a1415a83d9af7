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
