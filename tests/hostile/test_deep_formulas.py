"""Deep formulas and receptivities: past limits.MAX_NESTING a located error, never a RecursionError."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grafcet2smv.limits import MAX_NESTING
from tests.hostile.helpers import HANDOVER, PRESS, cli, cli_process, no_crash, one_error


@pytest.mark.parametrize(
    "formula", ["!" * 500 + "active(ugv_grab)", "AG " * 10_000 + "active(ugv_grab)"], ids=["500-not", "10000-AG"]
)
def test_deep_ctl_is_refused_at_its_column(formula: str) -> None:
    code, _, err = cli_process("check", HANDOVER, "--ctl", formula)
    line = one_error(code, err, f"formula nested deeper than {MAX_NESTING} at column ", "--ctl #1")
    assert int(line.split("at column ")[1]) > 1


def test_parentheses_alone_do_not_nest_a_formula() -> None:
    code, out, err = cli("check", HANDOVER, "--ctl", "AG !" + "(" * 5000 + "X13 & X23" + ")" * 5000)
    no_crash(code, err)
    assert code == 0 and out.startswith("HOLDS")


def test_a_long_implication_chain_is_nesting() -> None:
    code, _, err = cli("check", HANDOVER, "--ctl", " -> ".join(["X13"] * 300))
    one_error(code, err, f"nested deeper than {MAX_NESTING}")


def test_a_7000_term_conjunction_is_checked_and_exported() -> None:
    chain = "AG (" + " & ".join(["(!X13 | !X23)"] * 7000) + ")"
    code, out, err = cli("check", HANDOVER, "--ctl", chain)
    no_crash(code, err)
    assert code == 0 and out.startswith("HOLDS")  # ugv_grab and uav_grab are never active at once
    code, out, err = cli("check", HANDOVER, "--ctl", chain.replace("!X23", "X23"))
    assert code == 1 and out.startswith("VIOLATED"), err
    code, out, err = cli("export", HANDOVER, "--to", "smv", "--ctl", chain, "-o", "-")
    no_crash(code, err)
    assert out.count("!(x_13)") == 7000


@pytest.mark.parametrize("backend", ["embedded", "explicit"])
@pytest.mark.parametrize(
    "formula",
    [
        "!" * (MAX_NESTING - 1) + "X13",
        "EX " * (MAX_NESTING - 1) + "X13",
        "AG (X13 -> " * (MAX_NESTING // 2 - 1) + "AF X14" + ")" * (MAX_NESTING // 2 - 1),
        "E[X13 U " * (MAX_NESTING - 1) + "X14" + "]" * (MAX_NESTING - 1),
    ],
    ids=["not", "EX", "AG-implies", "EU"],
)
def test_formulas_at_the_limit_are_checked(backend: str, formula: str) -> None:
    code, _, err = cli("check", HANDOVER, "--ctl", formula, "--backend", backend)
    no_crash(code, err)


@pytest.mark.parametrize("to", ["smv", "gal", "pnml"])
@pytest.mark.parametrize(
    "formula",
    ["!" * (MAX_NESTING - 1) + "X13", "EX " * (MAX_NESTING - 1) + "X13", "AG " * (MAX_NESTING - 1) + "X13"],
    ids=["not", "EX", "AG"],
)
def test_formulas_at_the_limit_are_exported_or_refused(to: str, formula: str, tmp_path: Path) -> None:
    code, _, err = cli("export", HANDOVER, "--to", to, "--ctl", formula, "-o", str(tmp_path / f"m.{to}"))
    assert "Traceback" not in err, err
    if code == 2:  # a format that cannot write this formula says so, as for EX in PNML
        one_error(code, err, f"refused by the {to} export")
        assert "not exported to " + to in err
    else:
        assert code == 0, err


def _model(tmp_path: Path, receptivity: str) -> str:
    g = json.loads(PRESS.read_text())
    g["transitions"][0]["receptivity"] = receptivity
    path = tmp_path / "deep.grafcet.json"
    path.write_text(json.dumps(g))
    return str(path)


def test_deep_receptivity_is_refused_with_its_json_path(tmp_path: Path) -> None:
    model = _model(tmp_path, "!" * 3000 + "start")
    code, _, err = cli("check", model, "--ctl", "AG !error")
    one_error(code, err, "deep.grafcet.json:", "transitions[0].receptivity", f"nested deeper than {MAX_NESTING}")


@pytest.mark.parametrize(
    "args",
    [
        ("check", "--ctl", "AG !error"),
        ("check", "--ctl", "AG !error", "--backend", "explicit"),
        ("export", "--to", "smv", "-o", "-"),
        ("export", "--to", "gal", "-o", "-"),
        ("render", "--format", "svg", "-o", "-"),
        ("summary",),
    ],
    ids=lambda a: "-".join(x for x in a if not x.startswith("-") and x not in ("AG !error",)),
)
@pytest.mark.parametrize(
    "receptivity",
    ["!" * (MAX_NESTING - 1) + "start", " & ".join(["start"] * 7000), "(start & (clamped | " * 49 + "start" + "))" * 49],
    ids=["not-at-limit", "7000-and", "alternating-at-limit"],
)
def test_receptivities_at_the_limit_and_long_chains_work(tmp_path: Path, args: tuple[str, ...], receptivity: str) -> None:
    code, _, err = cli(args[0], _model(tmp_path, receptivity), *args[1:])
    no_crash(code, err)
