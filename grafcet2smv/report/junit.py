"""Return a JUnit XML report: a testsuite per plan, a testcase per instantiated property.

VIOLATED is a ``failure``; every inconclusive verdict (UNKNOWN, TIMEOUT,
MEMOUT, TOOL_ERROR, UNSUPPORTED) is an ``error``: nothing unchecked passes.
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.etree import ElementTree as ET

from ..check.verdict import Status
from ..textsafe import xml_chars
from ..verify.model import PlanReport


def render_junit(reports: Sequence[PlanReport]) -> str:
    """Return the JUnit XML text of the reports."""
    root = ET.Element("testsuites", name="grafcet2smv verify")
    tests = failures = errors = 0
    total = 0.0
    for rep in reports:
        fails = sum(o.status == Status.VIOLATED for o in rep.outcomes)
        errs = sum(o.status not in (Status.HOLDS, Status.VIOLATED) for o in rep.outcomes)
        suite = ET.SubElement(
            root,
            "testsuite",
            name=rep.path,
            tests=str(len(rep.outcomes)),
            failures=str(fails),
            errors=str(errs),
            skipped="0",
            time=f"{rep.time_s:.6f}",
        )
        props = ET.SubElement(suite, "properties")
        ET.SubElement(props, "property", name="plan", value=rep.name)
        for o in rep.outcomes:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=f"{rep.name}.{o.rule}",
                name=o.id,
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
        tests += len(rep.outcomes)
        failures += fails
        errors += errs
        total += rep.time_s
    root.set("tests", str(tests))
    root.set("failures", str(failures))
    root.set("errors", str(errors))
    root.set("time", f"{total:.6f}")
    ET.indent(root)
    # ElementTree escapes markup but writes C0 controls, U+FFFE and U+FFFF as they are, which
    # no XML 1.0 parser accepts: over the whole document, so that no field is forgotten.
    body = xml_chars(ET.tostring(root, encoding="unicode"))
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n"
