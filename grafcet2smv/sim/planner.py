"""Return a vehicle's local path: straight to its waypoint, around the areas it knows.

A shortest path in the visibility graph of the known areas inflated by a
margin (Lozano-Pérez and Wesley, 1979). A start or goal inside an inflated
area shrinks that area's margin; one inside the area itself drops it (the
guards, not the planner, handle a vehicle that is already inside).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import networkx as nx
from shapely.geometry import LineString, Point, Polygon
from shapely.prepared import prep

Point2 = tuple[float, float]


def _inflate(poly: Polygon, margin: float) -> Polygon:
    return poly.buffer(margin, join_style="mitre", mitre_limit=2.0) if margin > 0 else poly


def _usable(
    areas: Sequence[Polygon], start: Point2, goal: Point2, margin: float
) -> list[tuple[Polygon, float]]:
    out = []
    ends = (Point(start), Point(goal))
    for poly in areas:
        if any(poly.covers(p) for p in ends):
            continue
        m = margin
        while m > 1e-3 and any(_inflate(poly, m).covers(p) for p in ends):
            m /= 2
        out.append((poly, m if m > 1e-3 else 0.0))
    return out


def plan_path(
    start: Point2, goal: Point2, areas: Sequence[Polygon], margin: float = 0.4
) -> tuple[Point2, ...]:
    """Return the waypoints from ``start`` (excluded) to ``goal`` avoiding ``areas``."""
    usable = _usable(areas, start, goal, margin)
    blocks = [prep(_inflate(p, m).buffer(-1e-6)) for p, m in usable]
    if not any(b.intersects(LineString([start, goal])) for b in blocks):
        return (goal,)
    nodes: list[Point2] = [start, goal]
    for poly, m in usable:
        ring = _inflate(poly, m + 0.02).exterior.coords[:-1]
        nodes.extend((float(x), float(y)) for x, y in ring)
    g = nx.Graph()
    for i, a in enumerate(nodes):
        for j in range(i + 1, len(nodes)):
            b = nodes[j]
            seg = LineString([a, b])
            if not any(bl.intersects(seg) for bl in blocks):
                g.add_edge(i, j, weight=math.dist(a, b))
    try:
        idx = nx.shortest_path(g, 0, 1, weight="weight")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        return (goal,)  # no way around: go straight and let the guards stop the vehicle
    return tuple(nodes[i] for i in idx[1:])
