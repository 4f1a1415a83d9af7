"""SARIF: valid against the official 2.1.0 schema; rules, results at the commands' lines."""

from __future__ import annotations

import json

import jsonschema

from grafcet2smv.report import render_sarif
from tests.report.helpers import DATA, reports

SCHEMA = json.loads((DATA / "sarif-schema-2.1.0.json").read_text(encoding="utf-8"))


def test_sarif_validates_against_the_schema() -> None:
    log = json.loads(render_sarif(reports()))
    jsonschema.Draft4Validator.check_schema(SCHEMA)
    jsonschema.Draft4Validator(SCHEMA).validate(log)
    assert log["version"] == "2.1.0"


def test_a_broken_log_does_not_validate() -> None:
    log = json.loads(render_sarif(reports()))
    log["runs"][0]["results"][0]["level"] = "catastrophic"
    errors = list(jsonschema.Draft4Validator(SCHEMA).iter_errors(log))
    assert errors


def test_rules_and_results() -> None:
    log = json.loads(render_sarif(reports()))
    run = log["runs"][0]
    rule_ids = [r["id"] for r in run["tool"]["driver"]["rules"]]
    assert "no-shared-place" in rule_ids and "no-circular-wait" in rule_ids
    results = run["results"]
    violated = [o for r in reports() for o in r.outcomes if o.status.value == "VIOLATED"]
    assert len(results) == len(violated) > 0
    for res in results:
        assert rule_ids[res["ruleIndex"]] == res["ruleId"]
    shared = next(r for r in results if r["ruleId"] == "no-shared-place")
    loc = shared["locations"][0]["physicalLocation"]
    assert loc["artifactLocation"]["uri"] == "tests/data/verify/same_place.json"
    lines = (DATA / "same_place.json").read_text().splitlines()
    assert '"ugv_to_pad"' in lines[loc["region"]["startLine"] - 1]
    assert shared["level"] == "error" and shared["kind"] == "fail"


def test_holding_plan_has_no_results() -> None:
    log = json.loads(render_sarif(reports()[:1]))
    assert log["runs"][0]["results"] == []
