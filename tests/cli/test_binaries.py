"""--nusmv/--nuxmv/--its point the external backends at a binary, for check and verify alike."""

import os
import stat
import sys
from pathlib import Path

import pytest

from grafcet2smv.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
HANDOVER = str(ROOT / "examples" / "package_handover.json")


@pytest.fixture
def fake_nusmv(tmp_path, monkeypatch):
    for var in ("GRAFCET2SMV_NUSMV", "GRAFCET2SMV_NUXMV", "GRAFCET2SMV_ITS"):
        monkeypatch.delenv(var, raising=False)
    exe = tmp_path / "NuSMV"
    exe.write_text(f"#!{sys.executable}\n" + (ROOT / "tests" / "data" / "backends" / "fake_nusmv.py").read_text())
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    yield exe
    os.environ.pop("GRAFCET2SMV_NUSMV", None)  # use_binaries sets it for this process


def test_check_uses_the_given_binary(fake_nusmv, capsys):
    code = main(["check", HANDOVER, "--backend", "nusmv", "--nusmv", str(fake_nusmv), "--ctl", "EF ugv_dropDone"])
    out = capsys.readouterr().out
    assert code == 0 and out.startswith("HOLDS") and "nusmv" in out


def test_verify_uses_the_given_binary(fake_nusmv, capsys):
    code = main(
        ["verify", HANDOVER, "--no-cache", "--engine", "mc", "--backend", "nusmv", "--nusmv", str(fake_nusmv),
         "-p", "condition-reachable", "-f", "json"]
    )
    out = capsys.readouterr().out
    assert code == 0 and '"backend": "nusmv"' in out


def test_a_missing_binary_path_is_bad_input(tmp_path, capsys):
    assert main(["check", HANDOVER, "--nusmv", str(tmp_path / "nope"), "--ctl", "EF ugv_dropDone"]) == 2
    assert "--nusmv: no such file" in capsys.readouterr().err
