"""Run the micro-step SMV and GAL exports of a GRAFCET through real NuSMV / ITS-Tools, by hand.

Never run by the tests: it needs NuSMV 2.5.4 (``--nusmv``) and its-reach/its-ctl
(``--its DIR``) built outside the project. For each model it exports ``AG !error``,
``AG !unstable``, ``AG !conflict`` and ``EF X<s>`` for every step (or, with
``--steps ag``, ``AG !X<s>``: a step is reachable iff it is violated; NuSMV checks
it as an INVARSPEC, by forward reachability) (``--assume none``, ``--encoding
micro``), runs the tools under ``timeout`` and
``/usr/bin/time`` (wall seconds, peak resident memory), reads their verdicts with
the backends' own parsers, and compares them with the embedded checker's (given
``--embedded SECONDS``). The exported files stay in ``--out``.

Run: .venv/bin/python bench/exports_real.py [--timeout 600] [--embedded 120]
     [--tools smv,gal] [--steps ef|ag] [--out DIR] FILE.grafcet[:NAME=LO..HI,...] ...
(ranges default to tests/data/agrafe/ranges.json for the AGRAFE corpus)
"""

from __future__ import annotations

import argparse
import json
import re
import time
from pathlib import Path

from grafcet2smv.check.base import Target, get_checker
from grafcet2smv.check.its import ctl_command, interpret_ctl, interpret_reach, reach_command
from grafcet2smv.check.nusmv import read_output
from grafcet2smv.check.runner import RunResult, run
from grafcet2smv.check.verdict import Status
from grafcet2smv.ctl import syntax as s
from grafcet2smv.errors import ExportError, ModelError
from grafcet2smv.export.gal import export_gal
from grafcet2smv.export.smv import export_smv
from grafcet2smv.grafcet.expr import StepVar
from grafcet2smv.grafcet.load import load_model
from grafcet2smv.query import Query

RANGES = Path("tests/data/agrafe/ranges.json")
_TIME = re.compile(r"^BENCH (\S+) s (\d+) KB$", re.M)


def queries(g_steps: list[str], steps: str) -> list[Query]:
    """Return the exported properties: no error of each kind, then every step reachable (EF X,
    or its negation AG !X, which NuSMV decides by forward reachability: ``steps``)."""
    qs = [
        Query("no_error", s.AG(s.Not(s.Flag("error"))), "AG !error"),
        Query("no_unstable", s.AG(s.Not(s.Flag("unstable"))), "AG !unstable"),
        Query("no_conflict", s.AG(s.Not(s.Flag("conflict"))), "AG !conflict"),
    ]
    for k, n in enumerate(g_steps):
        x = s.Pred(StepVar(n))
        if steps == "ef":
            qs.append(Query(f"reach_{k}", s.EF(x), f"EF X{n}"))
        else:
            qs.append(Query(f"never_{k}", s.AG(s.Not(x)), f"AG !X{n}"))
    return qs


def timed(argv: list[str], timeout: float) -> tuple[RunResult, str]:
    """Return the run of ``argv`` under /usr/bin/time and its wall time and peak memory."""
    rr = run(["/usr/bin/time", "-f", "BENCH %e s %M KB", *argv], timeout=timeout)
    m = _TIME.search(rr.stderr)
    if rr.timed_out:
        return rr, f"no verdict within {timeout:.0f} s (killed)"
    return rr, f"{m.group(1)} s, {int(m.group(2)) / 1024:.0f} MB" if m else rr.describe()


def tally(verdicts: dict[str, Status]) -> str:
    """Return how many verdicts of each status."""
    counts: dict[str, int] = {}
    for v in verdicts.values():
        counts[v.name] = counts.get(v.name, 0) + 1
    return ", ".join(f"{n} {k}" for k, n in sorted(counts.items()))


