"""A real `grafcet2smv verify` batch killed as CI and users kill it: SIGTERM (a cancelled CI
job), SIGINT (Ctrl-C) and SIGKILL. No worker, model checker or child of one may outlive it,
the stop is prompt, and after SIGINT/SIGTERM what finished is in the cache."""

import json
import os
import signal
import stat
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from tests.batch.test_run import _plan

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "batch"
MARKER = "G2S_SIGNAL_TEST_MARKER"

pytestmark = pytest.mark.skipif(not Path("/proc/self/environ").exists(), reason="needs /proc")


def _descendants(marker: str) -> list[int]:
    """Return the live (non-zombie) processes whose environment holds the marker: everything
    the batch started, whoever its parent is now."""
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            env = (d / "environ").read_bytes().split(b"\0")
            state = (d / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if f"{MARKER}={marker}".encode() in env and state not in ("Z", "X"):
            found.append(int(d.name))
    return found


def _hung_checkers(marker: str) -> int:
    """Return how many hanging fake model checkers (or their children) are running."""
    n = 0
    for pid in _descendants(marker):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        if b"sleep(300)" in cmd or b"nusmv" in cmd:
            n += 1
    return n


def _wait(cond, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(0.1)
    return cond()


@pytest.fixture
def batch(tmp_path):
    fake = tmp_path / "nusmv"
    fake.write_text(f"#!{sys.executable}\n" + (DATA / "fake_nusmv_marker.py").read_text())
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    plans = tmp_path / "plans"
    plans.mkdir()
    for name in ("quick1", "quick2"):
        (plans / f"{name}.json").write_text(json.dumps(_plan([f"{name}_{i}" for i in range(6)])))
    for name in ("slow1", "slow2"):  # the fake checker hangs (with a child) on these
        ids = [f"{name}_{i}" for i in range(6)]
        ids[1] = "HANG_HERE"
        (plans / f"{name}.json").write_text(json.dumps(_plan(ids)))
    marker = uuid.uuid4().hex
    env = {
        **os.environ,
        "GRAFCET2SMV_NUSMV": str(fake),
        "FAKE_NUSMV_SCRIPT": str(ROOT / "tests" / "data" / "backends" / "fake_nusmv.py"),
        MARKER: marker,
        "PYTHONPATH": str(ROOT),
    }
    yield tmp_path, env, marker
    for pid in _descendants(marker):  # never leave a failed test's processes behind
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def _start(cwd: Path, env: dict[str, str]) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "grafcet2smv", "verify", "plans/"]
        + ["--backend", "nusmv", "--engine", "mc", "--jobs", "4", "--cache", "cache"]
        + ["-f", "json", "-o", "report.json"],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _entries(cwd: Path) -> list[Path]:
    return sorted((cwd / "cache").rglob("*.json")) if (cwd / "cache").is_dir() else []


def _running(cwd: Path, env: dict[str, str], marker: str) -> subprocess.Popen[str]:
    """Start the batch; return once the quick plans are cached and the slow ones hang."""
    proc = _start(cwd, env)
    ok = _wait(lambda: len(_entries(cwd)) == 2 and _hung_checkers(marker) >= 4, 60)
    if not ok:
        proc.kill()
        out, err = proc.communicate()
        pytest.fail(f"the batch did not get going: {err}")
    return proc


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupt_stops_at_once_kills_every_worker_and_keeps_what_finished(batch, sig):
    cwd, env, marker = batch
    proc = _running(cwd, env, marker)
    t0 = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    stopped = time.monotonic() - t0
    assert stopped < 5, stopped  # not waiting for the hanging workers
    assert proc.returncode == 128 + sig
    assert f"interrupted by {sig.name}: 2 of 4 plans finished, 2 kept in the cache" in err
    assert "Traceback" not in err
    assert not (cwd / "report.json").exists()  # no partial report that could read as a verdict
    assert _wait(lambda: not _descendants(marker), 5), _descendants(marker)
    # the finished plans come from the cache: a checker that now crashes is not even started
    res = subprocess.run(
        [sys.executable, "-m", "grafcet2smv", "verify", "plans/quick1.json", "plans/quick2.json"]
        + ["--backend", "nusmv", "--engine", "mc", "--cache", "cache", "-f", "json"],
        cwd=cwd,
        env={**env, "FAKE_NUSMV_MODE": "crash"},
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stderr
    statuses = {p["status"] for r in json.loads(res.stdout)["plans"] for p in r["properties"]}
    assert statuses == {"HOLDS"}


def test_sigkill_of_the_batch_takes_its_workers_and_their_checkers_down(batch):
    cwd, env, marker = batch
    proc = _running(cwd, env, marker)
    proc.kill()
    proc.communicate(timeout=10)
    # the workers see their parent die (parent-death signal, parent watch) and kill their checker
    assert _wait(lambda: not _descendants(marker), 8), _descendants(marker)
