import sys
import time
from pathlib import Path

from grafcet2smv.batch.pool import default_jobs, run_workers


def test_one_hanging_worker_times_out_alone(tmp_path):
    plans = [tmp_path / n for n in ("ok1", "hang", "crash", "ok2")]

    def argv(plan: Path) -> list[str]:
        body = {
            "hang": "import time; time.sleep(60)",
            "crash": "import os; os.abort()",
        }.get(plan.name, f"print('verified {plan.name}')")
        return [sys.executable, "-c", body]

    start = time.monotonic()
    out = dict(run_workers(plans, argv, jobs=2, timeout=3.0))
    assert time.monotonic() - start < 30
    assert out[plans[0]].ok and "verified ok1" in out[plans[0]].stdout
    assert out[plans[3]].ok and "verified ok2" in out[plans[3]].stdout
    assert out[plans[1]].timed_out and not out[plans[1]].ok
    assert not out[plans[2]].ok and not out[plans[2]].timed_out and out[plans[2]].returncode != 0


def test_default_jobs_is_positive():
    assert default_jobs() >= 1
