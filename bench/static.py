"""Benchmark: the static analyses of a plan of 1,000 vehicles x 100 commands (target: under 2 s).

    .venv/bin/python bench/static.py [VEHICLES] [COMMANDS] [teams|pipeline]
    .venv/bin/python bench/static.py --end-to-end [VxM ...]
    .venv/bin/python bench/static.py --against CHECKOUT [--runs N] [VxM ...]

The plan of the first form is timed in process, analysis by analysis (below).
``pipeline``: command k of vehicle v waits for command k of vehicle v-1 at every
third command (the whole fleet is one chain of waits); ``teams``: see make_plan.
Timed: happens-before graph and liveness (Kahn), cycle search, the
mutual-exclusion decision of every same-place pair (with its pair search),
EF of every condition variable, AG EF / AF all-ended, and the structural
checks of every mission. Not timed: building the Plan and its GRAFCET, and parsing the formulas
(done once per property by the library's instantiation).

``--end-to-end`` writes each pipeline plan as a JSON file and times the whole
process ``grafcet2smv verify --engine static --no-cache PLAN`` (start-up, reading,
GRAFCET, library, every property, the text report), wall clock and CPU; targets:
1,000 x 100 under 2 s, 10,000 x 2 under 5 s. The plan size limit is raised to 64 MiB.
The package's bytecode is written first (``compile_tree``), in the other checkout too.

``--against CHECKOUT`` times the same command for this tree and for another checkout
of the project (put first on PYTHONPATH, e.g. ``git worktree add /tmp/main main``), run
after run in turn, N runs each (default 5; 1,000 x 100 and 10,000 x 2), and prints the
medians and ranges: on a shared machine only such side-by-side figures compare, and it
says whether the two reports (their times stripped) are the same.
"""

from __future__ import annotations

import gc
import random
import sys
import time

from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.library import load_library
from grafcet2smv.library.instantiate import environment
from grafcet2smv.library.model import CommandFilter, Selector, StructuralCheck
from grafcet2smv.library.select import bindings
from grafcet2smv.plan.model import Plan
from grafcet2smv.static.decide import Decider
from grafcet2smv.static.happens_before import build
from grafcet2smv.static.structural import Index, check_structure
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet


def make_plan(vehicles: int, commands: int, shape: str = "teams", seed: int = 1) -> Plan:
    """Return a benchmark plan.

    ``teams``: vehicles work in teams of 10; in a team, vehicle i's command k
    waits for command k of vehicle i-1 with probability 0.3, and each team hands
    over to the next through one condition; vehicle i shares one place (its
    command 50) with vehicle i-1, guarded by a condition every other time.
    ``pipeline``: every vehicle's command k waits for command k of the vehicle
    before it at every third command (the whole fleet is one chain of waits) —
    the worst case for the precedence queries.
    """
    rng = random.Random(seed)
    missions = []
    # where vehicle v meets vehicle v-1; in the pipeline, at a command that waits (guarded)
    meet = commands // 2 if shape == "teams" else commands // 2 // 3 * 3
    for v in range(vehicles):
        cmds: list[dict[str, object]] = [{"id": f"v{v}_0", "command": "start"}]
        for k in range(1, commands - 1):
            x, y = float(v * 1000 + k), 0.0
            if k == meet and v % 10:
                x = float((v - 1) * 1000 + k)  # meets the previous vehicle there
            cmd: dict[str, object] = {
                "id": f"v{v}_{k}",
                "command": "driveTo",
                "params": {"pos_x": x, "pos_y": y, "vel": 1.0},
            }
            conds = []
            if shape == "teams" and v % 10 != 0 and rng.random() < 0.3:
                conds.append(f"v{v - 1}_{k}")
            if shape == "pipeline" and v > 0 and k % 3 == 0:
                conds.append(f"v{v - 1}_{k}")
            if shape == "teams" and k == commands // 2 and v % 10 and v % 2:
                conds.append(f"v{v - 1}_{k}")  # the guarded handovers
            if shape == "teams" and v % 10 == 0 and v > 0 and k == 1:
                conds.append(f"v{v - 1}_{commands - 2}")  # team-to-team handover
            if conds:
                cmd["conditions"] = sorted(set(conds))
            cmds.append(cmd)
        cmds.append({"id": f"v{v}_{commands - 1}", "command": "stop"})
        missions.append({"vehicle": f"v{v}", "commands": cmds})
    return Plan.model_validate(
        {
            "safety_distance": 0.5,
            "vehicles": [{"id": f"v{v}", "type": "UGV"} for v in range(vehicles)],
            "missions": missions,
        }
    )


