"""Run the exported models through the test interpreters: stable states and verdicts (tests)."""

from __future__ import annotations

from typing import Any

from grafcet2smv.check.base import Query, Target
from grafcet2smv.export.encoding import analyse
from grafcet2smv.export.smv import export_smv

from .ctl_explicit import FairCTL
from .models import project_state
from .oracle import Proj, project, reachable
from .smv_subset import STABLE_MARK, Evaluator, explore, explore_trans, parse_smv


def reference_projections(target: Target) -> set[Proj]:
    g = target.grafcet
    an = analyse(g)
    seen, _ = reachable(g)
    return {project(g, s, an.edges) for s in seen}


class SmvRun:
    """An exported SMV model, parsed, explored and ready to evaluate its specs."""

    def __init__(
        self, target: Target, queries: list[Query], assumption: str, flavour: str = "nusmv"
    ) -> None:
        self.target = target
        self.export = export_smv(target, queries, assumption, flavour, encoding="micro")
        self.model = parse_smv(self.export.text)
        self.an = analyse(target.grafcet)
        forget = frozenset(
            k
            for k, el in self.export.backmap.items()
            if el.kind == "input" and el.name not in self.an.edges
        )
        self.seen, self.edges = explore(self.model, "aux_stable", forget, keep="aux_ev")

    def stable_projections(self) -> set[Proj]:
        """Return the projections of the GRAFCET's states: the stable ones that have a fair
        path (a mark whose evolution stabilises dies before it: INVAR)."""
        out: set[Proj] = set()
        for s in self.seen:
            d = dict(s)
            if d.pop(STABLE_MARK):
                assert d.get("aux_mark", 0) == 0, "a stable state holds no mark"
                out |= project_state(d, self.export.backmap, self.target.grafcet, self.an.edges)
        return out

    def _label(self, node: Any, e: Any) -> bool:
        d = dict(node)
        mark = d.pop(STABLE_MARK)
        return bool(Evaluator(self.model, d, {"aux_stable": True} if mark else None).eval(e))

    def verdicts(self) -> dict[str, bool]:
        """Return spec name -> holds, as NuSMV would decide it (fair CTL, all initial states)."""
        ctl = FairCTL(self.seen, self.edges, self._label, self.model.fairness)
        init = [n for n in self.seen if dict(n)["aux_init"] is True]
        out = {}
        for kind, name, e in self.model.specs:
            if kind == "INVARSPEC":
                out[name] = all(self._label(n, e) for n in self.seen)
            else:
                sat = ctl.sat(e)
                out[name] = all(n in sat for n in init)
        return out


class CompactSmvRun:
    """A compact SMV export (one step per event, TRANS constraints), parsed and explored."""

    def __init__(self, target: Target, queries: list[Query], assumption: str) -> None:
        self.target = target
        self.export = export_smv(target, queries, assumption, encoding="compact")
        self.model = parse_smv(self.export.text)
        assert self.model.trans and not self.model.nexts, "not the compact encoding"
        self.seen, self.edges = explore_trans(self.model)

    def _label(self, node: Any, e: Any) -> bool:
        return bool(Evaluator(self.model, dict(node)).eval(e))

    def stable_projections(self) -> set[Proj]:
        out: set[Proj] = set()
        for node in self.seen:
            ev = Evaluator(self.model, dict(node))
            active = frozenset(
                el.name
                for k, el in self.export.backmap.items()
                if el.kind == "step" and ev.value(k) is True
            )
            values = tuple(
                sorted(
                    (el.name, bool(ev.value(k)))
                    for k, el in self.export.backmap.items()
                    if el.kind == "internal"
                )
            )
            assert not any(ev.value(f) for f in ("aux_error", "aux_conflict", "aux_unstable"))
            out.add((active, values, None, ()))
        return out

    def verdicts(self) -> dict[str, bool]:
        """Return spec name -> holds, as NuSMV would decide it (fair CTL, the initial state)."""
        ctl = FairCTL(self.seen, self.edges, self._label, self.model.fairness)
        init = {k: Evaluator(self.model, {}).eval(e) for k, e in self.model.inits.items()}
        root = tuple(sorted(init.items()))
        out = {}
        for kind, name, e in self.model.specs:
            if kind == "INVARSPEC":
                out[name] = all(self._label(n, e) for n in self.seen)
            else:
                out[name] = root in ctl.sat(e)
        return out


