"""Return the simulation report: JSON data (``report.json``) and a console summary."""

from __future__ import annotations

import json
import math
from typing import Any

from .harness import SimResult


def _r(x: float | None, nd: int = 3) -> float | None:
    return None if x is None or not math.isfinite(x) else round(x, nd)


def report_data(res: SimResult, plan_name: str, scenario_name: str) -> dict[str, Any]:
    """Return the report of a run as JSON data."""
    return {
        "plan": plan_name,
        "scenario": scenario_name,
        "guards": res.guards,
        "success": res.success,
        "completed": res.completed,
        "delivered": res.delivered,
        "safe": res.safe,
        "error": res.error,
        "mission_time": _r(res.mission_time, 2),
        "sim_time": _r(res.sim_time, 2),
        "wall_time": _r(res.wall_time, 3),
        "speedup": _r(res.sim_time / res.wall_time, 1) if res.wall_time > 0 else None,
        "faults": len(res.faults),
        "impending_faults": len(res.impending_faults),
        "replans": res.replans,
        "vehicles": {
            vid: {
                aid: {
                    "min_distance": _r(m.min_distance),
                    "entries": m.entries,
                    "time_inside": _r(m.time_inside, 2),
                    "pylon_contacts": m.pylon_contacts,
                }
                for aid, m in by.items()
            }
            for vid, by in res.metrics.items()
        },
        "events": [e.to_json() for e in res.events],
    }


def report_json(data: dict[str, Any]) -> str:
    """Return the report as indented, key-sorted JSON text."""
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


def summary_lines(data: dict[str, Any]) -> list[str]:
    """Return a short human summary of a report."""
    ok = "SUCCESS" if data["success"] else "FAILURE"
    mt = f"{data['mission_time']:.2f} s" if data["mission_time"] is not None else "not completed"
    lines = [
        f"{ok}: mission time {mt}, guards {'on' if data['guards'] else 'off (monitor only)'},"
        f" {data['faults']} fault(s), {data['impending_faults']} impending fault(s),"
        f" {data['sim_time']:.1f} s simulated in {data['wall_time']:.2f} s"
        f" ({data['speedup']}x real time)",
    ]
    if data["error"]:
        lines.append(f"  GRAFCET error: {data['error']}")
    if not data["safe"]:
        n = sum(m["entries"] for by in data["vehicles"].values() for m in by.values())
        lines.append(f"  UNSAFE: {n} entr{'y' if n == 1 else 'ies'} into a restricted area")
    if not data["delivered"]:
        lines.append("  the objects did not reach the target area")
    for vid, by in data["vehicles"].items():
        for aid, m in by.items():
            lines.append(
                f"  {vid} / {aid}: min distance {m['min_distance']:.3f} m, entries {m['entries']},"
                f" time inside {m['time_inside']:.2f} s, pylons touched {m['pylon_contacts']}"
            )
    return lines
