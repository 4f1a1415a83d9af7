"""The PNML export: a valid 1-safe P/T net whose settled markings are the GRAFCET's states,
MCC properties whose verdicts equal the embedded checker's, and refusals with a reason."""

from __future__ import annotations

import pytest

from grafcet2smv.check.base import Target, get_checker
from grafcet2smv.check.verdict import Status
from grafcet2smv.errors import ExportError
from grafcet2smv.export.pnml import REFUSE_NEXT, REFUSE_PATH, export_pnml

from .ctl_explicit import FairCTL
from .models import GRAFCETS, PLANS, plan_target
from .oracle import reachable as reference_reachable
from .pnml_subset import label, parse_pnml, parse_properties, reachable, validate
from .queries import PLAN_EXTRA, queries_for


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_net_is_valid_and_settled_markings_are_the_grafcet_states(plan: str) -> None:
    target = plan_target(plan)
    ex = export_pnml(target, queries_for(target, plan, []), "commands-finish")
    validate(ex.text)
    net = parse_pnml(ex.text)
    markings, _ = reachable(net)
    g = target.grafcet
    step_of = {k: el.name for k, el in ex.backmap.items() if el.kind in ("step", "internal")}
    starts = [t for t in g.transitions if g.step_by_name[t.pre[0]].initial]

    def settled(m: dict[str, int]) -> bool:
        marked = {step_of[p] for p, v in m.items() if v}
        if marked == set(g.initial_steps):
            return True
        return not any(
            t.pre[0] in marked
            and all(
                getattr(a, "name", None) in marked
                for a in getattr(t.receptivity, "args", (t.receptivity,))
                if getattr(a, "name", "").endswith("Done")
            )
            for t in starts
        )

    net_states = set()
    for m in markings:
        d = dict(m)
        if settled(d):
            marked = {step_of[p] for p, v in d.items() if v}
            net_states.add(
                (
                    frozenset(s for s in marked if s in g.step_by_name),
                    tuple(sorted((v.name, v.name in marked) for v in g.internals)),
                )
            )
    seen, _ = reference_reachable(g)
    ref = {(frozenset(s.situation.active), tuple(sorted(s.situation.values))) for s in seen}
    assert net_states == ref
    assert len(markings) > len(ref), "the net also has unsettled markings (no urgency)"


@pytest.mark.parametrize("plan", sorted(PLANS))
@pytest.mark.parametrize("assumption", ["commands-finish", "none"])
def test_mcc_verdicts_agree_with_embedded(plan: str, assumption: str) -> None:
    target = plan_target(plan)
    qs = queries_for(target, plan, PLAN_EXTRA[plan])
    ex = export_pnml(target, qs, assumption)
    for suffix, text in ex.companions.items():
        assert suffix in (".ReachabilityCardinality.xml", ".CTLCardinality.xml")
        for _, _, f in parse_properties(text):
            if suffix.startswith(".Reach"):
                assert f[0] in ("EF", "AG") and f[1][0] not in ("EF", "AG")
    net = parse_pnml(ex.text)
    markings, succ = reachable(net)
    init = tuple(sorted(net.places.items()))
    checker = FairCTL(markings, succ, label)
    files = {p.name: p.file for p in ex.properties if not p.refused}
    verdicts = {}
    for suffix, text in ex.companions.items():
        for pid, _, f in parse_properties(text):
            assert files[pid] == suffix
            verdicts[pid] = init in checker.sat(f)
    results = dict(
        zip(
            [q.id for q in qs],
            get_checker("embedded").check(target, qs, assumption=assumption),
            strict=True,
        )
    )
    exported = 0
    for p in ex.properties:
        if p.refused:
            assert p.refused in (REFUSE_NEXT, REFUSE_PATH) and p.file == ""
            continue
        exported += 1
        assert verdicts[p.name] == (results[p.query_id].status is Status.HOLDS), p.query_id
    assert exported >= 3 and any(p.refused for p in ex.properties)


def test_refusals_name_the_reason() -> None:
    target = plan_target("handover")
    qs = queries_for(
        target, None, ["EX active(ugv_start)", "AG (active(ugv_grab) -> AF done(ugv_drop))"]
    )
    ex = export_pnml(target, qs, "none")
    assert [p.refused for p in ex.properties] == [REFUSE_NEXT, REFUSE_PATH]
    assert ex.companions == {}


@pytest.mark.parametrize("name", sorted(GRAFCETS))
def test_non_plan_grafcets_are_refused(name: str) -> None:
    with pytest.raises(ExportError, match="plan"):
        export_pnml(Target(GRAFCETS[name]()), [], "none")


def test_mcc_files_are_well_formed_property_sets() -> None:
    target = plan_target("handover")
    ex = export_pnml(target, queries_for(target, "handover", []), "none")
    props = [x for text in ex.companions.values() for x in parse_properties(text)]
    assert {pid for pid, _, _ in props} == {p.name for p in ex.properties if not p.refused}
    assert all(
        desc.startswith(p.query_id)
        for p in ex.properties
        for pid, desc, _ in props
        if pid == p.name
    )
    _ = Status