def pipeline_json(vehicles: int, commands: int) -> dict[str, object]:
    """Return the JSON data of the pipeline plan, as a user would write it (via make_plan)."""
    return make_plan(vehicles, commands, "pipeline").to_json_data()


def compile_tree(tree: str) -> None:
    """Write the bytecode of a checkout's package (``__pycache__``), as an installed package
    has it: with PYTHONDONTWRITEBYTECODE set and no cache, every run would compile each
    module again (some 0.25 s), and a tree with a cache would be timed against one without."""
    import os
    import subprocess
    from pathlib import Path

    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    package = Path(tree) / "grafcet2smv"
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(package)], env=env, check=True)


def end_to_end(sizes: list[tuple[int, int]]) -> None:
    """Time ``grafcet2smv verify --engine static`` as a whole process on pipeline plans."""
    import json
    import os
    import resource
    import subprocess
    import tempfile
    from pathlib import Path

    exe = Path(sys.executable).with_name("grafcet2smv")
    env = {**os.environ, "GRAFCET2SMV_MAX_PLAN_BYTES": str(64 * 1024 * 1024)}
    compile_tree(str(Path(__file__).resolve().parents[1]))
    print(f"{exe.name} verify --engine static --no-cache PLAN (pipeline plans, whole process)")
    with tempfile.TemporaryDirectory() as tmp:
        for n, m in sizes:
            path = Path(tmp) / f"pipeline-{n}x{m}.json"
            path.write_text(json.dumps(pipeline_json(n, m), indent=1), encoding="utf-8")
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            run = subprocess.run(
                [str(exe), "verify", "--engine", "static", "--no-cache", str(path)],
                capture_output=True,
                text=True,
                env=env,
                cwd=tmp,
            )
            wall = time.perf_counter() - t
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            last = (run.stdout.strip().splitlines() or ["?"])[-1]
            summary = [ln.strip() for ln in run.stdout.splitlines() if " holds (" in ln]
            print(
                f"  {n:>6} x {m:<3} = {n * m:>7} commands, {path.stat().st_size / 1e6:5.1f} MB:"
                f" wall {wall:7.2f} s, CPU {cpu:7.2f} s, exit {run.returncode};"
                f" {summary[-1] if summary else ''} -> {last}"
            )


def side_by_side(other: str, runs: int, sizes: list[tuple[int, int]]) -> None:
    """Time the same command for this tree and the checkout ``other`` (PYTHONPATH), run after
    run in turn (the order swapped each round); print medians and ranges of wall and CPU."""
    import json
    import os
    import resource
    import statistics
    import subprocess
    import tempfile
    from pathlib import Path

    exe = Path(sys.executable).with_name("grafcet2smv")
    trees = {"this tree": str(Path(__file__).resolve().parents[1]), other: other}
    base = {**os.environ, "GRAFCET2SMV_MAX_PLAN_BYTES": str(64 * 1024 * 1024)}
    for tree in trees.values():
        compile_tree(tree)
    print(f"{exe.name} verify --engine static --no-cache PLAN, {runs} runs each, in turn")
    with tempfile.TemporaryDirectory() as tmp:
        for n, m in sizes:
            path = Path(tmp) / f"pipeline-{n}x{m}.json"
            path.write_text(json.dumps(pipeline_json(n, m), indent=1), encoding="utf-8")
            got: dict[str, list[tuple[float, float]]] = {t: [] for t in trees}
            outputs: dict[str, set[str]] = {t: set() for t in trees}
            for k in range(runs):
                for name in list(trees)[:: 1 if k % 2 == 0 else -1]:
                    env = {**base, "PYTHONPATH": trees[name]}
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    t = time.perf_counter()
                    run = subprocess.run(
                        [str(exe), "verify", "--engine", "static", "--no-cache", str(path)],
                        capture_output=True,
                        text=True,
                        env=env,
                        cwd=tmp,
                    )
                    wall = time.perf_counter() - t
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
                    got[name].append((wall, cpu))
                    # the report without its times (a " (N ms)" or " (N.N s)" per line)
                    stripped = "\n".join(
                        line.rsplit(" (", 1)[0] if line.endswith(("ms)", " s)")) else line
                        for line in run.stdout.splitlines()
                    )
                    outputs[name].add(f"exit {run.returncode}\n{stripped}")
            same = (
                "same report"
                if len({*outputs[other], *outputs["this tree"]}) == 1
                else "REPORTS DIFFER"
            )
            print(f"  {n:>6} x {m:<3} ({same}):")
            for name, times in got.items():
                walls, cpus = [w for w, _ in times], [c for _, c in times]
                print(
                    f"    {name:<24} wall median {statistics.median(walls):5.2f} s"
                    f" ({min(walls):.2f}-{max(walls):.2f}),"
                    f" CPU median {statistics.median(cpus):5.2f} s ({min(cpus):.2f}-{max(cpus):.2f})"
                )


