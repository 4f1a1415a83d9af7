"""Return the mission interpreter: the plan's GRAFCET evolved with the reference semantics.

Every tick is one external event (``grafcet.semantics.event``) whose inputs are
the ``<id>Finished`` signals the vehicles have raised. A command whose step is
active in the stable situation is dispatched to its vehicle (through the trace
map); the GRAFCET's condition variables make the UAV's takeOff wait for the
UGV's drop exactly as in the checked model.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..grafcet.expr import Value
from ..grafcet.semantics import Situation, event, initial_situation
from ..transform.plan_to_grafcet import PlanGrafcet


@dataclass
class MissionRunner:
    """The plan's GRAFCET in execution: situation, inputs, dispatched commands."""

    pg: PlanGrafcet
    situation: Situation = field(init=False)
    inputs: dict[str, Value] = field(init=False)
    previous: dict[str, Value] | None = field(default=None, init=False)
    dispatched: set[str] = field(default_factory=set, init=False)
    error: str | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        g = self.pg.grafcet
        self.situation = initial_situation(g)
        self.inputs = {v.name: False for v in g.inputs}

    def active_commands(self) -> list[str]:
        """Return the commands whose steps are active, in plan order."""
        steps = self.pg.trace.steps
        active = {steps[s].command for s in self.situation.active if steps[s].command is not None}
        return [c for c in self.pg.plan.commands if c in active]

    def finish(self, command: str) -> None:
        """Raise the ``<command>Finished`` input for the next event."""
        self.inputs[self.pg.trace.command_input[command]] = True

    def step(self) -> list[str]:
        """Run one external event; return the commands newly dispatched."""
        if self.error is not None:
            return []
        out = event(self.pg.grafcet, self.situation, self.inputs, self.previous)
        self.previous = dict(self.inputs)
        if out.error is not None:
            self.error = out.detail
            return []
        self.situation = out.situation
        new = [c for c in self.active_commands() if c not in self.dispatched]
        self.dispatched.update(new)
        return new

    def ended(self, vehicle: str) -> bool:
        """Return True when no step of ``vehicle``'s mission is active."""
        return not (set(self.pg.trace.mission_steps[vehicle]) & self.situation.active)

    @property
    def all_ended(self) -> bool:
        """Return True when every mission has ended."""
        return all(self.ended(m.vehicle) for m in self.pg.plan.missions)