def bench(path: str, ranges: list[str], args: argparse.Namespace) -> None:
    g = load_model(path, ranges).grafcet
    target = Target(g)
    qs = queries([st.name for st in g.steps], args.steps)
    name = Path(path).name.split(".grafcet")[0]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"== {name}: {len(g.steps)} steps, {len(g.inputs)} inputs, {len(qs)} properties")
    results: dict[str, dict[str, Status]] = {}
    if "smv" in args.tools:
        t0 = time.monotonic()
        ex = export_smv(target, qs, "none", encoding="micro")
        f = out / f"{name}.smv"
        f.write_text(ex.text, encoding="utf-8")
        print(f"  SMV export {time.monotonic() - t0:.1f} s, {len(ex.text) // 1024} KB: {f}")
        argv = [args.nusmv, "-dynamic", str(f)]
        rr, figures = timed(argv, args.timeout)
        got = read_output(rr, ex.properties, ex.backmap, "nusmv")
        by = {p.name: p.query_id for p in ex.properties}
        results["NuSMV"] = {by[k]: v.status for k, v in got.items()}
        print(f"  timeout {args.timeout:.0f} {' '.join(argv)}: {figures}")
        print(f"    {tally(results['NuSMV'])}")
        if rr.stderr and "error" in rr.stderr.lower():
            print("    " + rr.stderr.strip().splitlines()[0])
    if "gal" in args.tools:
        ex = export_gal(target, qs, "none", encoding="micro")
        f = out / f"{name}.gal"
        f.write_text(ex.text, encoding="utf-8")
        for suffix, text in ex.companions.items():
            (out / f"{name}{suffix}").write_text(text, encoding="utf-8")
        its: dict[str, Status] = {}
        by = {p.name: p.query_id for p in ex.properties}
        if ".prop" in ex.companions:
            prop = str(out / f"{name}.prop")
            argv = reach_command(f"{args.its}/its-reach", str(f), prop, witness=False)
            rr, figures = timed(argv, args.timeout)
            props = [p for p in ex.properties if p.file == ".prop"]
            its |= {by[k]: v.status for k, v in interpret_reach(rr, props, ex.backmap).items()}
            print(f"  timeout {args.timeout:.0f} {' '.join(argv)}: {figures}")
        if ".ctl" in ex.companions:
            argv = ctl_command(f"{args.its}/its-ctl", str(f), str(out / f"{name}.ctl"))
            rr, figures = timed(argv, args.timeout)
            props = [p for p in ex.properties if p.file == ".ctl"]
            its |= {by[k]: v.status for k, v in interpret_ctl(rr, props).items()}
            print(f"  timeout {args.timeout:.0f} {' '.join(argv)}: {figures}")
        results["ITS"] = its
        print(f"    {tally(its)}")
    if args.embedded:
        t0 = time.monotonic()
        got_e = get_checker("embedded").check(target, qs, assumption="none", timeout=args.embedded)
        results["embedded"] = {q.id: r.status for q, r in zip(qs, got_e, strict=True)}
        print(f"  embedded checker ({args.embedded:.0f} s budget): {time.monotonic() - t0:.1f} s")
        print(f"    {tally(results['embedded'])}")
    decided = (Status.HOLDS, Status.VIOLATED)
    for q in qs:
        seen = {k: v[q.id] for k, v in results.items() if v.get(q.id) in decided}
        if len(set(seen.values())) > 1:
            print(f"  DISAGREE {q.text}: {seen}")
    for q in qs[:3]:
        line = ", ".join(f"{k} {v[q.id].name if q.id in v else '-'}" for k, v in results.items())
        print(f"  {q.text}: {line}")
    bad = Status.VIOLATED if args.steps == "ef" else Status.HOLDS
    unreachable = [q.text for q in qs[3:] if any(v.get(q.id) is bad for v in results.values())]
    print(f"  steps found unreachable: {', '.join(unreachable) or 'none'}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("models", nargs="+")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--embedded", type=float, default=0.0)
    ap.add_argument("--tools", default="smv,gal")
    ap.add_argument("--steps", choices=("ef", "ag"), default="ef")
    ap.add_argument("--nusmv", default="/opt/checkers/bin/NuSMV")
    ap.add_argument("--its", default="/opt/checkers/bin")
    ap.add_argument("--out", default="/tmp/exports_real")
    args = ap.parse_args()
    known = json.loads(RANGES.read_text()) if RANGES.exists() else {}
    for spec in args.models:
        path, _, extra = spec.partition(":")
        ranges = extra.split(",") if extra else known.get(Path(path).name[: -len(".grafcet")], [])
        try:
            bench(path, ranges, args)
        except (ModelError, ExportError) as exc:
            print(f"== {Path(path).name}: refused: {exc}")


if __name__ == "__main__":
    main()
