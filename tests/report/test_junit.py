"""JUnit XML, read back by junitparser: a testcase per property, failures for violations."""

from __future__ import annotations

from pathlib import Path

from junitparser import Error, Failure, JUnitXml

from grafcet2smv.check.verdict import Result, Status
from grafcet2smv.report import render_junit
from grafcet2smv.verify import PlanReport
from tests.report.helpers import reports


def parse(text: str, tmp_path: Path) -> JUnitXml:
    p = tmp_path / "junit.xml"
    p.write_text(text, encoding="utf-8")
    return JUnitXml.fromfile(str(p))


def test_junit_counts_and_failures(tmp_path: Path) -> None:
    xml = parse(render_junit(reports()), tmp_path)
    suites = list(xml)
    assert [s.name for s in suites] == [r.path for r in reports()]
    for suite, rep in zip(suites, reports(), strict=True):
        cases = list(suite)
        assert len(cases) == len(rep.outcomes) == suite.tests
        failed = [c.name for c in cases if any(isinstance(x, Failure) for x in c.result)]
        assert failed == [o.id for o in rep.outcomes if o.status == Status.VIOLATED]
        assert suite.failures == len(failed)
    assert suites[0].failures == 0 and suites[1].failures > 0


def test_inconclusive_is_an_error_not_a_pass(tmp_path: Path) -> None:
    rep = reports()[0]
    o = rep.outcomes[0]
    unknown = type(o)(
        **{
            **o.__dict__,
            "result": Result(
                o.id, o.formula, Status.TIMEOUT, "embedded", "none", message="timed out"
            ),
        }
    )
    bad = PlanReport(rep.path, rep.name, (unknown,), rep.rules)
    case = next(iter(next(iter(parse(render_junit([bad]), tmp_path)))))
    assert any(isinstance(x, Error) for x in case.result)
    assert not case.is_passed
