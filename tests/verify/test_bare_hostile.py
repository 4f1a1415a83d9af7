"""Hostile cases for ``verify`` on bare GRAFCETs with integer inputs, each found failing on
the code it was written against (see its docstring) and fixed."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grafcet2smv.cli.main import main

# 1 -[x < -2 & !(prev(x) < -2)]-> 2 -[x = 0]-> 3: before the first event prev(x) is lo = -3,
# so step 2 needs an event with x >= -2 first; n := prev(x) shows which value that event had
NEG = {
    "format": "grafcet2smv/grafcet@1",
    "name": "neg",
    "steps": [{"name": "1", "initial": True}, {"name": "2"}, {"name": "3"}],
    "transitions": [
        {"name": "t1", "pre": ["1"], "post": ["2"], "receptivity": "x < (-2) & !(prev(x) < (-2))"},
        {"name": "t2", "pre": ["2"], "post": ["3"], "receptivity": "x = 0"},
    ],
    "variables": [
        {"name": "x", "kind": "input", "type": {"lo": -3, "hi": 2}},
        {"name": "n", "kind": "internal", "type": {"lo": -5, "hi": 5}, "init": 0},
    ],
    "actions": [{"step": "2", "variable": "n", "value": "prev(x)", "when": "activation"}],
}

# t1 fires on a and leaves step 1, whose two deactivation actions write v in conflict
@pytest.fixture()
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("GITHUB_STEP_SUMMARY", raising=False)
    (tmp_path / "neg.grafcet.json").write_text(json.dumps(NEG, indent=1))
    return tmp_path


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["verify", *args, "--no-cache", "--progress", "off"])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_a_repeated_step_in_exclusive_is_never_a_hold(here, capsys) -> None:
    """``--exclusive 1,1``: the group is deduplicated to one step after its size is checked,
    and ``steps-exclusive[1]`` HOLDS with the formula ``AG !(X1)``, false on a model whose
    initial step is 1. A group of fewer than two distinct steps is bad input (exit 2), or at
    least never HOLDS."""
    code, out, _ = run(capsys, "neg.grafcet.json", "--exclusive", "1,1", "-p", "steps-exclusive")
    assert "HOLDS  steps 1 are never active together" not in out
    assert code == 2


WIDE = {
    "format": "grafcet2smv/grafcet@1",
    "name": "wide",
    "steps": [{"name": "1", "initial": True}, {"name": "2"}],
    "transitions": [{"name": "t1", "pre": ["1"], "post": ["2"], "receptivity": "x > 2"}],
    "variables": [{"name": "x", "kind": "input", "type": {"lo": 0, "hi": 10**18}}],
}


def test_a_wide_integer_input_is_decided_or_times_out_within_its_timeout(tmp_path: Path) -> None:
    """An integer input of range 0..10**18 (accepted by the loader): the encoding builds one
    BDD per value of the range (``Encoding.clamped``) before the clock is first read, so
    ``analyse(g, timeout=2)`` never returns (``check --timeout 5`` on 0..10**6 answers
    after 35-50 s with 750 MB). It must be decided, refused, or TIMEOUT near its timeout."""
    import subprocess
    import sys

    model = tmp_path / "wide.grafcet.json"
    model.write_text(json.dumps(WIDE))
    code = (
        "import sys\n"
        "from grafcet2smv.grafcet.io import load_grafcet\n"
        "from grafcet2smv.verify.bare import analyse\n"
        "a = analyse(load_grafcet(sys.argv[1]), timeout=2)\n"
        "print(sorted({r.status.name for r in a.results}))\n"
    )
    try:
        done = subprocess.run(
            [sys.executable, "-c", code, str(model)], capture_output=True, text=True, timeout=30
        )
    except subprocess.TimeoutExpired:
        pytest.fail("analyse(timeout=2) on a 0..10**18 input still runs after 30 s")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "['UNSUPPORTED']", done.stdout  # refused, never decided
