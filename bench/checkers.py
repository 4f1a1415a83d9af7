"""Time each available checker on generated plans with the default properties; print a table.

    .venv/bin/python bench/checkers.py                      # the standard sizes
    .venv/bin/python bench/checkers.py --sizes 8x20 12x20 --backends embedded
    .venv/bin/python bench/checkers.py --largest 60         # grow N×M until one check takes > 60 s

Properties per plan (all under the commands-finish assumption):
AG !(active(a) & active(b)) for every pair of motion commands of different
vehicles whose targets are within the safety distance; EF of every condition
variable; AG EF (all missions ended); AF (all missions ended).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from generate import generate, pipeline  # noqa: E402

from grafcet2smv.check.base import Query, Target, get_checker  # noqa: E402
from grafcet2smv.ctl.parser import parse_ctl  # noqa: E402
from grafcet2smv.ctl.resolve import resolve  # noqa: E402
from grafcet2smv.plan.load import parse_plan_json  # noqa: E402
from grafcet2smv.transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet  # noqa: E402


def default_formulas(pg: PlanGrafcet) -> list[str]:
    """Return the default kind of properties of a plan (see the module docstring)."""
    plan, tm = pg.plan, pg.trace
    out = []
    cmds = list(plan.commands.values())
    for i, a in enumerate(cmds):
        for b in cmds[i + 1 :]:
            if (
                a.target is None
                or b.target is None
                or plan.mission_of[a.id] == plan.mission_of[b.id]
            ):
                continue
            if math.dist(a.target, b.target) <= max(plan.safety_distance, 1e-9):
                out.append(f"AG !(active({a.id}) & active({b.id}))")
    out += [f"EF {var}" for var in tm.condition_var.values()]
    ended = " & ".join(f"ended({v})" for v in tm.mission_steps)
    out += [f"AG EF ({ended})", f"AF ({ended})"]
    return out


def queries_of(pg: PlanGrafcet) -> list[Query]:
    """Return the resolved default queries of a plan."""
    return [Query(t, resolve(parse_ctl(t), pg.grafcet, pg.trace), t) for t in default_formulas(pg)]


def plan_of(data: dict[str, object]) -> PlanGrafcet:
    import json

    return plan_to_grafcet(parse_plan_json(json.dumps(data)).plan)


def run(
    backend: str, pg: PlanGrafcet, timeout: float, options: dict[str, object] | None = None
) -> tuple[float, str, int | None]:
    """Return (seconds end to end, verdict summary, reachable states) of one backend on one plan."""
    t0 = time.monotonic()
    qs = queries_of(pg)
    checker = get_checker(backend, **(options or {}))
    rs = checker.check(Target.of_plan(pg), qs, timeout=timeout)
    dt = time.monotonic() - t0
    kinds: dict[str, int] = {}
    for r in rs:
        kinds[r.status.value] = kinds.get(r.status.value, 0) + 1
    summary = " ".join(f"{k}:{v}" for k, v in sorted(kinds.items()))
    return dt, summary, next((r.states for r in rs if r.states is not None), None)


def row(label: str, props: int, backend: str, dt: float, states: int | None, summary: str) -> str:
    """Return one line of the table."""
    shown = "-" if states is None else f"{states:.3g}" if states >= 10**7 else str(states)
    return f"{label:<14}{props:>6}{backend:>10}{dt:>10.2f}{shown:>14}  {summary}"


def available(names: list[str]) -> list[str]:
    out = []
    for n in names:
        try:
            if get_checker(n).available().found:
                out.append(n)
            else:
                print(f"# {n}: not available here", file=sys.stderr)
        except ImportError as exc:
            print(f"# {n}: no module ({exc})", file=sys.stderr)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="*", default=["2x7", "4x10", "8x20", "12x20", "16x20"])
    ap.add_argument("--backends", nargs="*", default=["embedded", "explicit", "nusmv", "its"])
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument(
        "--handover", action="store_true", help="also time examples/package_handover.json"
    )
    ap.add_argument(
        "--strategy", default=None, help="embedded: collapsed (default), linear or squaring"
    )
    ap.add_argument(
        "--pipeline",
        action="store_true",
        help="the pipeline shape: a handover every third command (generate.pipeline)",
    )
    ap.add_argument(
        "--largest", type=float, default=None, help="grow N (M=20) until this many seconds"
    )
    args = ap.parse_args(argv)
    backends = available(args.backends)
    print(f"{'plan':<14}{'props':>6}{'backend':>10}{'seconds':>10}{'states':>14}  verdicts")
    rows: list[tuple[str, PlanGrafcet]] = []
    if args.handover:
        root = Path(__file__).resolve().parent.parent
        from grafcet2smv.plan.load import load_plan

        rows.append(
            ("handover", plan_to_grafcet(load_plan(root / "examples/package_handover.json").plan))
        )
    for size in args.sizes:
        n, m = (int(x) for x in size.split("x"))
        rows.append((size, plan_of(pipeline(n, m) if args.pipeline else generate(n, m))))
    for label, pg in rows:
        for b in backends:
            opts = {"strategy": args.strategy} if args.strategy and b == "embedded" else {}
            dt, summary, states = run(b, pg, args.timeout, opts)
            print(row(label, len(queries_of(pg)), b, dt, states, summary))
            sys.stdout.flush()
    if args.largest is not None:
        n = 8
        while True:
            pg = plan_of(generate(n, 20))
            dt, summary, states = run("embedded", pg, args.largest)
            print(row(f"{n}x20", len(queries_of(pg)), "embedded", dt, states, summary))
            sys.stdout.flush()
            if dt > args.largest or "TIMEOUT" in summary:
                break
            n += 4
    return 0


if __name__ == "__main__":
    sys.exit(main())
