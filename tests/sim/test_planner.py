"""Tests of the local planner: straight when clear, around known areas, never through them."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from grafcet2smv.sim.planner import plan_path

AREA = Polygon([(4, 1), (6, 1), (6, 5), (4, 5)])


def _crosses(start: tuple[float, float], path: tuple[tuple[float, float], ...]) -> bool:
    return LineString([start, *path]).intersects(AREA.buffer(0.3))


def test_straight_when_nothing_is_in_the_way() -> None:
    assert plan_path((0, 0), (3, 3), [AREA]) == ((3, 3),)


def test_around_a_known_area() -> None:
    path = plan_path((2, 3), (8, 3), [AREA], margin=0.4)
    assert path[-1] == (8, 3) and len(path) == 3
    assert not _crosses((2, 3), path)


def test_goal_inside_an_area_goes_straight() -> None:
    assert plan_path((2, 3), (5, 3), [AREA]) == ((5, 3),)


@settings(max_examples=40, deadline=None)
@given(st.floats(-2, 3.5), st.floats(-2, 8), st.floats(6.5, 12), st.floats(-2, 8))
def test_paths_never_cross_the_inflated_area(x0: float, y0: float, x1: float, y1: float) -> None:
    path = plan_path((x0, y0), (x1, y1), [AREA], margin=0.4)
    assert path[-1] == (x1, y1)
    assert not _crosses((x0, y0), path)
