"""Benchmark the plan layer and the renderer: load, transform, draw, and the error path.

Run: .venv/bin/python bench/plans_render.py
"""

from __future__ import annotations

import json
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from grafcet2smv.errors import PlanError
from grafcet2smv.plan.load import load_plan, parse_plan_json
from grafcet2smv.render.dot import render_dot
from grafcet2smv.render.svg import render_svg
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

ROOT = Path(__file__).resolve().parents[1]


def timed(fn: Callable[[], object], runs: int) -> float:
    """Return the median wall time of ``fn`` in milliseconds."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def big_plan(missions: int, commands: int) -> dict:
    """Return ``missions`` chains of ``commands`` driveTo, each waiting for the previous one."""
    out = []
    for m in range(missions):
        cmds = []
        for k in range(commands):
            c = {
                "id": f"v{m}_c{k}",
                "command": "driveTo",
                "params": {"pos_x": float(k), "pos_y": float(m), "vel": 1.0},
            }
            if m and k == 0:
                c["conditions"] = [f"v{m - 1}_c{commands // 2}"]
            cmds.append(c)
        out.append({"vehicle": f"v{m}", "commands": cmds})
    return {"vehicles": [{"id": f"v{m}", "type": "UGV"} for m in range(missions)], "missions": out}


def main() -> None:
    handover = ROOT / "examples" / "package_handover.json"
    listing = ROOT / "examples" / "package_handover.txt"
    pg = plan_to_grafcet(load_plan(handover).plan)
    print(
        f"load_plan handover JSON: {timed(lambda: load_plan(handover), 50):.2f} ms (median of 50)"
    )
    print(f"load_plan handover listing: {timed(lambda: load_plan(listing), 50):.2f} ms")
    print(f"plan_to_grafcet handover: {timed(lambda: plan_to_grafcet(pg.plan), 50):.2f} ms")
    svg_ms = timed(lambda: render_svg(pg.grafcet, pg.trace, plan=pg.plan), 20)
    dot_ms = timed(lambda: render_dot(pg.grafcet, pg.trace), 20)
    print(f"render_svg handover: {svg_ms:.1f} ms; render_dot: {dot_ms:.1f} ms")
    text = json.dumps(big_plan(5, 60))
    medium = plan_to_grafcet(parse_plan_json(text).plan)
    svg = render_svg(medium.grafcet, medium.trace, plan=medium.plan)
    ms = timed(lambda: render_svg(medium.grafcet, medium.trace, plan=medium.plan), 3)
    print(
        f"render_svg 5 missions x 60 commands ({len(medium.grafcet.steps)} steps):"
        f" {ms:.0f} ms, {len(svg) / 1e3:.0f} kB"
    )
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["GRAFCET2SMV_MAX_PLAN_BYTES"] = str(50_000_000)
        path = Path(tmp) / "big.json"
        path.write_text(json.dumps(big_plan(10, 9_000), indent=1), encoding="utf-8")
        size = path.stat().st_size / 1e6
        t0 = time.perf_counter()
        lp = load_plan(path)
        t1 = time.perf_counter()
        plan_to_grafcet(lp.plan)
        t2 = time.perf_counter()
        print(
            f"{size:.1f} MB plan (90 000 commands): load_plan {(t1 - t0):.2f} s,"
            f" plan_to_grafcet {(t2 - t1):.2f} s"
        )
        raw = path.read_text(encoding="utf-8")
        bad = (
            raw[: raw.rindex('"vel": 1.0')]
            + '"vel": NaN'
            + raw[raw.rindex('"vel": 1.0') + len('"vel": 1.0') :]
        )
        path.write_text(bad, encoding="utf-8")
        t0 = time.perf_counter()
        try:
            load_plan(path)
        except PlanError as exc:
            print(
                "same plan, NaN in the last command: error located in"
                f" {time.perf_counter() - t0:.2f} s ({exc.path})"
            )


if __name__ == "__main__":
    main()
