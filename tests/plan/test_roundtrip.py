"""JSON <-> timepoint listing round trips, on the examples and on generated plans."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from grafcet2smv.plan.load import load_plan, parse_plan_json, parse_plan_listing
from grafcet2smv.plan.model import Plan, param_problem
from grafcet2smv.plan.text import to_listing

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PLANS = [p for p in sorted(EXAMPLES.glob("*.json")) if not p.name.endswith(".grafcet.json")]


def _json_text(plan: Plan) -> str:
    return json.dumps(plan.to_json_data(), indent=2, ensure_ascii=False) + "\n"


@pytest.mark.parametrize("path", PLANS, ids=lambda p: p.stem)
def test_json_to_listing_to_json_gives_the_same_plan(path):
    plan = load_plan(path).plan
    back = parse_plan_listing(to_listing(plan)).plan
    assert back == plan
    assert _json_text(back) == _json_text(plan)


@pytest.mark.parametrize("path", PLANS, ids=lambda p: p.stem)
def test_listing_to_json_to_listing_gives_the_same_listing(path):
    listing = to_listing(load_plan(path).plan)
    again = to_listing(parse_plan_json(_json_text(parse_plan_listing(listing).plan)).plan)
    assert again == listing


def test_handover_listing_is_the_twin_of_the_json():
    json_plan = load_plan(EXAMPLES / "package_handover.json").plan
    text_plan = load_plan(EXAMPLES / "package_handover.txt")
    assert text_plan.form == "text"
    assert text_plan.plan == json_plan
    assert to_listing(json_plan) == (EXAMPLES / "package_handover.txt").read_text(encoding="utf-8")


# ids and words with everything the listing has to quote
tricky = st.sampled_from(
    [
        " ",
        '"',
        "=",
        "#",
        ",",
        "\\",
        "é",
        "漢",
        "\t",
        "'",
        "after",
        "id",
        "1",
        "-",
        "true",
        "NaN",
        "inf",
    ]
)
words = st.one_of(
    st.text(min_size=1, max_size=8),
    st.lists(
        st.one_of(tricky, st.text(alphabet="abc_", min_size=1, max_size=3)), min_size=1, max_size=4
    ).map("".join),
).filter(lambda s: "\x00" not in s)
values = st.one_of(
    st.booleans(),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.floats(allow_nan=False, allow_infinity=False),
    words,
    st.sampled_from(["", "NaN", "Infinity", "-inf", "1.5", "true", "false", "a b", '"', "#x"]),
)


@st.composite
def plans(draw) -> Plan:
    n = draw(st.integers(1, 3))
    vids = draw(st.lists(words, min_size=n, max_size=n, unique=True))
    sizes = [draw(st.integers(1, 4)) for _ in vids]
    cids = draw(st.lists(words, min_size=sum(sizes), max_size=sum(sizes), unique=True))
    missions, k = [], 0
    for v, size in zip(vids, sizes, strict=True):
        cmds = []
        for _ in range(size):
            cid = cids[k]
            k += 1
            params = draw(st.dictionaries(words, values, max_size=3))
            # the format types some parameters (pos_x "5" is an error): keep the valid ones
            params = {k: v for k, v in params.items() if param_problem(k, v) is None}
            if ("pos_x" in params) != ("pos_y" in params):
                params = {k: v for k, v in params.items() if k not in ("pos_x", "pos_y")}
            conds = draw(
                st.lists(
                    st.sampled_from([c for c in cids if c != cid] or ["-"]), max_size=2, unique=True
                )
            )
            cmds.append(
                {
                    "id": cid,
                    "command": draw(words),
                    "params": params,
                    "conditions": [c for c in conds if c in cids and c != cid],  # "-" may be cid
                }
            )
        missions.append({"vehicle": v, "commands": cmds})
    data = {
        "vehicles": [
            {"id": v, "type": draw(st.one_of(st.sampled_from(["UGV", "UAV", "USV"]), words))}
            for v in vids
        ],
        "missions": missions,
    }
    if draw(st.booleans()):
        data["name"] = draw(words)
    if draw(st.booleans()):
        data["safety_distance"] = draw(st.floats(min_value=0, max_value=100))
    if draw(st.booleans()):
        pt = st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
        data["areas"] = [{"id": draw(words), "polygon": draw(st.lists(pt, min_size=3, max_size=5))}]
    return Plan.model_validate(data)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plans())
def test_generated_plans_round_trip(plan):
    listing = to_listing(plan)
    back = parse_plan_listing(listing).plan
    assert back == plan
    assert to_listing(back) == listing
    assert parse_plan_json(_json_text(plan)).plan == plan
