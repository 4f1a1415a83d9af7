"""Benchmark the bare-GRAFCET analyses on AGRAFE corpus instances (tests/data/agrafe).

Default: the quality-control plant with the integer ranges of issue 14. Prints,
per instance, whether the whole set finished within the timeout, the wall time
and the phase times of ``verify.bare.analyse``. ``--rings`` prints the points
fixpoint alone: its rings, their BDD nodes, the points' and the manager's.
``--stations`` prints the curve of the plant cut down to 1, 2, … of its six
stations (the others removed, their ``Station*_fertig`` flags and GUTTEIL become
inputs), breadth first against chained (docs/performance.md).

Run: .venv/bin/python bench/agrafe_check.py [--timeout 120] [--rings | --stations]
     [FILE.grafcet --int-range NAME=LO..HI ...]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

from grafcet2smv.check.embedded import bare
from grafcet2smv.check.embedded.clock import Clock, Timeout
from grafcet2smv.grafcet import expr as ex
from grafcet2smv.grafcet.load import load_model
from grafcet2smv.grafcet.model import Grafcet, StoredAction, VarKind
from grafcet2smv.verify.bare import analyse

PLANT = "tests/data/agrafe/qualityControlPlantSchumacherVerified__plant.grafcet"
PLANT_RANGES = ["K2=0..4", "K3=0..6", "K51=0..6", "K52=0..6", "K71=0..6", "K72=0..1"]
STATIONS = ["G1", "G2", "G3", "G5", "G6", "G7"]


def rings(g: Grafcet, timeout: float) -> None:
    """Print the points fixpoint of ``g``: time, rings, nodes."""
    t0 = time.monotonic()
    try:
        f = bare.build_facts(g, Clock(timeout))
    except Timeout as exc:
        print(f"no fixpoint: {exc}")
        return
    sizes = [len(f.rings.ring(k)) for k in range(len(f.rings))]
    print(
        f"fixpoint in {time.monotonic() - t0:.1f} s: {len(sizes)} rings (largest {max(sizes)}"
        f" nodes, {sum(sizes)} in all), points {len(f.points)} nodes, stable states"
        f" {len(f.stable)} nodes, manager {len(f.bdd)} nodes"
    )


def cut(g: Grafcet, keep: set[str]) -> Grafcet:
    """Return the plant with only the stations in ``keep``: the others' partials, steps,
    transitions and actions removed, the variables they wrote and others read now inputs."""
    drop = {p.name for p in g.partials if p.name in STATIONS and p.name not in keep}
    gone = {s for p in g.partials if p.name in drop for s in p.steps}
    steps = tuple(s for s in g.steps if s.name not in gone)
    transitions = tuple(t for t in g.transitions if not set(t.pre) & gone)
    actions = tuple(a for a in g.actions if a.step not in gone)
    written = {a.variable for a in actions if isinstance(a, StoredAction)}
    read: set[str] = set()
    for t in transitions:
        read |= ex.variables(t.receptivity)
    for a in actions:
        read |= ex.variables(a.condition)
        if isinstance(a, StoredAction):
            read |= ex.variables(a.value)
    variables = []
    for v in g.variables:
        if v.kind is VarKind.INTERNAL and v.name not in written:
            if v.name in read:  # written by a station removed: the environment now
                variables.append(replace(v, kind=VarKind.INPUT))
        elif v.kind is not VarKind.INPUT or v.name in read:
            variables.append(v)
    partials = tuple(p for p in g.partials if p.name not in drop)
    return Grafcet(g.name, steps, transitions, tuple(variables), actions, partials, g.forcing)


def stations(g: Grafcet, timeout: float) -> None:
    """Print the analyses' wall time on the plant cut to 1..6 stations, both fixpoints."""
    print("| stations | steps | inputs | breadth first | chained |")
    print("|---|---:|---:|---:|---:|")
    groups = bare._input_groups
    for n in range(1, len(STATIONS) + 1):
        sub = cut(g, set(STATIONS[:n]))
        row = []
        for chained in (False, True):
            bare._input_groups = groups if chained else (lambda f: [])  # type: ignore[assignment]
            t0 = time.monotonic()
            a = analyse(sub, timeout=timeout)
            took = time.monotonic() - t0
            row.append(f"{took:.1f} s" if a.complete else f"TIMEOUT ({took:.0f} s)")
        bare._input_groups = groups
        names = ", ".join(STATIONS[:n])
        print(f"| {names} | {len(sub.steps)} | {len(sub.inputs)} | {row[0]} | {row[1]} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", default=PLANT)
    ap.add_argument("--int-range", action="append", default=None)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--rings", action="store_true")
    ap.add_argument("--stations", action="store_true")
    args = ap.parse_args()
    ranges = (
        args.int_range
        if args.int_range is not None
        else (PLANT_RANGES if args.file == PLANT else [])
    )
    g = load_model(args.file, ranges).grafcet
    print(
        f"{args.file}: {len(g.steps)} steps, {len(g.inputs)} inputs, {len(g.internals)} internals"
    )
    if args.rings:
        rings(g, args.timeout)
        return
    if args.stations:
        stations(g, args.timeout)
        return
    t = time.monotonic()
    a = analyse(g, timeout=args.timeout)
    phases = ", ".join(f"{k} {v:.1f}" for k, v in a.timings.items())
    print(f"complete={a.complete} wall {time.monotonic() - t:.1f} s; {a.message or phases}")


if __name__ == "__main__":
    main()
