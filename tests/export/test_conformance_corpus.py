"""The conformance corpus (tests/check/corpus.py), decided on the SMV, GAL and PNML exports."""

from __future__ import annotations

import pytest

from grafcet2smv.errors import ExportError
from grafcet2smv.export.pnml import export_pnml
from tests.check.corpus import groups, query, target

from .ctl_explicit import FairCTL
from .pnml_subset import label, parse_pnml, parse_properties, reachable
from .run import GalRun, SmvRun

GROUPS = groups()


@pytest.mark.parametrize(("model", "assumption"), sorted(GROUPS))
def test_corpus_on_exports(model: str, assumption: str) -> None:
    cases = GROUPS[(model, assumption)]
    t = target(model)
    qs = [query(c) for c in cases]
    expected = {c.name: c.expected == "HOLDS" for c in cases}

    smv = SmvRun(t, qs, assumption)
    verdicts = smv.verdicts()
    for p in smv.export.properties:
        assert verdicts[p.name] == expected[p.query_id], f"SMV, {p.query_id}"

    gal = GalRun(t, qs, assumption)
    verdicts = gal.verdicts()
    for p in gal.export.properties:
        if not p.refused:
            assert verdicts[p.name] == expected[p.query_id], f"GAL, {p.query_id}"

    if t.trace is None:  # bare GRAFCETs are outside the plan shape the net encodes
        with pytest.raises(ExportError):
            export_pnml(t, qs, assumption)
        return
    net_export = export_pnml(t, qs, assumption)
    net = parse_pnml(net_export.text)
    markings, succ = reachable(net)
    checker = FairCTL(markings, succ, label)
    init = tuple(sorted(net.places.items()))
    names = {p.name: p.query_id for p in net_export.properties if not p.refused}
    for text in net_export.companions.values():
        for pid, _, f in parse_properties(text):
            assert (init in checker.sat(f)) == expected[names[pid]], f"PNML, {names[pid]}"
