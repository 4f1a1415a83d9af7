"""Hostile AGRAFE .grafcet files through the CLI: one located ``error:`` line, exit 2."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.grafcet.agrafe_xmi import (
    HEAD,
    TAIL,
    arc,
    decl,
    document,
    p,
    partial,
    step,
    transition,
    true,
    var,
)
from tests.hostile.helpers import cli, one_error

GOOD = document(
    decl("a"),
    partial(
        step(1, True)
        + step(2)
        + transition(1, var(0))
        + transition(2, true())
        + arc(p(0, "steps", 0), p(0, "transitions", 0))
        + arc(p(0, "transitions", 0), p(0, "steps", 1))
        + arc(p(0, "steps", 1), p(0, "transitions", 1))
        + arc(p(0, "transitions", 1), p(0, "steps", 0))
    ),
)


def _run(tmp_path: Path, text: str | bytes, *extra: str) -> tuple[int, str, str, Path]:
    path = tmp_path / "m.grafcet"
    if isinstance(text, str):
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(text)
    code, out, err = cli("import", str(path), "-o", str(tmp_path / "out.grafcet.json"), *extra)
    return code, out, err, path


def _line_of(text: str, fragment: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if fragment in line)


def test_a_good_file_imports_and_its_json_checks(tmp_path: Path) -> None:
    code, _, err, _ = _run(tmp_path, GOOD)
    assert code == 0, err
    out = tmp_path / "out.grafcet.json"
    code, stdout, err = cli("summary", str(out))
    assert code == 0 and "G1_S1 (initial)" in stdout, err
    code, stdout, err = cli(
        "check", str(tmp_path / "m.grafcet"), "--ctl", "AG !(step(G1_S1) & step(G1_S2))"
    )
    assert code == 0, err + stdout


def test_broken_xml(tmp_path: Path) -> None:
    text = GOOD.replace(
        '<steps xsi:type="grafcet:Step" id="2"/>', '<steps xsi:type="grafcet:Step" id="2">'
    )
    code, _, err, path = _run(tmp_path, text)
    one_error(code, err, f"{path}:", "not well-formed XML")


def test_dangling_reference(tmp_path: Path) -> None:
    text = GOOD.replace(f'target="{p(0, "steps", 1)}"', 'target="//@partialGrafcets.0/@steps.9"')
    code, _, err, path = _run(tmp_path, text)
    line = _line_of(text, "@steps.9")
    one_error(code, err, f"{path}:{line}:5: //@partialGrafcets.0/@arcs.1:", "dangling reference")


def test_unknown_xsi_type(tmp_path: Path) -> None:
    text = GOOD.replace('xsi:type="terms:BooleanConstant"', 'xsi:type="terms:Modulo"')
    code, _, err, path = _run(tmp_path, text)
    one_error(
        code, err, "//@partialGrafcets.0/@transitions.1/@term:", "unknown term type", "terms:Modulo"
    )
    text = GOOD.replace('xsi:type="grafcet:Step" id="2"', 'xsi:type="grafcet:MacroStep" id="2"')
    code, _, err, path = _run(tmp_path, text)
    one_error(
        code,
        err,
        f"{path}:{_line_of(text, 'MacroStep')}:5: //@partialGrafcets.0/@steps.1:",
        "unknown step type",
    )


def test_billion_laughs(tmp_path: Path) -> None:
    text = (
        '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
        + "".join(
            f' <!ENTITY lol{i} "{("&lol" + str(i - 1) + ";") * 10 if i > 1 else "&lol;" * 10}">\n'
            for i in range(1, 10)
        )
        + ']>\n<grafcet:Grafcet xmlns:grafcet="http://www.example.org/grafcet">&lol9;</grafcet:Grafcet>\n'
    )
    code, _, err, path = _run(tmp_path, text)
    one_error(code, err, f"{path}:2:1:", "DTD", "refused")


def test_external_entity(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("secret")
    text = (
        f'<?xml version="1.0"?>\n<!DOCTYPE g [<!ENTITY x SYSTEM "file://{secret}">]>\n'
        '<grafcet:Grafcet xmlns:grafcet="http://www.example.org/grafcet">&x;</grafcet:Grafcet>\n'
    )
    code, _, err, path = _run(tmp_path, text)
    msg = one_error(code, err, f"{path}:2:1:", "refused")
    assert "secret" not in msg.replace(str(secret), "")


def test_an_entity_without_a_doctype_is_refused_before_parsing(tmp_path: Path) -> None:
    text = GOOD.replace(
        "<variableDeclarationContainer>", "<variableDeclarationContainer><!ENTITY x 'y'>"
    )
    code, _, err, path = _run(tmp_path, text)
    one_error(code, err, f"{path}:{_line_of(text, '<!ENTITY')}:", "entity declaration")


def test_a_100_mb_file_is_refused_without_being_read(tmp_path: Path) -> None:
    path = tmp_path / "big.grafcet"
    with path.open("wb") as f:
        f.truncate(100 * 1024 * 1024)  # sparse: 100 MB that cost no disk
    code, _, err = cli("import", str(path))
    one_error(code, err, f"{path}:1:1:", "larger than", "GRAFCET2SMV_MAX_XMI_BYTES")


def test_the_bound_is_on_the_bytes_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GRAFCET2SMV_MAX_XMI_BYTES", "100")
    code, _, err, path = _run(tmp_path, GOOD)
    one_error(code, err, f"{path}:1:1:", "larger than the 100 byte limit")
    monkeypatch.setenv("GRAFCET2SMV_MAX_XMI_BYTES", "ten")
    code, _, err, path = _run(tmp_path, GOOD)
    one_error(code, err, "GRAFCET2SMV_MAX_XMI_BYTES must be a whole number")


def test_deep_nesting(tmp_path: Path) -> None:
    deep = 300
    text = HEAD.format(attrs="") + "<a>" * deep + "</a>" * deep + TAIL
    code, _, err, path = _run(tmp_path, text)
    one_error(code, err, f"{path}:", "not well-formed XML", "depth")
    # terms nested within the XML depth limit, above the expression limit
    term = (
        '<subterm xsi:type="terms:Not">' * 150
        + '<subterm xsi:type="terms:BooleanConstant"/>'
        + "</subterm>" * 150
    )
    text = GOOD.replace(
        '<term xsi:type="terms:BooleanConstant" value="true"/>',
        f'<term xsi:type="terms:Not">{term}</term>',
    )
    code, _, err, path = _run(tmp_path, text)
    one_error(code, err, f"{path}:", "terms nest deeper than 100 levels")


@pytest.mark.parametrize(
    "old, new, fragment",
    [
        ('id="1" initial="true"', 'id="1" initial="yes"', "initial='yes' is not a Boolean"),
        (
            '<steps xsi:type="grafcet:Step" id="2"/>',
            '<steps xsi:type="grafcet:Step" id="x"/>',
            "id='x' is not an integer",
        ),
        ('value="true"', 'value="abc"', "value='abc' is not a Boolean"),
        (
            '<steps xsi:type="grafcet:Step" id="2"/>',
            '<steps xsi:type="grafcet:Step" id="1"/>',
            "duplicate step id 1",
        ),
        (
            '<transitions id="1">',
            '<transitions id="1" delayTime="soon" timeConditionType="timeDelayed">',
            "delayTime='soon'",
        ),
        (
            'variableDeclarations name="a"',
            'variableDeclarations name="a" variableDeclarationType="sometimes"',
            "expected one of input",
        ),
    ],
)
def test_wrong_attribute_values(tmp_path: Path, old: str, new: str, fragment: str) -> None:
    assert old in GOOD
    text = GOOD.replace(old, new, 1)
    code, _, err, path = _run(tmp_path, text)
    line = _line_of(text, new)
    one_error(code, err, f"{path}:{line}:", fragment)


def test_integer_constant_value_abc(tmp_path: Path) -> None:
    text = GOOD.replace(
        '<term xsi:type="terms:BooleanConstant" value="true"/>',
        '<term xsi:type="terms:LessThan"><subterm xsi:type="terms:IntegerConstant" value="abc"/>'
        '<subterm xsi:type="terms:IntegerConstant" value="2"/></term>',
    )
    code, _, err, path = _run(tmp_path, text)
    one_error(
        code,
        err,
        "//@partialGrafcets.0/@transitions.1/@term/@subterm.0:",
        "value='abc' is not an integer",
    )


@pytest.mark.parametrize(
    "spec, fragment",
    [
        ("n=0..x", "expected NAME=LO..HI"),
        ("n=\u0660..\u0663", "expected NAME=LO..HI"),  # Arabic-Indic digits are not 0..3
        ("n=5..1", "the range is empty"),
        ("zz=0..3", "names no variable"),
        ("a=0..3", "is Boolean"),
    ],
)
def test_bad_int_ranges(tmp_path: Path, spec: str, fragment: str) -> None:
    code, _, err, _ = _run(tmp_path, GOOD, "--int-range", spec)
    one_error(code, err, fragment)


def test_not_a_grafcet_document(tmp_path: Path) -> None:
    code, _, err, path = _run(tmp_path, '<?xml version="1.0"?>\n<plan/>\n')
    one_error(code, err, f"{path}:2:1:", "not a grafcet:Grafcet")
    code, _, err, path = _run(tmp_path, b"\xff\xfe\x00garbage")
    one_error(code, err, f"{path}:", "not well-formed XML")
    code, _, err = cli("import", str(tmp_path))
    one_error(code, err, "import reads AGRAFE .grafcet files")
    folder = tmp_path / "dir.grafcet"
    folder.mkdir()
    code, _, err = cli("import", str(folder))
    one_error(code, err, f"{folder}:", "is a folder, not a GRAFCET model file")
    code, _, err = cli("import", str(tmp_path / "none.grafcet"))
    one_error(code, err, "no such file")
    assert not os.path.exists(tmp_path / "out.grafcet.json")


def test_nested_boolean_equalities_that_would_blow_up_are_refused(tmp_path: Path) -> None:
    from tests.grafcet.agrafe_xmi import op, sub

    term = var(0)
    for _ in range(40):  # each Boolean Equality writes its sides twice: 2**40 as a tree
        term = op("Equality", sub(term), sub(var(0)))
    text = GOOD.replace('<term xsi:type="terms:BooleanConstant" value="true"/>', term)
    code, _, err, path = _run(tmp_path, text)
    one_error(
        code, err, f"{path}:", "//@partialGrafcets.0/@transitions.1/@term:", "expands to more than"
    )


@pytest.mark.parametrize("to", ["smv", "gal"])
def test_integer_inputs_are_exported_and_checked_but_refused_by_compact_exports(
    tmp_path: Path, to: str
) -> None:
    corpus = Path(__file__).resolve().parents[1] / "data" / "agrafe"
    model = corpus / "exclusiveSelectionOfSequences__exclusiveSelectionOfSequences.grafcet"
    out_file = tmp_path / f"m.{to}"
    code, _, err = cli("export", str(model), "--to", to, "-o", str(out_file))
    assert code == 0 and "Traceback" not in err, err
    assert "i_e1" in out_file.read_text(encoding="utf-8")
    code, _, err = cli(
        "export", str(model), "--to", to, "--encoding", "compact", "-o", str(out_file)
    )
    one_error(code, err, "input e1 is an integer", "--encoding micro")
    code, out, err = cli(
        "check", str(model), "--ctl", "AG !(step(GlobalGrafcet_S2) & step(GlobalGrafcet_S3))"
    )
    assert "Traceback" not in err and code == 0 and out.startswith("HOLDS"), out + err
