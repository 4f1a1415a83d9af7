"""Test helpers: the handover plan, the shipped scenario and rules, one run per configuration."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from grafcet2smv.plan.load import load_plan
from grafcet2smv.resources import asset_dir
from grafcet2smv.runtime.parser import load_rules
from grafcet2smv.sim.harness import Harness, SimOptions, SimResult
from grafcet2smv.sim.scenario import Scenario, load_scenario
from grafcet2smv.transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet

ROOT = Path(__file__).resolve().parents[2]
PLAN = ROOT / "examples" / "package_handover.json"
DATA = ROOT / "tests" / "data" / "runtime"


def handover() -> PlanGrafcet:
    """Return the GRAFCET of the paper's handover plan."""
    return plan_to_grafcet(load_plan(PLAN).plan)


def scenario(name: str = "handover") -> Scenario:
    """Return a shipped scenario, or one of the test scenarios by file stem."""
    path = asset_dir("runtime") / "scenarios" / f"{name}.yaml"
    return load_scenario(path if path.exists() else DATA / f"{name}.yaml")


@cache
def run(
    name: str = "handover",
    guards: bool = True,
    record: bool = False,
    replan: bool = True,
    max_time: float = 0.0,
) -> SimResult:
    """Return the result of simulating the handover plan (cached: runs are deterministic)."""
    sc = scenario(name)
    sc = sc.model_copy(update={"guards": sc.guards.model_copy(update={"replan_on_fault": replan})})
    if max_time:
        sc = sc.model_copy(update={"timing": sc.timing.model_copy(update={"max_time": max_time})})
    rules = load_rules(asset_dir("runtime") / "rules" / "geofence.swrl")
    return Harness(handover(), sc, rules, SimOptions(guards=guards, record_ticks=record)).run()
