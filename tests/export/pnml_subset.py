"""Read a PNML P/T net and MCC property files, and play the net (tests only)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lxml import etree

PNML_NS = "{http://www.pnml.org/version-2009/grammar/pnml}"
MCC_NS = "{http://mcc.lip6.fr/}"
GRAMMAR = Path(__file__).resolve().parents[1] / "data/pnml-grammar-2009/ptnet.pntd"


def validate(text: str) -> None:
    """Raise unless ``text`` is valid against the PNML 2009 P/T net grammar (RELAX NG)."""
    grammar = etree.RelaxNG(etree.parse(str(GRAMMAR)))
    grammar.assertValid(etree.fromstring(text.encode()))


@dataclass(frozen=True)
class Net:
    places: dict[str, int]  # id -> initial marking
    place_names: dict[str, str]
    transitions: dict[str, str]  # id -> name
    pre: dict[str, tuple[str, ...]]
    post: dict[str, tuple[str, ...]]


def parse_pnml(text: str) -> Net:
    root = etree.fromstring(text.encode())
    places, names, trans = {}, {}, {}
    pre: dict[str, list[str]] = {}
    post: dict[str, list[str]] = {}
    for p in root.iter(PNML_NS + "place"):
        m = p.find(f"{PNML_NS}initialMarking/{PNML_NS}text")
        places[p.get("id")] = int(m.text) if m is not None else 0
        names[p.get("id")] = p.find(f"{PNML_NS}name/{PNML_NS}text").text
    for t in root.iter(PNML_NS + "transition"):
        trans[t.get("id")] = t.find(f"{PNML_NS}name/{PNML_NS}text").text
        pre[t.get("id")], post[t.get("id")] = [], []
    for a in root.iter(PNML_NS + "arc"):
        src, dst = a.get("source"), a.get("target")
        assert a.find(f"{PNML_NS}inscription/{PNML_NS}text").text == "1"
        if src in trans:
            post[src].append(dst)
        else:
            pre[dst].append(src)
    return Net(
        places,
        names,
        trans,
        {k: tuple(v) for k, v in pre.items()},
        {k: tuple(v) for k, v in post.items()},
    )


Marking = tuple[tuple[str, int], ...]


def reachable(net: Net) -> tuple[set[Marking], dict[Marking, list[Marking]]]:
    """Return the reachable markings (dead ones stutter, the MCC convention) and successors."""
    init = tuple(sorted(net.places.items()))
    seen, todo = {init}, [init]
    succ: dict[Marking, list[Marking]] = {}
    while todo:
        m = todo.pop()
        d = dict(m)
        out = []
        for t in net.transitions:
            if all(d[p] >= net.pre[t].count(p) for p in net.pre[t]):
                nd = dict(d)
                for p in net.pre[t]:
                    nd[p] -= 1
                for p in net.post[t]:
                    nd[p] += 1
                assert all(v <= 1 for v in nd.values()), "the net must be 1-safe"
                out.append(tuple(sorted(nd.items())))
        succ[m] = out or [m]
        for x in succ[m]:
            if x not in seen:
                seen.add(x)
                todo.append(x)
    return seen, succ


def _formula(el: Any) -> Any:
    tag = el.tag.replace(MCC_NS, "")
    kids = list(el)
    if tag in ("all-paths", "exists-path"):
        (inner,) = kids
        itag = inner.tag.replace(MCC_NS, "")
        op = {
            ("all-paths", "globally"): "AG",
            ("exists-path", "finally"): "EF",
            ("all-paths", "finally"): "AF",
            ("exists-path", "globally"): "EG",
            ("all-paths", "next"): "AX",
            ("exists-path", "next"): "EX",
        }[(tag, itag)]
        (arg,) = list(inner)
        return (op, _formula(arg))
    if tag == "negation":
        (arg,) = kids
        return ("!", _formula(arg))
    if tag in ("conjunction", "disjunction"):
        assert len(kids) >= 2, "MCC conjunction/disjunction need two operands"
        e = _formula(kids[0])
        for k in kids[1:]:
            e = ("&" if tag == "conjunction" else "|", e, _formula(k))
        return e
    if tag == "integer-le":
        a, b = kids
        return ("le", _int(a), _int(b))
    raise ValueError(f"unexpected MCC element {tag}")


def _int(el: Any) -> Any:
    tag = el.tag.replace(MCC_NS, "")
    if tag == "integer-constant":
        return ("const", int(el.text))
    if tag == "tokens-count":
        return ("tokens", tuple(p.text for p in el))
    raise ValueError(tag)


def parse_properties(text: str) -> list[tuple[str, str, Any]]:
    """Return (id, description, formula AST) of an MCC property-set file."""
    root = etree.fromstring(text.encode())
    assert root.tag == MCC_NS + "property-set"
    out = []
    for p in root.findall(MCC_NS + "property"):
        (formula,) = list(p.find(MCC_NS + "formula"))
        out.append(
            (p.find(MCC_NS + "id").text, p.find(MCC_NS + "description").text, _formula(formula))
        )
    return out


def label(marking: Any, e: Any) -> bool:
    d = dict(marking)

    def val(x: Any) -> int:
        return x[1] if x[0] == "const" else sum(d[p] for p in x[1])

    op = e[0]
    if op == "le":
        return val(e[1]) <= val(e[2])
    if op == "!":
        return not label(marking, e[1])
    if op == "&":
        return label(marking, e[1]) and label(marking, e[2])
    if op == "|":
        return label(marking, e[1]) or label(marking, e[2])
    raise AssertionError(e)
