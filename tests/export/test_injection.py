"""No command id, vehicle id or plan name can change the meaning of an exported file."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from grafcet2smv.check.base import Target
from grafcet2smv.export.gal import export_gal
from grafcet2smv.export.pnml import export_pnml
from grafcet2smv.export.smv import export_smv
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

from .gal_subset import parse_ctl_file, parse_gal, parse_prop
from .hostile import HOSTILE, hostile_plan, hostile_queries
from .pnml_subset import PNML_NS, parse_pnml, parse_properties, validate
from .smv_subset import parse_smv

KEYWORDS = set(
    "MODULE VAR DEFINE ASSIGN CTLSPEC INVARSPEC NAME FAIRNESS JUSTICE TRUE FALSE case esac init"
    " next boolean gal int transition label self if else abort true false AG EF EX AX AF EG E A U"
    " property invariant reachable never".split()
)


def _targets(tmp_path: Path) -> tuple[Target, list[object], Target, list[object]]:
    out = []
    for benign in (False, True):
        plan = load_plan(hostile_plan(tmp_path, benign)).plan
        pg = plan_to_grafcet(plan)
        ids = [c.id for m in plan.missions for c in m.commands]
        target = Target.of_plan(pg)
        out += [
            target,
            hostile_queries(target, ids, (plan.missions[0].vehicle, plan.missions[1].vehicle)),
        ]
    return out[0], out[1], out[2], out[3]


def _code(text: str, marker: str) -> str:
    """Return ``text`` without its comments (``marker`` to end of line)."""
    return "\n".join(line.split(marker, 1)[0] for line in text.splitlines())


def _shape(text: str) -> str:
    """Return the text with every identifier and number (not keywords) replaced: its structure."""
    return re.sub(
        r"[A-Za-z_][A-Za-z0-9_]*|[0-9]+",
        lambda m: m.group() if m.group() in KEYWORDS else "N",
        text,
    )


def test_smv_injection(tmp_path: Path) -> None:
    hostile, hq, benign, bq = _targets(tmp_path)
    ex, ref = export_smv(hostile, hq, "commands-finish"), export_smv(benign, bq, "commands-finish")  # type: ignore[arg-type]
    assert ex.text.isascii() and "\r" not in ex.text
    code = _code(ex.text, "--")
    assert len(re.findall(r"\b(CTLSPEC|INVARSPEC)\b", code)) == len(hq)  # one spec per query
    assert _shape(code) == _shape(_code(ref.text, "--"))  # same keywords and punctuation
    assert "{{ 7*7 }}" in ex.text  # user text is never a template
    m, mr = parse_smv(ex.text), parse_smv(ref.text)
    assert (len(m.vars), len(m.defines), len(m.nexts), len(m.fairness)) == (
        len(mr.vars),
        len(mr.defines),
        len(mr.nexts),
        len(mr.fairness),
    )
    assert [k for k, _, _ in m.specs] == [k for k, _, _ in mr.specs]
    assert {el.name for el in ex.backmap.values() if el.kind == "property"} == {q.id for q in hq}  # type: ignore[attr-defined]
    assert any(h.split("\n")[0] in el.name for h in HOSTILE for el in ex.backmap.values())


def test_gal_injection(tmp_path: Path) -> None:
    hostile, hq, benign, bq = _targets(tmp_path)
    ex, ref = export_gal(hostile, hq, "none"), export_gal(benign, bq, "none")  # type: ignore[arg-type]
    for suffix in ("", ".ctl", ".prop"):
        text = ex.text if suffix == "" else ex.companions[suffix]
        ref_text = ref.text if suffix == "" else ref.companions[suffix]
        assert text.isascii()
        marker = "//" if suffix == "" else "#"
        code = _code(text, marker) if suffix != ".prop" else "\n".join(text.splitlines()[1:])
        assert _shape(code) == _shape(
            _code(ref_text, marker) if suffix != ".prop" else "\n".join(ref_text.splitlines()[1:])
        )
    g, gr = parse_gal(ex.text), parse_gal(ref.text)
    assert len(g.vars) == len(gr.vars) and [t.label is None for t in g.transitions] == [
        t.label is None for t in gr.transitions
    ]
    assert len(parse_ctl_file(ex.companions[".ctl"])) == len(parse_ctl_file(ref.companions[".ctl"]))
    assert len(parse_prop(ex.companions[".prop"])) == 2


def test_pnml_injection(tmp_path: Path) -> None:
    hostile, hq, benign, bq = _targets(tmp_path)
    ex, ref = export_pnml(hostile, hq, "none"), export_pnml(benign, bq, "none")  # type: ignore[arg-type]
    validate(ex.text)
    net, nr = parse_pnml(ex.text), parse_pnml(ref.text)
    assert (len(net.places), len(net.transitions)) == (len(nr.places), len(nr.transitions))
    assert [(len(net.pre[t]), len(net.post[t])) for t in net.transitions] == [
        (len(nr.pre[t]), len(nr.post[t])) for t in nr.transitions
    ]
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", i) for i in [*net.places, *net.transitions])
    names = " ".join(net.place_names.values())
    assert (
        HOSTILE[1] in names and HOSTILE[2] in names and "{{ 7*7 }}" in names
    )  # kept verbatim, escaped
    from lxml import etree

    root = etree.fromstring(ex.text.encode())
    assert [e.tag for e in root.iter()] == [
        e.tag for e in etree.fromstring(ref.text.encode()).iter()
    ]
    assert not root.findall(f".//{PNML_NS}place[@id='evil']")
    for suffix, text in ex.companions.items():
        props = parse_properties(text)
        assert len(props) == len(parse_properties(ref.companions[suffix]))
        assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", pid) for pid, _, _ in props)
    descs = [d for text in ex.companions.values() for _, d, _ in parse_properties(text)]
    assert any(HOSTILE[0] in d for d in descs)


@pytest.mark.parametrize("text", HOSTILE)
def test_comments_cannot_be_closed(text: str) -> None:
    from grafcet2smv.export.names import comment

    c = comment(text)
    assert (
        c.isascii() and "\n" not in c and "\r" not in c and all(0x20 <= ord(ch) < 0x7F for ch in c)
    )
