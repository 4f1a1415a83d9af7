"""Return the facts of one tick built from the vehicles' reported state, and the impending position.

(III) The impending position is predicted along the vehicle's known path (its
remaining waypoints) for ``speed * horizon`` metres; a vehicle with no known
waypoint is dead-reckoned from position, heading and speed over the horizon.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from shapely.geometry import Point, Polygon
from shapely.prepared import prep

from .kb import KnowledgeBase


@dataclass(frozen=True)
class VehicleState:
    """What a vehicle reports: class, position (None when lost), heading, speed, stamp, path."""

    id: str
    kind: str
    position: tuple[float, float, float] | None
    heading: float = 0.0
    speed: float = 0.0
    stamp: float = 0.0
    path: tuple[tuple[float, float], ...] = ()


@dataclass(frozen=True)
class AreaShape:
    """A restricted area for the guards: id and polygon."""

    id: str
    polygon: tuple[tuple[float, float], ...]


@dataclass
class FactBuilder:
    """Turns vehicle states into a fresh knowledge base each tick (areas prepared once)."""

    areas: Sequence[AreaShape]
    horizon: float = 2.0
    area_class: str = "RestrictedArea"
    position_class: str = "Position"
    area_geometry: dict[str, object] = field(default_factory=dict, init=False)

    def __post_init__(self) -> None:
        self.area_geometry = {a.id: prep(Polygon(a.polygon)) for a in self.areas}

    def add_area(self, area: AreaShape) -> None:
        """Guard one more restricted area from the next tick on (perceived during the mission)."""
        self.areas = [*self.areas, area]
        self.area_geometry[area.id] = prep(Polygon(area.polygon))

    def build(self, states: Iterable[VehicleState]) -> KnowledgeBase:
        """Return the knowledge base of one tick for ``states`` (passed by the fail-safe)."""
        kb = KnowledgeBase()
        areas = kb.classes[self.area_class]
        for aid, geom in self.area_geometry.items():
            areas.add(aid)
            kb.geometry[aid] = geom
        positions = kb.classes[self.position_class]
        for st in states:
            assert st.position is not None
            x, y, _ = st.position
            kb.classes[st.kind].add(st.id)
            here, ahead = f"{st.id}.position", f"{st.id}.impending"
            positions.add(here)
            positions.add(ahead)
            kb.objects["hasPosition"][st.id].append(here)
            kb.objects["hasImpendingPosition"][st.id].append(ahead)
            kb.data["Velocity"][st.id].append(float(st.speed))
            kb.geometry[here] = Point(x, y)
            kb.geometry[ahead] = Point(*impending_position(st, self.horizon))
        return kb


def impending_position(st: VehicleState, horizon: float) -> tuple[float, float]:
    """Return where ``st`` will be after ``horizon`` seconds at its current speed."""
    assert st.position is not None
    x, y = st.position[0], st.position[1]
    left = max(st.speed, 0.0) * horizon
    if not st.path:
        return x + left * math.cos(st.heading), y + left * math.sin(st.heading)
    for wx, wy in st.path:
        d = math.hypot(wx - x, wy - y)
        if d >= left:
            if d == 0:
                return x, y
            f = left / d
            return x + f * (wx - x), y + f * (wy - y)
        left -= d
        x, y = wx, wy
    return x, y
