"""Tests of scenario files: the shipped one, located errors, consistency with the plan."""

from __future__ import annotations

import pytest

from grafcet2smv.errors import InputError
from grafcet2smv.sim.scenario import check_against_plan, load_scenario, parse_scenario
from tests.sim.helpers import DATA, scenario


def test_shipped_handover_scenario() -> None:
    sc = scenario()
    assert sc.vehicle("ugv").ignore_areas == ("pylons",)
    assert sc.target is not None and sc.target.objects == ("package",)
    assert sc.pylons == ("pylons",)
    check_against_plan(sc, ["ugv", "uav"], ["pylons"], "handover.yaml")


def test_bad_value_is_located() -> None:
    with pytest.raises(InputError) as info:
        load_scenario(DATA / "bad_value.yaml")
    err = info.value
    assert err.path == "vehicles[0].max_speed" and (err.line, err.column) == (5, 16)
    assert "greater than 0" in err.message


def test_unknown_key_and_malformed_yaml() -> None:
    with pytest.raises(InputError) as info:
        parse_scenario("format: grafcet2smv/scenario@1\nguards:\n  horizn: 2\n", "s.yaml")
    assert info.value.path == "guards.horizn" and info.value.line == 3
    with pytest.raises(InputError) as info:
        parse_scenario("vehicles: [\n", "s.yaml")
    assert info.value.message.startswith("malformed YAML") and info.value.line == 2


def test_names_must_exist_in_the_plan() -> None:
    sc = parse_scenario("vehicles:\n  - {id: ugv, ignore_areas: [fence]}\n")
    with pytest.raises(InputError, match="unknown restricted area 'fence'"):
        check_against_plan(sc, ["ugv"], ["pylons"], "s.yaml")
    with pytest.raises(InputError, match="not in the plan"):
        check_against_plan(parse_scenario("vehicles: [{id: boat}]\n"), ["ugv"], [], "s.yaml")
