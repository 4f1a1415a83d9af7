"""Property test: the compiled engine derives what a naive evaluator derives, on random ticks."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from grafcet2smv.runtime.engine import Engine
from tests.runtime.helpers import geofence, tick_kb
from tests.runtime.naive import naive_conclusions

coord = st.floats(0.0, 10.0, allow_nan=False)
vehicle = st.tuples(
    st.sampled_from(["UGV", "UAV", "USV"]),
    st.tuples(coord, coord),
    st.tuples(coord, coord),
    st.floats(0.0, 3.0, allow_nan=False),
)


@settings(max_examples=150, deadline=None)
@given(st.lists(vehicle, max_size=6))
def test_geofence_engine_matches_the_naive_evaluator(
    vs: list[tuple[str, tuple[float, float], tuple[float, float], float]],
) -> None:
    kb = tick_kb(
        [(f"v{i}", cls, pos, ahead, speed) for i, (cls, pos, ahead, speed) in enumerate(vs)]
    )
    want = naive_conclusions(geofence(), kb)
    got = {
        (c.rule, c.predicate, c.subject, c.value) for c in Engine(geofence()).run(kb).conclusions
    }
    assert got == want


def test_the_naive_evaluator_itself_finds_each_rule() -> None:
    kb = tick_kb(
        [("g", "UGV", (5.0, 3.0), (5.0, 3.0), 1.0), ("a", "UAV", (1.0, 1.0), (5.0, 2.0), 2.0)]
    )
    got = naive_conclusions(geofence(), kb)
    assert ("R1", "Velocity", "g", 0.5) in got and ("R2", "Velocity", "g", 0.0) in got
    assert ("U1", "Velocity", "a", 1.0) in got and not any(r == "U2" for r, *_ in got)
