"""Every shipped pattern's own examples give their expected verdicts, with both engines compared."""

from __future__ import annotations

from grafcet2smv.library import load_library
from grafcet2smv.verify import VerifyOptions
from grafcet2smv.verify.selftest import run_examples


def test_pattern_examples_pass_with_cross_check() -> None:
    lib = load_library()
    outcomes = run_examples(lib, options=VerifyOptions(cross_check=True))
    assert len(outcomes) >= 20
    failed = [o for o in outcomes if not o.passed]
    assert failed == []
    # every default pattern but no-error (plan GRAFCETs have no errors) has a violated example
    violated = {o.pattern for o in outcomes if "VIOLATED" in o.detail}
    assert {lp.pattern.id for lp in lib.patterns if lp.pattern.default} - violated == {"no-error"}


def test_a_wrong_expectation_fails(tmp_path) -> None:
    src = (load_library().get("no-shared-place").path).read_text(encoding="utf-8")
    (tmp_path / "p.yaml").write_text(
        src.replace("expect: violated", "expect: holds"), encoding="utf-8"
    )
    outcomes = run_examples(load_library(tmp_path))
    assert [o.passed for o in outcomes] == [True, False]
    assert "VIOLATED" in outcomes[1].detail and outcomes[1].line is not None
