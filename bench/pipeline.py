"""Print the curve of the embedded checker (and NuSMV, ITS where given) on the pipeline shape.

    .venv/bin/python bench/pipeline.py                               # embedded, standard sizes
    .venv/bin/python bench/pipeline.py --backends embedded nusmv --timeout 120

Each size runs as its own process (``bench/checkers.py --pipeline``) under
``/usr/bin/time``, so the peak memory is that run's alone. The pipeline shape:
N vehicles × M commands, command i of vehicle j waits for command i of vehicle
j-1 at every third command; the default properties of bench/checkers.py.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SIZES = ["3x20", "4x20", "8x20", "12x20", "16x20", "20x20", "12x50", "20x50"]


def one(size: str, backend: str, timeout: float) -> tuple[str, str, str]:
    """Return (seconds, peak MB, verdict summary) of one size on one backend."""
    cmd = ["/usr/bin/time", "-f", "TIME %e %M", sys.executable, str(HERE / "checkers.py")]
    cmd += ["--pipeline", "--sizes", size, "--backends", backend, "--timeout", str(timeout)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout + 60)
    except subprocess.TimeoutExpired:
        return f">{timeout:.0f}", "-", "no verdict (killed)"
    m = re.search(r"TIME ([\d.]+) (\d+)", p.stderr)
    rows = [ln for ln in p.stdout.splitlines()[1:] if ln.strip()]
    # the checkers.py row: plan, properties, backend, seconds in the checker, states, verdicts
    summary = " ".join(rows[-1].split()[1:]) if rows else p.stderr.strip()[-80:]
    if not m:
        return "-", "-", summary
    return m.group(1), f"{int(m.group(2)) / 1024:.0f}", summary


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="*", default=SIZES)
    ap.add_argument("--backends", nargs="*", default=["embedded"])
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args(argv)
    print(f"{'plan':<8}{'backend':>10}{'seconds':>10}{'peak MB':>9}  properties backend check-s states verdicts")
    for size in args.sizes:
        for b in args.backends:
            sec, mb, summary = one(size, b, args.timeout)
            print(f"{size:<8}{b:>10}{sec:>10}{mb:>9}  {summary}")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
