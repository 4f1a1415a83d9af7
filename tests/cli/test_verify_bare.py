"""``verify MODEL.grafcet.json``: the bare-GRAFCET analyses from the command line, in every
report format, with exit codes, regions in the model file, folders and bad input."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import pytest

from grafcet2smv.cli.main import main
from grafcet2smv.resources import asset_dir  # noqa: F401 - the package resources load

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "verify" / "bare"
SCHEMA = json.loads((ROOT / "grafcet2smv" / "report" / "verify-report.schema.json").read_text())


@pytest.fixture()
def models(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for f in DATA.glob("*.grafcet.json"):
        shutil.copy(f, tmp_path / f.name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("GITHUB_STEP_SUMMARY", raising=False)
    return tmp_path


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["verify", *args, "--no-cache"])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_text_lists_every_property_and_the_concurrency_table(models, capsys) -> None:
    code, out, err = run(capsys, "findings.grafcet.json", "--exclusive", "4,5")
    assert code == 1 and err == ""
    assert "VIOLATED  step 6 is reachable" in out
    assert "VIOLATED  transition t4 can fire" in out
    assert "VIOLATED  steps 4,5 are never active together" in out
    assert "concurrent-steps: 1 pair of steps can be active together: {4,5}" in out
    assert "maximal-situations: 4 maximal sets" in out
    assert "counterexample" in out  # the trace of the violated exclusion, in GRAFCET words
    code, out, _ = run(capsys, "clean.grafcet.json")
    assert code == 0 and "all properties hold" in out and "VIOLATED" not in out


def test_short_places_each_finding_on_its_element(models, capsys) -> None:
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "short")
    assert code == 1
    text = (models / "findings.grafcet.json").read_text().split("\n")
    for line in out.splitlines():
        _, ln, col, rest = line.split(":", 3)
        rule, status = rest.split()[:2]
        assert status == "VIOLATED"
        token = text[int(ln) - 1][int(col) - 1 :]
        if rule == "step-reachable":
            assert token.startswith('"6"')
        if rule == "transition-can-fire":
            assert token.startswith('"t4"')


def test_json_is_valid_against_the_schema(models, capsys) -> None:
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "json", "--exclusive", "2,3")
    data = json.loads(out)
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    assert code == data["exit_code"] == 1
    props = {p["id"]: p for p in data["plans"][0]["properties"]}
    assert props["steps-exclusive[2,3]"]["status"] == "HOLDS"
    assert props["step-reachable[2]"]["status"] == "HOLDS"
    assert props["step-reachable[2]"]["trace"]["kind"] == "witness"
    assert props["transition-can-fire[t4]"]["locations"][0]["path"] == "transitions[3].name"
    kinds = {f["kind"]: f for f in data["plans"][0]["findings"]}
    assert kinds["concurrent-steps"]["commands"] == ["4,5"]


def test_sarif_has_regions_on_the_elements(models, capsys) -> None:
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "sarif")
    log = json.loads(out)
    results = log["runs"][0]["results"]
    assert code == 1 and {r["ruleId"] for r in results} >= {"step-reachable", "transition-can-fire"}
    text = (models / "findings.grafcet.json").read_text().split("\n")
    for r in results:
        region = r["locations"][0]["physicalLocation"]["region"]
        assert set(region) == {"startLine", "startColumn", "endLine", "endColumn"}
        if r["ruleId"] == "step-reachable":
            line = text[region["startLine"] - 1]
            assert line[region["startColumn"] - 1 : region["endColumn"] - 1] == '"6"'


def test_junit_github_and_gitlab(models, capsys) -> None:
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "junit")
    root = ET.fromstring(out)
    failures = [c for c in root.iter("testcase") if c.find("failure") is not None]
    assert code == 1 and any("step-reachable[6]" in (c.get("name") or "") for c in failures)
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "github")
    assert code == 1 and "::warning file=findings.grafcet.json,line=22" in out
    code, out, _ = run(capsys, "findings.grafcet.json", "-f", "gitlab")
    issues = json.loads(out)
    assert code == 1 and any(i["check_name"] == "transition-can-fire" for i in issues)


def test_the_reports_call_a_grafcet_model_a_grafcet(models, capsys, monkeypatch) -> None:
    name = json.loads((models / "findings.grafcet.json").read_text())["name"]
    _, out, _ = run(capsys, "findings.grafcet.json")
    assert out.splitlines()[0].startswith(f"findings.grafcet.json: GRAFCET {name!r}, ")
    _, out, _ = run(capsys, "findings.grafcet.json", "-f", "junit")
    (prop,) = ET.fromstring(out).iter("property")
    assert (prop.get("name"), prop.get("value")) == ("grafcet", name)
    summary = models / "summary.md"
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    run(capsys, "findings.grafcet.json", "clean.grafcet.json", "-f", "github", "-j", "1")
    text = summary.read_text()
    assert "2 GRAFCET models, " in text and "| GRAFCET model | properties |" in text
    monkeypatch.delenv("GITHUB_STEP_SUMMARY")
    _, out, _ = run(capsys, "findings.grafcet.json", "clean.grafcet.json", "--only-failures")
    assert "1 GRAFCET model where every property holds, not shown" in out
    # a plan beside them: its header says plan, and the counts speak of files
    shutil.copy(ROOT / "examples" / "package_handover.json", models / "plan.json")
    _, out, _ = run(capsys, "plan.json", "clean.grafcet.json", "-j", "1")
    assert "\nplan.json: plan " in "\n" + out and "clean.grafcet.json: GRAFCET " in out
    _, out, _ = run(capsys, "plan.json", "clean.grafcet.json", "--only-failures", "-j", "1")
    assert "2 files where every property holds, not shown" in out


def test_a_folder_routes_grafcet_models_to_the_analyses(models, capsys) -> None:
    shutil.copy(ROOT / "examples" / "package_handover.json", models / "plan.json")
    code, out, err = run(capsys, str(models), "-f", "json", "-j", "1")
    data = json.loads(out)
    paths = sorted(Path(p["path"]).name for p in data["plans"])
    assert paths == ["clean.grafcet.json", "findings.grafcet.json", "plan.json"]
    by = {Path(p["path"]).name: p for p in data["plans"]}
    assert (
        by["findings.grafcet.json"]["exit_code"] == 1 and by["clean.grafcet.json"]["exit_code"] == 0
    )
    assert "skipped" not in err


def test_bad_models_and_options_are_one_error_line(models, capsys) -> None:
    (models / "broken.grafcet.json").write_text(
        '{"steps": [{"name": "1", "initial": true}],\n "x": 1}\n'
    )
    code, _, err = run(capsys, "broken.grafcet.json")
    assert code == 2 and err.startswith("error: broken.grafcet.json:2:") and "Traceback" not in err
    code, _, err = run(capsys, "clean.grafcet.json", "--exclusive", "1,9")
    assert code == 2 and "no step '9'" in err
    # a step named twice would make a group of one step, which no situation violates
    code, out, err = run(capsys, "clean.grafcet.json", "--exclusive", "1,1")
    assert code == 2 and "step '1' is named twice" in err and "HOLDS" not in out
    code, _, err = run(capsys, "clean.grafcet.json", "--property", "step-reachabel")
    assert code == 2 and "did you mean 'step-reachable'" in err


def test_property_selects_families_and_instances(models, capsys) -> None:
    code, out, _ = run(
        capsys, "findings.grafcet.json", "-f", "json", "-p", "stable", "-p", "step-reachable[6]"
    )
    ids = [p["id"] for p in json.loads(out)["plans"][0]["properties"]]
    assert ids == ["step-reachable[6]", "stable"] and code == 1


def test_a_timeout_is_never_a_pass(models, capsys) -> None:
    code, out, _ = run(capsys, "clean.grafcet.json", "--timeout", "0.000001", "-f", "json")
    statuses = {p["status"] for plan in json.loads(out)["plans"] for p in plan["properties"]}
    assert "HOLDS" not in statuses and code in (1, 3)


AGRAFE = ROOT / "tests" / "data" / "agrafe"


def test_an_agrafe_model_is_verified_with_its_xmi_places(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    model = AGRAFE / "testInstances_reachability__stepReachability5.grafcet"
    code, out, err = run(capsys, str(model), "--format", "sarif")
    assert code == 1, err
    results = json.loads(out)["runs"][0]["results"]
    regions = {r["ruleId"]: r["locations"][0]["physicalLocation"]["region"] for r in results}
    # the step's <steps> element in the XMI file, not the top of the file
    assert regions["step-reachable"]["startLine"] > 1


def test_strict_makes_an_importer_note_one_located_error(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    model = AGRAFE / "testInstances_hierarchicalConflicts__hierarchicalConflict1.grafcet"
    code, out, err = run(capsys, str(model))
    assert code == 1 and "forcedSteps ignored" in out  # a warning of the report
    code, out, err = run(capsys, str(model), "--strict")
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and "Traceback" not in err
    assert f"{model}:50:5: //@partialGrafcets.0/@actionTypes.0" in lines[0]
    assert lines[0].count(str(model)) == 1
