"""``grafcet2smv render`` as a user runs it: files, formats, errors."""

from __future__ import annotations

from grafcet2smv.cli.main import main
from grafcet2smv.grafcet.io import load_grafcet
from grafcet2smv.render.svg import render_svg
from tests.render.helpers import EXAMPLES, find, parse, plan_grafcet
from tests.render.models import sync_grafcet


def test_render_plan_to_svg_file(tmp_path, capsys):
    out = tmp_path / "sub" / "model.svg"
    assert main(["render", str(EXAMPLES / "package_handover.json"), "-o", str(out)]) == 0
    pg = plan_grafcet(EXAMPLES / "package_handover.json")
    assert out.read_text(encoding="utf-8") == render_svg(pg.grafcet, pg.trace, plan=pg.plan)
    assert capsys.readouterr().err == ""


def test_render_listing_gives_the_same_drawing_as_json(tmp_path):
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    assert main(["render", str(EXAMPLES / "package_handover.json"), "-o", str(a)]) == 0
    assert main(["render", str(EXAMPLES / "package_handover.txt"), "-o", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()


def test_format_from_suffix_and_option(tmp_path, capsys):
    dot = tmp_path / "model.dot"
    assert main(["render", str(EXAMPLES / "mutual_wait.json"), "-o", str(dot)]) == 0
    assert dot.read_text(encoding="utf-8").startswith('digraph "mutual-wait"')
    assert main(["render", str(EXAMPLES / "mutual_wait.json"), "--format", "dot"]) == 0
    assert capsys.readouterr().out.startswith('digraph "mutual-wait"')
    assert main(["render", str(EXAMPLES / "mutual_wait.json")]) == 0
    assert capsys.readouterr().out.startswith("<?xml")


def test_bare_grafcet_model(tmp_path):
    path = EXAMPLES / "press_cell.grafcet.json"
    assert load_grafcet(path) == sync_grafcet()
    out = tmp_path / "cell.svg"
    assert main(["render", str(path), "-o", str(out)]) == 0
    root = parse(out.read_text(encoding="utf-8"))
    assert len(find(root, "sync", "line")) == 4
    assert find(root, "head", "text") == []  # no missions, no vehicle heads


def test_bad_format_and_missing_file(tmp_path, capsys):
    assert main(["render", str(EXAMPLES / "mutual_wait.json"), "--format", "png"]) == 2
    err = capsys.readouterr().err
    assert err.count("error:") == 1 and "--format must be svg or dot" in err
    assert main(["render", str(tmp_path / "nope.json")]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"error: {tmp_path / 'nope.json'}: no such file"