def main() -> None:
    if len(sys.argv) > 2 and sys.argv[1] == "--against":
        # --against CHECKOUT [--runs N] [VxM ...]: side by side with another checkout
        args = sys.argv[3:]
        runs = 5
        if args[:1] == ["--runs"]:
            runs, args = int(args[1]), args[2:]
        given = [tuple(int(x) for x in a.split("x")) for a in args]
        side_by_side(sys.argv[2], runs, [(n, m) for n, m in given] or [(1000, 100), (10000, 2)])
        return
    if len(sys.argv) > 1 and sys.argv[1] == "--end-to-end":
        given = [tuple(int(x) for x in a.split("x")) for a in sys.argv[2:]]
        default = [(10, 100), (30, 100), (100, 100), (300, 100), (1000, 100)]
        default += [(1000, 2), (3000, 2), (10000, 2)]
        end_to_end([(n, m) for n, m in given] or default)
        return
    vehicles = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    commands = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    shape = sys.argv[3] if len(sys.argv) > 3 else "teams"
    t = time.perf_counter()
    plan = make_plan(vehicles, commands, shape)
    pg = plan_to_grafcet(plan)
    pg.grafcet  # built when first read: built here, untimed, as the text below says
    setup = time.perf_counter() - t
    gc.freeze()  # the plan and GRAFCET live on; keep the collector from rescanning them
    vocab = load_library().vocabulary
    times: dict[str, float] = {}

    t = time.perf_counter()
    hb = build(plan)
    times["happens-before graph + liveness"] = time.perf_counter() - t
    t = time.perf_counter()
    cycles = hb.cycles()
    times["cycle search"] = time.perf_counter() - t
    t = time.perf_counter()
    motion = CommandFilter(category=("motion",))
    sel = Selector(
        scope="pair", first=motion, second=motion, relation=("different-vehicles", "same-place")
    )
    pairs = bindings(sel, plan, vocab)
    times["same-place pair search"] = time.perf_counter() - t
    decider = Decider(pg, hb)
    mutex = [parse_ctl(f"AG !(active({b.key[0]}) & active({b.key[1]}))") for b in pairs]
    t = time.perf_counter()
    verdicts = [decider.decide("m", f, "none", "") for f in mutex]
    times[f"mutual exclusion of {len(pairs)} pairs"] = time.perf_counter() - t
    conds = [v.name for v in pg.grafcet.internals]
    ef = [parse_ctl(f"EF {c}") for c in conds]
    conj = environment(None).filters["conj"]
    ended = conj(f"ended({m.vehicle})" for m in plan.missions)
    ag_ef, af = parse_ctl(f"AG EF {ended}"), parse_ctl(f"AF {ended}")
    t = time.perf_counter()
    reach = [decider.decide("c", f, "none", "") for f in ef]
    ends = [decider.decide("e", ag_ef, "none", ""), decider.decide("f", af, "commands-finish", "")]
    times[f"EF of {len(conds)} conditions, AG EF / AF all-ended"] = time.perf_counter() - t
    t = time.perf_counter()
    ix = Index.of(pg, vocab)
    checks = [
        StructuralCheck(name="first-command", category="begin"),
        StructuralCheck(name="last-command", category="end"),
    ]
    structural = [
        check_structure(c, pg, vocab, vehicle=m.vehicle, index=ix)[0]
        for m in plan.missions
        for c in checks
    ]
    times[f"structural checks of {vehicles} missions"] = time.perf_counter() - t

    total = sum(times.values())
    print(
        f"plan ({shape}): {vehicles} vehicles x {commands} commands"
        f" = {len(plan.commands)} commands,"
        f" {len(conds)} condition variables (plan + GRAFCET built in {setup:.1f} s, not timed)"
    )
    for what, s in times.items():
        print(f"  {what:<48} {s * 1000:8.1f} ms")
    print(
        f"  {'total static analysis':<48} {total * 1000:8.1f} ms"
        f"  ({'under' if total < 2 else 'OVER'} 2 s)"
    )
    holds = sum(v is not None and v.status.value == "HOLDS" for v in verdicts + reach + ends)
    print(
        f"  verdicts: {holds} HOLDS of {len(verdicts) + len(reach) + len(ends)};"
        f" cycles: {len(cycles)};"
        f" structural: {sum(structural)}/{len(structural)} hold"
    )


if __name__ == "__main__":
    main()