class GalRun:
    """An exported GAL model with its .ctl/.prop files, parsed and explored."""

    def __init__(
        self, target: Target, queries: list[Query], assumption: str, encoding: str = "micro"
    ) -> None:
        from grafcet2smv.export.gal import export_gal

        from .gal_subset import explore as gal_explore
        from .gal_subset import parse_ctl_file, parse_gal, parse_prop

        self.target = target
        self.export = export_gal(target, queries, assumption, encoding=encoding)
        self.model = parse_gal(self.export.text)
        self.an = analyse(target.grafcet)
        self.seen, self.edges = gal_explore(self.model)
        self.ctl = parse_ctl_file(self.export.companions.get(".ctl", ""))
        self.prop = parse_prop(self.export.companions.get(".prop", "#\n"))

    def stable_projections(self) -> set[Proj]:
        """Return the projections of the GRAFCET's states: the stable ones, and the states an
        event leads to whose evolution never stabilises (they stand for unstable sinks)."""
        out: set[Proj] = set()
        settles = FairCTL(self.seen, self.edges, lambda n, e: dict(n)["aux_st"] == 1)
        stabilises = settles.eu(settles.nodes, settles.states(None))
        for s in self.seen:
            d = dict(s)
            if d["aux_st"] == 1:
                out |= project_state(d, self.export.backmap, self.target.grafcet, self.an.edges)
            elif d.get("aux_ev", 0) == 1 and s not in stabilises:
                out |= project_state(
                    d, self.export.backmap, self.target.grafcet, self.an.edges, unstable=True
                )
        return out

    def verdicts(self) -> dict[str, bool]:
        """Return property name -> holds, as its-ctl/its-reach would decide (no fairness)."""
        from .gal_subset import evaluate

        def label(node: Any, e: Any) -> bool:
            op = e[0]
            if op == "gal":
                return bool(evaluate(e[1], dict(node)))
            if op == "!":
                return not label(node, e[1])
            if op == "&":
                return label(node, e[1]) and label(node, e[2])
            if op == "|":
                return label(node, e[1]) or label(node, e[2])
            raise AssertionError(e)

        init = tuple(sorted(self.model.vars.items()))
        checker = FairCTL(self.seen, self.edges, label)
        out: dict[str, bool] = {}
        ctl_props = [p for p in self.export.properties if p.file == ".ctl"]
        assert len(ctl_props) == len(self.ctl)
        for p, f in zip(ctl_props, self.ctl, strict=True):
            out[p.name] = init in checker.sat(f)
        for name, kind, e in self.prop:
            values = [bool(evaluate(e, dict(n))) for n in self.seen]
            out[name] = all(values) if kind == "invariant" else any(values)
        return out


class CompactGalRun(GalRun):
    """A compact GAL export (one aux_event per external event), parsed and explored."""

    def __init__(self, target: Target, queries: list[Query], assumption: str) -> None:
        super().__init__(target, queries, assumption, encoding="compact")
        assert any(el.kind == "position" for el in self.export.backmap.values())

    def situations(self) -> dict[Any, Any]:
        """Return each explored state's (active steps, internal values)."""
        from grafcet2smv.grafcet.collapse import collapse

        ce = collapse(self.target.grafcet)
        first = {ch.steps[0]: ch for ch in ce.chains}
        out = {}
        for node in self.seen:
            d = dict(node)
            active: set[str] = set()
            values = []
            for k, el in self.export.backmap.items():
                if el.kind == "position":
                    ch = first[el.name]
                    if d[k] < len(ch.steps):
                        active.add(ch.steps[d[k]])
                elif el.kind == "internal":
                    values.append((el.name, bool(d[k])))
                elif k in d and (k.startswith("aux_n_") or k.startswith("aux_x_")):
                    assert d[k] == 0, "a temporary is not reset between events"
            out[node] = (frozenset(active), tuple(sorted(values)))
        return out

    def stable_projections(self) -> set[Proj]:
        return {(a, v, None, ()) for a, v in self.situations().values()}
