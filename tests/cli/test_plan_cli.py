"""Bad plans through the CLI as a user runs it: exit 2, one located ``error:`` line, no traceback.

Also ``schema`` (a JSON Schema that accepts the examples and rejects broken
plans) and ``convert`` (lossless both ways).
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import jsonschema
import pytest

from grafcet2smv.cli.main import main
from grafcet2smv.plan.load import load_plan

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
DATA = ROOT / "tests" / "data" / "plan"
HANDOVER = json.loads((EXAMPLES / "package_handover.json").read_text(encoding="utf-8"))
PLANS = [p for p in sorted(EXAMPLES.glob("*.json")) if not p.name.endswith(".grafcet.json")]
LOCATED = re.compile(
    r"^error: (?P<src>.+?):(?P<line>\d+):(?P<col>\d+): (?:(?P<path>\S+): )?(?P<msg>.+)$"
)


def _run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _one_error(capsys, path: Path, command: str = "summary") -> str:
    code, out, err = _run(capsys, command, str(path))
    assert code == 2, err
    assert "Traceback" not in err and out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


def _located(capsys, path: Path) -> tuple[str | None, str, str]:
    """Return (json path, message, text at the reported line and column)."""
    line = _one_error(capsys, path)
    m = LOCATED.match(line)
    assert m, line
    assert m["src"] == str(path)
    text = path.read_bytes().decode("utf-8", "replace").split("\n")[int(m["line"]) - 1]
    return m["path"], m["msg"], text[int(m["col"]) - 1 :]


def _write_plan(tmp_path: Path, edit, name: str = "plan.json") -> Path:
    data = copy.deepcopy(HANDOVER)
    edit(data)
    path = tmp_path / name
    path.write_text(json.dumps(data, indent=2), encoding="utf-8")
    return path


def _set(keys, value):
    def edit(data):
        obj = data
        for k in keys[:-1]:
            obj = obj[k]
        obj[keys[-1]] = value

    return edit


def test_malformed_json_names_line_and_column(tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(
        '{\n  "vehicles": [\n    {"id": "ugv" "type": "UGV"}\n  ]\n}\n', encoding="utf-8"
    )
    jpath, msg, at = _located(capsys, path)
    assert jpath is None and msg == "malformed JSON: Expecting ',' delimiter"
    assert at.startswith('"type"')


@pytest.mark.parametrize(
    ("edit", "want_path", "want_msg", "at"),
    [
        (_set(["vehicles", 1, "type"], 5), "vehicles[1].type", "must be a valid string", "5"),
        (
            _set(["missions", 0, "commands", 1, "colour"], "red"),
            "missions[0].commands[1].colour",
            "unknown field 'colour'",
            '"red"',
        ),
        (
            _set(["missions", 0, "commands", 1, "params", "vel"], [1]),
            "missions[0].commands[1].params.vel",
            "must be a number, a string or a boolean",
            "[",
        ),
        (
            _set(["format"], "grafcet2smv/plan@2"),
            "format",
            "must be 'grafcet2smv/plan@1'",
            '"grafcet2smv/plan@2"',
        ),
        (
            _set(["safety_distance"], -1),
            "safety_distance",
            "must be greater than or equal to 0",
            "-1",
        ),
        (
            _set(["missions", 0, "commands", 0, "id"], ""),
            "missions[0].commands[0].id",
            "must not be empty",
            '""',
        ),
        (_set(["missions"], []), "missions", "needs at least 1 mission", "[]"),
        (
            _set(["missions", 1, "commands"], []),
            "missions[1].commands",
            "needs at least 1 command",
            "[]",
        ),
        (_set(["vehicles"], []), "vehicles", "needs at least 1 vehicle", "[]"),
        (
            _set(["areas", 0, "polygon"], [[0, 0], [1, 1]]),
            "areas[0].polygon",
            "needs at least 3 points",
            "[",
        ),
    ],
    ids=[
        "wrong-type",
        "unknown-field",
        "param-list",
        "format",
        "negative-distance",
        "empty-id",
        "no-missions",
        "no-commands",
        "no-vehicles",
        "short-polygon",
    ],
)
def test_schema_violations_name_the_json_path(tmp_path, capsys, edit, want_path, want_msg, at):
    jpath, msg, text = _located(capsys, _write_plan(tmp_path, edit))
    assert (jpath, msg) == (want_path, want_msg)
    assert text.startswith(at)


def test_missing_field(tmp_path, capsys):
    path = _write_plan(tmp_path, lambda d: d["missions"][0]["commands"][1].pop("command"))
    jpath, msg, text = _located(capsys, path)
    assert (jpath, msg) == ("missions[0].commands[1].command", "missing field 'command'")
    assert text.lstrip().startswith("{")  # the command object that lacks it


@pytest.mark.parametrize(
    ("edit", "want_path", "want_msg", "at"),
    [
        (
            _set(["vehicles", 1, "id"], "ugv"),
            "vehicles[1].id",
            "duplicate vehicle id 'ugv'",
            '"ugv"',
        ),
        (
            _set(["missions", 1, "commands", 2, "id"], "ugv_grab"),
            "missions[1].commands[2].id",
            "duplicate command id 'ugv_grab'",
            '"ugv_grab"',
        ),
        (
            _set(["missions", 1, "vehicle"], "uav1"),
            "missions[1].vehicle",
            "unknown vehicle 'uav1' (did you mean 'uav'?)",
            '"uav1"',
        ),
        (
            _set(["missions", 1, "commands", 0, "conditions"], ["ugv_dorp"]),
            "missions[1].commands[0].conditions[0]",
            "unknown command 'ugv_dorp' (did you mean 'ugv_drop'?)",
            '"ugv_dorp"',
        ),
        (
            _set(["missions", 1, "commands", 0, "conditions"], ["uav_takeoff"]),
            "missions[1].commands[0].conditions[0]",
            "command 'uav_takeoff' cannot wait for itself",
            '"uav_takeoff"',
        ),
        (
            _set(["missions", 1, "commands", 0, "conditions"], ["ugv_drop", "ugv_drop"]),
            "missions[1].commands[0].conditions[1]",
            "condition 'ugv_drop' is listed twice",
            '"ugv_drop"',
        ),
    ],
    ids=[
        "dup-vehicle",
        "dup-command",
        "unknown-vehicle",
        "unknown-condition",
        "self-condition",
        "twice",
    ],
)
def test_reference_errors(tmp_path, capsys, edit, want_path, want_msg, at):
    jpath, msg, text = _located(capsys, _write_plan(tmp_path, edit))
    assert (jpath, msg) == (want_path, want_msg)
    assert text.startswith(at)


def test_the_did_you_mean_message_in_full(tmp_path, capsys):
    path = _write_plan(tmp_path, _set(["missions", 1, "commands", 0, "conditions"], ["ugv_dorp"]))
    line = _one_error(capsys, path)
    want = "unknown command 'ugv_dorp' (did you mean 'ugv_drop'?)"
    assert line.endswith(f": missions[1].commands[0].conditions[0]: {want}")
    assert re.match(rf"error: {re.escape(str(path))}:\d+:\d+: ", line)


NUMBER_CASES = {
    "nan": (
        '"vel": 1.0',
        '"vel": NaN',
        "missions[0].commands[1].params.vel",
        "non-finite number NaN is not allowed",
        "NaN",
    ),
    "infinity": (
        '"vel": 1.0',
        '"vel": Infinity',
        "missions[0].commands[1].params.vel",
        "non-finite number Infinity is not allowed",
        "Infinity",
    ),
    "minus-infinity": (
        '"pos_x": 8.0',
        '"pos_x": -Infinity',
        "missions[0].commands[3].params.pos_x",
        "non-finite number -Infinity is not allowed",
        "-Infinity",
    ),
    "1e999": (
        '"vel": 1.0',
        '"vel": 1e999',
        "missions[0].commands[1].params.vel",
        "number 1e999 is out of range (not finite)",
        "1e999",
    ),
    "1e999-distance": (
        '"safety_distance": 0.5',
        '"safety_distance": 1e999',
        "safety_distance",
        "number 1e999 is out of range (not finite)",
        "1e999",
    ),
    "nan-polygon": (
        "[4.0, 1.0]",
        "[4.0, NaN]",
        "areas[0].polygon[0][1]",
        "non-finite number NaN is not allowed",
        "NaN",
    ),
    "duplicate-key": (
        '"name": "package-handover"',
        '"name": "a", "name": "b"',
        "name",
        "duplicate key 'name'",
        '"name": "b"',
    ),
}


@pytest.mark.parametrize("case", NUMBER_CASES)
def test_numbers_json_cannot_hold_and_duplicate_keys(tmp_path, capsys, case):
    old, new, want_path, want_msg, token = NUMBER_CASES[case]
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "plan.json"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    jpath, msg, at = _located(capsys, path)
    assert (jpath, msg) == (want_path, want_msg)
    assert at.startswith(token)


def test_huge_integer(tmp_path, capsys):
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    path = tmp_path / "plan.json"
    path.write_text(text.replace('"vel": 1.0', '"vel": 1' + "0" * 5000, 1), encoding="utf-8")
    jpath, msg, at = _located(capsys, path)
    assert jpath == "missions[0].commands[1].params.vel" and "too long" in msg
    assert at.startswith("1000")


def test_lone_surrogate(tmp_path, capsys):
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    path = tmp_path / "plan.json"
    path.write_text(text.replace('"ugv_start"', '"ugv_\\ud800start"', 1), encoding="utf-8")
    jpath, msg, _ = _located(capsys, path)
    assert jpath == "missions[0].commands[0].id" and "lone surrogate" in msg


def test_not_an_object_and_empty_file(tmp_path, capsys):
    path = tmp_path / "list.json"
    path.write_text("[1, 2]", encoding="utf-8")
    assert _one_error(capsys, path) == f"error: {path}:1:1: a plan must be a JSON object"
    path = tmp_path / "empty.json"
    path.write_text("", encoding="utf-8")
    assert _one_error(capsys, path) == f"error: {path}:1:1: malformed JSON: Expecting value"


def test_a_ten_megabyte_plan_is_refused_before_parsing(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", "8000000")
    data = copy.deepcopy(HANDOVER)
    cmds = [
        {
            "id": f"ugv_leg{k}",
            "command": "driveTo",
            "params": {"pos_x": float(k), "pos_y": 0.5, "vel": 1.0},
        }
        for k in range(120_000)
    ]
    data["missions"][0]["commands"] = cmds
    path = tmp_path / "huge.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    size = path.stat().st_size
    assert size > 10_000_000
    line = _one_error(capsys, path)
    assert line == (
        f"error: {path}: plan is {size / 1e6:.1f} MB, above the 8.0 MB limit"
        " (set GRAFCET2SMV_MAX_PLAN_BYTES to raise it)"
    )
    # the default limit (64 MiB) guards memory, not plan size: the same plan is read
    monkeypatch.delenv("GRAFCET2SMV_MAX_PLAN_BYTES")
    line = _one_error(capsys, path)
    assert "above the" not in line and "missions[1].commands[0].conditions[0]" in line


def test_a_ten_megabyte_plan_with_an_error_at_the_end(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", str(20_000_000))
    body = ",\n".join(f'    {{"id": "c{k}", "command": "wait"}}' for k in range(300_000))
    text = (
        '{"vehicles": [{"id": "ugv", "type": "UGV"}],\n'
        ' "missions": [{"vehicle": "ugv", "commands": [\n'
        + body
        + ',\n    {"id": "last", "command": "wait", "params": {"vel": NaN}}\n]}]}\n'
    )
    path = tmp_path / "huge.json"
    path.write_text(text, encoding="utf-8")
    assert path.stat().st_size > 10_000_000
    jpath, msg, at = _located(capsys, path)
    assert jpath == "missions[0].commands[300000].params.vel"
    assert msg == "non-finite number NaN is not allowed" and at.startswith("NaN")


def test_non_utf8_bytes(tmp_path, capsys):
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    path = tmp_path / "latin1.json"
    path.write_bytes(text.replace("package-handover", "café").encode("latin-1"))
    line = _one_error(capsys, path)
    assert line == f"error: {path}:3:15: not UTF-8 text"
    assert path.read_bytes().split(b"\n")[2][14:15] == b"\xe9"


def test_missing_file_and_folder(tmp_path, capsys):
    assert (
        _one_error(capsys, tmp_path / "nope.json")
        == f"error: {tmp_path / 'nope.json'}: no such file"
    )
    assert _one_error(capsys, tmp_path) == f"error: {tmp_path}: is a folder, not a plan file"


@pytest.mark.parametrize(
    ("listing", "want"),
    [
        (
            "vehicle ugv UGV\n0: start ugv\n1: driveTo ugv pos_x=2.0 pos_y=3.0 vel==1.0\n",
            (3, 40, None, "unexpected '=1.0'; expected 'TIMEPOINT: COMMAND VEHICLE key=value ...'"),
        ),
        (
            "vehicle ugv UGV\n0: start ugv\n  driveTo\n",
            (3, None, None, "unexpected end of line; expected 'COMMAND VEHICLE key=value ...'"),
        ),
        (
            "vehicle ugv UGV\n0: start ugv\n1: driveTo ugv vel=NaN\n",
            (3, 20, None, "non-finite number 'NaN' is not allowed (quote it to mean a string)"),
        ),
        (
            "vehicle ugv UGV\n0: start ugv\n1: driveTo ugv pos_x=1e999\n",
            (3, 22, None, "number 1e999 is out of range (not finite)"),
        ),
        (
            "vehicle ugv UGV\n0: start ugv id=a\n1: stop ugv id=a\n",
            (3, 13, "missions[0].commands[1].id", "duplicate command id 'a'"),
        ),
        (
            "vehicle ugv UGV\n0: start ugv\n1: stop ugv after=ugv_0_strat\n",
            (
                3,
                13,
                "missions[0].commands[1].conditions[0]",
                "unknown command 'ugv_0_strat' (did you mean 'ugv_0_start'?)",
            ),
        ),
        (
            "0: start robot\n",
            (
                1,
                10,
                None,
                "vehicle 'robot' is not declared; add a header line 'vehicle robot TYPE'",
            ),
        ),
        (
            "1: start ugv\n0: stop ugv\n",
            (2, 1, None, "timepoint 0 comes after timepoint 1; timepoints must not decrease"),
        ),
        (
            "0: start ugv\nvehicle ugv UGV\n",
            (
                2,
                1,
                None,
                "header lines (plan, safety_distance, vehicle, area) go before the timepoints",
            ),
        ),
        ("# nothing\n", (1, 1, None, "the listing has no timepoint lines")),
        ("vehicle ugv UGV\n0: start ugv id=a id=b\n", (2, 19, None, "id given twice")),
    ],
    ids=[
        "syntax",
        "short-line",
        "nan",
        "1e999",
        "dup-id",
        "unknown-after",
        "undeclared",
        "order",
        "header",
        "empty",
        "id-twice",
    ],
)
def test_listing_errors_name_line_and_column(tmp_path, capsys, listing, want):
    path = tmp_path / "plan.txt"
    path.write_text(listing, encoding="utf-8")
    line = _one_error(capsys, path)
    m = LOCATED.match(line)
    assert m, line
    wline, wcol, wpath, wmsg = want
    assert int(m["line"]) == wline and m["msg"] == wmsg and m["path"] == wpath
    if wcol is not None:
        assert int(m["col"]) == wcol


@pytest.mark.parametrize("command", ["summary", "convert", "render"])
def test_every_plan_command_reports_the_same_way(tmp_path, capsys, command):
    path = _write_plan(tmp_path, _set(["missions", 1, "commands", 0, "conditions"], ["ugv_dorp"]))
    assert "unknown command 'ugv_dorp'" in _one_error(capsys, path, command)


def test_cycle_of_conditions_is_not_a_format_error(capsys):
    code, out, err = _run(capsys, "summary", str(EXAMPLES / "mutual_wait.json"))
    assert code == 0 and err == ""
    assert "uav_landDone" in out and "ugv_dropDone" in out


def test_schema_validates_the_examples_and_rejects_broken_plans(capsys):
    code, out, _ = _run(capsys, "schema")
    assert code == 0
    schema = json.loads(out)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for path in PLANS:
        validator.validate(json.loads(path.read_text(encoding="utf-8")))
    broken = [
        {k: v for k, v in HANDOVER.items() if k != "vehicles"},
        {**HANDOVER, "colour": "red"},
        {**HANDOVER, "missions": []},
        {**HANDOVER, "format": "grafcet2smv/plan@2"},
        {**HANDOVER, "safety_distance": -1},
        {**HANDOVER, "vehicles": [{"id": "ugv"}]},
    ]
    for key, value in [
        ("vel", [1]),
        ("vel", 0),
        ("vel", "fast"),
        ("pos_x", "2"),
        ("pos_x", True),
        ("pos_y", None),
        ("object", 7),
    ]:
        data = copy.deepcopy(HANDOVER)
        params = data["missions"][0]["commands"][1]["params"]
        params[key] = value
        if value is None:
            del params[key]
        broken.append(data)
    broken.append({**HANDOVER, "safety_distance": "0.5"})
    for plan in broken:
        assert not validator.is_valid(plan), plan


def test_convert_round_trips(tmp_path, capsys):
    for path in PLANS:
        text, back = tmp_path / f"{path.stem}.txt", tmp_path / f"{path.stem}.json"
        assert main(["convert", str(path), "-o", str(text)]) == 0
        assert main(["convert", str(text), "-o", str(back)]) == 0
        assert load_plan(back).plan == load_plan(path).plan
        again = tmp_path / f"{path.stem}.again.txt"
        assert main(["convert", str(back), "--to", "text", "-o", str(again)]) == 0
        assert again.read_text(encoding="utf-8") == text.read_text(encoding="utf-8")
    assert main(["convert", str(EXAMPLES / "package_handover.json"), "--to", "text"]) == 0
    out = capsys.readouterr().out
    assert out == (EXAMPLES / "package_handover.txt").read_text(encoding="utf-8")
    assert main(["convert", str(EXAMPLES / "package_handover.json"), "--to", "yaml"]) == 2
    assert capsys.readouterr().err.strip() == "error: --to must be json or text, not 'yaml'"


def test_warnings_do_not_stop_a_plan(tmp_path, capsys):
    path = _write_plan(tmp_path, lambda d: d["vehicles"].append({"id": "usv", "type": "USV"}))
    code, out, err = _run(capsys, "summary", str(path))
    assert code == 0 and out
    assert re.fullmatch(
        rf"warning: {re.escape(str(path))}:\d+:\d+: vehicles\[2\]: vehicle 'usv' has no mission\n",
        err,
    )


@pytest.mark.parametrize(
    ("name", "code"),
    [
        ("package_handover", 0),
        ("three_vehicles", 0),
        ("guarded_same_target", 0),
        ("mutual_wait", 1),
        ("same_target", 1),
    ],
)
def test_examples_show_what_their_readme_says(capsys, name, code):
    got, out, err = _run(capsys, "verify", str(EXAMPLES / f"{name}.json"))
    assert got == code, out + err
    assert ("VIOLATED" in out) == (code == 1)


def test_json_nested_too_deeply(tmp_path, capsys):
    path = tmp_path / "deep.json"
    path.write_text('{"vehicles": ' + "[" * 100_000 + "]" * 100_000 + "}", encoding="utf-8")
    assert _one_error(capsys, path) == f"error: {path}: malformed JSON: nested too deeply"
