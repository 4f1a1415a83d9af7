"""Benchmark the simulation harness: how much faster than real time the handover runs (DIRECT).

Run: .venv/bin/python bench/sim.py [--runs N]
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from grafcet2smv.plan.load import load_plan
from grafcet2smv.resources import asset_dir
from grafcet2smv.runtime.parser import load_rules
from grafcet2smv.sim.harness import Harness, SimOptions
from grafcet2smv.sim.scenario import load_scenario
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    """Print sim time, wall time and speed-up of the handover, guards on and off."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    pg = plan_to_grafcet(load_plan(ROOT / "examples" / "package_handover.json").plan)
    sc = load_scenario(asset_dir("runtime") / "scenarios" / "handover.yaml")
    rules = load_rules(asset_dir("runtime") / "rules" / "geofence.swrl")
    for guards in (True, False):
        walls, sims = [], []
        for _ in range(args.runs):
            r = Harness(pg, sc, rules, SimOptions(guards=guards)).run()
            walls.append(r.wall_time)
            sims.append(r.sim_time)
        w = statistics.median(walls)
        ticks = sims[0] / sc.timing.dt
        print(
            f"handover, guards {'on ' if guards else 'off'}: {sims[0]:.2f} s simulated"
            f" ({ticks:.0f} ticks of {sc.timing.dt * 1000:.0f} ms), wall median {w:.3f} s"
            f" (min {min(walls):.3f}, max {max(walls):.3f}) over {args.runs} runs:"
            f" {sims[0] / w:.0f}x real time, {w / ticks * 1e6:.0f} us per tick"
        )


if __name__ == "__main__":
    main()
