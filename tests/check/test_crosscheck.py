"""Cross-checking: every backend runs, conclusive verdicts are compared, missing ones reported."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pytest

from grafcet2smv.check import base
from grafcet2smv.check.base import Availability, BackendSpec, Capability, Query, Target
from grafcet2smv.check.crosscheck import binary_options, cross_check, run_backends
from grafcet2smv.check.verdict import Result, Status
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

ROOT = Path(__file__).resolve().parents[2]


class Scripted:
    """A backend that answers from a fixed table: query id -> status."""

    capabilities = frozenset({Capability.CTL})

    def __init__(
        self, name: str = "scripted", table: dict[str, str] | None = None, found: bool = True
    ) -> None:
        self.name = name
        self.table = table or {}
        self.found = found
        self.calls = 0

    def available(self) -> Availability:
        return Availability(self.found, message="" if self.found else f"{self.name}: no binary")

    def check(
        self,
        target: Target,
        queries: Sequence[Query],
        *,
        assumption: str = "none",
        timeout: float | None = None,
    ) -> list[Result]:
        self.calls += 1
        return [
            Result(
                q.id,
                q.text,
                Status(self.table.get(q.id, "HOLDS")),
                self.name,
                assumption,
                message="scripted",
            )
            for q in queries
        ]


@pytest.fixture()
def registry(monkeypatch: pytest.MonkeyPatch) -> None:
    here = "tests.check.test_crosscheck"
    monkeypatch.setitem(base.REGISTRY, "a", BackendSpec(here, "Scripted", {"name": "a"}))
    monkeypatch.setitem(
        base.REGISTRY,
        "b",
        BackendSpec(
            here, "Scripted", {"name": "b", "table": {"q2": "VIOLATED", "q3": "UNSUPPORTED"}}
        ),
    )
    monkeypatch.setitem(
        base.REGISTRY, "gone", BackendSpec(here, "Scripted", {"name": "gone", "found": False})
    )
    monkeypatch.setitem(base.REGISTRY, "broken", BackendSpec("tests.check.no_such_module", "X"))


def handover() -> tuple[Target, list[Query]]:
    pg = plan_to_grafcet(load_plan(ROOT / "examples/package_handover.json").plan)
    target = Target.of_plan(pg)
    texts = {
        "q1": "AG !(active(ugv_drop) & active(uav_grab))",
        "q2": "EF ended(ugv)",
        "q3": "AG AF ended(uav)",
    }
    qs = [Query(k, resolve(parse_ctl(t), pg.grafcet, pg.trace), t) for k, t in texts.items()]
    return target, qs


def test_disagreements_inconclusive_and_missing_are_reported(registry: None) -> None:
    target, qs = handover()
    results, messages = cross_check(target, qs, ["a", "b", "gone", "broken"], "commands-finish", 10)
    assert [r.backend for r in results] == ["a", "a", "a"]
    assert [r.status for r in results] == [Status.HOLDS] * 3
    assert "disagreement: q2: a says HOLDS, b says VIOLATED" in messages
    assert sum(m.startswith("disagreement:") for m in messages) == 1  # q3 is not one
    assert any(m.startswith("inconclusive: q3: b gave UNSUPPORTED") for m in messages)
    assert any(m.startswith("missing: gone:") and "no binary" in m for m in messages)
    assert any(m.startswith("missing: broken:") and "not installed" in m for m in messages)
    # a missing backend does not also flood the list with inconclusive lines
    assert not any(m.startswith("inconclusive:") and " gone gave" in m for m in messages)
    assert results[1].extra["cross_check"] == {
        "a": "HOLDS",
        "b": "VIOLATED",
        "gone": "TOOL_ERROR",
        "broken": "TOOL_ERROR",
    }
    assert results[1].extra["disagreement"] is True and "disagreement" not in results[0].extra


def test_missing_first_backend_leads_with_tool_errors(registry: None) -> None:
    target, qs = handover()
    cc = run_backends(target, qs, ["gone", "a"], "none", None)
    assert [r.status for r in cc.results] == [Status.TOOL_ERROR] * 3
    assert cc.disagreements == [] and cc.by_backend["a"][0].status is Status.HOLDS


def test_embedded_and_explicit_agree_on_the_handover_plan() -> None:
    target, qs = handover()
    backends = ["embedded"] + (["explicit"] if _importable("grafcet2smv.check.explicit") else [])
    cc = run_backends(target, qs, backends, "commands-finish", 60)
    assert cc.disagreements == []
    assert [r.status for r in cc.results] == [Status.HOLDS, Status.HOLDS, Status.HOLDS]


def test_unknown_backend_is_bad_input() -> None:
    from grafcet2smv.errors import InputError

    target, qs = handover()
    with pytest.raises(InputError, match="unknown backend"):
        cross_check(target, qs, ["embedded", "nosuch"], "none", 5)


def test_binary_options() -> None:
    assert binary_options("nusmv", nusmv="/x/NuSMV", its="/its") == {"path": "/x/NuSMV"}
    assert binary_options("its", its="/its") == {"path": "/its"}
    assert binary_options("embedded", nusmv="/x") == {}
    assert binary_options("nuxmv") == {}


def _importable(module: str) -> bool:
    import importlib.util

    return importlib.util.find_spec(module) is not None
