"""Time the SMV, GAL and PNML exports (model + default library properties) on generated plans.

.venv/bin/python bench/exports.py            # handover, 4x10, 8x20, 16x40
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from generate import generate  # noqa: E402

from grafcet2smv.check.base import Target  # noqa: E402
from grafcet2smv.export.gal import export_gal  # noqa: E402
from grafcet2smv.export.pnml import export_pnml  # noqa: E402
from grafcet2smv.export.smv import export_smv  # noqa: E402
from grafcet2smv.library import default_queries  # noqa: E402
from grafcet2smv.plan.load import load_plan  # noqa: E402
from grafcet2smv.plan.model import Plan  # noqa: E402
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def main(runs: int = 5) -> None:
    plans = {"handover": load_plan(ROOT / "examples" / "package_handover.json").plan}
    for n, m in ((4, 10), (8, 20), (16, 40)):
        plans[f"{n}x{m}"] = Plan.model_validate(generate(n, m))
    for name, plan in plans.items():
        pg = plan_to_grafcet(plan)
        target = Target.of_plan(pg)
        qs = default_queries(pg)
        cells = []
        for label, fn in (("smv", export_smv), ("gal", export_gal), ("pnml", export_pnml)):
            times, size = [], 0
            for _ in range(runs):
                t0 = time.perf_counter()
                ex = fn(target, qs, "commands-finish")
                times.append(time.perf_counter() - t0)
                size = len(ex.text) + sum(len(t) for t in ex.companions.values())
            ms = statistics.median(times) * 1000
            cells.append(f"{label} {ms:.0f} ms ({size / 1024:.0f} KiB)")
        steps = len(pg.grafcet.steps)
        print(f"{name:>8}: {steps} steps, {len(qs)} properties; " + ", ".join(cells))


if __name__ == "__main__":
    main()
