"""Return a JUnit XML report: a testsuite per plan, a testcase per instantiated property.

VIOLATED is a ``failure``; every inconclusive verdict (UNKNOWN, TIMEOUT,
MEMOUT, TOOL_ERROR, UNSUPPORTED) is an ``error``: nothing unchecked passes.
A testcase has the plan's ``file`` and the ``line`` its verdict is placed on,
and its ``classname`` is the plan's path (``plans/a/b.json`` -> ``plans.a.b``),
so that CI test reports group the cases by plan file.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import PurePath
from xml.etree import ElementTree as ET

from ..check.verdict import Status
from ..textsafe import xml_chars
from ..verify.model import PlanReport
from .located import TOP, model_kind
from .view import View


def classname(path: str) -> str:
    """Return a plan path as a dotted class name: ``plans/a/b.json`` -> ``plans.a.b``."""
    p = PurePath(path)
    parts = [*p.parent.parts, p.stem] if p.suffix else list(p.parts)
    return ".".join(x for x in parts if x not in ("/", ".", "..")) or p.name


def render_junit(reports: Sequence[PlanReport], view: View | None = None) -> str:
    """Return the JUnit XML text of the reports (``only_failures``: no passing testcases)."""
    only = (view or View()).only_failures
    root = ET.Element("testsuites", name="grafcet2smv verify")
    tests = failures = errors = 0
    total = 0.0
    for rep in reports:
        cases = [o for o in rep.outcomes if not (only and o.status == Status.HOLDS)]
        fails = sum(o.status == Status.VIOLATED for o in cases)
        errs = sum(o.status not in (Status.HOLDS, Status.VIOLATED) for o in cases)
        suite = ET.SubElement(
            root,
            "testsuite",
            name=rep.path,
            tests=str(len(cases)),
            failures=str(fails),
            errors=str(errs),
            skipped="0",
            time=f"{rep.time_s:.6f}",
        )
        props = ET.SubElement(suite, "properties")
        ET.SubElement(props, "property", name=model_kind(rep.path).lower(), value=rep.name)
        for o in cases:
            where = o.locations[0] if o.locations else TOP
            case = ET.SubElement(
                suite,
                "testcase",
                classname=classname(rep.path),
                name=o.id,
                file=PurePath(rep.path).as_posix(),
                line=str(where.line),
                time=f"{o.result.time_s:.6f}",
            )
            body = "\n".join([o.formula, o.result.message, *o.explanation]).strip()
            if o.status == Status.VIOLATED:
                ET.SubElement(
                    case,
                    "failure",
                    message=f"{o.title}: {o.result.message or 'violated'}",
                    type="VIOLATED",
                ).text = body
            elif o.status != Status.HOLDS:
                ET.SubElement(
                    case,
                    "error",
                    message=f"{o.status.value}: {o.result.message}",
                    type=o.status.value,
                ).text = body
            else:
                ET.SubElement(case, "system-out").text = f"{o.engine}: {o.result.message}"
        tests += len(cases)
        failures += fails
        errors += errs
        total += round(rep.time_s, 6)  # as the JSON report keeps it: a merge gives the same total
    root.set("tests", str(tests))
    root.set("failures", str(failures))
    root.set("errors", str(errors))
    root.set("time", f"{total:.6f}")
    ET.indent(root)
    # ElementTree escapes markup but writes C0 controls, U+FFFE and U+FFFF as they are, which
    # no XML 1.0 parser accepts: over the whole document, so that no field is forgotten.
    body = xml_chars(ET.tostring(root, encoding="unicode"))
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n"
