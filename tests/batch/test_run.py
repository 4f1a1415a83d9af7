import json
import os
import stat
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from grafcet2smv.batch.discover import discover
from grafcet2smv.batch.run import BatchOptions, verify_many
from grafcet2smv.check.verdict import Status
from grafcet2smv.verify import VerifyOptions, verify_plan
from grafcet2smv.verify.codec import decode_report, encode_report

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "batch"


def _plan(ids, x2=9.0):
    return {
        "vehicles": [{"id": "a", "type": "UGV"}, {"id": "b", "type": "UGV"}],
        "missions": [
            {
                "vehicle": "a",
                "commands": [
                    {"id": ids[0], "command": "start"},
                    {
                        "id": ids[1],
                        "command": "driveTo",
                        "params": {"pos_x": 1.0, "pos_y": 1.0, "vel": 1.0},
                    },
                    {"id": ids[2], "command": "stop"},
                ],
            },
            {
                "vehicle": "b",
                "commands": [
                    {"id": ids[3], "command": "start"},
                    {
                        "id": ids[4],
                        "command": "driveTo",
                        "params": {"pos_x": x2, "pos_y": 1.0, "vel": 1.0},
                    },
                    {"id": ids[5], "command": "stop"},
                ],
            },
        ],
    }


@pytest.fixture
def plans(tmp_path):
    d = tmp_path / "plans"
    d.mkdir()
    (d / "one.json").write_text(json.dumps(_plan(["a0", "a1", "a2", "b0", "b1", "b2"]), indent=1))
    (d / "clash.json").write_text(
        json.dumps(_plan(["a0", "a1", "a2", "b0", "b1", "b2"], x2=1.0), indent=1)
    )
    (d / "bad.json").write_text('{"vehicles": [}')
    return d


def test_codec_round_trips_real_reports():
    for name in ("package_handover.json", "plan-repo/plans/broken/mutual_wait.json"):
        for engine in ("auto", "mc"):
            r = verify_plan(ROOT / "examples" / name, VerifyOptions(engine=engine))
            assert decode_report(json.loads(json.dumps(encode_report(r)))) == r


def test_workers_verify_each_plan_and_isolate_bad_input(plans):
    res = verify_many(discover([str(plans)]), BatchOptions(jobs=2))
    by = {Path(r.path).name: r for r in res.reports}
    assert set(by) == {"one.json", "clash.json", "bad.json"}
    assert by["one.json"].exit_code == 0
    assert by["clash.json"].exit_code == 1  # two vehicles to one place at once
    assert res.bad_input == (str(plans / "bad.json"),)
    assert "malformed JSON" in by["bad.json"].outcomes[0].result.message
    assert res.exit_code == 2


def test_cache_skips_unchanged_plans_and_rechecks_changed_ones(plans, tmp_path):
    (plans / "bad.json").unlink()
    opts = BatchOptions(jobs=2, cache_dir=tmp_path / "cache")
    paths = discover([str(plans)])
    t0 = time.perf_counter()
    first = verify_many(paths, opts)
    t1 = time.perf_counter()
    second = verify_many(paths, opts)
    t2 = time.perf_counter()
    assert (first.checked, second.checked, second.cached) == (2, 0, 2)
    assert second.reports == first.reports
    assert (t2 - t1) < (t1 - t0) / 3
    (plans / "one.json").write_text(json.dumps(_plan(["a0", "a1", "a2", "b0", "b1", "b9"])))
    third = verify_many(paths, opts)
    assert (third.checked, third.cached) == (1, 1)
    # a different option is a different verification
    fourth = verify_many(paths, replace(opts, verify=VerifyOptions(assume="none")))
    assert fourth.cached == 0


def test_a_hanging_worker_is_killed_and_only_its_plan_times_out(tmp_path, monkeypatch):
    fake = tmp_path / "nusmv"
    fake.write_text(f"#!{sys.executable}\n" + (DATA / "fake_nusmv_marker.py").read_text())
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("GRAFCET2SMV_NUSMV", str(fake))
    pids = tmp_path / "pids"
    monkeypatch.setenv("FAKE_NUSMV_PIDS", str(pids))
    d = tmp_path / "plans"
    d.mkdir()
    (d / "calm.json").write_text(json.dumps(_plan(["a0", "a1", "a2", "b0", "b1", "b2"])))
    (d / "stuck.json").write_text(json.dumps(_plan(["a0", "HANG_HERE", "a2", "b0", "b1", "b2"])))
    start = time.perf_counter()
    res = verify_many(
        discover([str(d)]),
        BatchOptions(jobs=2, timeout=8.0, verify=VerifyOptions(backend="nusmv", engine="mc")),
    )
    assert time.perf_counter() - start < 60
    by = {Path(r.path).name: r for r in res.reports}
    assert [o.status for o in by["stuck.json"].outcomes] == [Status.TIMEOUT]
    assert "killed" in by["stuck.json"].outcomes[0].result.message
    assert Status.TIMEOUT not in {o.status for o in by["calm.json"].outcomes}
    assert res.exit_code == 3
    # the worker's model checker (its own session) and its child went down with the worker
    hung = [int(p) for p in pids.read_text().split()]
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in hung) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(_alive(p) for p in hung)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"
