"""Long rules: the join order and the safety check are linear, and give the greedy answer."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grafcet2smv.cli.main import main
from grafcet2smv.errors import InputError
from grafcet2smv.runtime.builtins import builtin_table
from grafcet2smv.runtime.engine import _cost, join_order
from grafcet2smv.runtime.parser import parse_rules
from grafcet2smv.runtime.syntax import Atom, Kind, Rule, Variable

HEADER = """prefix swrlb: <http://www.w3.org/2003/11/swrlb#>
class UGV, RestrictedArea
objectproperty hasPosition
dataproperty Velocity, Fault
actuator Velocity
fault Fault
builtin swrlb:multiply, swrlb:add, swrlb:lessThan
"""


def greedy(rule: Rule, kinds: dict[str, Kind]) -> tuple[Atom, ...]:
    """The join order by its definition: cost every remaining atom at every pick."""
    table = builtin_table()
    bound: set[Variable] = set()
    rest, order = list(rule.body), []
    while rest:
        ready = [
            (c, i)
            for i, a in enumerate(rest)
            if (c := _cost(a, kinds[a.predicate], bound, table)) is not None
        ]
        _, i = min(ready)
        order.append(rest.pop(i))
        bound.update(order[-1].variables())
    return tuple(order)


variables = st.sampled_from([f"?x{i}" for i in range(6)])
terms = st.one_of(variables, variables, st.sampled_from(["1.0", '"s"', "UGV1"]))
atoms = st.one_of(
    st.builds(lambda v: f"UGV({v})", variables),
    st.builds(lambda s, o: f"hasPosition({s}, {o})", variables, variables),
    st.builds(lambda s, o: f"Velocity({s}, {o})", variables, terms),
    st.builds(lambda r, a, b: f"swrlb:multiply({r}, {a}, {b})", variables, terms, terms),
    st.builds(lambda a, b: f"swrlb:lessThan({a}, {b})", terms, terms),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(atoms, min_size=1, max_size=12))
def test_join_order_is_the_greedy_order(body: list[str]) -> None:
    text = HEADER + f"R: {' ^ '.join(body)} -> Fault(?x0, \"f\")\n"
    try:
        rs = parse_rules(text)
    except InputError:  # unsafe or ill-typed: the parser refused it, nothing to order
        return
    rule = rs.rules[0]
    assert join_order(rule, rs.vocabulary.kinds) == greedy(rule, rs.vocabulary.kinds)


def test_safety_check_matches_the_fixpoint_on_a_builtin_chain(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # each builtin reads the output of the one written after it: one builtin binds per pass
    n = 3000
    chain = " ^ ".join(f"swrlb:multiply(?s{i + 1}, 0.5, ?s{i})" for i in reversed(range(n)))
    ok = tmp_path / "chain.swrl"
    ok.write_text(HEADER + f"R1: Velocity(?v, ?s0) ^ {chain} -> Velocity(?v, ?s{n})\n")
    t = time.perf_counter()
    assert main(["rules", "check", str(ok)]) == 0
    assert time.perf_counter() - t < 30  # the former re-scan took minutes
    assert capsys.readouterr().out.count("swrlb:multiply") >= 2 * n
    # break the chain at ?s1500: the first builtin that cannot run (in body order) is named
    broken = tmp_path / "broken.swrl"
    broken.write_text(
        HEADER
        + "R1: Velocity(?v, ?s0) ^ "
        + chain.replace("(?s1501, 0.5, ?s1500)", "(?s1501, 0.5, ?t)")
        + f" -> Velocity(?v, ?s{n})\n"
    )
    assert main(["rules", "check", str(broken)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: {broken}:8:") and "rule R1 is unsafe: ?s3000, ?s" in err


def test_rules_check_of_a_rule_of_10000_atoms(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    n = 10_000
    body = " ^ ".join(["UGV(?v)"] * (n - 1) + ["Velocity(?v, ?s)"])
    path = tmp_path / "long.swrl"
    path.write_text(HEADER + f"R1: {body} -> Velocity(?v, 0.0)\n")
    t = time.perf_counter()
    assert main(["rules", "check", str(path)]) == 0
    assert time.perf_counter() - t < 30  # was 94 s (every atom costed at every pick)
    order = capsys.readouterr().out.split("join order: ")[1].strip().split(", ")
    assert order == ["UGV"] * (n - 1) + ["Velocity"]
