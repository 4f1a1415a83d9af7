"""The one subprocess runner, exercised with real small processes."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from grafcet2smv.check.runner import locate, run

PY = sys.executable


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still answers kill(0); look at its state
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def test_output_exit_code_and_time() -> None:
    r = run(
        [PY, "-c", "import sys; print('out'); print('err', file=sys.stderr); sys.exit(3)"],
        timeout=20,
    )
    assert r.returncode == 3
    assert r.stdout == "out\n" and r.stderr == "err\n"
    assert not r.ok and not r.timed_out and not r.missing and not r.error
    assert r.time_s > 0
    text = r.describe()
    assert "exit code: 3" in text and "out" in text and "err" in text and "command:" in text


def test_zero_exit_is_ok_and_stdin_is_passed() -> None:
    r = run([PY, "-c", "import sys; print(sys.stdin.read().upper())"], timeout=20, stdin="abc")
    assert r.ok and r.stdout.strip() == "ABC"


def test_no_shell_arguments_are_literal() -> None:
    r = run([PY, "-c", "import sys; print(sys.argv[1])", "$(echo hi); rm -rf /"], timeout=20)
    assert r.stdout.strip() == "$(echo hi); rm -rf /"


def test_missing_binary_is_a_result() -> None:
    r = run(["/nonexistent/grafcet2smv-no-such-tool", "-x"], timeout=5)
    assert r.missing and r.returncode is None and not r.ok
    assert "not found" in r.describe()


def test_not_executable_is_a_result(tmp_path: Path) -> None:
    f = tmp_path / "tool"
    f.write_text("#!/bin/sh\necho hi\n")
    f.chmod(0o644)
    r = run([str(f)], timeout=5)
    assert r.error and not r.missing and r.returncode is None


def test_bad_working_directory_is_a_result(tmp_path: Path) -> None:
    r = run([PY, "-c", "pass"], timeout=5, cwd=tmp_path / "nope")
    assert r.error.startswith("no such working directory") and not r.missing


def test_timeout_kills_the_whole_process_group(tmp_path: Path) -> None:
    pidfile = tmp_path / "child.pid"
    script = (
        "import subprocess, sys, time\n"
        f"c = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
        f"open({str(pidfile)!r}, 'w').write(str(c.pid))\n"
        "print('started', flush=True)\n"
        "time.sleep(60)\n"
    )
    t0 = time.monotonic()
    r = run([PY, "-c", script], timeout=1.0)
    assert time.monotonic() - t0 < 15
    assert r.timed_out and r.returncode is None and not r.ok
    assert "started" in r.stdout  # output before the kill is kept
    child = int(pidfile.read_text())
    deadline = time.monotonic() + 5
    while _alive(child) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(child), "the grandchild survived the timeout"
    assert "timed out" in r.describe()


def test_sigterm_ignored_then_sigkill() -> None:
    script = (
        "import signal, time\n"
        "signal.signal(signal.SIGTERM, signal.SIG_IGN)\n"
        "print('ready', flush=True)\n"
        "time.sleep(60)\n"
    )
    t0 = time.monotonic()
    r = run([PY, "-c", script], timeout=1.0)
    assert r.timed_out and time.monotonic() - t0 < 15


def test_large_output_is_bounded() -> None:
    r = run(
        [PY, "-c", "import sys; sys.stdout.write('x' * 3_000_000)"], timeout=30, max_output=100_000
    )
    assert r.returncode == 0 and r.truncated
    assert len(r.stdout) == 100_000
    r2 = run([PY, "-c", "import sys; sys.stdout.write('y' * 3_000_000)"], timeout=30)
    assert len(r2.stdout) == 3_000_000 and not r2.truncated


def test_env_is_added_to_the_environment() -> None:
    r = run(
        [PY, "-c", "import os; print(os.environ['G2S_TEST'], 'PATH' in os.environ)"],
        timeout=10,
        env={"G2S_TEST": "v"},
    )
    assert r.stdout.split() == ["v", "True"]


def test_locate_explicit_env_and_path(tmp_path: Path) -> None:
    tool = tmp_path / "bin" / "mytool"
    tool.parent.mkdir()
    tool.write_text("#!/bin/sh\n")
    tool.chmod(0o755)
    env = {"PATH": str(tool.parent), "MYTOOL": str(tool)}
    assert locate(["mytool"], environ={"PATH": str(tool.parent)}) == str(tool)
    assert locate(["mytool"], env_var="MYTOOL", environ=env) == str(tool)
    assert locate(["mytool"], explicit=tool.parent, environ={"PATH": ""}) == str(tool)
    # an explicit file is returned as given, for run() to report
    assert locate(["mytool"], explicit=tmp_path / "other", environ=env) == str(tmp_path / "other")
    # an explicit folder without the tool: not found, PATH is not consulted
    assert locate(["mytool"], explicit=tmp_path, environ=env) is None
    assert locate(["mytool"], environ={"PATH": str(tmp_path)}) is None
