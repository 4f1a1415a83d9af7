"""Return witness and counterexample paths from the symbolic fixpoints, as concrete states.

EU witnesses walk down the rings of the least fixpoint (Clarke, Grumberg,
McMillan, Zhao, "Efficient generation of counterexamples and witnesses in
symbolic model checking", DAC 1995); fair EG witnesses are lassos that cover
every justice constraint on an edge and then close the cycle, restarting
further down the SCC order when the cycle cannot be closed (same paper).
Inputs of each event are chosen minimally: false wherever that still works.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ...ctl import syntax as s
from ..explain import existential_form
from .bdd import Node
from .fixpoint import Evaluator
from .model import SymbolicModel
from .relational import RelationalModel

State = dict[str, bool]
Step = tuple[dict[str, bool], State]  # (inputs of the event, state it leads to)


@dataclass
class Path:
    """A path from a start state: the events taken, the states reached, a loop start (lasso)."""

    start: State
    steps: list[Step] = field(default_factory=list)
    loop_start: int | None = None

    @property
    def last(self) -> State:
        return self.steps[-1][1] if self.steps else self.start

    def states(self) -> list[State]:
        return [self.start] + [st for _, st in self.steps]


@dataclass
class Witnesses:
    """Builds paths in the model an Evaluator has computed sets for."""

    ev: Evaluator
    _cof: dict[tuple[tuple[str, bool], ...], dict[str, Node]] = field(default_factory=dict)

    def holds(self, st: State, S: Node) -> bool:
        return bool(self.ev.bdd.let(st, S) == self.ev.bdd.true)

    def _after_at(self, st: State) -> dict[str, Node]:
        key = tuple(sorted(st.items()))
        hit = self._cof.get(key)
        if hit is None:
            bdd = self.ev.bdd
            model = self.ev.model
            assert isinstance(model, SymbolicModel)
            hit = {v: bdd.let(st, u) for v, u in model.F.items()}
            self._cof[key] = hit
        return hit

    def step_into(self, st: State, target: Node, constraint: Node | None = None) -> Step | None:
        """Return an event from ``st`` into ``target`` (satisfying ``constraint``), if any."""
        if isinstance(self.ev.model, RelationalModel):  # no event function to cofactor
            return self.ev.model.step_into(st, target, constraint)
        bdd = self.ev.bdd
        fc = self._after_at(st)
        u = bdd.let(fc, target)
        if constraint is not None:
            u &= bdd.let(st, constraint)
        if u == bdd.false:
            return None
        inputs: dict[str, bool] = {}
        for b in self.ev.model.enc.input_bits:
            low = bdd.let({b: False}, u)
            if low != bdd.false:
                inputs[b], u = False, low
            else:
                inputs[b], u = True, bdd.let({b: True}, u)
        nxt = {v: bool(bdd.let(inputs, w) == bdd.true) for v, w in fc.items()}
        return inputs, nxt

    def rings(self, p: Node, q: Node) -> list[Node]:
        """Return the rings of E[p U q]: R0 = q, R_j+1 = R_j ∨ (p ∧ EX R_j), until stable."""
        out = [q]
        while True:
            self.ev.model.clock.tick()
            new = out[-1] | (p & self.ev.pre(out[-1]))
            if new == out[-1]:
                return out
            out.append(new)

    def walk(self, path: Path, p: Node, q: Node) -> bool:
        """Extend ``path`` along p-states to a q-state; False if its end is not in E[p U q]."""
        rings = self.rings(p, q)
        st = path.last
        j = next((j for j, r in enumerate(rings) if self.holds(st, r)), None)
        if j is None:
            return False
        while j > 0:
            step = self.step_into(st, rings[j - 1])
            assert step is not None, "ring walk lost its way"
            path.steps.append(step)
            st = step[1]
            j = next(i for i in range(j) if self.holds(st, rings[i]))
        return True

    def lasso(self, path: Path, p: Node) -> None:
        """Extend ``path`` (whose last state is in fair EG p) with a fair cycle inside EG p."""
        ev, m = self.ev, self.ev.model
        Z = ev.eg(p)
        targets = [Z & m.pre_k(Z, k) for k in range(len(m.justice))]
        cycle_start = len(path.steps)  # index into path.states()
        while True:
            m.clock.tick()
            for k in range(len(m.justice)):
                todo = self._uncovered(path, cycle_start)
                if k not in todo:
                    continue
                if not self.walk(path, Z, targets[k]):
                    raise AssertionError("fair EG witness: a justice target is unreachable")
                todo = self._uncovered(path, cycle_start)
                every = ev.bdd.true
                for j in todo:
                    every &= m.justice[j]
                # one event for all constraints still open, if there is one; else for k alone
                step = self.step_into(path.last, Z, every) or self.step_into(
                    path.last, Z, m.justice[k]
                )
                assert step is not None
                path.steps.append(step)
            states = path.states()
            if len(path.steps) > cycle_start and states[-1] == states[cycle_start]:
                path.loop_start = cycle_start
                return
            goal = ev.bdd.cube(states[cycle_start])
            back = self.rings(Z, goal)[-1]
            step = self.step_into(path.last, back)
            if step is not None:
                path.steps.append(step)
                self.walk(path, Z, goal)
                path.loop_start = cycle_start
                return
            if len(path.steps) == cycle_start:  # move on, so that the restart makes progress
                step = self.step_into(path.last, Z)
                assert step is not None, "a state of EG p without a successor in EG p"
                path.steps.append(step)
            cycle_start = len(path.steps)

    def _uncovered(self, path: Path, start: int) -> list[int]:
        """Return the justice constraints no event of ``path`` since state ``start`` satisfies."""
        m = self.ev.model
        states = path.states()
        events = [({**states[i], **path.steps[i][0]}) for i in range(start, len(path.steps))]
        return [
            k for k in range(len(m.justice)) if not any(self.holds(e, m.justice[k]) for e in events)
        ]

    def explain(self, path: Path, f: s.Formula, depth: int = 0) -> None:
        """Extend ``path`` to show why ``f`` holds at its last state (existential parts only)."""
        ev = self.ev
        if depth > 20 or path.loop_start is not None:
            return
        f = existential_form(f)
        if isinstance(f, s.EX):
            step = self.step_into(path.last, ev.sat(f.arg) & ev.fair)
            if step is not None:
                path.steps.append(step)
                self.explain(path, f.arg, depth + 1)
        elif isinstance(f, s.EF | s.EU):
            p = ev.universe if isinstance(f, s.EF) else ev.sat(f.left)
            q = ev.sat(f.arg if isinstance(f, s.EF) else f.right) & ev.fair
            if self.walk(path, p, q):
                self.explain(path, f.arg if isinstance(f, s.EF) else f.right, depth + 1)
        elif isinstance(f, s.EG):
            if self.holds(path.last, ev.eg(ev.sat(f.arg))):
                self.lasso(path, ev.sat(f.arg))
        elif isinstance(f, s.Or):
            first = f.left if self.holds(path.last, ev.sat(f.left)) else f.right
            self.explain(path, first, depth + 1)
        elif isinstance(f, s.And):
            for part in (f.left, f.right):
                before = len(path.steps)
                self.explain(path, part, depth + 1)
                if len(path.steps) > before or path.loop_start is not None:
                    return
