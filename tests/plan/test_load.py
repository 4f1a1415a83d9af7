"""The plan readers: located errors, positions of plan parts, forms, warnings."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from grafcet2smv.errors import EXIT_BAD_INPUT, PlanError, PlanSyntaxError
from grafcet2smv.plan.jsonpos import find_problem, format_path, line_col, locate
from grafcet2smv.plan.load import detect_form, load_plan, parse_json_text, parse_plan_json

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_errors_are_input_errors_with_exit_code_2():
    with pytest.raises(PlanSyntaxError) as info:
        parse_json_text('{"a": NaN}', source="p.json")
    err = info.value
    assert isinstance(err, PlanError) and isinstance(err, ValueError)
    assert err.exit_code == EXIT_BAD_INPUT
    assert (err.path, err.line, err.column) == ("a", 1, 7)
    assert str(err) == "p.json:1:7: a: non-finite number NaN is not allowed"


@pytest.mark.parametrize(
    ("text", "path", "offset", "message"),
    [
        ('{"a": [1, {"b": 2, "b": 3}]}', ("a", 1, "b"), 19, "duplicate key 'b'"),
        (
            '{"s": "NaN", "x": [0, -Infinity]}',
            ("x", 1),
            22,
            "non-finite number -Infinity is not allowed",
        ),
        ('{"x": 1.5e400}', ("x",), 6, "number 1.5e400 is out of range (not finite)"),
        ('{"x": 1.5e300, "y": "a\\"NaN"}', None, None, None),
    ],
)
def test_find_problem(text, path, offset, message):
    found = find_problem(text)
    if path is None:
        assert found is None
    else:
        assert found == (path, offset, message)


def test_locate_and_format_path():
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    line, col = locate(text, ("missions", 1, "commands", 0, "conditions", 0))
    assert text.split("\n")[line - 1][col - 1 :].startswith('"ugv_drop"')
    assert locate(text, ("missions", 7)) == locate(text, ("missions",))  # deepest existing parent
    assert format_path(("missions", 1, "commands", 0)) == "missions[1].commands[0]"
    assert line_col("ab\ncd", 4) == (2, 2)


def test_loaded_plan_finds_its_commands():
    lp = load_plan(EXAMPLES / "package_handover.json")
    assert lp.form == "json" and lp.warnings == ()
    assert lp.command_path("uav_takeoff") == ("missions", 1, "commands", 0)
    line = lp.line_of(lp.command_path("uav_takeoff"))
    assert '"uav_takeoff"' in lp.text.split("\n")[line - 1]
    lt = load_plan(EXAMPLES / "package_handover.txt")
    assert lt.form == "text"
    line = lt.line_of(lt.command_path("uav_takeoff"))
    assert lt.text.split("\n")[line - 1].strip().startswith("takeOff uav id=uav_takeoff")


def test_detect_form():
    assert detect_form("{}", "a.json") == "json"
    assert detect_form("0: start ugv", "a.txt") == "text"
    assert detect_form('  {"vehicles": []}') == "json"
    assert detect_form("vehicle ugv UGV") == "text"


def test_byte_order_mark_and_crlf_are_accepted(tmp_path):
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode("utf-8"))
    assert load_plan(path).plan == load_plan(EXAMPLES / "package_handover.json").plan
    listing = (EXAMPLES / "package_handover.txt").read_text(encoding="utf-8")
    path = tmp_path / "crlf.txt"
    path.write_bytes(listing.replace("\n", "\r\n").encode("utf-8"))
    assert load_plan(path).plan == load_plan(EXAMPLES / "package_handover.json").plan


def test_idle_vehicle_is_a_warning():
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    text = text.replace(
        '{"id": "uav", "type": "UAV"}', '{"id": "uav", "type": "UAV"}, {"id": "usv", "type": "USV"}'
    )
    lp = parse_plan_json(text, "p.json")
    (w,) = lp.warnings
    assert (w.path, w.message) == ("vehicles[2]", "vehicle 'usv' has no mission")
    assert (w.line, w.column) == (7, 35)  # the line of the uav, where usv was added


def test_one_mission_per_vehicle():
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    text = text.replace('{"vehicle": "uav", "commands"', '{"vehicle": "ugv", "commands"')
    with pytest.raises(PlanError) as info:
        parse_plan_json(text, "p.json")
    assert info.value.path == "missions[1].vehicle"
    assert "already has a mission (missions[0])" in info.value.message


def test_size_limit_can_be_raised(tmp_path, monkeypatch):
    path = tmp_path / "p.json"
    path.write_text(
        (EXAMPLES / "package_handover.json").read_text(encoding="utf-8"), encoding="utf-8"
    )
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", "100")
    with pytest.raises(PlanError, match="above the 100 bytes limit"):
        load_plan(path)
    monkeypatch.setenv("GRAFCET2SMV_MAX_PLAN_BYTES", "1000000")
    assert load_plan(path).plan.name == "package-handover"


def test_unreadable_file_is_an_input_error(tmp_path, monkeypatch):
    path = tmp_path / "p.json"
    path.write_text("{}", encoding="utf-8")

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(PlanError) as info:
        load_plan(path)
    assert str(info.value) == f"{path}: cannot read: Permission denied"


def test_other_errors_are_counted_once_each():
    text = (EXAMPLES / "package_handover.json").read_text(encoding="utf-8")
    bad = text.replace('"type": "UGV"', '"type": 5').replace('"type": "UAV"', '"type": 6')
    with pytest.raises(PlanError) as info:
        parse_plan_json(bad)
    assert info.value.path == "vehicles[0].type"
    assert info.value.message == "must be a valid string (and 1 more error)"
    one = text.replace('"vel": 1.0', '"vel": [1]', 1)  # four union members fail, one error
    with pytest.raises(PlanError) as info:
        parse_plan_json(one)
    assert info.value.message == "must be a number, a string or a boolean"
