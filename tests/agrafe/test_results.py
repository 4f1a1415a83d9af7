"""AGRAFE's result files are read strictly: every shape it prints, and nothing else."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from grafcet2smv.errors import InputError
from grafcet2smv.verify.agrafe_results import load_result, parse_result

CONCURRENCY = """Reachability and Concurrency analysis:

Partial Grafcet de.hsu.grafcet.staticAnalysis.hypergraf.Subgraf@10ddfcd8
 Dependency: G2 - with initialization type enclosed:
reachable steps: [s21, s22]
concurrent steps:
s21: []
s22: []
concurrent statements:
t21: null
s21: []
Partial Grafcet de.hsu.grafcet.staticAnalysis.hypergraf.Subgraf@1e1a116b
 Dependency: G1 - with initialization type initialStep:
reachable steps: [1, 2, 6]
concurrent steps:
2: [6]
6: [2]


 global Concurrncy:
2:  [6]
6:  [2, 21]
1:  []
"""

ABSTRACT = """

#################  Final interfaces  ###############
===== G1 =====
Variables: \tx\t
Step 2: \t[1.0,1.0]\t

#################  Final abstract values  ###############
===== G1 =====
===== G1 (0) =====
Variables: \tdummy\tx\t
Step 1: \t[-0.0,0.0]\t[-0.0,Infinity]\t
Step 3: \t[1.0,-1.0]\t[1.0,-1.0]\t
Tran 2: \t[1.0,-1.0]\t[-0.0,0.0]\t
===== G2 =====
Variables: \tdummy\tx\t
Step 3: \t[-0.0,0.0]  [2.0,2.0]
"""

VERDICTS = """

== Results FlawedTransitionDetecter: ==
ERROR: Transition 21 always fires.
ERROR: Transition 4 never fires.

== Results HierarchicalConflictDetecter: ==
The following conflicts between hierarchies were detected:
Hierarchy forced associated to step 5 is in conflict with enclosed associated to step 6

== Results RaceConditionDetecter: ==
The following race conditions were detected:
Action StAction [activation, val=IntegerConstantImpl, var=x, in=G2] is in conflict with StAction [deactivation, val=IntegerConstantImpl, var=x, in=G1]

== Results TransientRunDetecter: ==
Caution: Results might be unsound.
The following steps might be transient: [s3, 2]ErrorError"""


def _as_printed(text: str) -> str:
    """Return ``text`` with the trailing blanks AGRAFE prints after titles and colons."""
    return text.replace(":\n", ": \n").replace("]\n", "]  \n")


@pytest.mark.parametrize("printed", [False, True])
def test_concurrency_blocks_and_global_table(printed: bool) -> None:
    r = parse_result(_as_printed(CONCURRENCY) if printed else CONCURRENCY, "c.txt")
    assert r.kind == "concurrency"
    c = r.concurrency
    assert c is not None
    assert [(d.partial, d.initialisation) for d in c.dependencies] == [
        ("G2", "enclosed"),
        ("G1", "initialStep"),
    ]
    assert c.reachable == {"21", "22", "1", "2", "6"}
    assert c.pairs == {frozenset({"2", "6"}), frozenset({"6", "21"})}


@pytest.mark.parametrize("printed", [False, True])
def test_abstract_values_empty_interval_is_unreached_in_that_block(printed: bool) -> None:
    r = parse_result(_as_printed(ABSTRACT) if printed else ABSTRACT, "a.txt")
    assert r.kind == "abstract-values"
    a = r.abstract_values
    assert a is not None
    # Step 3 is empty in G1's block but reached in G2's: reached.
    assert a.steps == {"1": True, "3": True}
    assert a.reachable == {"1", "3"}
    # An empty interval for one variable is enough to mean "never reached".
    assert a.transitions == {"2": False}


@pytest.mark.parametrize("printed", [False, True])
def test_detector_verdicts(printed: bool) -> None:
    r = parse_result(_as_printed(VERDICTS) if printed else VERDICTS, "v.txt")
    v = r.verdicts
    assert v is not None and v.ran
    assert v.always_fires == {"21"} and v.never_fires == {"4"}
    assert [(x.variable, x.first, x.second) for x in v.races] == [
        ("x", "activation", "deactivation")
    ]
    assert v.transient_steps == {"3", "2"}
    assert v.hierarchy_conflicts == (("5", "6"),)


def test_a_run_that_printed_only_error_says_nothing() -> None:
    r = parse_result("Error\n\nConcurrency Analysis: \n\n\nConcurrency Analysis: \n", "e.txt")
    assert r.verdicts is not None and not r.verdicts.ran
    assert r.concurrency is None


def test_an_iteration_log_is_recognised_not_read() -> None:
    text = (
        " \n\n ========  iteration 1 ======== \n\n\n=== GRAFCETChart ===\nTran 1: \t[1.0,-1.0]\t\n"
    )
    r = parse_result(text, "log.txt")
    assert r.kind == "log" and r.log_from == 3


@pytest.mark.parametrize(
    ("text", "line"),
    [
        (CONCURRENCY.replace("2:  [6]", "2:  [6, x7]"), 21),
        (CONCURRENCY.replace("1:  []", "one:  []"), 23),
        (CONCURRENCY.replace("6:  [2, 21]", "6:  [2, 21]\n6:  []"), 23),
        (ABSTRACT.replace("[1.0,-1.0]\t[1.0,-1.0]", "[1.0,-1.0]\tmaybe"), 13),
        (VERDICTS.replace("always fires", "fires often"), 4),
        (VERDICTS.replace("var=x, in=G1", "var=y, in=G1"), 13),
    ],
)
def test_an_unknown_shape_is_an_error_with_its_line(text: str, line: int) -> None:
    with pytest.raises(InputError) as e:
        parse_result(text, "bad.txt")
    assert e.value.line == line
    assert e.value.source == "bad.txt"


def test_a_bad_id_in_a_list_is_located_at_its_column() -> None:
    with pytest.raises(InputError) as e:
        parse_result(CONCURRENCY.replace("2:  [6]", "2:  [6, x7]"), "bad.txt")
    assert (e.value.line, e.value.column) == (21, 9)


def test_text_of_no_known_kind_is_refused() -> None:
    with pytest.raises(InputError, match="not an AGRAFE result"):
        parse_result("hello\nworld\n", "x.txt")


def test_a_result_file_is_read_bounded_from_regular_files_only(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from grafcet2smv.verify import agrafe_results

    fifo = tmp_path / "r.txt"
    os.mkfifo(fifo)  # a FIFO without a writer would block an open(): refused, not waited for
    with pytest.raises(InputError, match="FIFO .*not a regular file"):
        load_result(fifo)
    with pytest.raises(InputError, match="is a folder, not a result file"):
        load_result(tmp_path)
    with pytest.raises(InputError, match="no such file"):
        load_result(tmp_path / "missing.txt")
    big = tmp_path / "big.txt"
    big.write_text(CONCURRENCY)
    monkeypatch.setattr(agrafe_results, "MAX_RESULT_BYTES", 100)
    with pytest.raises(InputError, match="larger than 100 bytes"):
        load_result(big)


def test_a_result_file_that_is_not_utf8_is_located_at_its_byte(tmp_path: Path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_bytes(b"Reachability and Concurrency analysis:\n\nab\xffc\n")
    with pytest.raises(InputError) as info:
        load_result(bad)
    assert "not UTF-8" in info.value.message
    assert (info.value.line, info.value.column) == (3, 3)
