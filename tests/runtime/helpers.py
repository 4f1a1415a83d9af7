"""Test helpers: the shipped rules, a square area, vehicle states and hand-built knowledge bases."""

from __future__ import annotations

from pathlib import Path

from shapely.geometry import Point, Polygon
from shapely.prepared import prep

from grafcet2smv.resources import asset_dir
from grafcet2smv.runtime.kb import KnowledgeBase
from grafcet2smv.runtime.parser import load_rules
from grafcet2smv.runtime.syntax import RuleSet

DATA = Path(__file__).resolve().parent.parent / "data" / "runtime"
SQUARE = ((4.0, 1.0), (6.0, 1.0), (6.0, 5.0), (4.0, 5.0))


def geofence() -> RuleSet:
    """Return the shipped geofence rules."""
    return load_rules(asset_dir("runtime") / "rules" / "geofence.swrl")


def tick_kb(
    vehicles: list[tuple[str, str, tuple[float, float], tuple[float, float], float]],
) -> KnowledgeBase:
    """Return a tick's facts for (id, class, position, impending position, speed), one area."""
    kb = KnowledgeBase()
    kb.add_class("RestrictedArea", "pylons")
    kb.geometry["pylons"] = prep(Polygon(SQUARE))
    for vid, cls, pos, ahead, speed in vehicles:
        kb.add_class(cls, vid)
        kb.add_object("hasPosition", vid, f"{vid}.position")
        kb.add_object("hasImpendingPosition", vid, f"{vid}.impending")
        kb.add_class("Position", f"{vid}.position")
        kb.add_class("Position", f"{vid}.impending")
        kb.add_data("Velocity", vid, speed)
        kb.geometry[f"{vid}.position"] = Point(pos)
        kb.geometry[f"{vid}.impending"] = Point(ahead)
    return kb
