"""``grafcet2smv backends``: every registered backend, found or not (fake tools on PATH)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from grafcet2smv.check.base import REGISTRY
from grafcet2smv.cli.main import main

DATA = Path(__file__).resolve().parents[1] / "data" / "backends"


def _tool(folder: Path, name: str, script: str, *args: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    exe = folder / name
    exe.write_text(f'#!/bin/sh\nexec "{sys.executable}" "{DATA / script}" {" ".join(args)} "$@"\n')
    exe.chmod(0o755)
    return exe


@pytest.fixture()
def no_tools(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for var in ("GRAFCET2SMV_NUSMV", "GRAFCET2SMV_NUXMV", "GRAFCET2SMV_ITS"):
        monkeypatch.delenv(var, raising=False)
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))
    return tmp_path


def test_lists_every_backend_found_or_not(
    no_tools: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["backends", "--format", "json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert list(rows) == list(REGISTRY)
    assert rows["embedded"]["found"] is True and "fairness" in rows["embedded"]["capabilities"]
    for name in ("nusmv", "nuxmv", "its"):
        assert rows[name]["found"] is False and "not found" in rows[name]["message"]
    assert "fairness" in rows["nusmv"]["capabilities"]
    assert "fairness" not in rows["its"]["capabilities"]


def test_binaries_from_options(no_tools: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nusmv = _tool(no_tools / "nusmv", "NuSMV", "fake_nusmv.py")
    its = no_tools / "its"
    _tool(its, "its-reach", "fake_its.py", "its-reach")
    _tool(its, "its-ctl", "fake_its.py", "its-ctl")
    assert main(["backends", "--format", "json", "--nusmv", str(nusmv), "--its", str(its)]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["nusmv"]["found"] and rows["nusmv"]["version"] == "NuSMV 2.5.4"
    assert rows["nusmv"]["path"] == str(nusmv)
    assert rows["its"]["found"] and rows["its"]["version"] == "libits 1.0-fake"
    assert rows["nuxmv"]["found"] is False


def test_text_table_and_environment(
    no_tools: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    nusmv = _tool(no_tools / "bin", "NuSMV", "fake_nusmv.py")
    monkeypatch.setenv("GRAFCET2SMV_NUSMV", str(nusmv))
    assert main(["backends"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["backend", "found", "version", "path", "capabilities"]
    nusmv_line = next(ln for ln in lines if ln.startswith("nusmv "))
    assert nusmv_line.split()[1] == "yes" and str(nusmv) in nusmv_line
    its_line = lines.index(next(ln for ln in lines if ln.startswith("its ")))
    assert "not found" in lines[its_line + 1]


def test_bad_format_is_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["backends", "--format", "xml"]) == 2
    assert "--format must be text or json" in capsys.readouterr().err
