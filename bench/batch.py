"""Time verifying the example plan repository cold and from the cache (issue: cache < 1/10).

    .venv/bin/python bench/batch.py [--runs 3]

Each run copies examples/plan-repo to a fresh folder, then runs the command the
GitHub action runs (``grafcet2smv verify plans/ --format sarif``) twice with a
fresh cache: the first run checks every plan in worker processes, the second
reads every report from the cache. Prints both times and their ratio.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).parent / "grafcet2smv"


def once(folder: Path, sarif: str) -> float:
    t0 = time.perf_counter()
    subprocess.run(
        [str(EXE), "verify", "plans/", "--format", "sarif", "-o", sarif, "--cache", ".cache"],
        cwd=folder, capture_output=True, check=False,
    )
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    cold, warm = [], []
    for _ in range(args.runs):
        with tempfile.TemporaryDirectory() as tmp:
            repo = Path(tmp) / "repo"
            shutil.copytree(ROOT / "examples" / "plan-repo", repo)
            cold.append(once(repo, "a.sarif"))
            warm.append(once(repo, "b.sarif"))
            same = (repo / "a.sarif").read_bytes() == (repo / "b.sarif").read_bytes()
            assert same, "the cached run gave another report"
    n = len(list((ROOT / "examples" / "plan-repo" / "plans").rglob("*.*")))
    print(f"examples/plan-repo ({n} plans), {args.runs} runs, jobs = core count")
    print(f"  first run (every plan checked):  median {statistics.median(cold):.2f} s  {[round(x, 2) for x in cold]}")
    print(f"  second run (all from the cache): median {statistics.median(warm):.2f} s  {[round(x, 2) for x in warm]}")
    print(f"  ratio second/first: {statistics.median(warm) / statistics.median(cold):.3f} (target < 0.1); reports identical")


if __name__ == "__main__":
    main()
