"""Return the GRAFCET model (IEC 60848): steps, transitions, variables, actions.

General, not plan-shaped: synchronisations (several pre/post steps), selections
(several transitions sharing a pre step), final transitions (no post step),
continuous actions and stored actions on activation/deactivation, Boolean and
bounded-integer variables. The model is frozen; ``graph`` is its networkx view.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property
from typing import TYPE_CHECKING, Literal

from .expr import TRUE, Expr, IntExpr, Value

if TYPE_CHECKING:
    import networkx as nx


class VarKind(str, Enum):
    """Who sets a variable: the environment, stored actions, or continuous actions."""

    INPUT = "input"
    INTERNAL = "internal"
    OUTPUT = "output"


@dataclass(frozen=True)
class IntRange:
    """A bounded integer type lo..hi (both included)."""

    lo: int
    hi: int


VarType = Literal["bool"] | IntRange


@dataclass(frozen=True)
class VarDecl:
    """A declared variable with its kind, type and initial value."""

    name: str
    kind: VarKind
    type: VarType = "bool"
    init: Value = False
    comment: str = ""

    @property
    def is_bool(self) -> bool:
        return self.type == "bool"


@dataclass(frozen=True)
class Step:
    """A step; initial steps are active in the initial situation."""

    name: str
    initial: bool = False
    comment: str = ""


@dataclass(frozen=True)
class Transition:
    """A transition from the steps ``pre`` to the steps ``post`` (empty: final transition)."""

    name: str
    pre: tuple[str, ...]
    post: tuple[str, ...]
    receptivity: Expr = TRUE
    comment: str = ""


@dataclass(frozen=True)
class ContinuousAction:
    """Output ``output`` is true while ``step`` is active and ``condition`` holds."""

    step: str
    output: str
    condition: Expr = TRUE
    label: str = ""


@dataclass(frozen=True)
class StoredAction:
    """``variable := value`` on activation or on deactivation of ``step``."""

    step: str
    variable: str
    value: Expr | IntExpr
    when: Literal["activation", "deactivation"]
    label: str = ""


Action = ContinuousAction | StoredAction


@dataclass(frozen=True)
class Grafcet:
    """A GRAFCET: its steps, transitions, declared variables and actions."""

    name: str
    steps: tuple[Step, ...]
    transitions: tuple[Transition, ...]
    variables: tuple[VarDecl, ...] = ()
    actions: tuple[Action, ...] = field(default=())

    @cached_property
    def step_by_name(self) -> dict[str, Step]:
        return {s.name: s for s in self.steps}

    @cached_property
    def transition_by_name(self) -> dict[str, Transition]:
        return {t.name: t for t in self.transitions}

    @cached_property
    def variable_by_name(self) -> dict[str, VarDecl]:
        return {v.name: v for v in self.variables}

    @cached_property
    def initial_steps(self) -> frozenset[str]:
        return frozenset(s.name for s in self.steps if s.initial)

    def vars_of(self, kind: VarKind) -> tuple[VarDecl, ...]:
        """Return the declared variables of one kind, in declaration order."""
        return tuple(v for v in self.variables if v.kind == kind)

    @cached_property
    def inputs(self) -> tuple[VarDecl, ...]:
        return self.vars_of(VarKind.INPUT)

    @cached_property
    def internals(self) -> tuple[VarDecl, ...]:
        return self.vars_of(VarKind.INTERNAL)

    @cached_property
    def outputs(self) -> tuple[VarDecl, ...]:
        return self.vars_of(VarKind.OUTPUT)

    @cached_property
    def stored_actions(self) -> tuple[StoredAction, ...]:
        return tuple(a for a in self.actions if isinstance(a, StoredAction))

    @cached_property
    def continuous_actions(self) -> tuple[ContinuousAction, ...]:
        return tuple(a for a in self.actions if isinstance(a, ContinuousAction))

    def actions_of(self, step: str) -> tuple[Action, ...]:
        """Return the actions attached to ``step``."""
        return tuple(a for a in self.actions if a.step == step)

    @cached_property
    def graph(self) -> nx.DiGraph:
        """Return the bipartite step/transition graph: nodes ('S', name) and ('T', name)."""
        import networkx as nx

        g = nx.DiGraph()
        for s in self.steps:
            g.add_node(("S", s.name), kind="step", initial=s.initial)
        for t in self.transitions:
            g.add_node(("T", t.name), kind="transition")
            for p in t.pre:
                g.add_edge(("S", p), ("T", t.name))
            for q in t.post:
                g.add_edge(("T", t.name), ("S", q))
        return g

    def downstream(self, step: str) -> tuple[Transition, ...]:
        """Return the transitions that ``step`` enables (it is in their pre set)."""
        return tuple(t for t in self.transitions if step in t.pre)

    def upstream(self, step: str) -> tuple[Transition, ...]:
        """Return the transitions that activate ``step``."""
        return tuple(t for t in self.transitions if step in t.post)
