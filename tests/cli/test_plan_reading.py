"""Reading a plan file: only regular files, a bounded read, a validated size limit (issue 10).

``/dev/zero`` used to end in MemoryError and a FIFO with no writer hung; a bad
``GRAFCET2SMV_MAX_PLAN_BYTES`` was silently replaced by the default.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from grafcet2smv.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
HANDOVER = ROOT / "examples" / "package_handover.json"


def _one_error(capsys, *args: str) -> str:
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 2, out + err
    assert "Traceback" not in err and out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("command", [["summary"], ["verify", "--no-cache"], ["verify"]])
def test_a_device_is_refused_not_read(capsys, tmp_path, monkeypatch, device, command):
    if not Path(device).exists():
        pytest.skip(f"{device} does not exist on this system")
    monkeypatch.chdir(tmp_path)  # verify's cache folder
    line = _one_error(capsys, *command, device)
    assert (
        line
        == f"error: {device}: is a character device, not a regular file; plans are read from files"
    )


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
@pytest.mark.parametrize("command", [["summary"], ["verify"]])
def test_a_fifo_without_writer_is_refused_at_once(tmp_path, command):
    fifo = tmp_path / "plan.json"
    os.mkfifo(fifo)
    # a subprocess with a timeout: a regression would hang, not fail
    run = subprocess.run(
        [sys.executable, "-m", "grafcet2smv", *command, str(fifo)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
    )
    assert run.returncode == 2, run.stderr
    assert run.stderr.splitlines() == [
        f"error: {fifo}: is a FIFO (named pipe), not a regular file; plans are read from files"
    ]


@pytest.mark.parametrize("value", ["abc", "-5", "0", "1e6", " 100", ""])
@pytest.mark.parametrize("command", [["summary"], ["verify", "--no-cache"]])
def test_a_bad_size_limit_is_an_error_naming_the_variable(capsys, monkeypatch, value, command):
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", value)
    line = _one_error(capsys, *command, str(HANDOVER))
    assert (
        line
        == f"error: GRAFCET2SMV_MAX_PLAN_BYTES must be a whole number of bytes > 0, not {value!r}"
    )


def test_the_read_is_bounded_whatever_the_file_claims(capsys, tmp_path, monkeypatch):
    """A file whose size the system under-reports (/proc, a growing file) is still cut at the limit."""
    plan = tmp_path / "plan.json"
    plan.write_text(HANDOVER.read_text(encoding="utf-8"), encoding="utf-8")
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", "1000")
    real_fstat = os.fstat

    def under_reported(fd: int) -> os.stat_result:
        st = list(real_fstat(fd))
        st[6] = 0  # st_size
        return os.stat_result(st)

    monkeypatch.setattr(os, "fstat", under_reported)
    line = _one_error(capsys, "summary", str(plan))
    assert line == (
        f"error: {plan}: plan is more than 1000 bytes, above the 1000 bytes limit"
        " (set GRAFCET2SMV_MAX_PLAN_BYTES to raise it)"
    )
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", str(plan.stat().st_size))
    assert main(["summary", str(plan)]) == 0
