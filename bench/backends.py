"""Benchmark the external-backend plumbing: process start-up through the runner, output parsing.

No real model checker is needed: the end-to-end figure uses the fake NuSMV of
tests/data/backends, so it measures grafcet2smv's own overhead (export, files,
process, parsing), not NuSMV.

Run: .venv/bin/python bench/backends.py [--states N] [--runs N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from grafcet2smv.check.nusmv import NuSMVChecker, parse_output, to_trace
from grafcet2smv.check.runner import run

ROOT = Path(__file__).resolve().parents[1]


def _median_ms(f, runs: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def synthetic_trace(states: int, width: int) -> str:
    """Return a NuSMV counterexample of ``states`` states over ``width`` Boolean variables."""
    lines = [
        "-- specification AG !x_0  is false",
        "-- as demonstrated by the following execution sequence",
        "Trace Description: CTL Counterexample ",
        "Trace Type: Counterexample ",
    ]
    for k in range(1, states + 1):
        lines.append(f"-> State: 1.{k} <-")
        if k == 1:
            lines += [f"  x_{i} = FALSE" for i in range(width)] + ["  aux_stable = TRUE"]
        else:
            lines.append(f"  x_{k % width} = {'TRUE' if k % 2 else 'FALSE'}")
            lines.append(f"  aux_stable = {'TRUE' if k % 3 == 0 else 'FALSE'}")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--states", type=int, default=20000)
    ap.add_argument("--runs", type=int, default=20)
    a = ap.parse_args()

    print(
        f"runner, /bin/true: {_median_ms(lambda: run(['/bin/true'], timeout=10), a.runs):.2f} ms"
        f" (median of {a.runs})"
    )
    py = [sys.executable, "-c", "pass"]
    print(f"runner, python -c pass: {_median_ms(lambda: run(py, timeout=10), a.runs):.2f} ms")

    text = synthetic_trace(a.states, 40)
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class El:
        kind: str
        name: str

    backmap = {f"x_{i}": El("step", str(i)) for i in range(40)} | {
        "aux_stable": El("aux", "stable")
    }
    t0 = time.perf_counter()
    out = parse_output(text)
    t1 = time.perf_counter()
    trace = out.verdicts[0].trace
    assert trace is not None
    mapped = to_trace(trace, backmap, "counterexample")
    t2 = time.perf_counter()
    assert mapped is not None
    print(
        f"parse_output, {a.states}-state trace ({len(text) / 1e6:.1f} MB):"
        f" {(t1 - t0) * 1000:.0f} ms;"
        f" to_trace ({len(mapped.states)} stable states kept): {(t2 - t1) * 1000:.0f} ms"
    )

    from grafcet2smv.check.base import Query, Target
    from grafcet2smv.ctl.parser import parse_ctl
    from grafcet2smv.ctl.resolve import resolve
    from grafcet2smv.plan.load import load_plan
    from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

    pg = plan_to_grafcet(load_plan(ROOT / "examples/package_handover.json").plan)
    qs = [
        Query(t, resolve(parse_ctl(t), pg.grafcet, pg.trace), t)
        for t in ("AG !(active(ugv_drop) & active(uav_grab))", "EF ended(ugv)", "AG AF ended(uav)")
    ]
    with tempfile.TemporaryDirectory() as d:
        exe = Path(d) / "NuSMV"
        exe.write_text(
            f'#!/bin/sh\nexec "{sys.executable}" "{ROOT}/tests/data/backends/fake_nusmv.py" "$@"\n'
        )
        exe.chmod(0o755)
        os.environ["FAKE_NUSMV_MODE"] = "honest"
        checker = NuSMVChecker(path=str(exe))
        ms = _median_ms(
            lambda: checker.check(Target.of_plan(pg), qs, timeout=30), max(a.runs // 4, 3)
        )
        print(f"nusmv adapter end to end with the fake NuSMV, handover, 3 queries: {ms:.0f} ms")


if __name__ == "__main__":
    main()
