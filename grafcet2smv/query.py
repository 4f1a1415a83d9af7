"""Return what a check is asked, under which assumption, and the names exports share with checkers.

A ``Query`` (a resolved CTL formula) is checked on a ``Target`` (a GRAFCET,
with the plan behind it) under an assumption: ``commands-finish`` (spec §5:
every command eventually finishes, one ``Justice`` constraint per command
step) or ``none``. The exporters (export/) write these and the checkers
(check/) read them, so they live below both: export/ never imports check/.

The identifiers at the end are the ones a micro-step export writes and a tool
adapter reads back from the tool's output (the stable-state marker, the
event transition, the error code); both sides name them from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from .ctl import syntax as s
from .grafcet.model import Grafcet
from .transform.plan_to_grafcet import PlanGrafcet, TraceMap

COMMANDS_FINISH = "commands-finish"
NO_ASSUMPTION = "none"
ASSUMPTIONS = (COMMANDS_FINISH, NO_ASSUMPTION)


@dataclass(frozen=True)
class Justice:
    """A justice constraint on events: infinitely often, step not active or ``input`` true (§5)."""

    step: str
    input: str


@dataclass(frozen=True)
class Target:
    """What is checked: a GRAFCET, with the plan trace map behind it if it came from a plan."""

    grafcet: Grafcet
    trace: TraceMap | None = None
    plan_grafcet: PlanGrafcet | None = None

    @staticmethod
    def of_plan(pg: PlanGrafcet) -> Target:
        return Target(pg.grafcet, pg.trace, pg)


def commands_finish(target: Target) -> tuple[Justice, ...]:
    """Return the default plan assumption: every command eventually finishes (spec §5)."""
    if target.trace is None:
        return ()
    return tuple(
        Justice(step, target.trace.command_input[cmd])
        for cmd, step in target.trace.command_step.items()
    )


def justice_for(target: Target, assumption: str) -> tuple[Justice, ...]:
    """Return the justice constraints of an assumption name."""
    if assumption == COMMANDS_FINISH:
        return commands_finish(target)
    if assumption == NO_ASSUMPTION:
        return ()
    raise ValueError(f"unknown assumption {assumption!r}; known: {', '.join(ASSUMPTIONS)}")


@dataclass(frozen=True)
class Query:
    """One property to check: its id, resolved formula and the text it was written as."""

    id: str
    formula: s.Formula  # resolved (atoms are Pred/Flag)
    text: str


def needs_fairness(f: s.Formula) -> bool:
    """Return True if fair and unfair CTL may disagree on ``f`` (it has AF, AU or EG).

    Every state of a plan's Kripke structure has a fair path (all commands
    finishing at every event), so EX, EU (hence EF, AX, AG) are the same on
    fair and on all paths; only EG (hence AF, AU) differs.
    """
    return any(isinstance(g, s.AF | s.AU | s.EG) for g in s.subformulas(f))


# ---------------------------------------------------------------- identifiers of the exports

STABLE_MARK = "aux_stable"  # SMV export: TRUE in the states of the Kripke structure (spec §3)
EVENT_TRANSITION = "aux_event"  # GAL export: the transition that starts one external event
ERROR_CODE = "aux_err"  # both exports: the error sink code, 0 while there is no error
ERROR_CODES = {1: "conflict", 2: "range", 3: "unstable"}
